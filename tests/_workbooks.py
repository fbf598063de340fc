"""Helpers that edit workbook copies in tests."""

from __future__ import annotations

from pathlib import Path

from openpyxl import load_workbook


def edit(folder: Path, file: str, sheet: str, changes: dict[str, object]) -> None:
    """Set cells of one sheet of a workbook copy, e.g. ``{"F12": "abc"}``."""
    path = folder / file
    wb = load_workbook(path)
    ws = wb[sheet]
    for cell, value in changes.items():
        ws[cell] = value
    wb.save(path)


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
