"""Shared click options and parameter types: ``--data``, ``--agent``, ``--posture``."""

from __future__ import annotations

import json
import math
import os
import re
import tempfile
from pathlib import Path

import click
import numpy as np

from sass.database import Database, load_database
from sgm.dynamics import GRAVITY


class CliError(click.ClickException):
    """A user-facing error: one message, exit code 2."""

    exit_code = 2


def data_option(f):
    """``--data DIR``: the workbook folder to use instead of the shipped one."""
    return click.option(
        "--data",
        "data_dir",
        type=click.Path(file_okay=False, path_type=Path),
        default=None,
        envvar="SGM_DATA",
        show_envvar=True,
        help="Folder of edited workbooks (e.g. one made by 'sgm sass template').",
    )(f)


def database(data_dir: Path | None) -> Database:
    if data_dir is not None and not data_dir.is_dir():
        raise click.BadParameter(f"{data_dir} is not a folder", param_hint="--data")
    return load_database(data_dir)


def parse_posture(text: str | None, db: Database, option: str = "--posture") -> dict[str, float]:
    """``"knee=60,hip=30"`` → {dof: degrees}; every DOF must be known."""
    out: dict[str, float] = {}
    if not text:
        return out
    for part in text.split(","):
        if not part.strip():
            continue
        key, eq, value = part.partition("=")
        key = key.strip()
        if not eq:
            raise click.BadParameter(f"{part.strip()!r} is not DOF=DEGREES", param_hint=option)
        if key in out:
            raise click.BadParameter(f"{key} is given twice", param_hint=option)
        if key not in db.dofs:
            raise click.BadParameter(
                f"unknown DOF {key!r}; expected one of {', '.join(db.dofs)}", param_hint=option
            )
        try:
            out[key] = float(value)
        except ValueError:
            raise click.BadParameter(
                f"{key}={value.strip()!r} is not a number of degrees", param_hint=option
            ) from None
        if not math.isfinite(out[key]):
            raise click.BadParameter(f"{key}={value.strip()!r} is not finite", param_hint=option)
    return out


def finite(ctx, param, value):
    """click callback: refuse nan and inf for a float option."""
    if value is not None and not math.isfinite(value):
        raise click.BadParameter(f"{value} is not a finite number")
    return value


def to_json(obj) -> str:
    """JSON text in which infinite or undefined numbers become null (strict JSON has none)."""

    def clean(x):
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, list | tuple):
            return [clean(v) for v in x]
        if isinstance(x, float) and not math.isfinite(x):
            return None
        return x

    return json.dumps(clean(obj), indent=2, allow_nan=False)


def posture_vector(posture_deg: dict[str, float], dofs) -> np.ndarray:
    """Degrees by DOF name → q [rad] in ``dofs`` order; DOFs not named are 0."""
    return np.radians([posture_deg.get(d, 0.0) for d in dofs])


MAX_LOAD_N = 5000.0  # the heaviest load any command accepts [N] (≈ 510 kg)


def parse_load(text: str) -> float:
    """``"45N"``, ``"45"`` (newtons) or ``"4.5kg"`` → newtons; negative loads are refused."""
    m = re.fullmatch(
        r"\s*([-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:e[-+]?[0-9]+)?)\s*(n|kg)?\s*",
        text,
        re.IGNORECASE,
    )
    if not m:
        raise click.BadParameter(
            f"{text!r} is not a load; expected e.g. 45N or 4.5kg", param_hint="--load"
        )
    value = float(m.group(1)) * (-GRAVITY[2] if (m.group(2) or "n").lower() == "kg" else 1.0)
    if value < 0:
        raise click.BadParameter(
            f"{text!r}: a load must not be negative (it hangs from the hand, downwards)",
            param_hint="--load",
        )
    if not math.isfinite(value) or value > MAX_LOAD_N:
        raise click.BadParameter(
            f"{text!r}: expected a load of at most {MAX_LOAD_N:g} N", param_hint="--load"
        )
    return value


def write_text_atomic(path: Path, text: str | bytes) -> None:
    """Write ``text`` (or bytes) to ``path`` through a temporary file and a rename."""
    path = Path(path)
    if path.is_dir():
        raise CliError(f"{path} is a folder; expected a file name")
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}-", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(text.encode() if isinstance(text, str) else text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
