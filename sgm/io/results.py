"""A plan's motion as a record that exports and animations read: from a
:class:`~sgm.planner.result.PlanResult` in memory, or from the folder ``sgm plan --out``
wrote (``result.pkl`` when it is there; else ``trajectory.csv`` rebuilt on the agent's
figure)."""

from __future__ import annotations

import dataclasses
import json
import pickle
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..kinematics import forward_kinematics, point_position
from .bvh import write_bvh
from .errors import MotionFileError
from .opensim import write_storage

__all__ = [
    "MOT_COORDINATES",
    "MOT_RATE_HZ",
    "PlanRecord",
    "even_times",
    "export_bvh",
    "export_mot",
    "load_record",
    "mot_columns",
    "resampled",
]

#: Figure joint -> (OpenSim gait-model coordinates it sets, sign). The pelvis's tilt and
#: position are written too (``pelvis_tilt = −(ankle − knee + hip)``: the feet flat), so that
#: reading the file back through ``data/mappings/opensim-gait.toml`` gives the angles back.
MOT_COORDINATES = {
    "ankle": (("ankle_angle_r", "ankle_angle_l"), 1.0),
    "knee": (("knee_angle_r", "knee_angle_l"), 1.0),
    "hip": (("hip_flexion_r", "hip_flexion_l"), 1.0),
    "lumbar": (("lumbar_extension",), -1.0),
    "shoulder": (("arm_flex_r", "arm_flex_l"), 1.0),
    "elbow": (("elbow_flex_r", "elbow_flex_l"), 1.0),
    "wrist": (("wrist_flex_r", "wrist_flex_l"), 1.0),
    "shoulder_r": (("arm_flex_r",), 1.0),
    "elbow_r": (("elbow_flex_r",), 1.0),
    "wrist_r": (("wrist_flex_r",), 1.0),
    "shoulder_l": (("arm_flex_l",), 1.0),
    "elbow_l": (("elbow_flex_l",), 1.0),
    "wrist_l": (("wrist_flex_l",), 1.0),
}


@dataclass(frozen=True, eq=False)
class PlanRecord:
    """One member's planned motion, for exports and drawings.

    Attributes
    ----------
    figure
        The sized figure (a batch of one).
    t, q
        Time [s] (S,) and joint angles [rad] (S, n) of the reached points.
    strategy
        The strategy of each point (``start`` first), (S,).
    hand, load_N
        Hand position [m] (S, 3) and load [N] (S,).
    goal
        The goal [m] (3,), or None when the folder does not say.
    summary
        The flat summary (``summary.json``).
    qdot
        Joint rates [rad/s] (S, n) where the plan itself is at hand (``result.pkl``), else
        None (``trajectory.csv`` holds angles only).
    """

    figure: object
    t: np.ndarray
    q: np.ndarray
    strategy: np.ndarray
    hand: np.ndarray
    load_N: np.ndarray
    goal: np.ndarray | None
    summary: dict
    qdot: np.ndarray | None = None

    @classmethod
    def from_result(cls, r, member: int = 0) -> PlanRecord:
        from ..planner.monitor import STRATEGIES
        from ..planner.result import figure_member

        k = int(r.steps[member]) + 1
        names = np.array([*STRATEGIES, "start"])[r.strategy[member, :k]]
        return cls(
            figure_member(r.figure, member),
            r.t[member, :k],
            r.q[member, :k],
            names,
            r.hand[member, :k],
            r.load_N[member, :k],
            r.goal[member],
            r._summary_row(member),
            r.qdot[member, :k],
        )

    def joint_xyz(self) -> np.ndarray:
        """Joint positions (S, n, 3) [m]."""
        p = np.asarray(forward_kinematics(self.figure.body, self._q()).p)
        return p.reshape(len(self.t), -1, 3)

    def point_xyz(self) -> np.ndarray:
        """Body points' positions (S, p, 3) [m], in ``figure.body.points`` order."""
        pts = [point_position(self.figure.body, self._q(), p) for p in self.figure.body.points]
        return np.stack([np.asarray(p).reshape(len(self.t), 3) for p in pts], axis=1)

    def _q(self) -> np.ndarray:
        return self.q[:, None, :] if self.figure.body.batch_shape else self.q


def load_record(result_dir: str | Path, spec: str | None = None, db=None) -> PlanRecord:
    """The plan in a folder written by ``sgm plan --out``.

    With ``result.pkl`` (a pickled :class:`~sgm.planner.result.PlanResult`) the plan comes
    back whole. Otherwise the angles and times of ``trajectory.csv`` are put on the figure of
    agent ``spec`` (default: the ``agent`` of ``summary.json``) whose joints are the file's
    columns; the goal is then unknown.
    """
    folder = Path(result_dir)
    if not folder.is_dir():
        raise MotionFileError(folder, None, "not a folder; expected what sgm plan --out wrote")
    pkl = folder / "result.pkl"
    if pkl.is_file() and spec is None:
        with pkl.open("rb") as fh:
            return PlanRecord.from_result(pickle.load(fh))
    traj_path, summary_path = folder / "trajectory.csv", folder / "summary.json"
    for p in (traj_path, summary_path):
        if not p.is_file():
            raise MotionFileError(p, None, "missing; expected what sgm plan --out wrote")
    summary = json.loads(summary_path.read_text(encoding="utf-8"))
    traj = pd.read_csv(traj_path)
    joints = [c[2:-4] for c in traj.columns if c.startswith("q_") and c.endswith("_deg")]
    from sass.agent import agent_from_spec

    from ..figure import build_figure

    agent = agent_from_spec(spec or summary["agent"], db=db)
    fig = next(
        (
            f
            for f in (build_figure(agent, name) for name in agent.db.figures)
            if list(f.joint_names) == joints
        ),
        None,
    )
    if fig is None:
        raise MotionFileError(
            traj_path, 1, f"no figure of the database has the joints {', '.join(joints)}"
        )
    if "seat_height_m" in summary and summary["seat_height_m"] is not None and fig.seat:
        fig = fig.with_seat_height(summary["seat_height_m"])
    t = traj["t_s"].to_numpy(float)
    q = np.radians(traj[[f"q_{j}_deg" for j in joints]].to_numpy(float))
    hand = traj[["hand_x_m", "hand_y_m", "hand_z_m"]].to_numpy(float)
    return PlanRecord(
        fig,
        t,
        q,
        traj["strategy"].to_numpy(str),
        hand,
        traj["load_N"].to_numpy(float),
        None,
        summary,
    )


