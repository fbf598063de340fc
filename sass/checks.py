"""Checks of a built database that need its strength evaluated, not only its cells read.

:func:`sass.database.build_database` runs these after the records are built and before
anyone can use them:

- **τmax > 0 over the whole range of motion** (docs/sass.md): every muscle group is evaluated
  with the one strength path (:mod:`sass.resolved`) over its DOF's range of motion, for the
  1st and 99th percentiles of every sex and age group and for every named agent of
  ``agents.xlsx``, all in one call (members × angles × groups). Where τmax reaches 0 (a cosine
  past its zero, a Gaussian below 0.1 % of its peak, or a percentile below the 0.1 % floor of
  the mean), the cell of the row that serves the group is named: ``c2`` for the shape, ``c1_sd``
  for the spread, a grid point's ``sd`` or ``tau``.
- **The paper1990 agent reproduces Figure 2**: its multipliers in ``agents.xlsx`` are stored,
  not derived, so its τmax at each Figure 2 posture must equal ``strength.xlsx!paper1990`` to
  the printed precision (0.005 ft·lb), else both cells are named with the multiplier expected.
  A curve edited for one's own population leaves that agent stale without making the rest
  of the database wrong: the database loads, ``sass validate`` warns, and the agent itself
  is refused (:attr:`sass.database.Database.stale`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from statistics import NormalDist
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import Problem
from .records import COMBOS, Curve
from .resolved import resolve_strength
from .strength import body_size, curve_shape
from .units import UNITS
from .workbook import Table

if TYPE_CHECKING:  # annotations only: the database calls this module
    from .database import Database

#: Percentiles of every sex and age group whose strength must stay > 0 (docs/sass.md).
CHECK_PERCENTILES = (1.0, 99.0)
#: Samples of each DOF's range of motion; with c2 ≤ 20 /rad (the schema's bound) a cosine's zero
#: region is 9 deg wide, more than four samples of a 360-deg range.
N_ANGLES = 181
#: τmax at or below this fraction of a member's own peak over the range counts as 0.
ZERO = 1e-3
#: Figure 2 of Lee et al. 1990 prints ft·lb to two decimals: half a unit of the last digit.
PAPER1990_TOL_FTLB = 0.005
#: Figure 2 column read as each database DOF's angle (a modelling choice: the paper names the
#: rotation axes x, y, z but not their conventions; y is taken as the sagittal axis).
PAPER1990_AXES = {"shoulder": "shoulder_y", "elbow": "elbow_y", "wrist": "wrist_y"}

_NORMAL = NormalDist()
FT_LB = UNITS["torque"]["ftlb"]

# (table, row index, own angle [rad] or None) of each model, by id (sass.builder.model_rows)
ModelRows = dict[int, list[tuple[Table, int, float | None]]]


@dataclass(frozen=True)
class Members:
    """The fields of :class:`sass.agent.Agent` that :func:`sass.resolved.resolve_strength`
    reads, for a population built here (the agent module builds on the database)."""

    db: Any
    label: tuple[str, ...]
    sex: np.ndarray
    age_group: np.ndarray
    hand: np.ndarray
    strength_z: np.ndarray
    absolute: np.ndarray
    stature_m: np.ndarray
    mass_kg: np.ndarray
    multiplier: np.ndarray
    residual: np.ndarray


def members(db: Database, rows: list[tuple[str, str, str, float, float, str, dict]]) -> Members:
    """A population of ``(label, sex, age, stature pct, strength pct, hand, multipliers)``."""
    names = [g.name for g in db.groups]
    h, m = [], []
    for _, sex, _, ps, _, _, _ in rows:
        zs = _NORMAL.inv_cdf(ps / 100.0)
        hh, mm = body_size(db.body[sex], zs, zs)
        h.append(float(hh))
        m.append(float(mm))
    mult = np.ones((len(rows), len(names)))
    for k, row in enumerate(rows):
        for g, v in row[6].items():
            mult[k, names.index(g)] = v
    return Members(
        db=db,
        label=tuple(r[0] for r in rows),
        sex=np.array([r[1] for r in rows]),
        age_group=np.array([r[2] for r in rows]),
        hand=np.array([r[5] for r in rows]),
        strength_z=np.array([_NORMAL.inv_cdf(r[4] / 100.0) for r in rows]),
        absolute=np.ones(len(rows), dtype=bool),
        stature_m=np.array(h),
        mass_kg=np.array(m),
        multiplier=mult,
        residual=np.ones_like(mult),
    )


def _population(db: Database) -> Members:
    rows = [
        (f"{sex} {age} P{p:g}", sex, age, p, p, "right", {})
        for sex, age in COMBOS
        for p in CHECK_PERCENTILES
    ]
    for a in db.agents.values():
        ps = a.stature_percentile if a.stature_percentile is not None else a.percentile
        pf = a.strength_percentile if a.strength_percentile is not None else a.percentile
        rows.append((f"agent {a.name}", a.sex, a.age_group, ps, pf, a.hand, {}))
    # multipliers and fatigue scale τmax by a positive factor and are left out: a zero comes
    # from the tables, which is what the message must name
    return members(db, rows)


def positive_strength_problems(db: Database, rows: ModelRows) -> list[Problem]:
    """τmax ≤ 0 (or at the 0.1 % floor) anywhere in a group's range of motion, per serving row.

    Every DOF sweeps its range of motion at once (``N_ANGLES`` postures; neighbour factors
    are positive by the schema, so the neighbours' angles cannot make a zero), for every
    member of :func:`_population`, in one call.
    """
    pop = _population(db)
    rs = resolve_strength(pop)
    lo = np.array([db.rom[d][0] for d in db.dofs])
    hi = np.array([db.rom[d][1] for d in db.dofs])
    t = np.linspace(0.0, 1.0, N_ANGLES)[:, None]
    sweep = lo + (hi - lo) * t  # (n, n_dof): every DOF over its range at once
    s = rs(sweep[:, None, :])  # (n, members, groups)
    own = np.array([db.dof_index(g.dof) for g in db.groups])
    tau = np.moveaxis(s.tau_max, -1, 0)  # (groups, n, members)
    mean = np.moveaxis(s.mean, -1, 0)
    peak = tau.max(axis=1, keepdims=True)
    zero = (tau <= 0) | (tau <= ZERO * peak) | ((mean > 0) & (tau <= 1.001 * ZERO * mean))
    found: dict[str, list] = {}
    for i, m in zip(*np.nonzero(zero.any(axis=1)), strict=True):
        k = int(np.argmax(zero[i, :, m]))
        g = db.groups[i]
        theta = float(sweep[k, own[i]])
        res = db.resolved[(g.name, str(pop.sex[m]), str(pop.age_group[m]))]
        column, why = _culprit(res.model, theta, float(tau[i, k, m]), float(peak[i, 0, m]))
        table, row = _row(rows, res.model, theta)
        if table is None:
            continue
        p = table.problem(row, column, "")
        entry = found.setdefault(p.where, [p, g, theta, why, []])
        entry[4].append(pop.label[m])
    out = []
    for p, g, theta, why, who in found.values():
        lo_d, hi_d = (math.degrees(x) for x in db.rom[g.dof])
        shown = ", ".join(who[:4]) + (f" and {len(who) - 4} more" if len(who) > 4 else "")
        out.append(
            Problem(
                p.file,
                p.sheet,
                p.cell,
                f"{g.name}: {why}, so tau_max reaches 0 at {g.dof} {math.degrees(theta):.0f} "
                f"deg, inside the range of motion {lo_d:g} to {hi_d:g} deg (for {shown}); "
                "expected tau_max > 0 over the whole range of motion",
            )
        )
    return out


def _culprit(model, theta: float, tau: float, peak: float) -> tuple[str, str]:
    """The column to blame for a zero at ``theta`` [rad], and why."""
    if isinstance(model, Curve):
        th = min(max(theta, model.lo), model.hi)
        shape = float(curve_shape(th, model.c2, model.c3, model.shape == "gaussian"))
        if shape <= ZERO:
            reach = math.degrees(math.pi / (2 * model.c2))
            lo, hi = (math.degrees(x) for x in (model.lo, model.hi))
            where = (
                "no measured range"
                if math.isinf(model.lo) and math.isinf(model.hi)
                else f"measured range {lo:g} to {hi:g} deg"
            )
            if model.shape == "gaussian":
                why = (
                    f"the gaussian of c2 {model.c2:g} /rad and c3 {math.degrees(model.c3):g} "
                    f"deg falls to {shape:.2g} of its peak ({where})"
                )
            else:
                why = (
                    f"the cosine of c2 {model.c2:g} /rad and c3 {math.degrees(model.c3):g} "
                    f"deg is 0 beyond c3 +/- {reach:.3g} deg ({where})"
                )
            return "c2", why
        cv = model.c1_sd / model.c1
        return "c1_sd", (
            f"c1_sd {model.c1_sd:g} with c1 {model.c1:g} (CV {cv:.2g} before body size) puts "
            "a low percentile at or below 0"
        )
    ratio = tau / peak if peak > 0 else 0.0
    return "sd", f"the grid's tau - z*sd falls to {ratio:.2g} of its peak at a low percentile"


def _row(rows: ModelRows, model, theta: float) -> tuple[Table | None, int]:
    """The row of ``model`` to name: a curve's row, or the grid point nearest ``theta``."""
    found = rows.get(id(model))
    if not found:
        return None, 0
    if len(found) == 1 or found[0][2] is None:
        return found[0][0], found[0][1]
    table, i, _ = min(found, key=lambda r: abs(r[2] - theta))
    return table, i


def paper1990_posture(db, row) -> np.ndarray:
    """The posture q [rad] of one Figure 2 row in database-DOF order; DOFs not listed are 0."""
    q = np.zeros(len(db.dofs))
    for dof, col in PAPER1990_AXES.items():
        if dof in db.dofs and row.get(col) is not None:
            q[db.dof_index(dof)] = row[col]
    return q


def paper1990_problems(db: Database, tables: dict[str, dict[str, Table]]) -> list[Problem]:
    """The ``paper1990`` agent's τmax at each Figure 2 posture against Figure 2's value.

    Its multipliers are stored in ``agents.xlsx`` (computed by data/provenance from the
    curves and ``strength.xlsx!paper1990``); an edit of either side that the other does not
    follow is named, with the multiplier that would agree.
    """
    if "paper1990" not in db.agents:
        return []
    agents = tables["agents.xlsx"]["agents"]
    ai = next(k for k, r in enumerate(agents.rows) if r["name"] == "paper1990")
    a = db.agents["paper1990"]
    ps = a.stature_percentile if a.stature_percentile is not None else a.percentile
    pf = a.strength_percentile if a.strength_percentile is not None else a.percentile
    paper = tables["strength.xlsx"]["paper1990"]
    names = {g.name for g in db.groups}
    want = [
        (k, r, f"{r['joint']}_{r['motion']}")
        for k, r in enumerate(paper.rows)
        if f"{r['joint']}_{r['motion']}" in names
    ]
    if not want:
        return []
    pop = members(db, [("paper1990", a.sex, a.age_group, ps, pf, a.hand, {})])
    rs = resolve_strength(pop, [name for _, _, name in want])
    q = np.array([paper1990_posture(db, r) for _, r, _ in want])  # (rows, n_dof)
    tau = rs(q).tau_max  # (rows, groups): row j's own group is column j
    out = []
    for j, (k, r, name) in enumerate(want):
        base = float(tau[j, j]) * (1.0 - a.fatigue)
        mult = a.multipliers.get(name, 1.0)
        if base <= 0:
            continue  # reported by positive_strength_problems
        got = base * mult
        if abs(got - r["strength"]) / FT_LB <= PAPER1990_TOL_FTLB:
            continue
        head = f"{name}_ratio"
        where = agents.problem(ai, head, "").where
        fig = paper.problem(k, "strength", "").where
        p = paper.problem(k, "strength", "")
        out.append(
            Problem(
                p.file,
                p.sheet,
                p.cell,
                f"the paper1990 agent's {name} is {got / FT_LB:.2f} ft-lb at Figure 2's posture "
                f"(multiplier {mult:g} at {where}), but {fig} is {r['strength'] / FT_LB:.2f} "
                f"ft-lb; expected them equal to {PAPER1990_TOL_FTLB} ft-lb: a multiplier of "
                f"{r['strength'] / base:.6f} (rebuild agents.xlsx with data/provenance, or "
                "edit the multiplier)",
            )
        )
    return out
