"""The examples in the docs run."""

from __future__ import annotations

import doctest
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_algorithm_example_runs():
    result = doctest.testfile(
        str(DOCS / "algorithm.md"), module_relative=False, optionflags=doctest.ELLIPSIS
    )
    assert result.attempted >= 4 and result.failed == 0
