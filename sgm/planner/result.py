"""PlanResult: what a plan produced, per member and per step, its tidy tables, and
:func:`build_result`, which times the recorded path (rate control) and assembles it."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd

from ..errors import SgmError
from ..figure import Figure, JointStrengths
from ..kinematics import forward_kinematics, point_position
from ..lowback import LowBackLoad, limit_shares, lowback_loads, model_for
from ..motion import Motion, StrengthUse, assess, strength_use, table
from .added import JERK_LEVEL
from .monitor import JERK, STRATEGIES
from .options import PlannerOptions
from .outcome import Reason, Status, describe, reason_of
from .path import smooth_path
from .rate import MIN_JERK_SMOOTHING, PROFILES, dynamic_timing, profile_timing, static_timing
from .strategies import reserve_m

__all__ = ["PlanResult", "build_result"]

STATUSES = tuple(s.label for s in Status if s is not Status.RUNNING)
#: The columns of ``PlanResult.to_frame()``, in order.
FRAME_COLUMNS = (
    "member",
    "task",
    "agent",
    "step",
    "t_s",
    "strategy",
    "hand_x_m",
    "hand_y_m",
    "hand_z_m",
    "load_N",
    "comfort",
    "joint",
    "q_deg",
    "qdot_deg_s",
    "tau_Nm",
    "tau_max_Nm",
    "ratio",
    "percent_capable",
    "l5s1_moment_Nm",
    "l5s1_compression_N",
    "l5s1_shear_N",
)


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
    :data:`~sgm.planner.monitor.STRATEGIES`; −1 at the start). The result keeps the sized
    figure it was planned with, so that it can be exported, drawn and re-assessed alone
    (``motion``, :func:`sgm.motion.assess`).

    Attributes
    ----------
    figure
        The sized :class:`~sgm.figure.Figure` (body batch B: segment lengths, masses, joint
        axes and limits, and the agents); ``joints`` its joint names.
    task, agent, mode, status, reason, reason_code
        Per member (B,): task and agent names, rate-control mode (``static``/``dynamic``),
        ``reached`` | ``aborted`` | ``step_limit``, the reason in words, and the reason as
        data (a value of :class:`~sgm.planner.outcome.Reason`: branch on this).
    nominal_load_N, pe, comfort_level
        The task's nominal load [N], perceived exertion and comfort level, (B,).
    t, q, qdot, qddot, hand, load_N, seat_N
        Time [s], joint angles [rad], rates [rad/s] and accelerations [rad/s²], hand position
        [m], load and seat force [N], per member and point.
    tau, tau_max, ratio, comfort, percent_capable, strategy
        Required torque, τmax of the acting group [N·m], ratio, comfort (max ratio), percent
        capable [%] and strategy, per member and point. Percent capable is NaN without
        segment weight: population strength is measured against real torques.
    goal
        Goal position [m], (B, 3).
    balance_margin_m
        How far the centre of mass lies inside the feet [m], per member and point.
    limiting_joint, abort_step
        Joint index of the highest ratio over the path, and the step of an abort (−1).
    joint_xyz, point_xyz
        Joint positions [m] (B, S+1, n, 3) and body points' positions (B, S+1, p, 3), for
        drawing (``parent``, ``points``).
    options
        The :class:`~sgm.planner.options.PlannerOptions` of the plan (``options.torque_model``:
        ``full``, or ``no segment weight``, the paper's eq. 4 and 17).
    compute_time_s
        Wall time of the whole batch [s].
    added
        The joints the condition monitor activated (Added Joints, §7), (B, n); None where
        the result was not planned (a measured motion).
    held_comfort
        The comfort of each held posture (the static torques the condition monitor judged,
        max r over the body), per member and point; ``comfort`` adds the inertial terms of
        the timing, whose peaks a smooth timing lets rise to max(cl, peak_level). None where
        the result was not planned.
    held_percent_capable
        The percent capable of each held posture's static torques [%], per member, point
        and joint: the task's demand as a static assessment (3DSSPP) gives it, free of how
        fast the timing moves each agent (``percent_capable`` includes the inertial terms,
        which a smooth timing lets rise to max(cl, peak_level)·τmax of each agent's own
        strength). None where the result was not planned.
    pace
        The posture pace each member was planned with (B,): ``progress``, ``fixed`` (the
        legs-first plan of ``PlannerOptions.pace_fallback``, or chosen) or ``none`` (no
        postural preference); None where the result was not planned.
    """

    figure: Figure
    task: np.ndarray
    agent: np.ndarray
    mode: np.ndarray
    status: np.ndarray
    reason: np.ndarray
    reason_code: np.ndarray
    nominal_load_N: np.ndarray
    pe: np.ndarray
    comfort_level: np.ndarray
    goal: np.ndarray
    steps: np.ndarray
    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    qddot: np.ndarray
    hand: np.ndarray
    load_N: np.ndarray
    seat_N: np.ndarray
    tau: np.ndarray
    tau_max: np.ndarray
    ratio: np.ndarray
    comfort: np.ndarray
    percent_capable: np.ndarray
    strategy: np.ndarray
    balance_margin_m: np.ndarray
    limiting_joint: np.ndarray
    abort_step: np.ndarray
    joint_xyz: np.ndarray
    point_xyz: np.ndarray
    options: PlannerOptions
    compute_time_s: float
    added: np.ndarray | None = None
    held_comfort: np.ndarray | None = None
    pace: np.ndarray | None = None
    held_percent_capable: np.ndarray | None = None

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if isinstance(value, np.ndarray):
                object.__setattr__(self, name, _frozen(value))

    def __len__(self) -> int:
        return len(self.status)

    def __eq__(self, other) -> bool:
        """Equal arrays (NaN equal to NaN), names, options and figure."""
        if not isinstance(other, PlanResult):
            return NotImplemented
        for f in dataclasses.fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray):
                nan = a.dtype.kind == "f"
                if a.shape != np.shape(b) or not np.array_equal(a, b, equal_nan=nan):
                    return False
            elif f.name == "figure":
                if not _same_figure(a, b):
                    return False
            elif a != b:
                return False
        return True

    __hash__ = None  # mutable-looking arrays: not hashable

    @property
    def joints(self) -> tuple[str, ...]:
        """Joint names (the last axis of ``q``, ``tau``, ...)."""
        return tuple(j.name for j in self.figure.joints)

    @property
    def parent(self) -> tuple[int, ...]:
        """Each joint's parent joint (−1 on the foot)."""
        return tuple(int(p) for p in self.figure.body.parent)

    @property
    def points(self) -> tuple[tuple[str, int], ...]:
        """The body points' names and links, the third axis of ``point_xyz``."""
        return tuple((p, int(v[0])) for p, v in self.figure.body.points.items())

    @property
    def seat_height_m(self) -> np.ndarray:
        """Height of the seat surface [m] of a seated figure, NaN otherwise, (B,)."""
        h = self.figure.seat_height_m
        return np.broadcast_to(np.nan if h is None else h, (len(self),)).astype(float)

    @property
    def valid(self) -> np.ndarray:
        """(B, S+1): True for the points each member reached."""
        return np.arange(self.t.shape[1]) <= self.steps[:, None]

    @property
    def motion(self) -> Motion:
        """The planned motion: times, joint angles and rates on the sized figure."""
        return Motion(self.figure, self.t, self.q, self.valid, self.qdot, self.qddot)

    def reasons(self) -> list[Reason]:
        """The reason of each member as a :class:`~sgm.planner.outcome.Reason`."""
        return [Reason(c) for c in self.reason_code]

    def assess(self) -> pd.DataFrame:
        """:func:`sgm.motion.assess` of the planned motion under its own load and seat force,
        inertia included unless the mode is static: the torque columns of :meth:`to_frame`."""
        moving = self.mode != "static"
        return assess(self.motion, self.load_N, dynamic=moving, seat_N=self.seat_N)

    def __repr__(self) -> str:
        counts = {s: int(np.sum(self.status == s)) for s in STATUSES}
        return f"PlanResult({len(self)} members, figure {self.figure.name!r}, {counts})"

    @cached_property
    def lowback(self) -> LowBackLoad:
        """The L5/S1 moment, compression and shear per member and point (B, S+1)
        (:func:`sgm.lowback.lowback_loads`), inertia included unless the mode is static; NaN
        for a figure without a lumbar joint."""
        try:
            return lowback_loads(self.motion, self.load_N, dynamic=self.mode != "static")
        except SgmError:
            return LowBackLoad(*(np.full(self.t.shape, np.nan) for _ in LowBackLoad._fields))

    # -- tables -----------------------------------------------------------------------------
    def to_frame(self) -> pd.DataFrame:
        """Tidy table: one row per member × step × joint; the L5/S1 columns
        (``l5s1_moment_Nm``, ``l5s1_compression_N``, ``l5s1_shear_N``) repeat per joint."""
        use = StrengthUse(self.tau_max, self.ratio, self.percent_capable)
        frame = table(self.motion, self.tau, use)
        mem, step = frame["member"].to_numpy(), frame["step"].to_numpy()
        frame["task"] = self.task[mem]
        frame["agent"] = self.agent[mem]
        frame["strategy"] = np.array([*STRATEGIES, "start"])[self.strategy[mem, step]]
        for axis, name in enumerate(("hand_x_m", "hand_y_m", "hand_z_m")):
            frame[name] = self.hand[mem, step, axis]
        frame["load_N"] = self.load_N[mem, step]
        frame["qdot_deg_s"] = np.degrees(self.qdot[mem, step, _joint(frame, self)])
        lb = self.lowback
        frame["l5s1_moment_Nm"] = lb.moment_Nm[mem, step]
        frame["l5s1_compression_N"] = lb.compression_N[mem, step]
        frame["l5s1_shear_N"] = lb.shear_N[mem, step]
        return frame[list(FRAME_COLUMNS)]

    def trajectory(self, member: int = 0) -> pd.DataFrame:
        """One member's steps as a wide table (the columns of ``trajectory.csv``)."""
        tidy = self.member(member).to_frame()
        head = tidy[tidy["joint"] == self.joints[0]][
            ["step", "t_s", "strategy", "hand_x_m", "hand_y_m", "hand_z_m", "load_N", "comfort"]
        ].set_index("step")
        wide = tidy.pivot(
            index="step", columns="joint", values=["q_deg", "tau_Nm", "tau_max_Nm", "ratio"]
        )
        parts = [head]
        for joint in self.joints:
            parts.append(
                pd.DataFrame(
                    {
                        f"q_{joint}_deg": wide[("q_deg", joint)],
                        f"tau_{joint}_Nm": wide[("tau_Nm", joint)],
                        f"tau_max_{joint}_Nm": wide[("tau_max_Nm", joint)],
                        f"ratio_{joint}": wide[("ratio", joint)],
                    }
                )
            )
        return pd.concat(parts, axis=1).reset_index()

    def member(self, i: int) -> PlanResult:
        """The result of member ``i`` alone (a batch of one)."""
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not 0 <= i < len(self):
            raise ValueError(
                f"member = {i!r}; expected a member index in [0, {len(self) - 1}] "
                f"(the result has {len(self)} member{'s' * (len(self) != 1)})"
            )
        picked = {
            f.name: getattr(self, f.name)[i : i + 1]
            for f in dataclasses.fields(self)
            if isinstance(getattr(self, f.name), np.ndarray)
        }
        return dataclasses.replace(self, figure=figure_member(self.figure, i), **picked)

    def summary(self) -> pd.DataFrame:
        """One row per member, flat (numbers and text only): the fields of ``summary.json``."""
        return pd.DataFrame([self._summary_row(i) for i in range(len(self))])

    def _summary_row(self, i: int) -> dict:
        k = int(self.steps[i])
        strat = self.strategy[i, 1 : k + 1]
        hand = self.hand[i, : k + 1]
        switches = int(np.sum(strat[1:] != strat[:-1])) if len(strat) > 1 else 0
        pb = np.flatnonzero(strat == STRATEGIES.index("pull_back"))
        row = {
            "status": str(self.status[i]),
            "reason_code": str(self.reason_code[i]),
            "reason": str(self.reason[i]),
            "task": str(self.task[i]),
            "agent": str(self.agent[i]),
            "nominal_load_N": float(self.nominal_load_N[i]),
            "pe": float(self.pe[i]),
            "comfort_level": float(self.comfort_level[i]),
            "mode": str(self.mode[i]),
            "pace": str(self.pace[i]) if self.pace is not None else "",
            "torque_model": self.options.torque_model,
            "steps": k,
            "duration_s": float(self.t[i, k]),
            "path_length_m": float(np.sum(np.linalg.norm(np.diff(hand, axis=0), axis=-1))),
            "straight_line_m": float(np.linalg.norm(self.goal[i] - hand[0])),
            "max_comfort": float(np.max(self.comfort[i, : k + 1])),
            "max_held_comfort": (
                float(np.max(self.held_comfort[i, : k + 1]))
                if self.held_comfort is not None
                else float(np.max(self.comfort[i, : k + 1]))
            ),
        }
        for c, name in enumerate(STRATEGIES):
            row[f"{name}_steps"] = int(np.sum(strat == c))
        row |= {
            "added_joints": self._added_names(i),
            "strategy_switches": switches,
            "first_pull_back_step": int(pb[0]) + 1 if len(pb) else None,
            "min_percent_capable": _number(np.min(self.percent_capable[i, : k + 1])),
            "min_held_percent_capable": _number(np.min(self._held_capable[i, : k + 1])),
            "limiting_joint": self.joints[int(self.limiting_joint[i])],
            **self._lowback_row(i, k),
            "compute_time_s": float(self.compute_time_s),
        }
        row |= {f"option_{k}": _flat(v) for k, v in dataclasses.asdict(self.options).items()}
        return row

    @property
    def _held_capable(self) -> np.ndarray:
        """``held_percent_capable``, or ``percent_capable`` where it is not kept."""
        held = self.held_percent_capable
        return self.percent_capable if held is None else held

    def _added_names(self, i: int) -> str:
        """Member ``i``'s added joints, comma-separated ("" for none)."""
        if self.added is None:
            return ""
        return ", ".join(j for j, a in zip(self.joints, self.added[i], strict=True) if a)

    def _lowback_row(self, i: int, k: int) -> dict:
        """Member ``i``'s peak L5/S1 compression [N] and the shares of its path points above
        the NIOSH action and maximum permissible limits [-]."""
        comp = self.lowback.compression_N[i : i + 1, : k + 1]
        if np.isnan(comp).all():
            return dict.fromkeys(
                ("peak_l5s1_compression_N", "share_above_action_limit", "share_above_mpl")
            )
        al, mpl = limit_shares(comp, np.ones(comp.shape, bool), model_for(self.figure))
        return {
            "peak_l5s1_compression_N": float(np.max(comp)),
            "share_above_action_limit": float(al[0]),
            "share_above_mpl": float(mpl[0]),
        }


