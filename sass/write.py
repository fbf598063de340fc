"""Write workbooks that open cleanly in Excel and LibreOffice.

Used to build the shipped data from its cited sources and by tests to write (broken)
fixtures. Writing is atomic: a temporary file in the same folder is renamed over the target,
so a failed write never leaves half a workbook behind.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from openpyxl import Workbook
from openpyxl.styles import Alignment, Font, PatternFill
from openpyxl.utils import get_column_letter


@dataclass(frozen=True)
class SheetData:
    """Headers (with units) and rows of one sheet."""

    name: str
    headers: Sequence[str]
    rows: Sequence[Sequence[Any]]
    widths: dict[str, float] = field(default_factory=dict)


HEADER_FONT = Font(bold=True, color="FFFFFF")
HEADER_FILL = PatternFill("solid", fgColor="305496")


def write_workbook(path: str | Path, sheets: Sequence[SheetData], readme: Sequence[str]) -> Path:
    """Write ``sheets`` plus a leading ``README`` sheet to ``path``, atomically.

    Parameters
    ----------
    path
        Target ``.xlsx`` file.
    sheets
        The data sheets, in order. Each gets one bold header row and frozen panes below it.
    readme
        Lines of the README sheet that explains the format.
    """
    path = Path(path)
    wb = Workbook()
    ws = wb.active
    ws.title = "README"
    for line in readme:
        ws.append([line])
        ws.cell(row=ws.max_row, column=1).alignment = Alignment(wrap_text=True, vertical="top")
    ws.column_dimensions["A"].width = 110
    ws["A1"].font = Font(bold=True, size=14)
    for sheet in sheets:
        ws = wb.create_sheet(sheet.name)
        ws.append(list(sheet.headers))
        for row in sheet.rows:
            ws.append(list(row))
        for j, head in enumerate(sheet.headers, start=1):
            cell = ws.cell(row=1, column=j)
            cell.font, cell.fill = HEADER_FONT, HEADER_FILL
            cell.alignment = Alignment(horizontal="center")
            longest = max(
                [len(str(head))] + [len(str(r[j - 1])) for r in sheet.rows if j <= len(r)]
            )
            width = sheet.widths.get(head, min(max(10, longest + 2), 60))
            ws.column_dimensions[get_column_letter(j)].width = width
        ws.freeze_panes = "A2"
    return save_atomic(wb, path)


def write_atomic(path: str | Path, write: Callable[[str], object], suffix: str = "") -> Path:
    """Create ``path`` atomically: ``write(tmp)`` fills a temporary file beside it, which is
    then renamed over ``path``; on any failure the temporary file is removed and ``path`` is
    left as it was. The one atomic writer of the toolkit (workbooks, plots, CSV, JSON, PNG).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}-", suffix=suffix, dir=path.parent)
    os.close(fd)
    try:
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; an output is an ordinary file
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def save_atomic(wb: Workbook, path: Path) -> Path:
    """Save an openpyxl workbook to ``path`` atomically (:func:`write_atomic`)."""
    return write_atomic(path, wb.save, suffix=".xlsx")
