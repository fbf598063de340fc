"""The step loop (§6, Figure 3): condition monitor → strategy → path planning → rate control.

All members of a batch (agents × tasks, each body sized from its own anthropometry) advance in
lockstep; finished members are masked. A step is five named calls, each a function of the
plan's context and state (:mod:`sgm.planner.state`)::

    reading = observe(ctx, state, k)              # the condition monitor's reading
    candidates = propose(ctx, state, reading)     # every goal-directed strategy's postures
    choice = choose(ctx, state, reading, candidates)  # the first good one, or Pull Back
    advance(ctx, state, reading, choice)          # move, keep time, track progress
    recorder.record(state.cond, state.q, choice.recorded)

The strategies live in :mod:`sgm.planner.strategies`; the result is built by
:func:`sgm.planner.result.build_result` from what was recorded. The loop runs over steps and,
inside Pull Back, over the joints of the figure — never over members.
"""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sass import Agent, agent_from_spec, stack

from ..dynamics import GRAVITY
from ..figure import Figure, build_figure
from ..ik import solve_ik
from ..kinematics import point_position
from . import added
from .monitor import ADDED_JOINTS, AVAILABLE_TORQUE, PULL_BACK, REDUCING_MOMENT, STRATEGIES
from .options import PlannerOptions
from .outcome import ABORT_CODES, Reason, Status
from .path import cone_half_angle, trunk_lean
from .rate import MAX_RAD_S
from .result import PlanResult, build_result
from .state import (
    Candidates,
    PlanContext,
    PlanState,
    Proposal,
    Reading,
    Recorder,
    load_at,
    pick_condition,
)
from .strategies import GOAL_DIRECTED, RECOVERY, virtual_displacements
from .task import Task, TaskError, load_task, shipped_tasks

__all__ = ["PlannerOptions", "plan"]

#: Added to the reason of a member that reached the goal only with the fixed pace.
LEGS_FIRST = ", legs first (the coordinated pace aborted)"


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


def plan(
    task: Task | str | os.PathLike | Sequence[Task | str | os.PathLike],
    agents: Agent | str | Sequence[Agent | str],
    options: PlannerOptions | None = None,
    **overrides,
) -> PlanResult:
    """Plan the motion of every agent for every task (in lockstep).

    Parameters
    ----------
    task
        One task or several tasks of the same figure: :class:`Task` objects, shipped task
        names (``"lift-top-shelf"``) or TOML paths.
    agents
        One agent, a 1-D population, an agent spec (``"M50"``, ``"female:5"``) or a list of
        agents or specs.
    options
        The planner's free parameters (:class:`PlannerOptions`).
    **overrides
        Task fields for every task: ``load_N``, ``pe``, ``comfort`` (cl), ``mode``, ``hands``
        (1 or 2), ``max_steps``, ``step_m``, ``goal``.

    Returns
    -------
    PlanResult
        Per member (agent-major: all tasks of agent 0, then of agent 1, ...) and per step.

    Examples
    --------
    >>> r = plan("lift-middle-shelf", ["M50", "M95"], load_N=20.0)
    >>> r.agent.tolist(), r.status.tolist()
    (['M50', 'M95'], ['reached', 'reached'])
    """
    clock0 = time.perf_counter()
    opt = PlannerOptions() if options is None else options
    if not isinstance(opt, PlannerOptions):
        raise TypeError(
            f"plan(): options = {options!r}; expected a PlannerOptions (for the paper's "
            "rules: PlannerOptions.lee1990())"
        )
    tasks = _with_overrides(_as_tasks(task), overrides)
    member_agent, ti = _members(tasks, _as_agents(agents))
    for t in tasks:
        t.check_figure(list(member_agent.db.figures))
    fig = build_figure(member_agent, tasks[0].figure).with_segment_weight(opt.segment_weight)
    effectors = _check_tasks(fig, tasks, opt)
    ctx, state = _setup(fig, tasks, ti, effectors, opt)
    ctx, arr, state = _steps(ctx, state)
    pace = np.full(len(ti), opt.posture_pace if opt.posture_gain > 0 else "none", dtype=object)
    # a member stopped before its first step (its start) would stop there with any pace
    aborted = (state.status == Status.ABORTED) & (state.steps > 0)
    again = aborted & (pace == "progress") & opt.pace_fallback
    if again.any():
        # an agent too weak for the coordinated motion straightens the legs first
        legs_first = dataclasses.replace(opt, posture_pace="fixed")
        sub = build_figure(member_agent[np.flatnonzero(again)], tasks[0].figure)
        sub = sub.with_segment_weight(opt.segment_weight)
        _, sub_arr, sub_state = _steps(*_setup(sub, tasks, ti[again], effectors, legs_first))
        arr, state, pace = _fall_back(arr, state, pace, again, sub_arr, sub_state)
    result = build_result(ctx, arr, state, time.perf_counter() - clock0)
    fell_back = again & (pace == "fixed")
    reason = np.where(fell_back, np.char.add(result.reason.astype(str), LEGS_FIRST), result.reason)
    return dataclasses.replace(result, pace=pace.astype(str), reason=reason)


