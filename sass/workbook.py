"""Read workbook sheets into validated tables, never writing to the file.

Each cell is checked against its column's schema; every problem is collected with its
``file!sheet!cell`` address. Values come out in SI units (radians, N·m, m, kg, s), converted by
the unit in their header.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from openpyxl import load_workbook
from openpyxl.utils import get_column_letter

from .errors import Problem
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


def _text(value: Any) -> str:
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value).strip()


def _blank(value: Any, numeric: bool = False) -> bool:
    """An empty cell; in a numeric column a lone '-' is empty too, as in printed tables."""
    if isinstance(value, str):
        return value.strip() in (("", "-") if numeric else ("",))
    return value is None


def _number(value: Any) -> float | None:
    if isinstance(value, bool):
        return None
    if isinstance(value, int | float):
        return float(value)
    try:
        return float(str(value).strip())
    except ValueError:
        return None


def _check(col: Column, value: Any, unit_factor: float) -> tuple[Any, str | None]:
    """Convert one cell; return (value, problem message or None)."""
    if _blank(value, numeric=col.kind != "text"):
        return None, None if col.blank else f"empty cell; expected {_expect(col)}"
    if col.kind == "text":
        s = _text(value)
        if col.choices and s not in col.choices:
            return s, f"{s!r} is not allowed; expected one of {', '.join(col.choices)}"
        return s, None
    x = _number(value)
    if x is None or not math.isfinite(x):
        return None, f"{value!r} is not a number; expected {_expect(col)}"
    if col.positive and x <= 0:
        return x, f"{x:g} must be greater than 0"
    if col.nonnegative and x < 0:
        return x, f"{x:g} must not be negative"
    si = x * unit_factor  # bounds are in SI, so a value typed in another unit is caught too
    if (col.lo is not None and si < col.lo) or (col.hi is not None and si > col.hi):
        floor = 0 if (col.nonnegative or col.positive) else None
        lo = col.lo if col.lo is not None else floor
        lo = "-inf" if lo is None else f"{lo:g}"
        hi = "inf" if col.hi is None else f"{col.hi:g}"
        if unit_factor == 1.0:
            return x, f"{x:g} is outside [{lo}, {hi}]"
        return x, (
            f"{x:g} ({si:g} in SI units) is outside [{lo}, {hi}]; check the value and "
            "the unit in the header"
        )
    return x * unit_factor, None


def _expect(col: Column) -> str:
    if col.kind == "text":
        return "one of " + ", ".join(col.choices) if col.choices else "text"
    return f"a number ({col.kind} in {expected_units(col.kind)})"


def read_sheet(ws, file: str, schema: Sheet, problems: list[Problem]) -> Table:
    """Validate one openpyxl worksheet against ``schema``; append problems, return the table."""
    rows = ws.iter_rows()
    try:
        header = next(rows)
    except StopIteration:
        problems.append(
            Problem(file, schema.name, "A1", "the sheet is empty; expected a header row")
        )
        return Table(file, schema.name, (), (), complete=False)
    kinds = {c.name: c.kind for c in schema.columns}
    complete = True
    where: dict[str, tuple[int, float]] = {}  # column name -> (index, unit factor)
    extra = []
    for j, cell in enumerate(header):
        if _blank(cell.value):
            continue
        head = str(cell.value).strip()
        split = split_header(head, kinds)
        addr = f"{get_column_letter(j + 1)}1"
        if split is None:
            extra.append(head)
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
    extra_at = {str(c.value).strip(): j for j, c in enumerate(header) if not _blank(c.value)}
    out, addrs, every = [], [], []
    for row_no, r in enumerate(rows, start=2):
        if all(_blank(c.value) for c in r):
            continue
        values: dict[str, Any] = {}
        cells: dict[str, str] = {}
        ok = True
        for col in schema.columns:
            if col.name not in where:
                continue
            j, f = where[col.name]
            value = r[j].value if j < len(r) else None
            addr = f"{get_column_letter(j + 1)}{row_no}"
            cells[col.name] = addr
            v, msg = _check(col, value, f)
            if msg:
                problems.append(Problem(file, schema.name, addr, msg))
                ok = False
            values[col.name] = v
        for head in extra:
            j = extra_at[head]
            values[head] = r[j].value if j < len(r) else None
            cells[head] = f"{get_column_letter(j + 1)}{row_no}"
        every.append(values)
        if ok:  # a row with a bad cell stays out of the cross-checks; its problem is reported
            out.append(values)
            addrs.append(cells)
    return Table(file, schema.name, tuple(out), tuple(addrs), tuple(extra), complete, tuple(every))


def read_workbook(
    path: Path, sheets: tuple[Sheet, ...], problems: list[Problem]
) -> dict[str, Table]:
    """Read and validate every sheet of one workbook; a missing sheet is a problem.

    The workbook is opened read-only and its bytes are never written.
    """
    file = os.path.basename(path)
    try:
        wb = load_workbook(path, read_only=True, data_only=True)
    except FileNotFoundError:
        problems.append(Problem(file, "", "", f"file not found: {path}"))
        return {}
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
