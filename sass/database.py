"""The strength and anthropometry database: five workbooks, validated together.

:func:`load_database` reads ``strength.xlsx``, ``anthropometry.xlsx``, ``fatigue.xlsx``,
``agents.xlsx`` and ``figures.xlsx`` from one folder, checks every cell and every
cross-reference (:mod:`sass.builder`), and returns a frozen :class:`Database` of the records of
:mod:`sass.records`. Parsing is lazy (on first use) and cached by path, modification time and
size, so an edited workbook is re-read and an unchanged one is not. Nothing is ever written.

A database pickles as the workbook files it was read from and the SHA-256 of their bytes:
unpickling reads them again (or takes the cached database) and refuses files that changed.
"""

from __future__ import annotations

import hashlib
import os
import weakref
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, is_dataclass, replace
from functools import cached_property, lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from .builder import AGENT_NAME, Builder
from .checks import paper1990_problems, positive_strength_problems
from .errors import Problem, UnknownNameError, WorkbookError
from .figure import FigureSpec
from .paths import default_data_dir
from .records import (
    COMBOS,
    AgentRow,
    BodySize,
    Curve,
    Factor,
    Grid,
    MuscleGroup,
    PassiveTerm,
    Resolved,
    SegmentInertia,
)
from .resolved import StrengthTables
from .schema import WORKBOOKS
from .workbook import read_workbook

__all__ = [
    "AGENT_NAME",
    "COMBOS",
    "Curve",
    "Database",
    "Factor",
    "Grid",
    "MuscleGroup",
    "Resolved",
    "build_database",
    "load_database",
    "workbook_paths",
]


@dataclass(frozen=True, eq=False, repr=False)
class Database:
    """A validated strength and anthropometry database (values in SI units).

    Two databases are equal when they were read from the same files (resolved) with the same
    bytes (:attr:`digest`).
    """

    folder: Path
    files: dict[str, Path]
    dofs: tuple[str, ...]
    positive_motion: dict[str, str]
    groups: tuple[MuscleGroup, ...]
    resolved: dict[tuple[str, str, str], Resolved]  # (group name, sex, age group)
    neighbours: dict[str, tuple[Factor, ...]]
    handedness: dict[tuple[str, str], tuple[float, float]]  # (group, hand) -> (right, left)
    passive: dict[str, tuple[PassiveTerm, ...]]
    # the rows of strength.xlsx!paper1990 by column name (data/provenance reads them so)
    paper1990: tuple[Mapping[str, Any], ...]
    body: dict[str, BodySize]  # by sex
    segment_lengths: dict[tuple[str, str], float]  # (measure, sex) -> fraction of stature
    segment_inertia: dict[tuple[str, str], SegmentInertia]  # (segment, sex)
    rom: dict[str, tuple[float, float]]  # the range of motion in use (weight-bearing ankle)
    fatigue: dict[tuple[str, str], tuple[float, float, float]]  # (region, sex) -> F, R, r
    endurance: dict[str, tuple[float, float, float]]
    agents: dict[str, AgentRow]
    reference_stature: dict[str, float]
    figures: dict[str, FigureSpec]
    counts: dict[str, int] = field(default_factory=dict)
    #: SHA-256 (hex) of each workbook's bytes, by file name; what pickling checks.
    digest: dict[str, str] = field(default_factory=dict)
    #: Why the ``paper1990`` agent no longer gives Figure 2 (its stored multipliers against
    #: edited curves or Figure 2 values), or empty; that agent is refused while it is stale.
    stale: tuple[Problem, ...] = ()

    def __post_init__(self):
        # The database is cached and shared by every caller of load_database(): its mappings
        # are read-only views and its arrays non-writeable, so no caller can change another's.
        for f in fields(self):
            object.__setattr__(self, f.name, _frozen(getattr(self, f.name)))

    def __repr__(self) -> str:
        c = self.counts
        shown = ", ".join(
            f"{c[k]} {k}" for k in ("DOFs", "muscle groups", "agents", "figures") if k in c
        )
        return f"Database({str(self.folder)!r}: {shown})"

    # -- identity and pickling -------------------------------------------------------------
    def _source(self) -> tuple:
        return tuple(
            (name, os.path.realpath(p), self.digest.get(name))
            for name, p in sorted(self.files.items())
        )

    def __eq__(self, other) -> bool:
        if not isinstance(other, Database):
            return NotImplemented
        return self is other or (bool(self.digest) and self._source() == other._source())

    def __hash__(self) -> int:
        return hash(self._source())

    def __reduce__(self):
        shipped = default_data_dir()
        if all(Path(p) == shipped / name for name, p in self.files.items()):
            files = None  # the shipped data: the unpickling side's own copy
        else:
            files = {name: os.path.abspath(p) for name, p in self.files.items()}
        return (_unpickle, (files, dict(self.digest)))

    # -- lookups -------------------------------------------------------------------------
    def group(self, dof: str, direction: str) -> MuscleGroup:
        """The muscle group of ``dof`` that moves it in ``direction``."""
        if dof not in self.dofs:
            raise UnknownNameError("DOF", dof, self.dofs)
        for g in self.groups:
            if g.dof == dof and g.direction == direction:
                return g
        raise UnknownNameError(
            f"direction of {dof}", direction, [g.direction for g in self.groups if g.dof == dof]
        )

    def group_index(self, group: MuscleGroup) -> int:
        return self.groups.index(group)

    def dof_index(self, dof: str) -> int:
        if dof not in self.dofs:
            raise UnknownNameError("DOF", dof, self.dofs)
        return self.dofs.index(dof)

    def fatigue_params(self, group: MuscleGroup, sex: str) -> tuple[float, float, float]:
        """(F [1/s], R [1/s], r) of the 3CC-r model for a group and sex."""
        key = (group.fatigue_region, sex)
        return self.fatigue.get(key) or self.fatigue[(group.fatigue_region, "any")]

    @cached_property
    def strength_tables(self) -> StrengthTables:
        """The resolved strength models as arrays (:class:`sass.resolved.StrengthTables`)."""
        return StrengthTables.from_database(self)


