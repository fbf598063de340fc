"""Shared fixtures: the shipped database, and editable copies of it for broken-workbook tests."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from sass import default_data_dir, load_database
from sass.schema import WORKBOOKS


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
