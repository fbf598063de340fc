"""The planner's invariants (§6-7, Appendix), batch = single runs, and the monitor's one path."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sass import agent_from_spec, sample_population, stack
from sgm.figure import build_figure
from sgm.planner import STRATEGIES, PlannerOptions, Reason, load_task, plan
from sgm.planner.monitor import condition
from sgm.planner.path import held_increment
from sgm.planner.strategies import ratio_gradient
from sgm.planner.task import LoadTrajectory, TaskError
from sgm.posture import assess_posture, required_torques, resisting
from sgm.report.paths import _member_title

AT, RM, PB = (STRATEGIES.index(s) for s in ("available_torque", "reducing_moment", "pull_back"))


@pytest.fixture(scope="module")
def batch(db):
    """Two agents × two tasks of the sagittal figure, static mode (torques = the monitor's),
    the steps as planned (no smoothing afterwards: these are invariants of the steps)."""
    agents = stack([agent_from_spec("M50", db=db), agent_from_spec("F50", db=db)])
    tasks = [load_task("lift-middle-shelf"), load_task("lift-top-shelf").with_(load_N=45.0)]
    return plan(tasks, agents, PlannerOptions(smooth_share=0.0), mode="static")


def test_batch_runs_every_member_to_an_end(batch):
    assert len(batch) == 4
    assert list(batch.agent) == ["M50", "M50", "F50", "F50"]
    assert set(batch.status) <= {"reached", "aborted", "step_limit"}
    assert (batch.status == "reached").sum() >= 2
    for name in (
        "t",
        "q",
        "qdot",
        "hand",
        "tau",
        "tau_max",
        "ratio",
        "comfort",
        "percent_capable",
    ):
        assert np.all(np.isfinite(getattr(batch, name))), name


def test_available_torque_steps_stay_within_the_comfort_limit(batch):
    at = batch.strategy == AT
    assert at.sum() > 20
    assert np.all(
        batch.comfort[at] <= batch.comfort_level[:, None].repeat(at.shape[1], 1)[at] + 1e-9
    )


def test_stress_locked_joints_do_not_move_under_w1(batch):
    """A joint at r ≥ stress_lock·cl before an Available Torque step keeps its angle (A.2.2)."""
    lock = PlannerOptions().stress_lock * batch.comfort_level[:, None, None]
    locked = batch.ratio[:, :-1] >= lock
    at_next = (batch.strategy[:, 1:] == AT)[..., None]
    moved = np.abs(np.diff(batch.q, axis=1)) > 1e-12
    assert (locked & at_next).sum() > 0  # the case occurs
    assert not np.any(locked & at_next & moved)


def test_the_cone_holds_when_not_relaxed(batch):
    """Available Torque steps move the hand within pe·80° of the goal direction (plus the
    1° of slack allowed for the linear planning of a step)."""
    d = np.diff(batch.hand, axis=1)
    to_goal = batch.goal[:, None, :] - batch.hand[:, :-1]
    cos = np.sum(d * to_goal, -1) / (
        np.linalg.norm(d, axis=-1) * np.linalg.norm(to_goal, axis=-1) + 1e-15
    )
    angle = np.degrees(np.arccos(np.clip(cos, -1, 1)))
    at = batch.strategy[:, 1:] == AT
    half = batch.pe[:, None] * PlannerOptions().cone_max_deg
    assert np.all(angle[at] <= np.broadcast_to(half, angle.shape)[at] + 1.0 + 1e-9)


def test_pull_back_moves_the_hand_away_from_the_goal(batch):
    dist = np.linalg.norm(batch.goal[:, None, :] - batch.hand, axis=-1)
    pb = batch.strategy[:, 1:] == PB
    assert pb.sum() > 5
    assert np.all(np.diff(dist, axis=1)[pb] > 0)


def test_batch_equals_single_runs(db, batch):
    tasks = [load_task("lift-middle-shelf"), load_task("lift-top-shelf").with_(load_N=45.0)]
    for i, (spec, task) in enumerate(
        [("M50", tasks[0]), ("M50", tasks[1]), ("F50", tasks[0]), ("F50", tasks[1])]
    ):
        one = plan(
            task, agent_from_spec(spec, db=db), PlannerOptions(smooth_share=0.0), mode="static"
        )
        k = int(one.steps[0])
        assert batch.steps[i] == k and batch.status[i] == one.status[0]
        np.testing.assert_allclose(batch.q[i, : k + 1], one.q[0, : k + 1], atol=1e-9)
        np.testing.assert_allclose(batch.t[i, : k + 1], one.t[0, : k + 1], atol=1e-9)
        np.testing.assert_array_equal(batch.strategy[i, : k + 1], one.strategy[0, : k + 1])
        assert batch.reason[i] == one.reason[0]


def test_a_default_batch_equals_single_runs(db):
    """The human-like default (postural preference, anticipation, smoothing, minimum-jerk
    timing) plans each member of a batch as it plans it alone."""
    agents = stack([agent_from_spec("M50", db=db), agent_from_spec("F05", db=db)])
    together = plan("lift-top-shelf", agents)
    for i, spec in enumerate(("M50", "F05")):
        one = plan("lift-top-shelf", agent_from_spec(spec, db=db))
        k = int(one.steps[0])
        assert together.steps[i] == k and together.reason[i] == one.reason[0]
        for name in ("q", "t", "tau", "hand"):
            np.testing.assert_allclose(
                getattr(together, name)[i, : k + 1], getattr(one, name)[0, : k + 1], atol=1e-9
            )


def test_a_step_has_the_torques_of_assess_posture(db, batch):
    """One strength and torque path: the planner's recorded torques and τmax at a step equal
    those of ``assess_posture`` (``sgm body torques``) at the same posture and load."""
    fig = build_figure(agent_from_spec("F50", db=db), "sagittal")
    for k in (0, 7, int(batch.steps[2])):
        r = assess_posture(fig, batch.q[2, k], float(batch.load_N[2, k]))
        np.testing.assert_allclose(batch.tau[2, k], r.tau, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(batch.tau_max[2, k], r.tau_max, rtol=1e-12)
        np.testing.assert_allclose(batch.percent_capable[2, k], r.percent_capable, atol=1e-9)


def test_monitor_comfort_is_the_largest_ratio(db):
    fig = build_figure(agent_from_spec("M50", db=db), "sagittal")
    q = fig.posture({"hip": 40, "lumbar": 20, "shoulder": 60, "elbow": 30})
    c = condition(fig, q, 20.0, comfort_level=0.5, stress_lock=0.9, effectors=("grip",))
    r = assess_posture(fig, q, 20.0)
    np.testing.assert_allclose(c.ratio, r.ratio)
    assert c.comfort == pytest.approx(r.ratio.max())
    np.testing.assert_array_equal(c.locked, r.ratio >= 0.45)


def test_dynamic_mode_respects_the_torque_limits_and_stops_at_the_goal(db):
    """Rate control (eq. 3, 9-15): from rest to rest, |τ| within cl·τmax wherever the static
    torque fits, and joint rates zero at both ends."""
    r = plan(load_task("lift-bottom-shelf"), agent_from_spec("M50", db=db), mode="dynamic")
    k = int(r.steps[0])
    assert r.status[0] == "reached" and r.mode[0] == "dynamic"
    np.testing.assert_allclose(r.qdot[0, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(r.qdot[0, k], 0.0, atol=1e-12)
    assert np.all(np.diff(r.t[0, : k + 1]) >= 0) and r.t[0, k] > 0.5
    assert r.comfort[0, : k + 1].max() <= 0.5 + 1e-6
    static = plan(load_task("lift-bottom-shelf"), agent_from_spec("M50", db=db), mode="static")
    np.testing.assert_allclose(static.q, r.q)  # the same path, timed differently
    assert not np.allclose(static.tau[0, : k + 1], r.tau[0, : k + 1])


def test_auto_mode_follows_the_load(db):
    """The paper: a light load is fast (dynamic), heavy loads are slow (static)."""
    m50 = agent_from_spec("M50", db=db)
    rules = PlannerOptions.paper_rules()
    light = plan(load_task("lift-bottom-shelf"), m50, rules, load_N=10.0, max_steps=1)
    heavy = plan(load_task("lift-bottom-shelf"), m50, rules, load_N=45.0, max_steps=1)
    assert light.mode[0] == "dynamic" and heavy.mode[0] == "static"
    # the human-like default times every auto task with the smoothed time-optimal profile
    assert plan(load_task("lift-bottom-shelf"), m50, max_steps=1).mode[0] == "smooth"


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    sex=st.sampled_from(["female", "male"]),
    pct=st.floats(2, 98),
    load=st.floats(0, 120),
    pe=st.floats(0, 1),
    cl=st.floats(0.1, 1.0),
    goal_x=st.floats(0.0, 0.4),
    goal_z=st.floats(0.3, 1.1),
    hands=st.sampled_from([1, 2]),
    paper=st.booleans(),
)
def test_every_plan_ends_within_its_step_cap(
    db, sex, pct, load, pe, cl, goal_x, goal_z, hands, paper
):
    """Termination, proven over random agents, loads, goals, pe and cl, one or two hands,
    either torque model: every plan returns a status and a reason within the cap, with
    finite numbers only."""
    task = load_task("lift-middle-shelf").with_(goal=(goal_x, goal_z), max_steps=40)
    options = PlannerOptions.lee1990() if paper else PlannerOptions()
    agent = agent_from_spec(f"{sex}:{pct}", db=db)
    r = plan(task, agent, options, load_N=load, pe=pe, comfort=cl, hands=hands)
    assert r.status[0] in ("reached", "aborted", "step_limit")
    assert r.steps[0] <= 40 and r.reason[0]
    for name in ("t", "q", "tau", "tau_max", "ratio", "comfort", "hand"):
        assert np.all(np.isfinite(getattr(r, name)))
    if r.status[0] == "aborted":
        assert any(w in r.reason[0] for w in ("reach", "strength", "comfort", "progress"))


def test_a_members_dynamic_timing_does_not_depend_on_the_batch(db):
    """A short plan timed alone equals the same plan next to a longer one (the path
    smoothing near a member's end sees only its own segments)."""
    m50 = agent_from_spec("M50", db=db)
    top = load_task("lift-top-shelf").with_(load_N=10.0)
    rules = PlannerOptions.paper_rules()
    alone = plan(top, m50, rules)
    both = plan([load_task("lift-bottom-shelf").with_(load_N=10.0), top], m50, rules)
    k = int(alone.steps[0])
    assert alone.mode[0] == both.mode[1] == "dynamic" and both.steps[1] == k
    np.testing.assert_allclose(both.t[1, : k + 1], alone.t[0, : k + 1], rtol=1e-12)
    np.testing.assert_allclose(both.tau[1, : k + 1], alone.tau[0, : k + 1], atol=1e-9)


def _rm_comfort_steps(r):
    """(entered, rose) over the Reducing Moment steps of every member: steps from comfort into
    discomfort, and steps that raised the comfort while already in discomfort."""
    c, cl = r.comfort, r.comfort_level[:, None]
    rm = r.strategy[:, 1:] == RM
    before, after = c[:, :-1], c[:, 1:]
    entered = rm & (before < cl) & (after >= cl)
    rose = rm & (before >= cl) & (after > before + 1e-12)
    return entered, rose, after


def test_reducing_moment_enters_discomfort_only_from_comfort(db, batch):
    """§7: a path towards the goal is still possible while no strength is surpassed, so
    Reducing Moment may step from comfort into discomfort (r < 1); once in discomfort it may
    not raise the comfort further (Pull Back must regain it)."""
    paper = plan(
        load_task("lift-middle-shelf-two-hands"),
        agent_from_spec("paper1990", db=db),
        PlannerOptions.lee1990(),
        load_N=30.0,
        pe=0.15,
    )
    entered_any = 0
    for r in (batch, paper):
        entered, rose, after = _rm_comfort_steps(r)
        assert not rose.any()
        assert np.all(after[entered] < 1.0)
        entered_any += entered.sum()
    assert entered_any > 0  # the case occurs


def grip_gap(r) -> float:
    """The largest x or z distance [m] between the two grips over member 0's path."""
    names = [p for p, _ in r.points]
    k = int(r.steps[0])
    right, left = (r.point_xyz[0, : k + 1, names.index(g)] for g in ("grip_r", "grip_l"))
    return float(np.abs(right - left)[:, [0, 2]].max())


def test_two_hands_on_one_load_stay_together(db):
    """With pair_hands the left and right arm joints move together, so the grips keep the
    same x and z (they differ only across the body, in y) while the stronger right side and
    weaker left side have different ratios; without it they drift apart. At 30 N the plan
    takes held Reducing Moment steps, and the grips stay together through them too."""
    task = load_task("lift-top-shelf-two-hands")
    agent = agent_from_spec("paper1990", db=db)
    paired, unpaired, r30 = (
        plan(task, agent, PlannerOptions.lee1990(pair_hands=on), load_N=load, pe=0.15)
        for on, load in ((True, 45.0), (False, 45.0), (True, 30.0))
    )
    i_r, i_l = paired.joints.index("wrist_r"), paired.joints.index("wrist_l")
    assert paired.ratio[0, 0, i_l] > paired.ratio[0, 0, i_r]  # handedness
    assert grip_gap(paired) < 1e-9 and grip_gap(r30) < 1e-9
    assert grip_gap(unpaired) > 0.02  # [m]
    assert r30.status[0] == "reached"


def test_a_stress_locked_side_locks_its_pair_under_w1(db):
    """Two hands: the pair moves as one, so when one side is stress-locked (here the weaker
    left wrist) neither side moves in an Available Torque step."""
    r = plan(
        load_task("lift-top-shelf-two-hands"),
        agent_from_spec("paper1990", db=db),
        PlannerOptions.lee1990(),
        load_N=30.0,
        pe=0.15,
    )
    lock = PlannerOptions().stress_lock * r.comfort_level[:, None, None]
    locked = r.ratio[:, :-1] >= lock
    i_r, i_l = r.joints.index("wrist_r"), r.joints.index("wrist_l")
    either = locked[..., [i_r, i_l]].any(-1)
    at_next = r.strategy[:, 1:] == AT
    moved = np.abs(np.diff(r.q[..., [i_r, i_l]], axis=1)).max(-1) > 1e-12
    assert (either & at_next).sum() > 0  # the case occurs
    assert not np.any(either & at_next & moved)


def test_f50_lifts_from_the_bottom_shelf(db):
    """Regression (behaviour, not a published value): Pull Back corrected by every other
    active joint lets F50 reach the overhead goal from the bottom shelf, where she used to
    abort within ten steps. At 15 N: since the second-pass shoulder flexion (52.5 N·m at 90°
    for men, 23 for women) 20 N overhead is beyond her shoulder at cl 0.5."""
    r = plan(
        load_task("lift-bottom-shelf"),
        agent_from_spec("F50", db=db),
        PlannerOptions.paper_rules(),
        load_N=15.0,
    )
    assert r.status[0] == "reached"


def test_hands_on_one_load_must_share_their_active_joints(db):
    task = load_task("lift-middle-shelf-two-hands")
    one_sided = task.with_(joints=("shoulder_r", "elbow_r", "wrist_r"))
    with pytest.raises(TaskError, match=r"\[limits\] joints: two hands hold one load"):
        plan(one_sided, agent_from_spec("M50", db=db))


def test_the_paper_model_refuses_a_seated_figure(db):
    with pytest.raises(TaskError, match="seated"):
        plan(load_task("rise-from-chair"), agent_from_spec("M50", db=db), PlannerOptions.lee1990())


def test_the_ratio_gradient_is_the_derivative_of_the_limiting_ratio(db):
    """The virtual displacements of eq. 18, with τ and τmax recomputed, give the gradient of
    the most stressed joint's ratio: it equals a fine central difference of |τ|/τmax."""
    fig = build_figure(agent_from_spec("M50", db=db), "sagittal")
    q = fig.posture({"knee": 60, "hip": 90, "lumbar": 30, "shoulder": 30, "elbow": 30})[None]
    c = condition(
        fig, q, 30.0, comfort_level=np.array([0.5]), stress_lock=0.9, effectors=fig.end_effectors
    )
    active = np.ones((1, fig.body.n_dof), dtype=bool)
    grad = ratio_gradient(fig, q, c, active, np.radians(0.5))
    # the ankle, whose τmax varies with its angle
    assert fig.joint_names[int(np.argmax(c.ratio[0]))] == "ankle"
    j = int(np.argmax(c.ratio[0]))

    def ratio(qq):
        tau = required_torques(fig, qq, 30.0)
        return (np.abs(tau) / resisting(fig.tau_max(qq), tau))[:, j]

    eye = 1e-6 * np.eye(fig.body.n_dof)
    numeric = (ratio(q + eye) - ratio(q - eye)) / 2e-6
    np.testing.assert_allclose(grad[0], numeric, rtol=1e-2, atol=1e-3)
    tau = required_torques(fig, q, 30.0)[0, j]
    held = (np.abs(required_torques(fig, q + eye, 30.0)[:, j]) - abs(tau)) / 1e-6
    assert abs(held[0] / c.tau_max[0, j] - numeric[0]) > 0.05 * abs(numeric[0])  # τmax matters


def test_a_held_step_moves_the_hand_and_holds_the_ratio():
    """held_increment: J dθ = h·d and gradient·dθ = 0 (to the damping), for random
    redundant chains."""
    rng = np.random.default_rng(3)
    jac = rng.normal(size=(20, 3, 7))
    grad = rng.normal(size=(20, 7))
    d = rng.normal(size=(20, 3))
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    dq = held_increment(jac, grad, np.ones((20, 7)), d, 0.01, damping=1e-6, max_joint_step=10.0)
    np.testing.assert_allclose(np.einsum("bij,bj->bi", jac, dq), 0.01 * d, atol=1e-8)
    np.testing.assert_allclose(np.sum(grad * dq, -1), 0.0, atol=1e-8)
    # at the planner's damping the ratio row still holds as a constraint, and a change is met
    dq = held_increment(jac, grad, np.ones((20, 7)), d, 0.01, 0.02, 10.0, ratio_change=-0.003)
    np.testing.assert_allclose(np.sum(grad * dq, -1), -0.003, atol=2e-5)


def test_a_held_step_freezes_a_pair_at_a_limit():
    """Joints 0 and 1 are a left/right pair; joint 0 sits on its lower limit. A step that
    would push it past the limit leaves the whole pair still, and the rest still move the
    hand as planned."""
    rng = np.random.default_rng(4)
    jac, grad = rng.normal(size=(3, 6)), rng.normal(size=6)
    jac[:, 1] = jac[:, 0]  # a pair moves the hand alike
    pair = np.eye(6)
    pair[np.ix_([0, 1], [0, 1])] = 0.5
    q, lo, hi = np.zeros(6), np.full(6, -1.0), np.full(6, 1.0)
    d = np.array([0.0, 0.0, 1.0])
    free = held_increment(jac @ pair, grad @ pair, np.ones(6), d, 0.01, 1e-6, 10.0)
    lo[0] = 0.0 if free[0] < 0 else lo[0]
    hi[0] = 0.0 if free[0] > 0 else hi[0]
    dq = held_increment(
        jac @ pair, grad @ pair, np.ones(6), d, 0.01, 1e-6, 10.0, 0.0, q, (lo, hi), pair
    )
    np.testing.assert_allclose((dq @ pair.T)[:2], 0.0, atol=1e-12)
    np.testing.assert_allclose(jac @ (dq @ pair.T), 0.01 * d, atol=1e-8)


def test_hold_stressed_smooths_a_stressed_lift(db):
    """Behaviour, measured (not a published value): F50 lifting 35 N from the bottom shelf
    at pe 0.3 (under the paper's rules) reaches the goal with the held Reducing Moment step
    and aborts without it, switching strategy less often on the way (79 against 152
    switches); both keep the comfort limit in every Available Torque step. (The case was pe
    0.15 before the balance counted the load's weight, 30 N from the middle shelf before the
    second-pass trunk strength, 38 N before the issue-16 data; a scan of the four agents,
    four tasks, 10-50 N and pe 0.15 and 0.3 on this data found it, with 15 and 20 N.)"""
    task = load_task("lift-bottom-shelf")
    f50 = agent_from_spec("F50", db=db)
    runs = [
        plan(task, f50, PlannerOptions.paper_rules(hold_stressed=on), load_N=35.0, pe=0.3)
        for on in (True, False)
    ]
    held, plain = (r.summary().iloc[0] for r in runs)
    assert held["status"] == "reached" and plain["status"] == "aborted"
    assert held["strategy_switches"] < 0.7 * plain["strategy_switches"]
    for r in runs:
        at = r.strategy[0] == AT
        assert np.all(r.comfort[0][at] <= 0.5 + 1e-9)


def test_available_torque_keeps_the_comfort_limit_under_a_load_over_height(db):
    """A load that grows with the hand's height is checked at each candidate's own hand, so
    no Available Torque step exceeds cl (the monitor's comfort after the step)."""
    task = load_task("lift-bottom-shelf").with_(
        load=LoadTrajectory("linear", (0.0,), over="height_m", slope=40.0), mode="static"
    )
    r = plan(task, agent_from_spec("M50", db=db))
    at = r.strategy[0] == AT
    assert at.sum() > 10
    assert np.all(r.comfort[0][at] <= r.comfort_level[0] + 1e-9)


def test_the_notebook_api_takes_names_specs_and_lists(db):
    """A task name and a list of agents plan as the Task and the stacked population do; what
    cannot be planned is refused naming the argument."""
    m50, f05 = agent_from_spec("M50", db=db), agent_from_spec("F05", db=db)
    task = load_task("lift-middle-shelf")
    by_name = plan("lift-middle-shelf", [m50, f05], load_N=20.0)
    by_object = plan(task, stack([m50, f05]), load_N=20.0)
    assert by_name == dataclasses.replace(by_object, compute_time_s=by_name.compute_time_s)
    assert plan(task, "M50", load_N=20.0).agent.tolist() == ["M50"]
    with pytest.raises(TypeError, match="agents = None"):
        plan(task, None)
    with pytest.raises(TypeError, match=r"options = 'lee1990'.*PlannerOptions\.lee1990"):
        plan(task, m50, "lee1990")
    with pytest.raises(TypeError, match="task = 3"):
        plan(3, m50)
    with pytest.raises(ValueError, match="empty population"):
        plan(task, sample_population(3, seed=1, db=db)[:0])


def test_the_summary_is_flat_and_groups(batch):
    """One number or text per cell: CSV writes no Python reprs and groupby works."""
    s = batch.summary()
    assert not any(isinstance(v, (dict, list)) for v in s.to_numpy().ravel())
    assert "{" not in s.to_csv(index=False)
    worst = s.groupby("agent")["max_comfort"].max()
    assert set(worst.index) == {"M50", "F50"}
    steps = s[[f"{name}_steps" for name in STRATEGIES]].sum(axis=1)
    assert (steps == s["steps"]).all()  # every step counted under one strategy
    assert set(s["reason_code"]) <= {r.value for r in Reason}


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"static_speed_m_s": 0}, r"static_speed_m_s = 0; expected a number in \(0, 10\]"),
        ({"static_speed_m_s": -1}, "static_speed_m_s = -1"),
        ({"damping": 0}, "damping = 0"),
        ({"pull_back_deg": float("nan")}, "pull_back_deg = nan"),
        ({"max_joint_step_deg": 0}, "max_joint_step_deg = 0"),
        ({"no_progress_steps": 0}, "no_progress_steps = 0; expected a whole number"),
        ({"seat_contact_m": -1}, "seat_contact_m = -1"),
        ({"keep_balance": 1}, "keep_balance = 1; expected True or False"),
        ({"stress_lock": True}, "stress_lock = True"),
        ({"timing": "fast"}, "timing = 'fast'; expected one of"),
        ({"posture_pace": "fast"}, "posture_pace = 'fast'; expected one of"),
        ({"posture_weight": (("knee", -1.0),)}, r"posture_weight\['knee'\] = -1.0"),
    ],
)
def test_every_option_is_bounded_and_named(change, message):
    """Issue 18, item 19: a bad option is refused naming the option, the value and the
    range, never as infinite times, a zero-time lift or a LinAlgError."""
    with pytest.raises(ValueError, match=message):
        PlannerOptions(**change)