def _flat(value):
    """A summary cell: pairs (dof, number) as the text ``dof=number, ...``."""
    if isinstance(value, (tuple, list)):
        return ", ".join(f"{k}={v:g}" for k, v in value)
    return value


def _joint(frame: pd.DataFrame, r: PlanResult) -> np.ndarray:
    """The joint index of each row of a tidy frame."""
    return pd.Index(r.joints).get_indexer(frame["joint"])


def figure_member(fig: Figure, i: int) -> Figure:
    """Member ``i`` of a figure sized for a batch, as a batch of one."""
    sl = slice(i, i + 1)
    batch = fig.body.batch_shape

    def pick(a):
        return None if a is None else np.broadcast_to(a, batch + np.shape(a)[len(batch) :])[sl]

    return dataclasses.replace(
        fig,
        agent=fig.agent[sl],
        body=fig.body.take(sl),
        support_x=pick(fig.support_x),
        landmarks={k: pick(v) for k, v in fig.landmarks.items()},
        seat_height_m=pick(fig.seat_height_m),
    )


def _same_figure(a: Figure, b: Figure) -> bool:
    """Same name, joints, options and body arrays."""
    if (a.name, a.joints, a.end_effectors, a.seat, a.segment_weight) != (
        b.name,
        b.joints,
        b.end_effectors,
        b.seat,
        b.segment_weight,
    ):
        return False
    fields = ("lower", "upper", "mass", "parent")
    return all(np.array_equal(getattr(a.body, f), getattr(b.body, f)) for f in fields)