def _fall_back(arr, state, pace, again, sub_arr, sub_state):
    """The recorded points (B, S+1, ...), final state and pace of the plan with the members
    ``again`` (B,) replaced by their fixed-pace plan where that one reached the goal; the
    shorter record is padded with its last point (a finished member repeats its state)."""
    keep = sub_state.status == Status.REACHED
    use = np.flatnonzero(again)[keep]
    if not len(use):
        return arr, state, pace
    length = max(arr["q"].shape[1], sub_arr["q"].shape[1])

    def padded(x):
        widths = [(0, 0), (0, length - x.shape[1])] + [(0, 0)] * (x.ndim - 2)
        return np.pad(x, widths, mode="edge")

    merged = {k: padded(v).copy() for k, v in arr.items()}
    for k, v in sub_arr.items():
        merged[k][use] = padded(v)[keep]
    fields = {}
    for f in dataclasses.fields(state):
        mine, theirs = getattr(state, f.name), getattr(sub_state, f.name)
        if isinstance(mine, np.ndarray) and mine.shape[:1] == again.shape:
            mine = mine.copy()
            mine[use] = theirs[keep]
        fields[f.name] = mine
    pace = pace.copy()
    pace[use] = "fixed"
    return merged, dataclasses.replace(state, **fields), pace


def _as_tasks(task) -> list[Task]:
    """``task`` as a list of tasks: a Task, a shipped task name or a path, or a list."""
    if isinstance(task, Task):
        return [task]
    if isinstance(task, (str, os.PathLike)):
        return [load_task(task)]
    if isinstance(task, Sequence) and len(task) and not isinstance(task, (str, bytes)):
        return [t for one in task for t in _as_tasks(one)]
    raise TypeError(
        f"plan(): task = {task!r}; expected a Task, a shipped task name (one of "
        f"{', '.join(shipped_tasks())}), a TOML path, or a list of them"
    )


def _as_agents(agents) -> Agent:
    """``agents`` as one Agent (a single one or a population)."""
    if isinstance(agents, str):
        return agent_from_spec(agents)
    if isinstance(agents, Agent):
        if agents.shape and agents.shape[0] == 0:
            raise ValueError("plan(): agents is an empty population; expected one agent or more")
        return agents
    if isinstance(agents, Sequence) and len(agents):
        return stack([a if isinstance(a, Agent) else _as_agents(a) for a in agents])
    raise TypeError(
        f"plan(): agents = {agents!r}; expected an Agent, a population, an agent spec such "
        "as 'M50' or 'female:5', or a list of them"
    )