def test_plain_api_mistakes_name_the_argument(db):
    """Issue 18, items 17-18 and 20: what a user would reasonably pass is accepted (numpy
    scalars, a path), the rest refused naming the argument."""
    m50 = agent_from_spec("M50", db=db)
    r = plan("lift-top-shelf", m50, pe=np.float32(0.15), max_steps=2)
    assert float(r.pe[0]) == pytest.approx(0.15)
    with pytest.raises(ValueError, match=r"member = 5; expected a member index in \[0, 0\]"):
        r.trajectory(5)
    with pytest.raises(TaskError, match="load_N = True"):
        plan("lift-top-shelf", m50, load_N=True)
    with pytest.raises(TaskError, match=r"goal = .*within ±10"):
        plan("lift-top-shelf", m50, goal=(1e308, 1e308))


def test_a_member_too_weak_to_coordinate_straightens_the_legs_first(db):
    """``pace_fallback``: F05 cannot finish the two-handed bottom-shelf lift with the
    progress pace (it aborts near the goal with the ankle and shoulders at cl); replanned
    with the fixed pace it reaches, and that member's motion is the fixed-pace plan itself,
    while the members that reached with the progress pace keep it."""
    agents = stack([agent_from_spec(a, db=db) for a in ("F05", "M50")])
    task = "lift-bottom-shelf-two-hands"
    r = plan(task, agents)
    assert r.status.tolist() == ["reached", "reached"]
    assert r.pace.tolist() == ["fixed", "progress"]
    assert r.summary()["pace"].tolist() == ["fixed", "progress"]
    assert r.reason[0].endswith("legs first (the coordinated pace aborted)")
    assert "legs first" not in r.reason[1]
    alone = plan(task, agents, PlannerOptions(pace_fallback=False))
    assert alone.status.tolist() == ["aborted", "reached"]
    assert alone.pace.tolist() == ["progress", "progress"]
    np.testing.assert_array_equal(r.q[1, : r.steps[1] + 1], alone.q[1, : alone.steps[1] + 1])
    fixed = plan(task, agent_from_spec("F05", db=db), PlannerOptions(posture_pace="fixed"))
    k = int(fixed.steps[0])
    assert int(r.steps[0]) == k
    np.testing.assert_allclose(r.q[0, : k + 1], fixed.q[0], atol=1e-12)
    np.testing.assert_allclose(r.t[0, : k + 1], fixed.t[0], atol=1e-9)
    assert plan(task, agents, PlannerOptions.paper_rules()).pace.tolist() == ["none", "none"]
    # the drawing's title says which member fell back
    assert "legs first" in _member_title(r, 0) and "legs first" not in _member_title(r, 1)


def test_a_start_beyond_strength_is_not_planned_again(db, monkeypatch):
    """``pace_fallback`` replans only members that took a step: F05's one-handed top-shelf
    start needs more than τmax (aborted at step 0), which no pace changes, so the plan is set
    up once."""
    import importlib

    planning = importlib.import_module("sgm.planner.plan")  # the module, not the function
    calls = []
    setup = planning._setup
    monkeypatch.setattr(planning, "_setup", lambda *a: calls.append(1) or setup(*a))
    r = plan("lift-top-shelf", agent_from_spec("F05", db=db))
    assert r.reason_code[0] == "overloaded" and r.steps[0] == 0
    assert len(calls) == 1
    plan("lift-bottom-shelf-two-hands", agent_from_spec("F05", db=db))
    assert len(calls) == 3  # aborted after its first steps: planned again, legs first
