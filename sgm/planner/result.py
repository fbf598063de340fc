"""PlanResult: what a plan produced, per member and per step, and its tidy tables."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from .monitor import STRATEGIES

__all__ = ["PlanResult"]

STATUSES = ("reached", "aborted", "step_limit")


def _number(x) -> float | None:
    """A float, or None where it is not defined (NaN)."""
    return None if np.isnan(x) else float(x)


def _frozen(a) -> np.ndarray:
    a = np.array(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class PlanResult:
    """A batch of plans: arrays (B, S+1, ...) over B members and S+1 recorded points.

    Member ``i`` has ``steps[i] + 1`` valid points (``valid``); later points repeat its last
    state. ``strategy`` is the strategy that produced each point (an index into
    :data:`~sgm.planner.monitor.STRATEGIES`; −1 at the start).

    Attributes
    ----------
    figure, joints
        Figure name and its joint names (the DOF columns of the tables).
    task, agent, mode, status, reason
        Per member (B,): task and agent names, rate-control mode (``static``/``dynamic``),
        ``reached`` | ``aborted`` | ``step_limit``, and the reason in words.
    load_N, pe, comfort_level
        The task's nominal load [N], perceived exertion and comfort level, (B,).
    t, q, qdot, hand, load, tau, tau_max, ratio, comfort, percent_capable, strategy
        Time [s], joint angles [rad] and rates [rad/s], hand position [m], load [N], required
        torque, τmax of the acting group [N·m], ratio, comfort (max ratio), percent capable
        [%] and strategy, per member and point. Percent capable is NaN without segment
        weight: population strength is measured against real torques, segments included.
    goal
        Goal position [m], (B, 3).
    limiting_joint, abort_step
        Joint index of the highest ratio over the path, and the step of an abort (−1).
    parent, joint_xyz, points, point_xyz
        The skeleton for drawing: each joint's parent (−1 on the foot), joint positions [m]
        (B, S+1, n, 3), the body points' names and links, and their positions (B, S+1, p, 3).
    seat_height_m
        Height of the seat surface [m] of a seated figure, NaN otherwise, (B,).
    options
        The :class:`~sgm.planner.plan.PlannerOptions` of the plan (``options.torque_model``:
        ``full``, or ``no segment weight``, the paper's eq. 4 and 17).
    compute_time_s
        Wall time of the whole batch [s].
    """

    figure: str
    joints: tuple[str, ...]
    task: np.ndarray
    agent: np.ndarray
    mode: np.ndarray
    status: np.ndarray
    reason: np.ndarray
    load_N: np.ndarray
    pe: np.ndarray
    comfort_level: np.ndarray
    goal: np.ndarray
    steps: np.ndarray
    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    hand: np.ndarray
    load: np.ndarray
    tau: np.ndarray
    tau_max: np.ndarray
    ratio: np.ndarray
    comfort: np.ndarray
    percent_capable: np.ndarray
    strategy: np.ndarray
    balance_margin_m: np.ndarray
    limiting_joint: np.ndarray
    abort_step: np.ndarray
    parent: tuple[int, ...]
    joint_xyz: np.ndarray
    points: tuple[tuple[str, int], ...]
    point_xyz: np.ndarray
    seat_height_m: np.ndarray
    options: Any
    compute_time_s: float

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if isinstance(value, np.ndarray):
                object.__setattr__(self, name, _frozen(value))

    def __len__(self) -> int:
        return len(self.status)

    @property
    def valid(self) -> np.ndarray:
        """(B, S+1): True for the points each member reached."""
        return np.arange(self.t.shape[1]) <= self.steps[:, None]

    def __repr__(self) -> str:
        counts = {s: int(np.sum(self.status == s)) for s in STATUSES}
        return f"PlanResult({len(self)} members, figure {self.figure!r}, {counts})"

    # -- tables -----------------------------------------------------------------------------
    def to_frame(self) -> pd.DataFrame:
        """Tidy table: one row per member × step × joint."""
        b, s, n = self.q.shape
        mem, step, joint = np.meshgrid(np.arange(b), np.arange(s), np.arange(n), indexing="ij")
        keep = self.valid[mem, step]
        mem, step, joint = mem[keep], step[keep], joint[keep]
        strategy = np.array([*STRATEGIES, "start"])[self.strategy[mem, step]]
        return pd.DataFrame(
            {
                "member": mem,
                "task": self.task[mem],
                "agent": self.agent[mem],
                "step": step,
                "t_s": self.t[mem, step],
                "strategy": strategy,
                "hand_x_m": self.hand[mem, step, 0],
                "hand_y_m": self.hand[mem, step, 1],
                "hand_z_m": self.hand[mem, step, 2],
                "load_N": self.load[mem, step],
                "comfort": self.comfort[mem, step],
                "dof": np.array(self.joints)[joint],
                "q_deg": np.degrees(self.q[mem, step, joint]),
                "qdot_deg_s": np.degrees(self.qdot[mem, step, joint]),
                "tau_Nm": self.tau[mem, step, joint],
                "tau_max_Nm": self.tau_max[mem, step, joint],
                "ratio": self.ratio[mem, step, joint],
                "percent_capable": self.percent_capable[mem, step, joint],
            }
        )

    def trajectory(self, member: int = 0) -> pd.DataFrame:
        """One member's steps as a wide table (the columns of ``trajectory.csv``)."""
        tidy = self._member(member).to_frame()
        head = (
            tidy[tidy["dof"] == self.joints[0]][
                ["step", "t_s", "strategy", "hand_x_m", "hand_y_m", "hand_z_m", "comfort"]
            ]
            .rename(
                columns={
                    "t_s": "t",
                    "hand_x_m": "hand_x",
                    "hand_y_m": "hand_y",
                    "hand_z_m": "hand_z",
                }
            )
            .set_index("step")
        )
        wide = tidy.pivot(
            index="step", columns="dof", values=["q_deg", "tau_Nm", "tau_max_Nm", "ratio"]
        )
        parts = [head]
        for dof in self.joints:
            parts.append(
                pd.DataFrame(
                    {
                        f"q_{dof}_deg": wide[("q_deg", dof)],
                        f"tau_{dof}_Nm": wide[("tau_Nm", dof)],
                        f"tau_max_{dof}_Nm": wide[("tau_max_Nm", dof)],
                        f"ratio_{dof}": wide[("ratio", dof)],
                    }
                )
            )
        return pd.concat(parts, axis=1).reset_index()

    def _member(self, i: int) -> PlanResult:
        """The result of member ``i`` alone (a batch of one)."""
        from dataclasses import fields, replace

        picked = {
            f.name: getattr(self, f.name)[i : i + 1]
            for f in fields(self)
            if isinstance(getattr(self, f.name), np.ndarray)
        }
        return replace(self, **picked)

    def summary(self) -> pd.DataFrame:
        """One row per member: the fields of ``summary.json``."""
        rows = [self._summary_row(i) for i in range(len(self))]
        return pd.DataFrame(rows)

    def _summary_row(self, i: int) -> dict:
        k = int(self.steps[i])
        strat = self.strategy[i, 1 : k + 1]
        hand = self.hand[i, : k + 1]
        counts = {name: int(np.sum(strat == c)) for c, name in enumerate(STRATEGIES)}
        switches = int(np.sum(strat[1:] != strat[:-1])) if len(strat) > 1 else 0
        pb = np.flatnonzero(strat == STRATEGIES.index("pull_back"))
        return {
            "status": str(self.status[i]),
            "reason": str(self.reason[i]),
            "task": str(self.task[i]),
            "agent": str(self.agent[i]),
            "load_N": float(self.load_N[i]),
            "pe": float(self.pe[i]),
            "comfort_level": float(self.comfort_level[i]),
            "mode": str(self.mode[i]),
            "torque_model": self.options.torque_model,
            "steps": k,
            "duration_s": float(self.t[i, k]),
            "path_length_m": float(np.sum(np.linalg.norm(np.diff(hand, axis=0), axis=-1))),
            "straight_line_m": float(np.linalg.norm(self.goal[i] - hand[0])),
            "max_comfort": float(np.max(self.comfort[i, : k + 1])),
            "strategy_counts": counts,
            "strategy_switches": switches,
            "first_pull_back_step": int(pb[0]) + 1 if len(pb) else None,
            "min_percent_capable": _number(np.min(self.percent_capable[i, : k + 1])),
            "limiting_dof": self.joints[int(self.limiting_joint[i])],
            "compute_time_s": float(self.compute_time_s),
            "options": dataclasses.asdict(self.options),
        }
