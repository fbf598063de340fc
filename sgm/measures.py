"""What a biomechanist reads off a planned motion: trunk lean, joint angles at the end, the
hand path's smoothness and speed, the step times and the moment arm of the load.

Each function takes a :class:`~sgm.planner.result.PlanResult` and returns one value per
member (B,), over the points each member reached; :func:`motion_measures` gathers them into
one table.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = [
    "hand_speed",
    "longest_step_s",
    "motion_measures",
    "reversals_per_m",
    "seat_off_margin_m",
    "trunk_lean_deg",
]


def _valid(r) -> np.ndarray:
    return r.valid


def trunk_lean_deg(r) -> np.ndarray:
    """Forward lean of the trunk from vertical [deg] (B, S+1): the line from the hip joint to
    the upper trunk point, positive forward (anterior), negative behind vertical."""
    hip = r.joint_xyz[..., r.joints.index("hip"), :]
    names = [p for p, _ in r.points]
    top = r.point_xyz[..., names.index("upper_trunk"), :]
    d = top - hip
    return np.degrees(np.arctan2(d[..., 0], d[..., 2]))


def _masked(x: np.ndarray, valid: np.ndarray, fill: float) -> np.ndarray:
    return np.where(valid, x, fill)


def reversals_per_m(r, min_step_m: float = 1e-4) -> np.ndarray:
    """Direction reversals of the hand per metre of path (B,): sign changes of the step
    displacement, horizontal (x) plus vertical (z), over steps longer than ``min_step_m`` [m]
    in that axis (a pause is not a reversal)."""
    out = np.zeros(len(r))
    for i in range(len(r)):
        k = int(r.steps[i])
        hand = r.hand[i, : k + 1]
        d = np.diff(hand, axis=0)
        length = float(np.sum(np.linalg.norm(d, axis=-1)))
        count = 0
        for axis in (0, 2):
            s = np.sign(d[np.abs(d[:, axis]) > min_step_m, axis])
            count += int(np.sum(s[1:] != s[:-1]))
        out[i] = count / length if length > 0 else 0.0
    return out


def hand_speed(r) -> np.ndarray:
    """Hand speed [m/s] (B, S) over each step (0 where a step takes no time)."""
    dt = np.diff(r.t, axis=1)
    ds = np.linalg.norm(np.diff(r.hand, axis=1), axis=-1)
    return np.where(dt > 0, ds / np.where(dt > 0, dt, 1.0), 0.0)


def longest_step_s(r) -> np.ndarray:
    """The longest step's duration [s] (B,)."""
    dt = np.diff(r.t, axis=1)
    return np.where(r.valid[:, 1:], dt, 0.0).max(axis=1, initial=0.0)


def seat_off_margin_m(r) -> np.ndarray:
    """How far the centre of pressure lies inside the base of support at seat-off [m] (B,).

    Seat-off is the first point at which the seat carries no weight (the feet carry it
    all); the margin is the distance of the static centre of pressure (the centre of mass,
    moved by any load in the hands: the monitor's ``balance_margin_m``) from the nearer edge
    of the feet, heel or toe (negative: outside). A body that rises statically must have it
    over the feet there, or it falls back onto the seat.

    Parameters
    ----------
    r
        A :class:`~sgm.planner.result.PlanResult`.

    Returns
    -------
    numpy.ndarray
        The margin [m] per member; NaN for a figure without a seat and for a member that
        never leaves the seat.
    """
    out = np.full(len(r), np.nan)
    if r.figure.seat is None:
        return out
    off = r.valid & (r.seat_N <= 0.0)
    left = off.any(axis=1)
    first = np.argmax(off, axis=1)
    members = np.arange(len(r))
    return np.where(left, r.balance_margin_m[members, first], out)


def motion_measures(r) -> pd.DataFrame:
    """One row per member: the measures a biomechanist checks.

    Columns: ``task``, ``agent``, ``load_N``, ``status``, ``duration_s``, ``peak_hand_speed_m_s``,
    ``longest_step_s``, ``reversals_per_m``, ``path_ratio`` (path length over straight line),
    ``max_back_lean_deg`` (the largest lean behind vertical, ≥ 0), ``end_trunk_lean_deg``,
    ``lumbar_extended_share`` (share of points with the lumbar spine extended beyond 20°),
    ``end_<joint>_deg`` for every joint, ``mean_reach_m`` (mean horizontal distance of the
    hand in front of the ankle), ``head_behind_heel_m`` (how far the head goes behind the
    heel, ≥ 0), and ``start_comfort``, ``max_comfort``.
    """
    valid = r.valid
    lean = trunk_lean_deg(r)
    k = r.steps.astype(int)
    members = np.arange(len(r))
    speed = hand_speed(r)
    lumbar = np.degrees(r.q[..., r.joints.index("lumbar")])
    names = [p for p, _ in r.points]
    head_x = r.point_xyz[..., names.index("head"), 0]
    heel = r.figure.support_x[..., 0]
    heel = np.broadcast_to(heel, (len(r),))
    reach = r.hand[..., 0] - r.joint_xyz[..., 0, 0]  # in front of the ankle joint
    length = np.array(
        [np.sum(np.linalg.norm(np.diff(r.hand[i, : k[i] + 1], axis=0), axis=-1)) for i in members]
    )
    straight = np.linalg.norm(r.goal - r.hand[:, 0], axis=-1)
    n = valid.sum(axis=1)
    table = {
        "task": r.task,
        "agent": r.agent,
        "load_N": r.nominal_load_N,
        "status": r.status,
        "steps": k,
        "duration_s": r.t[members, k],
        "peak_hand_speed_m_s": _masked(speed, valid[:, 1:], 0.0).max(axis=1, initial=0.0),
        "longest_step_s": longest_step_s(r),
        "reversals_per_m": reversals_per_m(r),
        "path_ratio": np.where(straight > 0, length / np.where(straight > 0, straight, 1), 1.0),
        "max_back_lean_deg": np.maximum(-_masked(lean, valid, np.inf).min(axis=1), 0.0),
        "end_trunk_lean_deg": lean[members, k],
        "lumbar_extended_share": (_masked(lumbar, valid, 0.0) < -20.0).sum(axis=1) / n,
        "mean_reach_m": _masked(reach, valid, 0.0).sum(axis=1) / n,
        "head_behind_heel_m": np.maximum(
            (heel[:, None] - _masked(head_x, valid, np.inf)).max(axis=1), 0.0
        ),
        "seat_off_margin_m": seat_off_margin_m(r),
        "start_comfort": r.comfort[:, 0],
        "max_comfort": _masked(r.comfort, valid, -np.inf).max(axis=1),
    }
    for j, name in enumerate(r.joints):
        table[f"end_{name}_deg"] = np.degrees(r.q[members, k, j])
    for j, joint in enumerate(r.figure.joints):  # by dof too: the first joint of each
        table.setdefault(f"end_{joint.strength_dof}_deg", np.degrees(r.q[members, k, j]))
    return pd.DataFrame(table)