def _with_overrides(tasks: list[Task], overrides: dict) -> list[Task]:
    """The tasks with the fields ``overrides`` names replaced (checked again)."""
    unknown = set(overrides) - set(_TASK_OVERRIDES)
    if unknown:
        raise TaskError(
            f"unknown override {sorted(unknown)[0]!r}; expected one of {sorted(_TASK_OVERRIDES)}"
        )
    mapped = {_TASK_OVERRIDES[k]: v for k, v in overrides.items() if v is not None}
    tasks = [t.with_(**mapped) for t in tasks]
    if len({t.figure for t in tasks}) != 1:
        raise TaskError("plan() takes tasks of one figure; plan each figure separately")
    return tasks


def _check_tasks(fig: Figure, tasks: list[Task], opt: PlannerOptions) -> tuple[str, ...]:
    """Refuse what the sized figure cannot plan; the moved points (end effectors)."""
    for t in tasks:
        for where, names in (
            ("[start] posture_deg", t.start_deg),
            ("[limits] joints", t.joints),
            ("[limits] added_joints", t.added_joints or ()),
        ):
            try:
                fig.resolve(names)
            except (KeyError, ValueError) as exc:
                msg = exc.args[0] if isinstance(exc, KeyError) and len(exc.args) == 1 else exc
                raise TaskError(f"{t.source}: {where}: {msg}") from None
        t.check_start(fig)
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
            added = _addable(fig, [t], np.zeros(1, dtype=int), active[None], opt)[0]
            for key, which in (("joints", active), ("added_joints", added)):
                for rows in _pairs(fig):
                    if len(set(which[rows])) > 1:
                        names = ", ".join(fig.joints[i].name for i in rows)
                        raise TaskError(
                            f"{t.source}: [limits] {key}: two hands hold one load, so "
                            f"{names} must all be {key.replace('_', ' ')} or none"
                        )
    return tuple(effectors)


def _start_posture(fig: Figure, tasks, ti) -> np.ndarray:
    # in range: Task.check_start refused any angle outside the figure's range of motion
    return np.array([fig.posture(t.start_deg) for t in tasks])[ti]


def _active(fig: Figure, tasks, ti) -> np.ndarray:
    """(B, n): the joints each member's task lets the strategies move (all if none named)."""
    rows = np.ones((len(tasks), fig.body.n_dof), dtype=bool)
    for i, t in enumerate(tasks):
        if t.joints:
            rows[i] = _named(fig, t.joints)
    return rows[ti]


def _named(fig: Figure, names) -> np.ndarray:
    """(n,): the joints of ``names`` (joint or DOF names)."""
    row = np.zeros(fig.body.n_dof, dtype=bool)
    for joints in fig.resolve(names).values():
        row[list(joints)] = True
    return row


def _addable(fig: Figure, tasks, ti, active: np.ndarray, opt: PlannerOptions) -> np.ndarray:
    """(B, n): the inactive joints the condition monitor may add (Added Joints, §7): the
    task's ``added_joints``, or every inactive joint if it names none; none without
    ``opt.add_joints``."""
    rows = np.ones((len(tasks), fig.body.n_dof), dtype=bool)
    for i, t in enumerate(tasks):
        if t.added_joints is not None:
            rows[i] = _named(fig, t.added_joints)
    return rows[ti] & ~active & opt.add_joints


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


