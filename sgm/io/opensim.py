"""OpenSim storage files: coordinates (``.mot``) and other time series (``.sto``).

The format (OpenSim's ``Storage``/``TimeSeriesTable``): header lines of ``key=value``
(``nRows``, ``nColumns``, ``inDegrees``), free text, then ``endheader``; one line of
tab-separated column labels beginning with ``time``; then one row per time, tab- or
space-separated numbers. ``inDegrees=yes`` says that rotational coordinates are in degrees;
translations (``pelvis_tx``) and generalised forces are in SI units whatever it says.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sass.write import write_atomic

from .errors import MotionFileError

__all__ = ["TRANSLATIONS", "Storage", "read_storage", "write_storage"]

#: Columns of OpenSim's gait models that are translations [m], never converted from degrees.
TRANSLATIONS = frozenset({"pelvis_tx", "pelvis_ty", "pelvis_tz"})


@dataclass(frozen=True, eq=False)
class Storage:
    """The content of a storage file, rotations in radians.

    Attributes
    ----------
    path
        The file read.
    name
        Its first header line (``Coordinates``, ``Inverse Dynamics``).
    t
        Time [s], (S,), increasing.
    columns
        The column labels after ``time``.
    data
        (S, len(columns)): rotations [rad] (converted when ``inDegrees=yes``), translations
        [m], forces [N] and moments [N·m] as stored.
    in_degrees
        Whether the file stored its rotations in degrees.
    first_data_line
        The file line of the first row (1-based), for messages.
    """

    path: str
    name: str
    t: np.ndarray
    columns: tuple[str, ...]
    data: np.ndarray
    in_degrees: bool
    first_data_line: int

    def __contains__(self, column: str) -> bool:
        return column in self.columns

    def __getitem__(self, column: str) -> np.ndarray:
        try:
            return self.data[:, self.columns.index(column)]
        except ValueError:
            raise MotionFileError(
                self.path, None, f"no column {column!r}; the file has: {', '.join(self.columns)}"
            ) from None


def _is_rotation(column: str) -> bool:
    return column not in TRANSLATIONS and not column.endswith(("_force", "_moment"))


def read_storage(path: str | Path) -> Storage:
    """Read an OpenSim ``.mot`` or ``.sto`` file.

    Raises
    ------
    MotionFileError
        Naming the file and line: no ``endheader``, no ``time`` column, a row with the wrong
        number of values, a value that is not a finite number, times that do not increase,
        fewer rows than ``nRows`` says (a truncated file).
    """
    path = Path(path)
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    header: dict[str, str] = {}
    try:
        end = next(i for i, ln in enumerate(lines) if ln.strip().lower() == "endheader")
    except StopIteration:
        raise MotionFileError(
            path, None, "no 'endheader' line; expected an OpenSim storage file (.mot, .sto)"
        ) from None
    for ln in lines[:end]:
        if "=" in ln:
            k, _, v = ln.partition("=")
            header[k.strip().lower()] = v.strip()
    label_line = end + 1
    while label_line < len(lines) and not lines[label_line].strip():
        label_line += 1
    if label_line >= len(lines):
        raise MotionFileError(path, end + 1, "no column labels after 'endheader'")
    labels = (
        lines[label_line].split("\t") if "\t" in lines[label_line] else lines[label_line].split()
    )
    labels = [c.strip() for c in labels if c.strip()]
    if not labels or labels[0].lower() != "time":
        raise MotionFileError(
            path, label_line + 1, f"the first column is {labels[:1]}; expected 'time'"
        )
    n = len(labels)
    rows, numbers = [], []
    for i in range(label_line + 1, len(lines)):
        text = lines[i].strip()
        if not text:
            continue
        values = text.split()
        if len(values) != n:
            raise MotionFileError(
                path, i + 1, f"{len(values)} values; expected {n} (time and {n - 1} columns)"
            )
        try:
            row = [float(v) for v in values]
        except ValueError as exc:
            raise MotionFileError(path, i + 1, f"not a number: {exc}") from None
        bad = [labels[k] for k, v in enumerate(row) if not np.isfinite(v)]
        if bad:
            raise MotionFileError(path, i + 1, f"not a finite number in {', '.join(bad)}")
        rows.append(i + 1)
        numbers.append(row)
    if not numbers:
        raise MotionFileError(path, label_line + 1, "no data rows after the column labels")
    expected = header.get("nrows") or header.get("datarows")
    if expected and expected.isdigit() and int(expected) > len(numbers):
        raise MotionFileError(
            path,
            rows[-1],
            f"the file ends after {len(numbers)} rows; its header says "
            f"nRows={expected} (truncated?)",
        )
    data = np.array(numbers)
    t = data[:, 0]
    back = np.flatnonzero(np.diff(t) <= 0)
    if len(back):
        k = int(back[0]) + 1
        raise MotionFileError(
            path, rows[k], f"time {t[k]:g} s does not increase (previous row {t[k - 1]:g} s)"
        )
    in_degrees = header.get("indegrees", "no").lower().startswith("y")
    columns = tuple(labels[1:])
    values = data[:, 1:].copy()
    if in_degrees:
        rot = np.array([_is_rotation(c) for c in columns], bool)
        values[:, rot] = np.radians(values[:, rot])
    name = lines[0].strip() if lines and "=" not in lines[0] else path.stem
    return Storage(str(path), name, t, columns, values, in_degrees, rows[0])


def write_storage(
    path: str | Path,
    t,
    columns: dict[str, np.ndarray],
    *,
    name: str = "Coordinates",
    in_degrees: bool = True,
) -> Path:
    """Write an OpenSim storage file: ``time`` then ``columns`` (rotations given in radians,
    written in degrees when ``in_degrees``; translations [m] as given)."""
    path = Path(path)
    t = np.asarray(t, dtype=float)
    labels = list(columns)
    cols = []
    for c in labels:
        v = np.asarray(columns[c], dtype=float)
        cols.append(np.degrees(v) if in_degrees and _is_rotation(c) else v)
    data = np.column_stack([t, *cols]) if cols else t[:, None]
    head = [
        name,
        "version=1",
        f"nRows={len(t)}",
        f"nColumns={len(labels) + 1}",
        f"inDegrees={'yes' if in_degrees else 'no'}",
        "",
        "Units are S.I. units (second, meters, Newtons, ...)",
        "If the header above contains a line with 'inDegrees', this indicates whether "
        "rotational values are in degrees (yes) or radians (no).",
        "",
        "endheader",
        "\t".join(["time", *labels]),
    ]
    body = ["\t".join(f"{v:.8f}" for v in row) for row in data]
    text = "\n".join(head + body) + "\n"
    # atomically, into a folder made if need be, as every output of the toolkit
    write_atomic(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    return path
