"""Read workbook sheets into validated tables, never writing to the file.

Each cell is checked against its column's schema; every problem is collected with its
``file!sheet!cell`` address. Values come out in SI units (radians, N·m, m, kg, s), converted by
the unit in their header.
"""

from __future__ import annotations

import datetime
import os
import stat
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from openpyxl import load_workbook
from openpyxl.utils import get_column_letter
from openpyxl.worksheet._reader import FORMULA_TAG, WorkSheetParser

from .errors import NumberError, Problem
from .numbers import parse_number
from .schema import Column, Sheet
from .units import expected_units, factor, split_header


@dataclass(frozen=True)
class Table:
    """The data rows of one sheet: values in SI, and each value's cell address."""

    file: str
    sheet: str
    rows: tuple[dict[str, Any], ...]
    cells: tuple[dict[str, str], ...]
    extra: tuple[str, ...] = field(default=())  # headers outside the schema, kept verbatim
    complete: bool = True  # False when the sheet, a required column or a unit is wrong
    every_row: tuple[dict[str, Any], ...] = ()  # with the rows left out (bad cells as None)

    def problem(self, i: int, column: str, message: str) -> Problem:
        """A problem at row ``i``'s cell of ``column`` (or the row's first cell)."""
        cells = self.cells[i]
        return Problem(
            self.file, self.sheet, cells.get(column) or next(iter(cells.values())), message
        )


class _CellParser(WorkSheetParser):
    """openpyxl's sheet parser, keeping both a formula and its cached value.

    With ``data_only=True`` openpyxl returns the cached value and forgets the formula, so a
    formula that was never computed (a workbook written by a script) would read as blank.
    """

    def parse_cell(self, element):
        cell = super().parse_cell(element)
        formula = element.find(FORMULA_TAG)
        if formula is not None:
            cell["formula"] = "=" + formula.text if formula.text else "a shared formula"
        return cell


@dataclass(frozen=True)
class _Cell:
    value: Any
    data_type: str = "n"
    formula: str | None = None


_EMPTY = _Cell(None)


def _sparse_rows(ws) -> Iterator[tuple[int, dict[int, _Cell]]]:
    """(row number, {column number: cell}) of each row the sheet XML holds, cells as stored.

    Only the cells present in the file are seen, whatever the sheet's ``<dimension>`` record
    says: a stray cell at ``XFD1048576`` costs one cell, not a billion empty ones.
    """
    with ws._get_source() as src:
        parser = _CellParser(
            src,
            ws._shared_strings,
            data_only=True,
            epoch=ws.parent.epoch,
            date_formats=ws.parent._date_formats,
            timedelta_formats=ws.parent._timedelta_formats,
        )
        for idx, cells in parser.parse():
            yield (
                idx,
                {
                    c["column"]: _Cell(c["value"], c["data_type"], c.get("formula"))
                    for c in cells
                    if c["value"] is not None or c.get("formula")
                },
            )


def _text(value: Any) -> str:
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value).strip()


def _blank(value: Any, numeric: bool = False) -> bool:
    """An empty cell; in a numeric column a lone '-' is empty too, as in printed tables."""
    if isinstance(value, str):
        return value.strip() in (("", "-") if numeric else ("",))
    return value is None


def _check(col: Column, cell: _Cell, unit_factor: float) -> tuple[Any, str | None]:
    """Convert one cell; return (value, problem message or None)."""
    value = cell.value
    if cell.formula is not None and value is None:
        return None, (
            f"formula {cell.formula!r} has no computed value; open and save the workbook "
            "in Excel or LibreOffice, or type the value"
        )
    if cell.data_type == "e":
        return None, f"{value} is an error value; expected {_expect(col)}"
    if _blank(value, numeric=col.kind != "text"):
        return None, None if col.blank else f"empty cell; expected {_expect(col)}"
    if col.kind == "text":
        s = _text(value)
        if col.choices and s not in col.choices:
            return s, f"{s!r} is not allowed; expected one of {', '.join(col.choices)}"
        return s, None
    if isinstance(value, bool):
        return None, f"{str(value).upper()} is a true/false value; expected {_expect(col)}"
    if isinstance(value, datetime.date | datetime.time | datetime.timedelta):
        return None, (
            f"{value} is a date or time (the cell is formatted as one); expected "
            f"{_expect(col)}: format the cell as a number"
        )
    try:
        x = parse_number(value)
    except NumberError:
        return None, f"{value!r} is not a number; expected {_expect(col)}"
    if col.positive and x <= 0:
        return x, f"{x:g} must be greater than 0"
    if col.nonnegative and x < 0:
        return x, f"{x:g} must not be negative"
    if col.integer and not x.is_integer():
        return x, f"{x:g} is not a whole number; expected a count"
    si = x * unit_factor  # bounds are in SI, so a value typed in another unit is caught too
    if (col.lo is not None and si < col.lo) or (col.hi is not None and si > col.hi):
        floor = 0 if (col.nonnegative or col.positive) else None
        lo = col.lo if col.lo is not None else floor
        lo = "-inf" if lo is None else f"{lo / unit_factor:g}"
        hi = "inf" if col.hi is None else f"{col.hi / unit_factor:g}"
        unit = col.kind if unit_factor == 1.0 else "the unit in the header"
        if unit_factor == 1.0:
            return x, f"{col.name} {x:g} is outside [{lo}, {hi}]"
        return x, (
            f"{col.name} {x:g} is outside [{lo}, {hi}] (in {unit}); check the value and the "
            "unit in the header"
        )
    return si, None