def _setup(fig: Figure, tasks, ti, effectors, opt: PlannerOptions):
    """The plan's context and its state at the start posture: the goal of each member, its
    reach, the first condition, and the rate-control mode each member runs in."""
    body = fig.body
    b = len(ti)
    q = _start_posture(fig, tasks, ti)
    active = _active(fig, tasks, ti)
    cl = _per_task(tasks, ti, "comfort_level")
    half = cone_half_angle(_per_task(tasks, ti, "perceived_exertion"), opt.cone_max_deg)
    tol = _per_task(tasks, ti, "tolerance_m")
    pair = _pairing(fig, effectors) if opt.pair_hands else np.eye(body.n_dof)
    hand0 = np.mean([point_position(body, q, e) for e in effectors], axis=0)
    goal = _goals(fig, tasks, ti, effectors, hand0)
    zeros = np.zeros(b)
    load = load_at(tasks, ti, hand0, zeros, zeros)
    weight_N = -GRAVITY[2] * body.total_mass
    ctx = PlanContext(
        fig=fig,
        tasks=tuple(tasks),
        task_index=ti,
        effectors=tuple(effectors),
        opt=opt,
        cl=cl,
        pe=_per_task(tasks, ti, "perceived_exertion"),
        half=half,
        relaxed=np.maximum(half, np.radians(opt.relaxed_cone_deg)),
        step_m=_per_task(tasks, ti, "step_m"),
        tol=tol,
        cap=_per_task(tasks, ti, "max_steps", int),
        active=active,
        addable=_addable(fig, tasks, ti, active, opt),
        goal=goal,
        mode=_modes(tasks, ti, load / weight_N, opt),
        pair=pair,
        paired=not np.array_equal(pair, np.eye(body.n_dof)),
        links=tuple(body.points[e][0] for e in effectors),
        delta=np.radians(opt.moment_delta_deg),
        max_joint=np.radians(opt.max_joint_step_deg),
        slack=np.radians(opt.cone_slack_deg),
        varying=any(t.load.kind != "constant" for t in tasks),
        neutral=_by_dof(fig, opt.neutral_deg, np.radians),
        posture_w=opt.posture_gain * _by_dof(fig, opt.posture_weight),
        weight_N=weight_N,
    )
    cond = ctx.monitor(q, load)
    state = PlanState(
        q=q,
        cond=cond,
        load=load,
        status=np.full(b, int(Status.RUNNING)),
        code=np.zeros(b, dtype=int),
        code_joint=np.zeros(b, dtype=int),
        abort_step=np.full(b, -1),
        steps=np.zeros(b, dtype=int),
        path_m=zeros.copy(),
        clock=zeros.copy(),
        in_pb=np.zeros(b, dtype=bool),
        pb_stall=np.zeros(b, dtype=int),
        best=np.linalg.norm(goal - cond.hand, axis=-1),
        since_best=np.zeros(b, dtype=int),
        direction=np.zeros((b, 3)),
        added=np.zeros_like(active),
        recoil=np.zeros(b, dtype=bool),
        recoil_load=zeros.copy(),
        jerk_left=np.zeros(b, dtype=int),
    )
    # within reach of the body with every joint it may add
    reach = _reachable(fig, q, goal, effectors, active | ctx.addable, tol)
    state.abort(~reach, Reason.UNREACHABLE, 0, np.zeros(b, dtype=int))
    # no strength to begin: a joint beyond its τmax cannot move at all (§6.3)
    state.abort(state.running & (cond.comfort >= 1.0), Reason.OVERLOADED, 0, cond.limiting)
    return ctx, state


def _goals(fig: Figure, tasks, ti, effectors, hand0: np.ndarray) -> np.ndarray:
    """Each member's goal [m] (B, 3), from its task's goal frame: a standing goal is placed
    from where the effectors are when the body stands upright (every joint at 0)."""
    body = fig.body
    upright = np.zeros((len(ti), body.n_dof))
    standing = np.mean([point_position(body, upright, e) for e in effectors], axis=0)
    stature = np.atleast_1d(fig.agent.stature)
    goal = np.zeros((len(ti), 3))
    for i, t in enumerate(tasks):
        m = ti == i
        goal[m] = t.goal_m(stature[m], hand0[m, 1], standing[m])
    return goal


def _modes(tasks, ti, share: np.ndarray, opt: PlannerOptions) -> np.ndarray:
    """Each member's timing mode (B,): the task's, with ``auto`` resolved by the options'
    timing (or, for the paper's rate control, static from ``static_share`` of body weight,
    the load's ``share``, up); a load over time is only known on the static planning clock."""
    mode = np.array([tasks[i].mode for i in ti])
    by_share = np.where(share >= opt.static_share, "static", "dynamic")
    mode = np.where(mode == "auto", by_share if opt.timing == "rate" else opt.timing, mode)
    timed = np.array(
        [tasks[i].load.over == "time_s" and tasks[i].load.kind != "constant" for i in ti]
    )
    return np.where(timed, "static", mode)


