"""Figures as data: topology, landmarks and masses from ``figures.xlsx``, sized for an agent.

A figure lists its joints (one revolute DOF each, named for the DOF), their parents, axes and
landmarks, the de Leva segments each link carries, and its named points. :func:`size_figure`
turns a figure and an agent (or a population) into plain arrays of lengths, masses and
inertias, with the agent's batch shape leading; :mod:`sgm.body` builds a ``Body`` from them.
Everything is SI; the listed posture (all angles 0) is upright standing.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Joint:
    name: str
    parent: str  # a joint name or "base"
    strength_dof: str
    side: str  # right / left / none
    limbs: int
    axis: tuple[float, float, float]
    at: str  # landmark


@dataclass(frozen=True)
class FigureSpec:
    """One figure of ``figures.xlsx``."""

    name: str
    description: str
    landmarks: tuple[tuple[str, str, str, str, float], ...]  # name, rel, measure, axis, scale
    joints: tuple[Joint, ...]
    masses: tuple[tuple[str, str, int, str, str], ...]  # joint, segment, count, origin, end
    points: dict[str, tuple[str, str]]  # point -> (joint, landmark)
    end_effectors: tuple[str, ...]
    seat: str | None

    @property
    def dofs(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)


def parse_figures(tables, problems, dofs, measures, segments, bad) -> dict[str, FigureSpec]:
    """Build and cross-check the figures; ``bad(table, i, column, message)`` records problems."""
    t = tables
    by_fig: dict[str, dict[str, Any]] = {}
    ft = t["figures"]
    for i, r in enumerate(ft.rows):
        by_fig[r["figure"]] = {
            "row": (ft, i, r),
            "landmarks": [],
            "joints": [],
            "masses": [],
            "points": {},
        }
    for sheet in ("landmarks", "links", "masses", "points"):
        table = t[sheet]
        for i, r in enumerate(table.rows):
            if r["figure"] not in by_fig:
                bad(
                    table,
                    i,
                    "figure",
                    f"unknown figure {r['figure']!r}; expected one of "
                    f"{', '.join(by_fig)} (the figures sheet)",
                )
                continue
            by_fig[r["figure"]].setdefault(f"_{sheet}", []).append((table, i, r))
    out = {}
    for name, f in by_fig.items():
        known = {"floor"}
        for table, i, r in f.get("_landmarks", []):
            if r["relative_to"] not in known:
                bad(
                    table,
                    i,
                    "relative_to",
                    f"landmark {r['relative_to']!r} is not defined "
                    "above this row; expected 'floor' or an earlier landmark",
                )
            m = r["measure"]
            if m != "stature":
                table_, key = (segments, m[7:]) if m.startswith("deleva:") else (measures, m)
                if key not in table_:
                    bad(
                        table,
                        i,
                        "measure",
                        f"unknown measure {m!r}; expected 'stature', a "
                        "segment_lengths measure or deleva:<segment of segment_inertia>",
                    )
                elif not _both_sexes(table_[key]):
                    bad(
                        table,
                        i,
                        "measure",
                        f"measure {m!r} has no row for "
                        f"{_missing_sex(table_[key])}; a figure needs it for both sexes",
                    )
            if r["scale"] == 0:
                bad(
                    table,
                    i,
                    "scale",
                    "scale 0 puts the landmark on its reference; expected a non-zero scale",
                )
            if r["landmark"] in known:
                bad(
                    table,
                    i,
                    "landmark",
                    f"landmark {r['landmark']!r} is defined twice in "
                    f"figure {name!r}; expected each name once",
                )
            known.add(r["landmark"])
            f["landmarks"].append((r["landmark"], r["relative_to"], m, r["axis"], r["scale"]))
        joints = {}
        for table, i, r in f.get("_links", []):
            if r["parent"] != "base" and r["parent"] not in joints:
                bad(
                    table,
                    i,
                    "parent",
                    f"parent {r['parent']!r} is not a joint listed above; "
                    "expected 'base' or an earlier joint",
                )
            if r["strength_dof"] not in dofs:
                bad(
                    table,
                    i,
                    "strength_dof",
                    f"unknown DOF {r['strength_dof']!r}; expected one of {', '.join(dofs)}",
                )
            if r["at"] not in known:
                bad(table, i, "at", f"unknown landmark {r['at']!r}")
            axis = np.array([r["axis_x"], r["axis_y"], r["axis_z"]], dtype=float)
            if abs(np.linalg.norm(axis) - 1.0) > 1e-9:
                shown = ", ".join(f"{v:g}" for v in axis)
                bad(
                    table,
                    i,
                    "axis_x",
                    f"axis ({shown}) is not a unit vector; expected "
                    "axis_x² + axis_y² + axis_z² = 1",
                )
            if r["limbs"] != int(r["limbs"]):
                bad(table, i, "limbs", f"limbs {r['limbs']:g} is not a whole number")
            if r["joint"] in joints:
                bad(table, i, "joint", f"joint {r['joint']!r} is listed twice")
            joints[r["joint"]] = Joint(
                r["joint"],
                r["parent"],
                r["strength_dof"],
                r["side"],
                int(r["limbs"]),
                tuple(axis),
                r["at"],
            )
        loaded = set()
        for table, i, r in f.get("_masses", []):
            if r["joint"] != "base" and r["joint"] not in joints:
                bad(
                    table,
                    i,
                    "joint",
                    f"unknown joint {r['joint']!r}; expected 'base' or a joint of the links sheet",
                )
            if r["segment"] not in segments:
                bad(table, i, "segment", f"unknown de Leva segment {r['segment']!r}")
            elif not _both_sexes(segments[r["segment"]]):
                bad(
                    table,
                    i,
                    "segment",
                    f"segment {r['segment']!r} has no segment_inertia row "
                    f"for {_missing_sex(segments[r['segment']])}",
                )
            for c in ("origin", "end"):
                if r[c] not in known:
                    bad(table, i, c, f"unknown landmark {r[c]!r}")
            if r["origin"] == r["end"]:
                bad(
                    table,
                    i,
                    "end",
                    f"segment {r['segment']!r} runs from {r['origin']!r} to "
                    "itself; expected two different landmarks",
                )
            if r["count"] != int(r["count"]):
                bad(table, i, "count", f"count {r['count']:g} is not a whole number")
            loaded.add(r["joint"])
            f["masses"].append((r["joint"], r["segment"], int(r["count"]), r["origin"], r["end"]))
        ft_, fi, fr = f["row"]
        for j in joints:
            if j not in loaded:
                bad(
                    ft_,
                    fi,
                    "figure",
                    f"figure {name!r}: joint {j!r} carries no mass; expected a masses row for it",
                )
        for table, i, r in f.get("_points", []):
            if r["joint"] not in joints:
                bad(table, i, "joint", f"unknown joint {r['joint']!r}")
            if r["landmark"] not in known:
                bad(table, i, "landmark", f"unknown landmark {r['landmark']!r}")
            if r["point"] in f["points"]:
                bad(
                    table,
                    i,
                    "point",
                    f"point {r['point']!r} is defined twice in figure "
                    f"{name!r}; expected each name once",
                )
            f["points"][r["point"]] = (r["joint"], r["landmark"])
        ends = tuple(fr["end_effector"].split())
        for e in ends:
            if e not in f["points"]:
                bad(ft_, fi, "end_effector", f"end effector {e!r} is not a point of {name!r}")
        seat = fr["seat"]
        if seat and seat not in f["points"]:
            bad(ft_, fi, "seat", f"seat {seat!r} is not a point of {name!r}")
        if not joints:
            bad(ft_, fi, "figure", f"figure {name!r} has no joints")
        for lm in ("heel", "toe"):  # the base of support, for balance
            if lm not in known:
                bad(
                    ft_,
                    fi,
                    "figure",
                    f"figure {name!r} has no {lm!r} landmark; expected heel "
                    "and toe, the base of support",
                )
        dofs_here = {j.strength_dof for j in joints.values()}
        if seat and not {"knee", "hip"} <= dofs_here:
            bad(
                ft_,
                fi,
                "seat",
                f"figure {name!r} has a seat but no "
                f"{' and '.join(sorted({'knee', 'hip'} - dofs_here))} joint; a seated figure "
                "needs both to sit",
            )
        out[name] = FigureSpec(
            name,
            fr["description"],
            tuple(f["landmarks"]),
            tuple(joints.values()),
            tuple(f["masses"]),
            f["points"],
            ends,
            seat or None,
        )
    return out


def _both_sexes(sexes: set[str]) -> bool:
    return "any" in sexes or {"M", "F"} <= sexes


def _missing_sex(sexes: set[str]) -> str:
    return " and ".join(s for s in ("M", "F") if s not in sexes) or "any"


def _measure(db, measure: str, sex: np.ndarray, stature: np.ndarray) -> np.ndarray:
    if measure == "stature":
        return stature
    if measure.startswith("deleva:"):
        seg = measure[7:]
        ref = {s: db.reference_stature[s] for s in ("M", "F")}
        length = {s: db.segment_inertia[(seg, s)]["length"] for s in ("M", "F")}
        return np.where(sex == "F", length["F"] / ref["F"], length["M"] / ref["M"]) * stature

    def frac(s):
        v = db.segment_lengths.get((measure, s))
        return v if v is not None else db.segment_lengths[(measure, "any")]

    return np.where(sex == "F", frac("F"), frac("M")) * stature


def landmark_positions(db, fig: FigureSpec, sex, stature) -> dict[str, np.ndarray]:
    """Landmarks in the zero posture [m], each of shape (..., 3) over the agents' shape."""
    sex = np.asarray(sex)
    stature = np.asarray(stature, dtype=float)
    pos = {"floor": np.zeros((*stature.shape, 3))}
    unit = {"x": np.array([1.0, 0, 0]), "y": np.array([0, 1.0, 0]), "z": np.array([0, 0, 1.0])}
    for name, rel, measure, axis, scale in fig.landmarks:
        d = scale * _measure(db, measure, sex, stature)
        pos[name] = pos[rel] + d[..., None] * unit[axis]
    return pos