def _expect(col: Column) -> str:
    if col.kind == "text":
        return "one of " + ", ".join(col.choices) if col.choices else "text"
    return f"a number ({col.kind} in {expected_units(col.kind)})"


def read_sheet(ws, file: str, schema: Sheet, problems: list[Problem]) -> Table:
    """Validate one openpyxl worksheet against ``schema``; append problems, return the table.

    Only the declared columns (and headers kept verbatim) are read, up to the last row that
    holds data in them; a row is identified by the sheet's key columns, and a second row
    with the same key is a problem that names both rows.
    """
    rows = _sparse_rows(ws)
    first = next(rows, None)
    if first is None or first[0] != 1 or not any(not _blank(c.value) for c in first[1].values()):
        problems.append(
            Problem(file, schema.name, "A1", "the sheet is empty; expected a header row")
        )
        return Table(file, schema.name, (), (), complete=False)
    header = first[1]
    kinds = {c.name: c.kind for c in schema.columns}
    complete = True
    where: dict[str, tuple[int, float]] = {}  # column name -> (column number, unit factor)
    extra: list[str] = []
    extra_at: dict[str, int] = {}
    for j in sorted(header):
        cell = header[j]
        if _blank(cell.value):
            continue
        head = str(cell.value).strip()
        split = split_header(head, kinds)
        addr = f"{get_column_letter(j)}1"
        if split is None:
            if head not in extra_at:
                extra.append(head)
                extra_at[head] = j
            continue
        name, unit = split
        col = schema.column(name)
        f = 1.0 if col.kind == "text" else factor(col.kind, unit)
        if f is None:
            problems.append(
                Problem(
                    file,
                    schema.name,
                    addr,
                    f"header {head!r}: unit {unit!r} does not fit {col.kind}; expected "
                    f"{name}_<unit> with unit one of {expected_units(col.kind)}",
                )
            )
            complete = False
            continue
        if name in where:
            problems.append(Problem(file, schema.name, addr, f"column {name!r} appears twice"))
            continue
        where[name] = (j, f)
    for col in schema.columns:
        if col.required and col.name not in where:
            want = col.name if col.kind == "text" else f"{col.name}_<{expected_units(col.kind)}>"
            problems.append(Problem(file, schema.name, "A1", f"missing column {want!r}"))
            complete = False
    read_at = {j for j, _ in where.values()} | set(extra_at.values())
    needed = [c for c in schema.columns if c.name in where and not c.blank]
    key_cols = [k for k in schema.key_columns() if k in where]
    seen: dict[tuple, int] = {}
    out, addrs, every = [], [], []
    for row_no, sparse in rows:
        r = {j: c for j, c in sparse.items() if j in read_at}
        if all(_blank(c.value) and c.formula is None for c in r.values()):
            continue  # empty in every column read: cells elsewhere are not data
        if needed and all(
            _blank(r.get(where[c.name][0], _EMPTY).value)
            and r.get(where[c.name][0], _EMPTY).formula is None
            for c in needed
        ):
            first_col = needed[0]
            addr = f"{get_column_letter(where[first_col.name][0])}{row_no}"
            names = ", ".join(c.name for c in needed)
            problems.append(
                Problem(
                    file,
                    schema.name,
                    addr,
                    f"row {row_no} holds no data, only a note or source; expected {names} "
                    "(or an empty row)",
                )
            )
            continue
        values: dict[str, Any] = {}
        cells: dict[str, str] = {}
        ok = True
        for col in schema.columns:
            if col.name not in where:
                continue
            j, f = where[col.name]
            addr = f"{get_column_letter(j)}{row_no}"
            cells[col.name] = addr
            v, msg = _check(col, r.get(j, _EMPTY), f)
            if msg:
                problems.append(Problem(file, schema.name, addr, msg))
                ok = False
            values[col.name] = v
        for head in extra:
            j = extra_at[head]
            cell = r.get(j, _EMPTY)
            values[head] = cell.value
            cells[head] = f"{get_column_letter(j)}{row_no}"
            if cell.formula is not None and cell.value is None:
                problems.append(
                    Problem(
                        file,
                        schema.name,
                        cells[head],
                        f"formula {cell.formula!r} has no computed value; open and save the "
                        "workbook in Excel or LibreOffice, or type the value",
                    )
                )
                ok = False
        every.append(values)
        if not ok:  # a row with a bad cell stays out of the cross-checks; it is reported
            continue
        key = tuple(values.get(k) for k in key_cols)
        if key_cols and key in seen:
            shown = ", ".join(_shown(schema, where, k, values.get(k)) for k in schema.key)
            what = f"with {shown}, like" if shown else "identical to"
            where_first = f"{file}!{schema.name}!{seen[key]}"
            at = [k for k in key_cols if values.get(k) is not None] or key_cols
            problems.append(
                Problem(
                    file,
                    schema.name,
                    cells[at[-1]],
                    f"row {row_no} is a second row {what} row {seen[key]}: rows "
                    f"{where_first} and {file}!{schema.name}!{row_no}; expected one row per "
                    f"{', '.join(schema.key) or 'set of values'}: delete or change one of them",
                )
            )
            continue
        seen[key] = row_no
        out.append(values)
        addrs.append(cells)
    return Table(file, schema.name, tuple(out), tuple(addrs), tuple(extra), complete, tuple(every))