def _by_dof(fig: Figure, pairs, convert=np.asarray) -> np.ndarray:
    """Per joint (n,): the value of its dof in ``pairs`` ((dof, value), ...), 0 if unnamed."""
    values = dict(pairs)
    return np.array([float(convert(values.get(j.strength_dof, 0.0))) for j in fig.joints])


def _steps(ctx: PlanContext, state: PlanState):
    """Step every member until it reaches the goal, aborts or hits its step cap; the last
    context (Added Joints rebinds it), the recorded points (B, S+1, ...) and the final
    state."""
    recorder = Recorder()
    recorder.record(state.cond, state.q, np.full(len(state.q), -1))
    for k in range(ctx.max_steps):
        if not finish_arrivals(ctx, state, k).any():
            break
        added.begin_step(ctx, state)
        reading = observe(ctx, state, k)
        candidates = propose(ctx, state, reading)
        choice = choose(ctx, state, reading, candidates)
        advance(ctx, state, reading, choice)
        ctx = added.after_step(ctx, state, choice.recorded)
        recorder.record(state.cond, state.q, choice.recorded)
    finish_arrivals(ctx, state, None)
    return ctx, recorder.arrays(), state


def finish_arrivals(ctx: PlanContext, state: PlanState, k: int | None) -> np.ndarray:
    """End the members whose hand is within tolerance of the goal (reached) or that have
    used up their step cap at step ``k`` (``None``: after the last step); the members still
    running (B,)."""
    dist = np.linalg.norm(ctx.goal - state.cond.hand, axis=-1)
    state.status[state.running & (dist <= ctx.tol)] = Status.REACHED
    over_cap = state.running & (True if k is None else k >= ctx.cap)
    state.status[over_cap] = Status.STEP_LIMIT
    return state.running


def observe(ctx: PlanContext, state: PlanState, k: int) -> Reading:
    """The condition monitor's reading of step ``k`` (§6.1): the goal's distance and
    direction, discomfort, and whether Pull Back is wanted; Pull Back under way ends here once
    comfort is regained ("a region of high comfort") or it stops helping."""
    cond, opt, b = state.cond, ctx.opt, len(state.q)
    dist = np.linalg.norm(ctx.goal - cond.hand, axis=-1)
    state.in_pb &= ~(
        (cond.comfort <= opt.release * ctx.cl) | (state.pb_stall >= opt.pull_back_patience)
    )
    discomfort = cond.comfort >= ctx.cl
    # seated, the moment to reduce is the one of rising: the weight with the seat let go
    rising = (
        ctx.monitor(state.q, state.load, seat_N=np.zeros(b)) if ctx.fig.seat is not None else cond
    )
    if "upper_trunk" in ctx.fig.body.points:
        lean, lean_grad = trunk_lean(ctx.fig, state.q)
    else:
        lean, lean_grad = np.zeros(b), np.zeros_like(state.q)
    return Reading(
        k=k,
        run=state.running,
        dist=dist,
        gdir=(ctx.goal - cond.hand) / np.maximum(dist, 1e-12)[:, None],
        h=np.minimum(ctx.step_m, dist),
        discomfort=discomfort,
        want_pb=state.in_pb | (discomfort & (state.pb_stall < opt.pull_back_patience)),
        # seated and not yet able to rise: lean to balance the weight (§9, Figure A10)
        leaning=(rising.comfort >= ctx.cl) & (cond.seat_N > 0),
        rising=rising,
        # eq. 18's virtual displacements, shared by Reducing Moment and the held step (which
        # is only tried where no seat carries, so that rising's torques are the body's)
        displaced=virtual_displacements(ctx.fig, state.q, rising, ctx.delta),
        lean=lean,
        lean_grad=lean_grad,
    )


