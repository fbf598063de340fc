"""The step loop (§6, Figure 3): condition monitor → strategy → path planning → rate control.

All members of a batch (agents × tasks, each body sized from its own anthropometry) advance in
lockstep; finished members are masked. The loop runs over steps and, inside Pull Back, over
the joints of the figure — never over members.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from sass import Agent, stack

from ..dynamics import GRAVITY
from ..figure import Figure, build_figure
from ..ik import dls_step, solve_ik
from ..kinematics import forward_kinematics, jacobian, point_position
from ..posture import resisting
from .monitor import AVAILABLE_TORQUE, PULL_BACK, REDUCING_MOMENT, Condition, condition, ratios
from .path import (
    angle_to,
    cap_step,
    cone_half_angle,
    hand_direction,
    held_increment,
    joint_increment,
)
from .rate import MAX_RAD_S, dynamic_timing, static_timing
from .result import PlanResult
from .strategies import (
    available_torque,
    most_stressed,
    pull_back,
    ratio_gradient,
    reducing_moment,
    virtual_displacements,
)
from .task import Task, TaskError

__all__ = ["PlannerOptions", "plan"]

RUNNING, REACHED, ABORTED, STEP_LIMIT = range(4)
# abort codes, turned into words after the loop
UNREACHABLE, NO_STRENGTH, EXHAUSTED, NO_PROGRESS, BLOCKED = range(1, 6)


@dataclass(frozen=True)
class PlannerOptions:
    """The choices the paper leaves open (docs/algorithm.md), each a parameter.

    Attributes
    ----------
    stress_lock
        A joint is stress-locked at r ≥ stress_lock · cl (A.2.2).
    release
        Pull Back continues until the comfort is ≤ release · cl ("a region of high comfort").
    cone_max_deg
        Cone half-angle at pe = 1 [deg]; the half-angle is pe · cone_max_deg.
    moment_delta_deg
        Virtual displacement of Reducing Moment (eq. 18) [deg].
    pull_back_deg
        Displacement of the most stressed joint in one Pull Back step [deg] (A.3.1).
    pull_back_patience
        Pull Back steps without a gain in comfort before it counts as exhausted.
    no_progress_steps
        Steps without getting closer to the goal before the plan is aborted.
    max_joint_step_deg
        Largest joint increment of one step [deg].
    static_speed_m_s
        Hand speed of static mode with all strength in hand [m/s].
    static_share
        Auto mode is static when the load is at least this fraction of body weight (the
        paper: a light load is fast, heavy loads are slow and static, A.1). The default 0.02
        is about 40 % of the weight of one arm (4.9 % of body mass, de Leva 1996), so above
        it the load, not the arm's own inertia, dominates.
    moment_measure
        What Reducing Moment reduces: each joint's ``own`` moment (eq. 19) or the ratio of
        the ``limiting`` joint.
    seat_contact_m
        A seated figure's seat carries weight while the seat point is within this height of
        the seat [m]: the soft tissue under the pelvis lets it rock forward a few cm without
        lifting off (a modelling choice; ``sgm body torques`` uses 1 mm for a held posture).
    keep_balance
        Refuse a goal-directed step that moves the centre of mass out over the edge of the
        feet (while no seat carries the body): the paper's figure had no balance, but a
        person does not lean back past the heels to lift.
    cone_slack_deg
        How far past the cone a realised step may turn [deg] (the step is planned linearly).
    relaxed_cone_deg
        Cone half-angle of Reducing Moment [deg]: perceived exertion is relaxed in
        discomfort (§8), but the hand still approaches the goal.
    pull_back_clearance
        Pull Back moves the hand away from the goal by at least this fraction of its
        displacement (sine of the angle past perpendicular).
    damping
        λ of the damped least-squares joint increments [m].
    segment_weight
        Whether the segments' own weight loads the joints. ``False`` is the paper's torque
        model: eq. 4 and 17 carry only the force trajectory F (the chair rise's body weight
        is itself a force trajectory, §9). :meth:`lee1990` sets it.
    enter_discomfort
        When no comfortable step approaches the goal, Reducing Moment may step into
        discomfort (cl ≤ r < 1): "a path towards the goal is still possible as long as the
        maximum strength is not surpassed" (§7); discomfort is the zone of Reducing Moment
        and Pull Back (§8, Figure 4).
    hold_stressed
        When no candidate fits, Reducing Moment tries a last step towards the goal that holds
        the most stressed active joint's ratio to first order (in discomfort, brings it back
        towards cl); the gradient comes from eq. 18's virtual displacements with τ and τmax
        recomputed: "the joint tries to avoid stress lock while trying to reach a goal"
        (§7).
    pair_hands
        With two end effectors holding one load, each left/right pair of joints moves
        together (their increments are averaged), so the hands stay on the object; the
        weaker side's ratio still limits.
    """

    @classmethod
    def lee1990(cls, **changes) -> PlannerOptions:
        """The paper's model: the segments' weight does not load the joints, only the force
        trajectory (and, in dynamic mode, inertia: eq. 4, 17), and the figure keeps no balance
        (the paper's figure had none). Under it the Figure 2 agent
        ``paper1990`` can hold the §9 loads; with the segments' weight it cannot hold its own
        arm level at cl = 0.5 (docs/algorithm.md)."""
        return cls(**{"segment_weight": False, "keep_balance": False, **changes})

    @property
    def torque_model(self) -> str:
        """``full`` (the segments' weight, the load and, in dynamic mode, inertia) or ``no
        segment weight`` (the paper's eq. 4 and 17: the load and inertia)."""
        return "full" if self.segment_weight else "no segment weight"

    def __post_init__(self) -> None:
        for name in ("stress_lock", "release", "static_share", "pull_back_clearance"):
            v = getattr(self, name)
            if not (np.isfinite(v) and 0 <= v <= 1):
                raise ValueError(f"PlannerOptions.{name} = {v!r}; expected a number in [0, 1]")
        for name in ("cone_max_deg", "relaxed_cone_deg"):
            v = getattr(self, name)
            if not (np.isfinite(v) and 0 <= v < 90):
                raise ValueError(f"PlannerOptions.{name} = {v!r}; expected an angle in [0, 90)")
        if self.moment_measure not in ("own", "limiting"):
            raise ValueError(
                f"PlannerOptions.moment_measure = {self.moment_measure!r}; "
                "expected 'own' or 'limiting'"
            )

    stress_lock: float = 0.9
    release: float = 0.9
    cone_max_deg: float = 80.0
    moment_delta_deg: float = 1.0
    pull_back_deg: float = 2.0
    pull_back_patience: int = 4
    no_progress_steps: int = 120
    max_joint_step_deg: float = 8.0
    static_speed_m_s: float = 0.5
    static_share: float = 0.02
    pull_back_clearance: float = 0.1
    damping: float = 0.02
    moment_measure: str = "limiting"
    seat_contact_m: float = 0.03
    keep_balance: bool = True
    cone_slack_deg: float = 1.0
    relaxed_cone_deg: float = 80.0
    segment_weight: bool = True
    enter_discomfort: bool = True
    pair_hands: bool = True
    hold_stressed: bool = True


_TASK_OVERRIDES = {
    "load_N": "load_N",
    "pe": "perceived_exertion",
    "perceived_exertion": "perceived_exertion",
    "comfort": "comfort_level",
    "cl": "comfort_level",
    "comfort_level": "comfort_level",
    "mode": "mode",
    "hands": "hands",
    "max_steps": "max_steps",
    "step_m": "step_m",
    "goal": "goal",
}


def _members(tasks: Sequence[Task], agents: Agent) -> tuple[Agent, np.ndarray]:
    """Every agent with every task: the member agents and each member's task index."""
    pop = agents if agents.shape else stack([agents])
    if len(pop.shape) != 1:
        raise TaskError(f"agents must be one agent or a 1-D population, got shape {pop.shape}")
    n_a, n_t = len(pop), len(tasks)
    member_agent = pop[np.repeat(np.arange(n_a), n_t)]
    return member_agent, np.tile(np.arange(n_t), n_a)


def _per_task(tasks, task_index, attr, dtype=float) -> np.ndarray:
    return np.array([getattr(tasks[i], attr) for i in task_index], dtype=dtype)


def _load(tasks, task_index, hand, path_m, time_s) -> np.ndarray:
    out = np.zeros(len(task_index))
    for i, t in enumerate(tasks):  # a loop over tasks (few), each vectorised over its members
        m = task_index == i
        if m.any():
            out[m] = t.load(hand[m, 2], path_m[m], time_s[m])
    return out


def _outward(q, w, lower, upper) -> np.ndarray:
    """w with the joints that sit on a limit and would push past it set to 0."""
    return np.where(((q <= lower + 1e-9) & (w < 0)) | ((q >= upper - 1e-9) & (w > 0)), 0.0, w)


def plan(
    task: Task | Sequence[Task],
    agents: Agent,
    options: PlannerOptions | None = None,
    **overrides,
) -> PlanResult:
    """Plan the motion of every agent for every task (in lockstep).

    Parameters
    ----------
    task
        One task or several tasks of the same figure.
    agents
        One agent or a 1-D population.
    options
        The planner's free parameters (:class:`PlannerOptions`).
    **overrides
        Task fields for every task: ``load_N``, ``pe``, ``comfort`` (cl), ``mode``, ``hands``
        (1 or 2), ``max_steps``, ``step_m``, ``goal``.

    Returns
    -------
    PlanResult
        Per member (agent-major: all tasks of agent 0, then of agent 1, ...) and per step.
    """
    clock0 = time.perf_counter()
    opt = options or PlannerOptions()
    tasks = [task] if isinstance(task, Task) else list(task)
    unknown = set(overrides) - set(_TASK_OVERRIDES)
    if unknown:
        raise TaskError(
            f"unknown override {sorted(unknown)[0]!r}; expected one of {sorted(_TASK_OVERRIDES)}"
        )
    mapped = {_TASK_OVERRIDES[k]: v for k, v in overrides.items() if v is not None}
    tasks = [t.with_(**mapped) for t in tasks]
    if len({t.figure for t in tasks}) != 1:
        raise TaskError("plan() takes tasks of one figure; plan each figure separately")
    member_agent, ti = _members(tasks, agents)
    fig = build_figure(member_agent, tasks[0].figure).with_segment_weight(opt.segment_weight)
    joints = [j.name for j in fig.joints]
    dofs = [j.strength_dof for j in fig.joints]
    for t in tasks:
        t.check(joints, dofs)
    effectors = tasks[0].end_effectors or fig.end_effectors
    if any((t.end_effectors or fig.end_effectors) != effectors for t in tasks):
        raise TaskError("plan() takes tasks with the same end effectors")
    for e in effectors:
        if e not in fig.body.points:
            raise TaskError(
                f"{tasks[0].source}: end_effectors: unknown point {e!r} of figure {fig.name!r}"
            )
    if not opt.segment_weight and fig.seat is not None:
        raise TaskError(
            f"{tasks[0].source}: figure {fig.name!r} is seated: its load is its own body "
            "weight, which the paper's torque model (no segment weight) leaves out; plan it "
            "with the full model (segment_weight=True, no --paper-model)"
        )
    if opt.pair_hands and len(effectors) > 1:
        for t in tasks:
            active = _active(fig, [t], np.zeros(1, dtype=int))[0]
            for rows in _pairs(fig):
                if len(set(active[rows])) > 1:
                    names = ", ".join(fig.joints[i].name for i in rows)
                    raise TaskError(
                        f"{t.source}: [limits] joints: two hands hold one load, so {names} "
                        "must all be active or all inactive"
                    )
    return _run(fig, tasks, ti, effectors, opt, clock0)


def _start_posture(fig: Figure, tasks, ti) -> np.ndarray:
    starts = np.array([fig.posture(t.start_deg) for t in tasks])
    return np.clip(starts[ti], fig.body.lower, fig.body.upper)


def _active(fig: Figure, tasks, ti) -> np.ndarray:
    rows = []
    for t in tasks:
        names = set(t.joints)
        rows.append([not names or j.name in names or j.strength_dof in names for j in fig.joints])
    return np.array(rows, dtype=bool)[ti]


def _pairs(fig: Figure) -> list[list[int]]:
    """Joint indices of each left/right pair (joints of one strength DOF on the two sides)."""
    sided: dict[str, list[int]] = {}
    for i, j in enumerate(fig.joints):
        if j.side in ("left", "right"):
            sided.setdefault(j.strength_dof, []).append(i)
    return [rows for rows in sided.values() if len(rows) > 1]


def _pairing(fig: Figure, effectors) -> np.ndarray:
    """The projection (n, n) that averages the increments of each left/right pair of joints
    when two or more end effectors hold one load, so that the hands stay together; the
    identity otherwise."""
    pair = np.eye(fig.body.n_dof)
    if len(effectors) > 1:
        for rows in _pairs(fig):
            pair[np.ix_(rows, rows)] = 1.0 / len(rows)
    return pair


def _reachable(fig, q0, goal, effectors, active, tol) -> np.ndarray:
    """Whether the goal is within reach of the (first) effector, offset as the mean is."""
    first = point_position(fig.body, q0, effectors[0])
    mean = np.mean([point_position(fig.body, q0, e) for e in effectors], axis=0)
    ik = solve_ik(
        fig.body, q0, goal + (first - mean), effectors[0], active=active, strict=False, restarts=4
    )
    return ik.error_m <= np.maximum(tol, 1e-3)


def _run(fig: Figure, tasks, ti, effectors, opt: PlannerOptions, clock0: float) -> PlanResult:
    body = fig.body
    b = len(ti)
    lower, upper = body.lower, body.upper
    q = _start_posture(fig, tasks, ti)
    active = _active(fig, tasks, ti)
    cl = _per_task(tasks, ti, "comfort_level")
    pe = _per_task(tasks, ti, "perceived_exertion")
    half = cone_half_angle(pe, opt.cone_max_deg)
    step_m = _per_task(tasks, ti, "step_m")
    tol = _per_task(tasks, ti, "tolerance_m")
    cap = _per_task(tasks, ti, "max_steps", int)
    links = tuple(body.points[e][0] for e in effectors)
    delta = np.radians(opt.moment_delta_deg)
    pair = _pairing(fig, effectors) if opt.pair_hands else np.eye(body.n_dof)
    paired = not np.array_equal(pair, np.eye(body.n_dof))

    def monitor(qq, load, **kw):
        return condition(
            fig,
            qq,
            load,
            comfort_level=cl,
            stress_lock=opt.stress_lock,
            effectors=effectors,
            seat_contact_m=opt.seat_contact_m,
            **kw,
        )

    def monitor_at(qs):
        """The monitor at candidate postures (k, B, n), each under the load at its own hand
        (a load over time at the step's start)."""
        if not varying:
            return monitor(qs, load)
        hands = np.mean([point_position(body, qs, e) for e in effectors], axis=0)
        moved = np.linalg.norm(hands - cond.hand, axis=-1)
        at_hand = [_load(tasks, ti, hands[j], path_m + moved[j], clock) for j in range(len(qs))]
        return monitor(qs, np.stack(at_hand))

    status = np.full(b, RUNNING)
    code = np.zeros(b, dtype=int)
    code_joint = np.zeros(b, dtype=int)
    abort_step = np.full(b, -1)
    steps = np.zeros(b, dtype=int)
    path_m = np.zeros(b)
    clock = np.zeros(b)

    hand0 = np.mean([point_position(body, q, e) for e in effectors], axis=0)
    goal = np.zeros((b, 3))
    for i, t in enumerate(tasks):
        m = ti == i
        goal[m] = t.goal_m(np.atleast_1d(fig.agent.stature)[m], hand0[m, 1])
    reach = _reachable(fig, q, goal, effectors, active, tol)
    status[~reach], code[~reach], abort_step[~reach] = ABORTED, UNREACHABLE, 0
    load = _load(tasks, ti, hand0, path_m, clock)
    cond = monitor(q, load)
    mode = np.array([t.mode for t in (tasks[i] for i in ti)])
    weight = -GRAVITY[2] * (body.mass.sum(-1) + body.base_mass)
    share = load / weight
    mode = np.where(mode == "auto", np.where(share >= opt.static_share, "static", "dynamic"), mode)
    # a load over time is only known on the static planning clock
    timed = np.array(
        [tasks[i].load.over == "time_s" and tasks[i].load.kind != "constant" for i in ti]
    )
    mode = np.where(timed, "static", mode)

    rec: dict[str, list] = {
        k: []
        for k in (
            "q",
            "strategy",
            "hand",
            "load",
            "seat",
            "tau",
            "tmax",
            "mean",
            "sd",
            "ratio",
            "margin",
        )
    }

    def record(c, q_now, strategy):
        rec["q"].append(q_now)
        rec["strategy"].append(strategy)
        rec["hand"].append(c.hand)
        rec["load"].append(c.load_N)
        rec["seat"].append(c.seat_N)
        rec["tau"].append(c.tau)
        rec["tmax"].append(c.strength.tau_max)
        rec["mean"].append(c.strength.mean)
        rec["sd"].append(c.strength.sd)
        rec["ratio"].append(c.ratio)
        rec["margin"].append(c.margin_m)

    record(cond, q, np.full(b, -1))
    in_pb = np.zeros(b, dtype=bool)
    pb_stall = np.zeros(b, dtype=int)
    best = np.linalg.norm(goal - cond.hand, axis=-1)
    since_best = np.zeros(b, dtype=int)
    max_steps = int(cap.max())
    varying = any(t.load.kind != "constant" for t in tasks)
    max_joint = np.radians(opt.max_joint_step_deg)
    slack = np.radians(opt.cone_slack_deg)

    for k in range(max_steps):
        dist = np.linalg.norm(goal - cond.hand, axis=-1)
        done = (status == RUNNING) & (dist <= tol)
        status[done] = REACHED
        over_cap = (status == RUNNING) & (k >= cap)
        status[over_cap] = STEP_LIMIT
        run = status == RUNNING
        if not run.any():
            break
        gdir = (goal - cond.hand) / np.maximum(dist, 1e-12)[:, None]
        h = np.minimum(step_m, dist)

        # Pull Back continues until comfort is regained or it stops helping
        in_pb &= ~((cond.comfort <= opt.release * cl) | (pb_stall >= opt.pull_back_patience))
        discomfort = cond.comfort >= cl
        want_pb = in_pb | (discomfort & (pb_stall < opt.pull_back_patience))

        # the two goal-directed candidates, checked by a virtual displacement (one call)
        # a pair moves as one, so a pair with a stress-locked side is locked (A.2.2)
        at_cond = dataclasses.replace(cond, locked=(cond.locked @ pair.T) > 0) if paired else cond
        w1 = _outward(q, available_torque(at_cond, gdir, active), lower, upper)
        # seated, the moment to reduce is the one of rising: the weight with the seat let go
        # (the paper's force trajectory of the chair rise is the body weight, §9)
        rising = monitor(q, load, seat_N=np.zeros(b)) if fig.seat is not None else cond
        # eq. 18's virtual displacements, shared by Reducing Moment and the held step (which
        # is only tried where no seat carries, so that rising's torques are the body's)
        displaced = virtual_displacements(fig, q, rising, delta)
        w2 = reducing_moment(fig, q, rising, active, delta, opt.moment_measure, displaced)
        if fig.seat is not None:
            # until rising is comfortable, Reducing Moment keeps the pelvis on the seat:
            # joints whose move would lift the seat point are left out
            rise_rate = np.swapaxes(jacobian(body, q, fig.seat), -1, -2)[..., 2]  # [m/rad]
            gap = fig.seat_gap(q)[:, None] + rise_rate * w2 * max_joint
            lifts = gap > opt.seat_contact_m
            w2 = np.where(lifts & (rising.comfort >= cl)[:, None], 0.0, w2)
        w2 = _outward(q, w2, lower, upper)
        relaxed = np.maximum(half, np.radians(opt.relaxed_cone_deg))
        # seated and not yet able to rise: lean to balance the weight (§9, Figure A10), the
        # direction free of the cone, judged by the moment of rising it reduces
        leaning = (rising.comfort >= cl) & (cond.seat_N > 0)
        # candidates: each strategy at the full step and at a third of it, all checked by
        # one virtual displacement (the monitor at the candidate postures)
        # (stacked on a leading axis of 4: AT, AT/3, RM, RM/3, so that each function runs once)
        free = np.stack([np.zeros(b, dtype=bool), np.broadcast_to(leaning, (b,))])
        d, length = hand_direction(
            cond.jac, np.stack([w1, w2]), gdir, np.stack([half, relaxed]), free
        )
        w4, d4 = np.repeat(np.stack([w1, w2]), 2, axis=0), np.repeat(d, 2, axis=0)
        h4 = h * np.array([1.0, 1.0 / 3.0, 1.0, 1.0 / 3.0])[:, None]
        dq = joint_increment(cond.jac, w4, d4, h4, opt.damping, max_joint, q, (lower, upper), pair)
        lengths = np.repeat(length, 2, axis=0)
        cones = np.repeat(np.where(free, np.pi, np.stack([half, relaxed])), 2, axis=0)
        qc = np.clip(q + dq @ pair.T, lower, upper)  # (4, B, n): AT, AT/3, RM, RM/3
        cc = monitor_at(qc)
        closer = np.linalg.norm(goal - cc.hand, axis=-1) < dist - 1e-6
        # the realised hand motion (not only its linear prediction) must stay in the cone
        turn = angle_to(cc.hand - cond.hand, gdir)
        fits = (lengths > 1e-9) & (turn <= cones + slack)
        rm_limit = np.where(discomfort, np.minimum(cond.comfort, 1.0), cl)
        good = (
            fits & closer & (cc.comfort <= np.stack([cl - 1e-12, cl - 1e-12, rm_limit, rm_limit]))
        )
        if opt.keep_balance:
            steady = _steady(cc, cond)
            good &= steady
        need_held = run & ~good.any(axis=0) & ~leaning & ~(cond.seat_N > 0)
        if opt.hold_stressed and need_held.any():
            # no candidate fits: Reducing Moment's last resort approaches the goal while it
            # holds the most stressed joint's ratio ("the joint tries to avoid stress lock
            # while trying to reach a goal", §7); candidates 4 and 5, full and a third
            h2 = h * np.array([1.0, 1.0 / 3.0])[:, None]
            # in discomfort the step also brings that ratio back towards cl
            worst = most_stressed(cond, active)
            r_worst = np.take_along_axis(cond.ratio, worst[:, None], -1)[:, 0]
            back = np.minimum(0.0, cl - r_worst) * np.array([1.0, 1.0 / 3.0])[:, None]
            grad = ratio_gradient(fig, q, cond, active, delta, displaced)
            # solved in the paired joints' subspace, so that pairing keeps the ratio held
            dh = held_increment(
                cond.jac @ pair,
                grad @ pair,
                active.astype(float),
                gdir,
                h2,
                opt.damping,
                max_joint,
                back,
                q,
                (lower, upper),
                pair,
            )
            qh = np.clip(q + dh @ pair.T, lower, upper)
            ch = monitor_at(qh)
            turn_h = angle_to(ch.hand - cond.hand, gdir)
            good_h = (
                (turn_h <= relaxed + slack)
                & (np.linalg.norm(goal - ch.hand, axis=-1) < dist - 1e-6)
                & (ch.comfort <= rm_limit)
                & need_held
            )
            if opt.keep_balance:
                good_h &= _steady(ch, cond)
            qc = np.concatenate([qc, qh])
            cc = _stack_conditions(cc, ch)
            good = np.concatenate([good, good_h])
        if opt.enter_discomfort:
            # no comfortable step approaches the goal: Reducing Moment may step into
            # discomfort while no joint's strength is surpassed (§7, "a path towards the goal
            # is still possible as long as the maximum strength is not surpassed")
            bold = fits[2:] & closer[2:] & (cc.comfort[2:4] < 1.0)
            if opt.keep_balance:
                bold &= steady[2:]
            stuck_now = ~good.any(axis=0) & ~discomfort
            good[2:4] = np.where(stuck_now, bold, good[2:4])
        if leaning.any():
            lean = monitor(qc[2:4], load, seat_N=np.zeros(b), with_jacobian=False)
            eased = (
                fits[2:] & (lean.comfort < rising.comfort - 1e-4) & (cc.comfort[2:4] <= rm_limit)
            )
            good[2:4] = np.where(leaning, eased, good[2:4])
        pick = np.argmax(good, axis=0)  # the first good candidate, in order of preference
        # a seated body that cannot rise yet leans first (Reducing Moment before Available
        # Torque), or Available Torque would sit it back up
        lean_first = np.where(good[2], 2, np.where(good[3], 3, pick))
        pick = np.where(leaning, lean_first, pick)
        ok_at = (good[0] | good[1]) & ~(leaning & (good[2] | good[3]))
        ok_rm = good[2:].any(axis=0)
        choice = np.where(ok_at, AVAILABLE_TORQUE, np.where(ok_rm, REDUCING_MOMENT, PULL_BACK))
        choice = np.where(want_pb, PULL_BACK, choice)
        exhausted = run & (choice == PULL_BACK) & (pb_stall >= opt.pull_back_patience)
        # no strategy left: abort (the Added Joints family would be tried here)
        kind = np.where(
            cond.comfort >= 1.0, NO_STRENGTH, np.where(cond.comfort >= cl, EXHAUSTED, BLOCKED)
        )
        stop = exhausted
        status[stop], code[stop], abort_step[stop] = ABORTED, kind[stop], k
        code_joint[stop] = cond.limiting[stop]
        run = status == RUNNING

        q_new = np.take_along_axis(qc, pick[None, :, None], 0)[0]
        use_pb = run & (choice == PULL_BACK)
        if use_pb.any():
            q_pb, pb_ok, c_pb, pick_pb = _pull_back_step(
                fig, q, cond, active, gdir, dist, load, monitor, links, opt, cl, pair
            )
            # Pull Back that cannot move away without losing comfort has failed here: a
            # goal-directed candidate that fits is taken instead, or the plan is aborted
            fallback = use_pb & ~pb_ok & (ok_at | ok_rm)
            choice = np.where(fallback, np.where(ok_at, AVAILABLE_TORQUE, REDUCING_MOMENT), choice)
            failed = use_pb & ~pb_ok & ~(ok_at | ok_rm)
            status[failed], code[failed], abort_step[failed] = ABORTED, kind[failed], k
            code_joint[failed] = cond.limiting[failed]
            run = status == RUNNING
            use_pb = run & use_pb & pb_ok
            q_new = np.where(use_pb[:, None], q_pb, q_new)
            in_pb |= use_pb
        q_new = np.where(run[:, None], q_new, q)

        hand_before = cond.hand
        comfort_before = cond.comfort
        # the candidate (or Pull Back variant) monitored at q_new is the next condition: no
        # second monitor pass
        following = _pick_condition(cc, pick, run & ~use_pb, cond)
        cond = _pick_condition(c_pb, pick_pb, use_pb, following) if use_pb.any() else following
        moved = np.linalg.norm(cond.hand - hand_before, axis=-1)
        path_m = path_m + np.where(run, moved, 0.0)
        v = opt.static_speed_m_s * np.maximum(1.0 - np.maximum(comfort_before, cond.comfort), 0.1)
        # the planning clock of a time-dependent load runs as static timing will (rate.py)
        turned = np.linalg.norm(q_new - q, axis=-1) / MAX_RAD_S
        clock = clock + np.where(run, np.maximum(moved / v, turned), 0.0)
        if varying:  # the force trajectory at the new hand position, path length and time
            load = _load(tasks, ti, cond.hand, path_m, clock)
            cond = monitor(q_new, load)
        gained = cond.comfort < comfort_before - 1e-4
        new_dist = np.linalg.norm(goal - cond.hand, axis=-1)
        improved = new_dist < best - 1e-4
        best = np.where(run & improved, new_dist, best)
        # Pull Back gets new patience once comfort is regained or the hand has come closer to
        # the goal than ever, not merely because another strategy took a step
        renewed = run & ((cond.comfort <= opt.release * cl) | improved)
        pb_stall = np.where(
            use_pb, np.where(gained, 0, pb_stall + 1), np.where(renewed, 0, pb_stall)
        )
        since_best = np.where(run, np.where(improved, 0, since_best + 1), since_best)
        stuck = run & (since_best >= opt.no_progress_steps)
        status[stuck], code[stuck], abort_step[stuck] = ABORTED, NO_PROGRESS, k + 1
        code_joint[stuck] = cond.limiting[stuck]
        q = q_new
        steps = steps + run
        record(cond, q, np.where(run, choice, -1))
    else:
        dist = np.linalg.norm(goal - cond.hand, axis=-1)
        status[(status == RUNNING) & (dist <= tol)] = REACHED
        status[status == RUNNING] = STEP_LIMIT

    arr = {k: np.moveaxis(np.array(v), 0, 1) for k, v in rec.items()}  # (B, S+1, ...)
    ends = _Ends(steps, status, code, code_joint, abort_step)
    return _finish(fig, tasks, ti, arr, ends, mode, cl, pe, goal, opt, clock0)


def _map_conditions(fn, *conds: Condition) -> Condition:
    """A condition whose every array is ``fn`` of the same arrays of ``conds``."""
    out = {}
    for f in dataclasses.fields(Condition):
        values = [getattr(c, f.name) for c in conds]
        strength = f.name == "strength"
        out[f.name] = type(values[0])(*map(fn, *values)) if strength else fn(*values)
    return Condition(**out)


def _stack_conditions(a: Condition, b: Condition) -> Condition:
    """Two sets of candidate conditions, (k, B, ...) and (m, B, ...), as one (k + m, B, ...)."""
    return _map_conditions(lambda x, y: np.concatenate([np.asarray(x), np.asarray(y)]), a, b)


def _pick_condition(cc: Condition, pick: np.ndarray, take: np.ndarray, old: Condition):
    """Member i's condition: candidate ``pick[i]`` of ``cc`` (k, B, ...) where ``take[i]``,
    else ``old``'s."""
    members = np.arange(len(pick))

    def one(v, o):
        chosen = np.asarray(v)[pick, members]
        return np.where(take.reshape((-1,) + (1,) * (chosen.ndim - 1)), chosen, o)

    return _map_conditions(one, cc, old)


def _steady(c: Condition, now: Condition) -> np.ndarray:
    """Balance kept: the centre of mass stays over the feet (or the seat carries), or at
    least does not move further out than ``now``."""
    return (c.margin_m >= 0) | (c.margin_m >= now.margin_m) | (c.seat_N > 0)


class _Ends(NamedTuple):
    """How each member's loop ended: steps taken, status, abort code, joint and step."""

    steps: np.ndarray
    status: np.ndarray
    code: np.ndarray
    code_joint: np.ndarray
    abort_step: np.ndarray


def _finish(fig, tasks, ti, arr, ends: _Ends, mode, cl, pe, goal, opt, clock0) -> PlanResult:
    """Time the recorded paths (rate control) and assemble the PlanResult."""
    steps, status, code, code_joint, abort_step = ends
    b, s1 = arr["strategy"].shape
    valid = np.arange(s1) <= steps[:, None]
    # points after a member finished repeat its last state (the loop kept q unchanged)
    strategy = np.where(valid, arr["strategy"], -1)
    tmax_both = arr["tmax"]
    static = static_timing(
        arr["q"], arr["hand"], arr["ratio"].max(-1), valid, arr["tau"], opt.static_speed_m_s
    )
    t, qdot, tau = static.t, static.qdot, arr["tau"]
    dyn = mode == "dynamic"
    if dyn.any():
        timing = dynamic_timing(
            fig, arr["q"], arr["load"], arr["seat"], tmax_both, cl, valid, arr["tau"]
        )
        t = np.where(dyn[:, None], timing.t, t)
        qdot = np.where(dyn[:, None, None], timing.qdot, qdot)
        tau = np.where(dyn[:, None, None], timing.tau, tau)
    tau_max = resisting(tmax_both, tau)
    ratio = ratios(tau, tau_max)
    comfort = ratio.max(-1)
    from sass.agent import percent_capable

    if opt.segment_weight:
        pc = percent_capable(tau, resisting(arr["mean"], tau), resisting(arr["sd"], tau))
    else:  # population strength is measured against real torques, which include the segments
        pc = np.full(tau.shape, np.nan)
    masked = np.where(valid[..., None], ratio, -np.inf).max(axis=1)
    limiting = np.argmax(masked, axis=-1)
    names = [j.name for j in fig.joints]
    reason = []
    for i in range(b):  # words only, after the loop
        reason.append(
            _reason(
                status[i],
                code[i],
                names[code_joint[i]],
                abort_step[i],
                steps[i],
                ratio[i, steps[i], code_joint[i]],
                opt.keep_balance,
            )
        )
    agent_names = np.array([str(n) for n in np.atleast_1d(fig.agent.name)])
    q_steps = np.moveaxis(arr["q"], 1, 0)  # (S+1, B, n) against the body batch (B,)
    joint_xyz = np.moveaxis(forward_kinematics(fig.body, q_steps).p, 0, 1)
    point_names = tuple(fig.body.points)
    point_xyz = np.stack(
        [np.moveaxis(point_position(fig.body, q_steps, p), 0, 1) for p in point_names], -2
    )
    return PlanResult(
        figure=fig.name,
        joints=tuple(names),
        task=np.array([tasks[i].name for i in ti]),
        agent=agent_names,
        mode=mode,
        status=np.array(["", "reached", "aborted", "step_limit"])[status],
        reason=np.array(reason),
        load_N=np.array([tasks[i].load.nominal_N for i in ti]),
        pe=pe,
        comfort_level=cl,
        goal=goal,
        steps=steps,
        t=t,
        q=arr["q"],
        qdot=qdot,
        hand=arr["hand"],
        load=arr["load"],
        tau=tau,
        tau_max=tau_max,
        ratio=ratio,
        comfort=comfort,
        percent_capable=pc,
        strategy=strategy,
        balance_margin_m=arr["margin"],  # the monitor's, recorded per step
        limiting_joint=limiting,
        abort_step=abort_step,
        parent=tuple(fig.body.parent),
        joint_xyz=joint_xyz,
        points=tuple((p, int(fig.body.points[p][0])) for p in point_names),
        point_xyz=point_xyz,
        seat_height_m=np.broadcast_to(
            np.nan if fig.seat_height_m is None else fig.seat_height_m, (b,)
        ).astype(float),
        options=opt,
        compute_time_s=time.perf_counter() - clock0,
    )


def _pull_back_step(fig, q, cond, active, gdir, dist, load, monitor, links, opt, cond_cl, pair):
    """The Pull Back posture (eq. 20-21) that moves the hand away from the goal, whether it
    does so without losing comfort or while staying within cl (else Pull Back has failed at
    this posture), and the monitored variants with the index of the one taken.

    Four variants are checked in one monitor call: the raw Pull Back step; the step with the
    smallest weak-joint correction that turns the hand away from the goal; that correction
    made without the most stressed joint (so it cannot undo that joint's move); and the
    correction made by every other active joint (when the most stressed joint is the one next
    to the hand, the weak joints alone cannot move it away). The variant with the lowest
    comfort among those that realise a motion away from the goal is taken.
    """
    b = len(q)
    body = fig.body
    max_joint = np.radians(opt.max_joint_step_deg)
    dq, weak = pull_back(fig, q, cond, active, np.radians(opt.pull_back_deg), links)
    dx = np.einsum("bij,bj->bi", cond.jac, dq)
    towards = np.sum(dx * gdir, -1) + opt.pull_back_clearance * np.linalg.norm(dx, axis=-1)
    fix = np.where((towards > 0)[:, None], -towards[:, None] * gdir, 0.0)
    lam = np.full(b, opt.damping)
    worst = most_stressed(cond, active)
    stressed = np.arange(q.shape[-1]) == worst[:, None]
    others = weak & ~stressed
    variants = np.stack(
        [
            dq,
            dq + dls_step(cond.jac, weak.astype(float), fix, lam),
            dq + dls_step(cond.jac, others.astype(float), fix, lam),
            dq + dls_step(cond.jac, (active & ~stressed).astype(float), fix, lam),
        ]
    )
    variants = variants @ pair.T
    variants = cap_step(variants, max_joint)
    qv = np.clip(q + variants, body.lower, body.upper)
    cv = monitor(qv, load)
    goal = cond.hand + gdir * dist[:, None]
    away = np.linalg.norm(goal - cv.hand, axis=-1) > dist + 1e-9
    score = np.where(away, cv.comfort, np.inf)
    pick = np.argmin(score, axis=0)
    after = np.take_along_axis(score, pick[None], 0)[0]
    ok = (after <= cond.comfort + 1e-12) | (after < np.asarray(cond_cl))
    return np.take_along_axis(qv, pick[None, :, None], 0)[0], ok, cv, pick


def _reason(status, code, joint, step, steps, ratio, balance: bool) -> str:
    if status == REACHED:
        return f"goal reached in {steps} steps"
    if status == STEP_LIMIT:
        return f"step cap of {steps} steps reached before the goal"
    if code == UNREACHABLE:
        return "goal out of reach of this body from the start posture (inverse kinematics)"
    if code == NO_STRENGTH:
        return (
            f"no strength left: {joint} needs {ratio:.2f} of its τmax; available_torque, "
            f"reducing_moment and pull_back exhausted at step {step}"
        )
    if code == EXHAUSTED:
        return (
            f"comfort limit exceeded at {joint} (ratio {ratio:.2f}); available_torque and "
            f"reducing_moment cannot advance and pull_back is exhausted at step {step}"
        )
    if code == BLOCKED:
        return (
            f"no strategy advances within the cone, {'the balance ' * balance}and the comfort "
            f"limit (highest ratio {ratio:.2f}, at {joint}) and pull_back is exhausted at step "
            f"{step}"
        )
    return f"no progress towards the goal for many steps; limiting joint {joint} at step {step}"
