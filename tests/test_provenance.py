"""The shipped workbooks are exactly what data/provenance rebuilds from the cited sources."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest
from openpyxl import load_workbook

from sass.schema import WORKBOOKS

ROOT = Path(__file__).resolve().parents[1]
BUILDER = ROOT / "data" / "provenance" / "build_workbooks.py"


def values(path: Path) -> dict[str, list[tuple]]:
    wb = load_workbook(path, read_only=True)
    try:
        return {ws.title: [tuple(r) for r in ws.iter_rows(values_only=True)] for ws in wb}
    finally:
        wb.close()


@pytest.fixture(scope="module")
def rebuilt(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("rebuilt")
    sys.path.insert(0, str(BUILDER.parent))
    try:
        spec = importlib.util.spec_from_file_location("build_workbooks", BUILDER)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        module.main(out)
    finally:
        sys.path.remove(str(BUILDER.parent))
    return out


@pytest.mark.parametrize("book", WORKBOOKS)
def test_builder_reproduces_the_shipped_workbook_cell_for_cell(rebuilt, book):
    shipped, again = values(ROOT / "data" / book), values(rebuilt / book)
    assert list(shipped) == list(again)  # the same sheets, in order
    for sheet in shipped:
        assert shipped[sheet] == again[sheet], f"{book}!{sheet} differs from its rebuild"