def _sentences(fig: Figure, state, reasons: list[Reason], use, balance: bool) -> list[str]:
    """Each member's reason in words (after the loop: the loop keeps codes)."""
    names = [j.name for j in fig.joints]
    out = []
    for i, reason in enumerate(reasons):
        k, joint = state.steps[i], state.code_joint[i]
        ratio, tau_max = use.ratio[i, k, joint], use.tau_max[i, k, joint]
        step = state.abort_step[i]
        text = describe(reason, names[joint], step, k, ratio, balance, tau_max)
        if state.status[i] == Status.ABORTED and state.added[i].any():
            joined = ", ".join(n for n, a in zip(names, state.added[i], strict=True) if a)
            text += f"; with {joined} added (Added Joints, Recoil, Jerk: §7), none left to add"
        out.append(text)
    return out


def _skeleton(fig: Figure, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joint positions (B, S+1, n, 3) and body points' positions (B, S+1, p, 3) [m] along the
    recorded postures ``q`` (B, S+1, n)."""
    q_steps = np.moveaxis(q, 1, 0)  # (S+1, B, n) against the body batch (B,)
    joint_xyz = np.moveaxis(forward_kinematics(fig.body, q_steps).p, 0, 1)
    point_xyz = np.stack(
        [np.moveaxis(point_position(fig.body, q_steps, p), 0, 1) for p in fig.body.points], -2
    )
    return joint_xyz, point_xyz


def _monitored(ctx, arr: dict[str, np.ndarray], q: np.ndarray):
    """The condition monitor at postures ``q`` (B, S+1, n) under the recorded loads: its
    conditions (S+1, B, ...) and the recorded fields of those postures (B, S+1, ...)."""
    c = ctx.monitor(np.moveaxis(q, 1, 0), np.moveaxis(arr["load"], 1, 0), with_jacobian=False)
    fields = {
        "q": np.moveaxis(q, 1, 0),
        "hand": c.hand,
        "seat": c.seat_N,
        "tau": c.tau,
        "tmax": c.strength.tau_max,
        "mean": c.strength.mean,
        "sd": c.strength.sd,
        "ratio": c.ratio,
        "margin": c.margin_m,
    }
    return c, {k: np.moveaxis(v, 0, 1) for k, v in fields.items()}


def _take(arr, fields, members) -> dict[str, np.ndarray]:
    """``arr`` with ``fields`` in the rows of ``members`` (B,)."""
    out = dict(arr)
    for k, v in fields.items():
        out[k] = np.where(members.reshape((-1,) + (1,) * (v.ndim - 1)), v, arr[k])
    return out


def _keeps(ctx, arr: dict[str, np.ndarray], valid, c) -> np.ndarray:
    """The members (B,) whose postures under the conditions ``c`` (S+1, B, ...) need no more
    than max(cl, their planned highest comfort) and keep the centre of pressure inside the
    functional base of support or no further out than planned: a smoothing of the recorded
    path that :func:`smoothed` and :func:`realised` may take."""
    planned_comfort = np.where(valid, arr["ratio"].max(-1), -np.inf).max(-1)
    planned_margin = np.where(valid, arr["margin"], np.inf).min(-1)
    comfort = np.where(valid, c.comfort.T, -np.inf).max(-1)
    margin = np.where(valid, c.margin_m.T, np.inf).min(-1)
    fits = comfort <= np.maximum(ctx.cl, planned_comfort) + 1e-6
    return fits & (margin >= np.minimum(planned_margin, reserve_m(ctx)) - 1e-6)


def smoothed(ctx, arr: dict[str, np.ndarray], valid, share: float) -> dict[str, np.ndarray]:
    """The recorded path with its joint angles smoothed over ``share`` of its length (the
    steps as keyframes of a smooth motion: :func:`~sgm.planner.path.smooth_path`), and the
    condition monitor run again at every smoothed posture, so that the torques, strength,
    hand and balance recorded are those of the motion that is timed and reported.

    Smoothing cuts corners, and a cut corner can need more strength or balance than the
    planned one: a member keeps the smoothest of ``share``, ``share/2`` and ``share/4`` whose
    comfort stays within max(cl, its planned highest comfort) and whose balance margin stays
    inside the functional base of support or no worse than planned; a member that no share
    suits keeps its planned steps.
    """
    out = dict(arr)
    todo = np.ones(len(valid), dtype=bool)
    for part in (share, share / 2, share / 4):
        c, fields = _monitored(ctx, arr, smooth_path(arr["q"], valid, part))
        fine = todo & _keeps(ctx, arr, valid, c)
        out = _take(out, fields, fine)
        todo &= ~fine
        if not todo.any():
            break
    return out


def realised(ctx, arr: dict[str, np.ndarray], valid, members) -> dict[str, np.ndarray]:
    """The recorded path of ``members`` (B,) replaced by the motion the smoothed optimum
    (timing ``smooth``) follows: the path smoothed over MIN_JERK_SMOOTHING of its length, the
    curve whose derivatives :func:`~sgm.planner.rate.profile_timing` takes, with the monitor
    run again there. The postures, hand path and held torques reported are then those of
    the motion whose rates and torques are: differentiated again, an exported motion gives
    its own torques back. As in :func:`smoothed`, a member whose smoothed postures would need
    more than max(cl, its planned highest comfort) or lose balance keeps its steps (its
    tangents are then those of a curve within a few degrees of them)."""
    c, fields = _monitored(ctx, arr, smooth_path(arr["q"], valid, MIN_JERK_SMOOTHING))
    return _take(arr, fields, members & _keeps(ctx, arr, valid, c))


def _timing(ctx, arr: dict[str, np.ndarray], strategy, valid, planned_q):
    """Each member's rate control by its mode (static, dynamic, or a smooth profile) along
    the recorded path; ``planned_q`` is the path the ``smooth`` members' recorded postures
    are the smoothing of (:func:`realised`)."""
    fig, opt = ctx.fig, ctx.opt
    timing = static_timing(
        arr["q"], arr["hand"], arr["ratio"].max(-1), valid, arr["tau"], opt.static_speed_m_s
    )
    # a jerk's torques with the inertial terms may reach JERK_LEVEL·τmax, not cl·τmax (§7)
    cl = np.where(strategy == JERK, JERK_LEVEL, ctx.cl[:, None])
    path = (arr["q"], arr["load"], arr["seat"], arr["tmax"], cl, valid, arr["tau"])
    for mode in ("dynamic", *PROFILES):
        members = ctx.mode == mode
        if not members.any():
            continue
        if mode in PROFILES:
            moving = profile_timing(
                fig, path[0], arr["hand"], *path[1:], opt.peak_hand_speed_m_s, opt.peak_level,
                mode, planned=planned_q if mode == "smooth" else None,
            )  # fmt: skip
        else:
            moving = dynamic_timing(fig, *path)
        timing = type(timing)(
            *(
                np.where(members.reshape((-1,) + (1,) * (s.ndim - 1)), d, s)
                for s, d in zip(timing, moving, strict=True)
            )
        )
    return timing


def build_result(ctx, arr: dict[str, np.ndarray], state, compute_time_s: float) -> PlanResult:
    """Time the recorded paths (rate control) and assemble the PlanResult.

    ``arr`` holds the recorded points (B, S+1, ...) (:class:`~sgm.planner.state.Recorder`);
    ``state`` the plan's final :class:`~sgm.planner.state.PlanState`.
    """
    fig, opt, tasks, ti = ctx.fig, ctx.opt, ctx.tasks, ctx.task_index
    steps = state.steps
    b, s1 = arr["strategy"].shape
    valid = np.arange(s1) <= steps[:, None]
    # points after a member finished repeat its last state (the loop kept q unchanged)
    strategy = np.where(valid, arr["strategy"], -1)
    if opt.smooth_share > 0 and not ctx.varying:  # a varying load was met at the planned hand
        arr = smoothed(ctx, arr, valid, opt.smooth_share)
    # the smoothed optimum differentiates the path smoothed in joint-space length, the curve
    # realised reports (the bell smooths in the hand's length, so it keeps its steps)
    planned_q = arr["q"]
    timed = (ctx.mode == "smooth") & (not ctx.varying)
    if timed.any():
        arr = realised(ctx, arr, valid, timed)
    timing = _timing(ctx, arr, strategy, valid, planned_q)
    tau = timing.tau
    strengths = JointStrengths(arr["tmax"], arr["mean"], arr["sd"], None, None)
    use = strength_use(fig, tau, strengths)
    held = strength_use(fig, arr["tau"], strengths)  # the monitor's static torques
    masked = np.where(valid[..., None], use.ratio, -np.inf).max(axis=1)
    reasons = [reason_of(state.status[i], state.code[i]) for i in range(b)]
    joint_xyz, point_xyz = _skeleton(fig, arr["q"])
    return PlanResult(
        figure=fig,
        task=np.array([tasks[i].name for i in ti]),
        agent=np.array([str(n) for n in np.atleast_1d(fig.agent.name)]),
        mode=ctx.mode,
        status=np.array([Status(s).label for s in state.status]),
        reason=np.array(_sentences(fig, state, reasons, use, opt.keep_balance)),
        reason_code=np.array([r.value for r in reasons]),
        nominal_load_N=np.array([tasks[i].load.nominal_N for i in ti]),
        pe=ctx.pe,
        comfort_level=ctx.cl,
        goal=ctx.goal,
        steps=steps,
        t=timing.t,
        q=arr["q"],
        qdot=timing.qdot,
        qddot=timing.qddot,
        hand=arr["hand"],
        load_N=arr["load"],
        seat_N=arr["seat"],
        tau=tau,
        tau_max=use.tau_max,
        ratio=use.ratio,
        comfort=use.ratio.max(-1),
        percent_capable=use.percent_capable,
        strategy=strategy,
        balance_margin_m=arr["margin"],  # the monitor's, recorded per step
        limiting_joint=np.argmax(masked, axis=-1),
        abort_step=state.abort_step,
        joint_xyz=joint_xyz,
        point_xyz=point_xyz,
        options=opt,
        compute_time_s=compute_time_s,
        added=state.added,
        held_comfort=arr["ratio"].max(-1),
        held_percent_capable=held.percent_capable,
    )
