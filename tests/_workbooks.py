"""Helpers that edit workbook copies in tests.

Tests address a cell by its column header and a row match, never by a cell letter, so that a
column or a DOF added to the data moves the address and not the test:
``c = cell(folder, "strength.xlsx", "curves", "c1_mgh", dof="knee", direction="flexion")``
gives ``"F12"``, which both the edit and the expected ``file!sheet!cell`` message use.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from openpyxl import load_workbook


def edit(folder: Path, file: str, sheet: str, changes: dict[str, object]) -> None:
    """Set cells of one sheet of a workbook copy, e.g. ``{"F12": "abc"}``."""
    path = folder / file
    wb = load_workbook(path)
    ws = wb[sheet]
    for cell, value in changes.items():
        ws[cell] = value
    wb.save(path)


def headers(folder: Path, file: str, sheet: str) -> list[str]:
    """The headers in row 1 of a sheet, in order."""
    wb = load_workbook(folder / file, read_only=True)
    heads = [c.value for c in next(wb[sheet].iter_rows(max_row=1))]
    wb.close()
    return heads


def header_cell(folder: Path, file: str, sheet: str, header: str) -> str:
    """The column letter of a header in row 1."""
    wb = load_workbook(folder / file, read_only=True)
    for cell in next(wb[sheet].iter_rows(max_row=1)):
        if cell.value == header:
            letter = cell.column_letter
            wb.close()
            return letter
    wb.close()
    raise KeyError(header)


def find_row(folder: Path, file: str, sheet: str, **match) -> int:
    """The 1-based row number of the first data row whose cells equal ``match``."""
    wb = load_workbook(folder / file, read_only=True)
    rows = wb[sheet].iter_rows(values_only=True)
    heads = list(next(rows))
    for n, row in enumerate(rows, start=2):
        if all(row[heads.index(k)] == v for k, v in match.items()):
            wb.close()
            return n
    wb.close()
    raise KeyError(match)


def cell(folder: Path, file: str, sheet: str, header: str, row: int | None = None, **match) -> str:
    """The address (``"F12"``) of the cell under ``header`` in one row of a sheet.

    The row is the first data row whose cells equal ``match``, or ``row`` when given (``row=1``
    is the header cell itself), or else the first data row (2).
    """
    if match:
        if row is not None:
            raise TypeError("give row or a match, not both")
        row = find_row(folder, file, sheet, **match)
    return f"{header_cell(folder, file, sheet, header)}{2 if row is None else row}"


def append_rows(folder: Path, file: str, sheet: str, rows: list[dict[str, object]]) -> list[int]:
    """Append rows given as ``{header: value}`` (other cells empty); return their row numbers."""
    path = folder / file
    wb = load_workbook(path)
    ws = wb[sheet]
    heads = [c.value for c in ws[1]]
    out = []
    for values in rows:
        unknown = set(values) - set(heads)
        if unknown:
            raise KeyError(sorted(unknown))
        ws.append([values.get(h) for h in heads])
        out.append(ws.max_row)
    wb.save(path)
    return out


def delete_rows(folder: Path, file: str, sheet: str, **match) -> int:
    """Delete every data row whose cells equal ``match``; return how many were deleted."""
    path = folder / file
    wb = load_workbook(path)
    ws = wb[sheet]
    heads = [c.value for c in ws[1]]
    cols = {k: heads.index(k) + 1 for k in match}
    gone = 0
    for r in range(ws.max_row, 1, -1):
        if all(ws.cell(row=r, column=cols[k]).value == v for k, v in match.items()):
            ws.delete_rows(r)
            gone += 1
    wb.save(path)
    return gone


def q_of(db, **deg: float) -> np.ndarray:
    """A posture in the database's DOF order [rad], from angles by DOF name [deg]; DOFs not
    named are 0."""
    q = np.zeros(len(db.dofs))
    for dof, value in deg.items():
        q[db.dof_index(dof)] = np.radians(value)
    return q