def _shown(schema: Sheet, where: dict[str, tuple[int, float]], name: str, value: Any) -> str:
    """``name=value`` as typed in the sheet (a number back in its header's unit)."""
    if value is None:
        return f"{name} empty"
    if schema.column(name).kind == "text":
        return f"{name}={value!r}"
    return f"{name}={value / where[name][1]:g}"


def _refuse_special(path: Path, file: str) -> Problem | None:
    """A problem if ``path`` (as given) is not an ordinary file, checked before opening."""
    try:
        st = os.stat(path)  # follows symlinks: a link to /dev/null is a device
    except FileNotFoundError:
        return Problem(file, "", "", f"file not found: {path}")
    except OSError as exc:
        return Problem(file, "", "", f"cannot be read: {path} ({exc.strerror})")
    if stat.S_ISDIR(st.st_mode):
        return Problem(file, "", "", f"{path} is a folder; expected an xlsx workbook file")
    if not stat.S_ISREG(st.st_mode):
        kind = (
            "a named pipe (FIFO)"
            if stat.S_ISFIFO(st.st_mode)
            else "a device"
            if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode)
            else "not an ordinary file"
        )
        return Problem(file, "", "", f"{path} is {kind}; expected an xlsx workbook file")
    if not os.access(path, os.R_OK):
        return Problem(file, "", "", f"cannot be read: {path} (permission denied)")
    return None


def read_workbook(
    path: Path, sheets: tuple[Sheet, ...], problems: list[Problem]
) -> dict[str, Table]:
    """Read and validate every sheet of one workbook; a missing sheet is a problem.

    ``path`` is named as the user gave it (a symlink is not resolved in messages). A folder,
    FIFO or device is refused before it is opened. The workbook is opened read-only and its
    bytes are never written.
    """
    file = os.path.basename(path)
    refused = _refuse_special(Path(path), file)
    if refused is not None:
        problems.append(refused)
        return {}
    try:
        wb = load_workbook(path, read_only=True, data_only=True)
    except Exception as exc:  # openpyxl raises many types for a file that is not xlsx
        problems.append(Problem(file, "", "", f"cannot be read as an xlsx workbook ({exc})"))
        return {}
    try:
        tables = {}
        for schema in sheets:
            if schema.name not in wb.sheetnames:
                problems.append(
                    Problem(
                        file,
                        schema.name,
                        "",
                        f"missing sheet {schema.name!r}; the workbook "
                        f"has {', '.join(wb.sheetnames)}",
                    )
                )
                continue
            try:
                tables[schema.name] = read_sheet(wb[schema.name], file, schema, problems)
            except Exception as exc:  # sheets are parsed lazily: a corrupt one fails here
                problems.append(
                    Problem(file, schema.name, "", f"the sheet cannot be read ({exc})")
                )
        return tables
    finally:
        wb.close()