def _segment_inertia(row, sex_is_f, mass, p0, p1, count):
    """Mass [kg], COM [m] and inertia about the COM [kg m²] of ``count`` de Leva segments."""
    pct = lambda key: np.where(sex_is_f, row["F"][key], row["M"][key]) / 100.0  # noqa: E731
    m = count * pct("mass") * mass
    d = p1 - p0
    length = np.linalg.norm(d, axis=-1)
    com = p0 + pct("com")[..., None] * d
    e_long = d / length[..., None]
    e_trans = np.broadcast_to([0.0, 1.0, 0.0], e_long.shape)
    e_sag = np.cross(e_trans, e_long)
    inertia = np.zeros((*m.shape, 3, 3))
    for key, e in (("r_sag", e_sag), ("r_trans", e_trans), ("r_long", e_long)):
        k = (pct(key) * length) ** 2 * m
        inertia = inertia + k[..., None, None] * e[..., :, None] * e[..., None, :]
    return m, com, inertia


def size_figure(db, fig: FigureSpec, sex, stature, mass) -> dict[str, Any]:
    """Arrays of a figure sized for agents of ``sex``, ``stature`` [m] and ``mass`` [kg].

    Returns a dict with ``names``, ``parent`` (indices, −1 = base), ``axis`` (n, 3), and, with
    the agents' shape leading: ``origin`` (..., n, 3) in the parent frame, ``mass`` (..., n),
    ``com`` (..., n, 3) and ``inertia`` (..., n, 3, 3) in the link frame, ``points`` {name:
    (link, offset (..., 3))}, ``base_mass``, ``base_com``, ``support_x`` (..., 2) heel and toe;
    plus ``lower``/``upper`` limits [rad] and the joints' metadata.
    """
    sex = np.asarray(sex)
    stature = np.asarray(stature, dtype=float)
    mass = np.asarray(mass, dtype=float)
    pos = landmark_positions(db, fig, sex, stature)
    names = fig.dofs
    index = {n: i for i, n in enumerate(names)}
    at = {j.name: pos[j.at] for j in fig.joints}
    origin = np.stack(
        [at[j.name] - (at[j.parent] if j.parent != "base" else 0.0) for j in fig.joints], axis=-2
    )
    is_f = sex == "F"
    groups: dict[str, list] = {}
    for joint, seg, count, o, e in fig.masses:
        row = {s: db.segment_inertia[(seg, s)] for s in ("M", "F")}
        groups.setdefault(joint, []).append(
            _segment_inertia(row, is_f, mass, pos[o], pos[e], count)
        )

    def lump(parts, frame_origin):
        m = sum(p[0] for p in parts)
        c = sum(p[0][..., None] * p[1] for p in parts) / m[..., None]
        inertia = 0.0
        for mi, ci, ii in parts:
            r = ci - c
            inertia = (
                inertia
                + ii
                + mi[..., None, None]
                * (
                    np.einsum("...i,...i", r, r)[..., None, None] * np.eye(3)
                    - r[..., :, None] * r[..., None, :]
                )
            )
        return m, c - frame_origin, inertia

    lumped = [lump(groups[j.name], at[j.name]) for j in fig.joints]
    base = (
        lump(groups["base"], 0.0)
        if "base" in groups
        else (np.zeros(stature.shape), np.zeros((*stature.shape, 3)), None)
    )
    lower = np.array([db.rom[j.strength_dof][0] for j in fig.joints])
    upper = np.array([db.rom[j.strength_dof][1] for j in fig.joints])
    support = (
        np.stack([pos["heel"][..., 0], pos["toe"][..., 0]], axis=-1)
        if "heel" in pos and "toe" in pos
        else None
    )
    return {
        "names": names,
        "parent": tuple(index[j.parent] if j.parent != "base" else -1 for j in fig.joints),
        "axis": np.array([j.axis for j in fig.joints]),
        "origin": origin,
        "mass": np.stack([m for m, _, _ in lumped], axis=-1),
        "com": np.stack([c for _, c, _ in lumped], axis=-2),
        "inertia": np.stack([i for _, _, i in lumped], axis=-3),
        "lower": lower,
        "upper": upper,
        "points": {p: (index[j], pos[lm] - at[j]) for p, (j, lm) in fig.points.items()},
        "base_mass": base[0],
        "base_com": base[1],
        "support_x": support,
        "landmarks": pos,
        "joints": fig.joints,
        "end_effectors": fig.end_effectors,
        "seat": fig.seat,
    }