def propose(ctx: PlanContext, state: PlanState, reading: Reading) -> Candidates:
    """Every goal-directed strategy's candidate postures, in order of preference."""
    candidates = Candidates()
    for strategy in (*GOAL_DIRECTED, *added.FAMILY):
        candidates.add(strategy(ctx, state, reading, candidates))
    return candidates


@dataclass(frozen=True, eq=False)
class Choice:
    """What a step does, per member: the strategy (a code of ``STRATEGIES``), the candidate
    row it moves to, or the Pull Back proposal it takes; ``run``, the members that step."""

    strategy: np.ndarray
    pick: np.ndarray
    candidates: Candidates
    run: np.ndarray
    use_pb: np.ndarray
    pull_back: Proposal | None

    @property
    def recorded(self) -> np.ndarray:
        """The strategy code recorded at the new point (−1 for members that did not step)."""
        return np.where(self.run, self.strategy, -1)


def choose(ctx: PlanContext, state: PlanState, reading: Reading, cands: Candidates) -> Choice:
    """The first good candidate, in order of preference; Pull Back in discomfort or when
    none is good; an abort when Pull Back is exhausted or fails with nothing to fall back on.

    A seated body that cannot rise yet leans first (Reducing Moment before Available Torque),
    or Available Torque would sit it back up.
    """
    cond, k = state.cond, reading.k
    good = cands.good
    at, rm = cands.rows(strategy=STRATEGIES[0]), cands.rows(strategy=STRATEGIES[1])
    weighted_rm = cands.rows(kind="reducing_moment")
    pick = np.argmax(good, axis=0)
    lean_first = np.where(
        good[weighted_rm].any(0), np.argmax(good & weighted_rm[:, None], 0), pick
    )
    pick = np.where(reading.leaning, lean_first, pick)
    ok_at = good[at].any(0) & ~(reading.leaning & good[weighted_rm].any(0))
    ok_rm = good[rm].any(0)
    choice = np.where(ok_at, AVAILABLE_TORQUE, np.where(ok_rm, REDUCING_MOMENT, PULL_BACK))
    choice = np.where(reading.want_pb, PULL_BACK, choice)
    # members in Recoil or Jerk take the family's step (§7, sgm.planner.added)
    phase = added.phase_choice(ctx, state, cands)
    in_phase = phase.code >= 0
    choice, pick = np.where(in_phase, phase.code, choice), np.where(in_phase, phase.row, pick)
    # no strategy left: add a joint if one is left (Added Joints), else abort
    kind = np.where(
        cond.comfort >= 1.0,
        _code(Reason.NO_STRENGTH),
        np.where(cond.comfort >= ctx.cl, _code(Reason.EXHAUSTED), _code(Reason.BLOCKED)),
    )
    stall = state.pb_stall >= ctx.opt.pull_back_patience
    # a member about to be aborted for no progress adds a joint too, if one is left
    stuck = state.since_best >= ctx.opt.no_progress_steps - 1
    spent = reading.run & (((choice == PULL_BACK) & stall) | phase.failed)
    spent |= reading.run & stuck & ~in_phase & added.can_add(ctx)
    choice = _add_or_abort(ctx, state, spent, choice, kind, k)
    run = state.running
    use_pb = run & (choice == PULL_BACK)
    pb = None
    if use_pb.any():
        pb = RECOVERY(ctx, state, reading, cands)
        pb_ok = pb.good.any(0)
        # Pull Back that cannot move away without losing comfort has failed here: a
        # goal-directed candidate that fits is taken instead, or the plan is aborted
        fallback = use_pb & ~pb_ok & (ok_at | ok_rm)
        choice = np.where(fallback, np.where(ok_at, AVAILABLE_TORQUE, REDUCING_MOMENT), choice)
        choice = _add_or_abort(ctx, state, use_pb & ~pb_ok & ~(ok_at | ok_rm), choice, kind, k)
        run = state.running
        use_pb = run & use_pb & pb_ok
        state.in_pb |= use_pb
    return Choice(choice, pick, cands, run, use_pb, pb)


