"""Shared fixtures: the shipped database, and editable copies of it for broken-workbook tests."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from hypothesis import settings

from sass import default_data_dir, load_database
from sass.schema import WORKBOOKS

# The property tests draw the same examples on every run (a CI run must not fail on what a
# new random draw happens to find); SGM_HYPOTHESIS=hunt draws new ones to look for failures.
settings.register_profile("repeatable", derandomize=True)
settings.register_profile("hunt", derandomize=False)
settings.load_profile("hunt" if os.environ.get("SGM_HYPOTHESIS") == "hunt" else "repeatable")


@pytest.fixture(scope="session")
def db():
    return load_database()


@pytest.fixture
def data_copy(tmp_path) -> Path:
    """A writable copy of the shipped workbooks."""
    out = tmp_path / "data"
    out.mkdir()
    for name in WORKBOOKS:
        shutil.copyfile(default_data_dir() / name, out / name)
    return out


@pytest.fixture
def tiny_data(tmp_path) -> Path:
    """A writable folder of five tiny workbooks written by code (tests/_tiny_data.py): one DOF,
    two muscle groups, one figure; for tests of the format, not of the shipped numbers."""
    from _tiny_data import write_tiny_data

    return write_tiny_data(tmp_path / "tiny")
