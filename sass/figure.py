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
            elif m in measures and isinstance(measures[m], dict) and measures[m]:
                # the derived offset, not only the cell: no landmark lies a stature away
                reach = abs(r["scale"]) * max(measures[m].values())
                if reach > 1.0:
                    bad(
                        table,
                        i,
                        "scale",
                        f"scale {r['scale']:g} × {m} ({max(measures[m].values()):g} of "
                        f"stature) puts landmark {r['landmark']!r} {reach:.2f} statures from "
                        f"{r['relative_to']!r}; expected at most 1 stature (a segment of a body)",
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


def _both_sexes(sexes) -> bool:
    sexes = set(sexes)
    return "any" in sexes or {"M", "F"} <= sexes


def _missing_sex(sexes: set[str]) -> str:
    return " and ".join(s for s in ("M", "F") if s not in sexes) or "any"
