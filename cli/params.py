"""Shared click options and parameter types: ``--data``, ``--agent``, ``--posture``."""

from __future__ import annotations

import json
import math
from pathlib import Path

import click
import numpy as np

from sass.database import Database, load_database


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