def _unpickle(files: dict[str, str] | None, digest: dict[str, str]) -> Database:
    """The database of ``files`` (None: the shipped data), if their bytes are still ``digest``.

    Raises
    ------
    WorkbookError
        Naming each workbook whose bytes changed since the database was pickled.
    """
    paths = workbook_paths() if files is None else {n: Path(p) for n, p in files.items()}
    db = _cached(_stamp(paths))
    changed = [
        Problem(
            name,
            "",
            "",
            f"{paths[name]} changed since the database was pickled; expected the same bytes "
            "(unpickle where the same workbooks are)",
        )
        for name in sorted(paths)
        if db.digest.get(name) != digest.get(name)
    ]
    if changed:
        raise WorkbookError(changed)
    return db


# -- loading --------------------------------------------------------------------------------
def workbook_paths(folder: str | Path | None = None, overrides=()) -> dict[str, Path]:
    """The five workbook paths of a data folder, with single files overriding by name."""
    folder = Path(folder) if folder is not None else default_data_dir()
    paths = {name: folder / name for name in WORKBOOKS}
    for p in overrides:
        p = Path(p)
        if p.name not in WORKBOOKS:
            raise WorkbookError(
                [
                    Problem(
                        p.name,
                        "",
                        "",
                        f"not a database workbook; expected one of {', '.join(WORKBOOKS)}",
                    )
                ]
            )
        paths[p.name] = p
    return paths


def _stamp(paths: dict[str, Path]) -> tuple:
    """The cache key: each path as given, the file it resolves to, its mtime and size."""
    out = []
    for name, p in sorted(paths.items()):
        try:
            st = os.stat(p)
            out.append((name, str(p), str(p.resolve()), st.st_mtime_ns, st.st_size))
        except OSError:
            out.append((name, str(p), str(p), None, None))
    return tuple(out)


