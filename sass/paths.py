"""Where the shipped workbooks live: inside an installed wheel, or in a source checkout."""

from __future__ import annotations

from pathlib import Path

from .schema import WORKBOOKS


def default_data_dir() -> Path:
    """The folder of the shipped workbooks.

    A wheel carries them as ``sass/_data`` (mapped at build time); a checkout or an editable
    install finds them in the repository's ``data/``.
    """
    here = Path(__file__).resolve().parent
    for candidate in (here / "_data", here.parent / "data"):
        if all((candidate / name).is_file() for name in WORKBOOKS):
            return candidate
    raise FileNotFoundError(
        f"the shipped workbooks were not found in {here / '_data'} or {here.parent / 'data'}"
    )