def resampled(record: PlanRecord, rate_hz: float) -> PlanRecord:
    """The record's motion at even times ``rate_hz`` apart [Hz], from its start to its last
    sample at or before its end (within 1/rate; even times are what a filter before
    differentiation needs): a cubic Hermite curve through the planned postures with the
    plan's own rates where the record has them, else a cubic spline. A plan's own times are
    uneven (a step's duration follows its speed); joined by straight lines they put corners
    into the motion. The Hermite curve's rates are continuous, its accelerations not quite
    (they step at the planned points; for M50's middle-shelf lift by 0.4 rad/s² at the
    median, 2.7 at most, against a peak of 12): differentiated again, unfiltered, it needs
    0.79 of τmax where the plan needs 0.80. (A quintic curve through the plan's own
    accelerations too needed 0.87: those come from the timing's gridded second differences,
    and matched at every point they make the curve wave between.) The hand is the resampled
    postures' (forward kinematics); the strategy and load are those of the point at or
    before each time."""
    from scipy.interpolate import CubicHermiteSpline, CubicSpline

    t = np.asarray(record.t, dtype=float)
    keep = np.concatenate([[True], np.diff(t) > 1e-9])  # a step of no time adds no sample
    times = even_times(t, rate_hz)
    if keep.sum() < 2:
        q = np.repeat(record.q[:1], len(times), axis=0)
    elif record.qdot is not None:
        q = CubicHermiteSpline(t[keep], record.q[keep], record.qdot[keep])(times)
    else:
        q = CubicSpline(t[keep], record.q[keep])(times)
    at = np.clip(np.searchsorted(t, times + 1e-12, side="right") - 1, 0, len(t) - 1)
    even = dataclasses.replace(
        record, t=times, q=q, strategy=record.strategy[at], load_N=record.load_N[at], qdot=None
    )
    effectors = [list(record.figure.body.points).index(e) for e in record.figure.end_effectors]
    return dataclasses.replace(even, hand=even.point_xyz()[:, effectors].mean(axis=1))


def even_times(t: np.ndarray, rate_hz: float) -> np.ndarray:
    """Times [s] ``rate_hz`` apart [Hz] from ``t[0]`` to the last at or before ``t[-1]``:
    ``floor(duration·rate) + 1`` of them."""
    duration = float(t[-1] - t[0])
    return t[0] + np.arange(int(np.floor(duration * rate_hz + 1e-9)) + 1) / rate_hz


def export_bvh(record: PlanRecord, path: str | Path, fps: float = 30.0) -> Path:
    """The record as BVH (:func:`sgm.io.bvh.write_bvh`), :func:`resampled` to ``fps``."""
    even = resampled(record, fps)
    return write_bvh(path, even.figure, even.t, even.q, fps)


def mot_columns(record: PlanRecord) -> dict[str, np.ndarray]:
    """The OpenSim coordinates of the record [rad, m] (:data:`MOT_COORDINATES`)."""
    names = list(record.figure.joint_names)
    q = {n: record.q[:, i] for i, n in enumerate(names)}
    cols: dict[str, np.ndarray] = {}
    if {"ankle", "knee", "hip"} <= set(q):
        cols["pelvis_tilt"] = -(q["ankle"] - q["knee"] + q["hip"])
        i_hip = names.index("hip")
        hip = record.joint_xyz()[:, i_hip]
        cols["pelvis_tx"], cols["pelvis_ty"] = hip[:, 0], hip[:, 2]
    for n in names:
        coords, sign = MOT_COORDINATES.get(n, ((n,), 1.0))
        for c in coords:
            cols.setdefault(c, sign * q[n])
    return cols


#: The sample rate of an exported OpenSim motion [Hz] (OpenSim's inverse kinematics writes
#: the rate of the markers; 100 Hz is common for motion capture of lifting).
MOT_RATE_HZ = 100.0


def export_mot(record: PlanRecord, path: str | Path, rate_hz: float = MOT_RATE_HZ) -> Path:
    """The record as an OpenSim coordinates file, :func:`resampled` to ``rate_hz`` [Hz]:
    time and the gait models' coordinates in degrees (``inDegrees=yes``), translations in
    metres."""
    even = resampled(record, rate_hz)
    return write_storage(path, even.t, mot_columns(even), name="Coordinates")