def load_database(path: str | Path | None = None, *, files=()) -> Database:
    """Load and validate the database in folder ``path`` (default: the shipped data).

    Parameters
    ----------
    path
        A folder holding the five workbooks, e.g. one written by ``sgm sass template``.
    files
        Single workbook files that replace the folder's file of the same name.

    Raises
    ------
    WorkbookError
        With every problem found, each addressed as ``file!sheet!cell``.
    """
    paths = workbook_paths(path, files)
    return _cached(_stamp(paths))


#: Every database still in use, by its files' stamp: the same files give the same object for
#: as long as someone holds it, however many other folders the bounded cache has seen since.
_LIVE: weakref.WeakValueDictionary[tuple, Database] = weakref.WeakValueDictionary()


def _cached(stamp: tuple) -> Database:
    db = _LIVE.get(stamp)
    if db is None:
        db = _LIVE[stamp] = _load_cached(stamp)
    return db


@lru_cache(maxsize=16)
def _load_cached(stamp: tuple) -> Database:
    paths = {name: Path(p) for name, p, *_ in stamp}  # as the user gave them, for messages
    return build_database(paths)


def build_database(paths: dict[str, Path]) -> Database:
    """Read, validate and cross-check the workbooks at ``paths`` (file name -> path).

    Raises
    ------
    WorkbookError
        With every problem found.
    """
    problems: list[Problem] = []
    tables = {name: read_workbook(p, WORKBOOKS[name], problems) for name, p in paths.items()}
    complete = all(
        schema.name in tables[name] and tables[name][schema.name].complete
        for name, sheets in WORKBOOKS.items()
        for schema in sheets
    )
    if not complete:  # a missing sheet, column or unit: cross-checks would only add noise
        raise WorkbookError(problems)
    # Rows with a bad cell were left out; the cross-checks run on the others, so one pass
    # reports every problem.
    builder = Builder(tables, problems)
    try:
        parts = builder.build()
    except (KeyError, StopIteration, TypeError, ValueError):
        if problems:  # a consequence of a row left out above; its cause is reported
            raise WorkbookError(problems) from None
        raise
    if problems:
        raise WorkbookError(problems)
    db = Database(
        folder=next(iter(paths.values())).parent,
        files=dict(paths),
        digest={name: _sha256(p) for name, p in paths.items()},
        **parts,
    )
    # what needs the strength evaluated: tau_max > 0 over every range of motion
    problems = positive_strength_problems(db, builder.model_rows)
    if problems:
        raise WorkbookError(problems)
    # the stored paper1990 multipliers against Figure 2: an edited curve leaves that agent
    # stale, which only its users need to hear of (sass.agent refuses it; validate warns)
    stale = paper1990_problems(db, tables)
    return replace(db, stale=tuple(stale)) if stale else db


def _sha256(path: Path) -> str:
    """SHA-256 (hex) of a file's bytes (an ordinary file: read_workbook checked it)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _frozen(x):
    """A read-only view of ``x``: mappings as ``MappingProxyType``, lists as tuples, sets as
    frozensets and arrays non-writeable, recursively (frozen dataclasses are kept; their
    arrays are made non-writeable)."""
    if isinstance(x, Mapping):
        return MappingProxyType({k: _frozen(v) for k, v in x.items()})
    if isinstance(x, list | tuple) and type(x) in (list, tuple):
        return tuple(_frozen(v) for v in x)
    if isinstance(x, set | frozenset):
        return frozenset(x)
    if isinstance(x, np.ndarray):
        x.setflags(write=False)
        return x
    if is_dataclass(x) and not isinstance(x, type):
        for f in fields(x):
            v = getattr(x, f.name)
            if isinstance(v, np.ndarray):
                v.setflags(write=False)
    return x