def _add_or_abort(ctx, state, spent, choice, kind, k) -> np.ndarray:
    """The members whose strategies are ``spent`` add a joint where one is left (Added
    Joints: a step without motion, sgm.planner.added) and are aborted for ``kind`` where none
    is; the new choice."""
    adding = spent & added.can_add(ctx)
    state.abort(spent & ~adding, kind, k, state.cond.limiting)
    return np.where(adding, ADDED_JOINTS, choice)


def _code(reason: Reason) -> int:
    return ABORT_CODES.index(reason)


def advance(ctx: PlanContext, state: PlanState, reading: Reading, choice: Choice) -> None:
    """Move to the chosen posture (its monitored condition becomes the state's: no second
    monitor pass), advance the path and the planning clock, and track progress: Pull Back's
    patience, and the abort of a member that has not come closer for many steps."""
    opt, run, use_pb = ctx.opt, choice.run, choice.use_pb
    q, cond = state.q, state.cond
    q_new = np.take_along_axis(choice.candidates.q(), choice.pick[None, :, None], 0)[0]
    stay = choice.strategy == ADDED_JOINTS  # adding joints moves nothing
    following = pick_condition(choice.candidates.cond(), choice.pick, run & ~use_pb & ~stay, cond)
    q_new = np.where(stay[:, None], q, q_new)
    if choice.pull_back is not None and use_pb.any():
        pb = choice.pull_back
        pb_pick = np.argmax(pb.good, axis=0)
        q_pb = np.take_along_axis(pb.q, pb_pick[None, :, None], 0)[0]
        q_new = np.where(use_pb[:, None], q_pb, q_new)
        following = pick_condition(pb.cond, pb_pick, use_pb, following)
    q_new = np.where(run[:, None], q_new, q)
    step = following.hand - cond.hand
    moved = np.linalg.norm(step, axis=-1)
    state.path_m = state.path_m + np.where(run, moved, 0.0)
    went = run & (moved > 1e-9)
    state.direction = np.where(
        went[:, None], step / np.where(went, moved, 1.0)[:, None], state.direction
    )
    v = opt.static_speed_m_s * np.maximum(1.0 - np.maximum(cond.comfort, following.comfort), 0.1)
    # the planning clock of a time-dependent load runs as static timing will (rate.py)
    turned = np.linalg.norm(q_new - q, axis=-1) / MAX_RAD_S
    state.clock = state.clock + np.where(run, np.maximum(moved / v, turned), 0.0)
    if ctx.varying:  # the force trajectory at the new hand position, path length and time
        state.cond = following
        state.load = ctx.load_now(state)
        following = ctx.monitor(q_new, state.load)
    gained = following.comfort < cond.comfort - 1e-4
    new_dist = np.linalg.norm(ctx.goal - following.hand, axis=-1)
    improved = new_dist < state.best - 1e-4
    state.best = np.where(run & improved, new_dist, state.best)
    # Pull Back gets new patience once comfort is regained or the hand has come closer to
    # the goal than ever, not merely because another strategy took a step
    renewed = run & ((following.comfort <= opt.release * ctx.cl) | improved)
    state.pb_stall = np.where(
        use_pb, np.where(gained, 0, state.pb_stall + 1), np.where(renewed, 0, state.pb_stall)
    )
    state.since_best = np.where(run, np.where(improved, 0, state.since_best + 1), state.since_best)
    state.cond, state.q = following, q_new
    stuck = run & (state.since_best >= opt.no_progress_steps) & ~stay
    state.abort(stuck, Reason.NO_PROGRESS, reading.k + 1, following.limiting)
    state.steps = state.steps + run
