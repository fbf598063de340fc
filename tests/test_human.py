"""The human-like default against the paper's rules, on the shipped shelf lifts.

Measured properties (not published values): the default keeps the lumbar spine out of deep
extension, takes smooth hand paths, leans back less and holds heavier loads closer, where
the paper's rules do not; both refuse a start beyond τmax. The targets come from issue 14
and docs/algorithm.md ("What the default does and does not yet do"); those not yet met are
not asserted here.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from sass import agent_from_spec, stack
from sgm.measures import motion_measures, reversals_per_m, seat_off_margin_m, trunk_lean_deg
from sgm.planner import PlannerOptions, Reason, load_task, plan

SHELVES = [
    f"lift-{shelf}-shelf{hands}"
    for shelf in ("bottom", "middle", "top")
    for hands in ("", "-two-hands")
]


@pytest.fixture(scope="module")
def measured(db):
    agents = stack([agent_from_spec(a, db=db) for a in ("F05", "F50", "M50", "M95")])
    out = {}
    for name, opt in (("default", PlannerOptions()), ("rules", PlannerOptions.paper_rules())):
        out[name] = pd.concat(
            [motion_measures(plan(t, agents, opt)) for t in SHELVES], ignore_index=True
        )
    return out


def test_the_lumbar_spine_stays_out_of_deep_extension(measured):
    """Issue 14: the lumbar spine extended beyond 20° in at most 5 % of the steps (the
    paper's rules: about a third)."""
    assert measured["default"]["lumbar_extended_share"].mean() <= 0.05
    assert measured["rules"]["lumbar_extended_share"].mean() > 0.2


def test_hand_paths_are_smooth(measured):
    """Issue 14: a median of at most 3 direction reversals per metre over the reached plans,
    and none above 8 (the paper's rules zig-zag at over 20, up to 50)."""
    for name in ("default", "rules"):
        m = measured[name]
        reached = m[m["status"] == "reached"]["reversals_per_m"]
        if name == "rules":
            assert reached.median() > 10.0 and reached.max() > 20.0
        else:
            assert reached.median() <= 3.0 and reached.max() <= 8.0


def test_the_trunk_leans_back_less_and_ends_upright(measured):
    """Issue 14: over the six shelf lifts × F05, F50, M50, M95 the trunk never leans more
    than 10° behind vertical (the paper's rules: 37°), and M50 and F50 end every reached
    lift with the trunk within 15° of vertical."""
    d, r = measured["default"], measured["rules"]
    assert d["max_back_lean_deg"].max() <= 10.0 < r["max_back_lean_deg"].max() - 20.0
    ends = d[(d["status"] == "reached") & d["agent"].isin(["M50", "F50"])]
    assert len(ends) >= 8 and (ends["end_trunk_lean_deg"].abs() <= 15.0).all()


@pytest.mark.parametrize(
    ("task", "light", "heavy", "nearer_m"),
    [
        ("lift-bottom-shelf-two-hands", 10.0, 98.0, 0.025),
        ("lift-bottom-shelf", 10.0, 45.0, 0.025),
        ("lift-bottom-shelf", 10.0, 20.0, 0.01),
    ],
)
def test_a_heavier_load_is_held_closer(db, task, light, heavy, nearer_m):
    """§9 (Figure A4: the bottom-shelf lift at 20 against 10 N, "the heavier weight draws the
    hand closer to the body"), by centimetres: M50 holds the heavier load nearer the ankle on
    average over the path, 11.4, 7.5 and 1.2 cm when this was written (close_gain; without
    it 9.4, 6.4 cm nearer and 0.6 cm further). The top-shelf lift is not among them: it starts
    with the hand at arm's length at shoulder height and ends nearer, and at 45 N against
    10 N the path's mean reach is 0.5 cm further out under the default (5.4 cm nearer with
    the fixed pace); §9's claim for it (Figure A8) is more Pull Back, tested below."""
    m50 = agent_from_spec("M50", db=db)
    reach = [motion_measures(plan(task, m50, load_N=w))["mean_reach_m"][0] for w in (light, heavy)]
    assert reach[1] < reach[0] - nearer_m


def test_a_heavier_top_lift_pulls_back_more_and_deviates_more(db):
    """§9 on Figure A8 under the default: 45 N from the top shelf "has to pull back more
    because the object is much heavier" than 30 N, and "the larger external force requires
    greater path deviation". M50 (the paper's one body) needs Pull Back only at 45 N and its
    path deviates more (2.02× against 1.21× the straight line when this was written); M95 is
    strong enough to need Pull Back at neither load (its path, 1.20× against 1.24×, then
    deviates no more)."""
    task = load_task("lift-top-shelf")
    agents = stack([agent_from_spec(a, db=db) for a in ("M50", "M95")])
    light, heavy = (plan(task, agents, load_N=w).summary() for w in (30.0, 45.0))
    assert (light["status"] == "reached").all() and (heavy["status"] == "reached").all()
    assert heavy["pull_back_steps"][0] > light["pull_back_steps"][0]
    assert heavy["pull_back_steps"][1] == light["pull_back_steps"][1] == 0
    ratio = [s["path_length_m"][0] / s["straight_line_m"][0] for s in (light, heavy)]
    assert ratio[1] > ratio[0] + 0.2


def test_a_start_between_cl_and_tau_max_is_planned(db):
    """Issue 14: below τmax a start above cl is discomfort, and the planner moves to regain
    comfort instead of giving up. M50 starts the top-shelf lift at 45 and 60 N between cl and
    τmax (0.62 and 0.76 of it when this was written) and reaches the goal; the held comfort
    ends below cl."""
    m50 = agent_from_spec("M50", db=db)
    task = load_task("lift-top-shelf")
    for load in (45.0, 60.0):
        r = plan(task, m50, load_N=load)
        start = r.comfort[0, 0]
        assert task.comfort_level < start < 1.0, load
        assert r.status[0] == "reached", (load, r.reason[0])
        assert r.held_comfort[0, r.steps[0]] < task.comfort_level


@pytest.mark.parametrize("options", [PlannerOptions(), PlannerOptions.paper_rules()])
def test_a_start_beyond_tau_max_is_aborted_at_step_0(db, options):
    """§6.3: a joint at its maximum strength cannot go on. 200 N in one hand at the middle
    shelf's start needs more than the wrist's τmax: aborted at step 0, naming the joint, its
    ratio and its strength; nothing is planned."""
    r = plan("lift-middle-shelf", agent_from_spec("M50", db=db), options, load_N=200.0)
    assert r.reasons()[0] is Reason.OVERLOADED and r.steps[0] == 0
    j = int(np.argmax(r.ratio[0, 0]))
    assert r.ratio[0, 0, j] >= 1.0
    assert f"strength of {r.joints[j]}" in r.reason[0]
    assert f"{r.tau_max[0, 0, j]:.1f} N·m" in r.reason[0]


def test_the_smoothed_motion_keeps_comfort_and_balance(db):
    """Smoothing the steps never costs comfort or balance: the reported motion's highest
    static ratio stays within cl (or the plan's own highest) and the centre of mass within
    the feet where the plan kept it there; the hand path is smoother than the steps'."""
    m50 = agent_from_spec("M50", db=db)
    raw = plan("lift-bottom-shelf", m50, PlannerOptions(smooth_share=0.0), mode="static")
    smooth = plan("lift-bottom-shelf", m50, mode="static")
    k = int(smooth.steps[0])
    assert smooth.comfort[0, : k + 1].max() <= max(0.5, raw.comfort[0].max()) + 1e-6
    assert (
        smooth.balance_margin_m[0, : k + 1].min() >= min(0.0, raw.balance_margin_m[0].min()) - 1e-6
    )
    assert reversals_per_m(smooth)[0] < reversals_per_m(raw)[0]
    np.testing.assert_allclose(smooth.q[0, [0, k]], raw.q[0, [0, k]], atol=1e-12)


@pytest.mark.parametrize("timing", ["smooth", "min_jerk"])
def test_smooth_timing_runs_rest_to_rest_within_strength(db, timing):
    """Both smooth timings run an auto task from rest to rest with one speed peak inside the
    path, no ratio above max(cl, peak_level) beyond the discomfort band; the minimum-jerk one
    rises and falls once, in the middle."""
    r = plan("lift-top-shelf", agent_from_spec("M50", db=db), PlannerOptions(timing=timing))
    assert r.mode[0] == timing and r.status[0] == "reached"
    k = int(r.steps[0])
    speed = np.linalg.norm(np.diff(r.hand[0, : k + 1], axis=0), axis=-1) / np.diff(r.t[0, : k + 1])
    peak = int(np.argmax(speed))
    # from rest: the first and last steps' mean speeds are well below the peak, which lies
    # inside the motion (the rates at both ends are 0, below)
    assert speed[0] < 0.5 * speed[peak] and speed[-1] < 0.3 * speed[peak]
    middle = 0.5 * (r.t[0, 1 : k + 1] + r.t[0, :k])
    assert 0.1 * r.t[0, k] < middle[peak] < 0.9 * r.t[0, k]
    if timing == "min_jerk":
        assert 0.2 * k < peak < 0.8 * k
    np.testing.assert_allclose(r.qdot[0, [0, k]], 0.0, atol=1e-9)
    assert r.comfort[0, : k + 1].max() <= 0.8 + 0.05 + 1e-9
    assert trunk_lean_deg(r)[0, k] > -15.0


def test_no_step_of_the_shelf_lifts_stalls(measured):
    """Issue 14: no step stalls (with minimum-jerk timing the longest was 1.2 s; with the
    paper's rules a last step of 2 cm once took 534 s)."""
    assert measured["default"]["longest_step_s"].max() <= 0.7


def test_no_step_of_a_reached_lift_is_longer_than_half_a_second(measured):
    """Issue 14: no single step of a reached lift longer than 0.5 s (none of the shipped
    lifts' loads demands one)."""
    m = measured["default"]
    assert m[m["status"] == "reached"]["longest_step_s"].max() <= 0.5


@pytest.fixture(scope="module")
def bottom_lifts(db):
    """M50, two hands, from the bottom shelf with 10 N and 98 N (the issue's timing case)."""
    task = load_task("lift-bottom-shelf-two-hands")
    m50 = agent_from_spec("M50", db=db)
    return {w: motion_measures(plan(task, m50, load_N=w)).iloc[0] for w in (10.0, 98.0)}


def test_a_light_lift_is_fast_and_not_slower_than_a_heavy_one(bottom_lifts):
    """Issue 14: the 10 N lift peaks at 0.5 m/s or more and is not slower than 98 N (with
    minimum-jerk timing: 0.38 m/s, and 7.3 s against 6.7 s)."""
    light, heavy = bottom_lifts[10.0], bottom_lifts[98.0]
    assert light["status"] == heavy["status"] == "reached"
    assert light["peak_hand_speed_m_s"] >= 0.5
    assert light["duration_s"] < heavy["duration_s"]


def test_a_light_lift_from_the_bottom_shelf_takes_at_most_3_s(bottom_lifts):
    """Issue 14: M50 lifts 10 N from the bottom shelf two-handed in at most 3 s (2.34 s
    when this was written; measured 10 kg floor lifts last 2.0-2.5 s)."""
    assert bottom_lifts[10.0]["duration_s"] <= 3.0


def test_the_trunk_lean_and_its_gradient_match_the_measure(db):
    """path.trunk_lean is sgm.measures.trunk_lean_deg's angle, and its gradient matches
    central differences."""
    from sgm.figure import build_figure
    from sgm.planner.path import trunk_lean

    fig = build_figure(agent_from_spec("M50", db=db), "sagittal")
    r = plan("lift-bottom-shelf", agent_from_spec("M50", db=db), max_steps=5)
    lean, grad = trunk_lean(fig, r.q[0])
    np.testing.assert_allclose(np.degrees(lean), trunk_lean_deg(r)[0], atol=1e-9)
    q, h = r.q[0, 3], 1e-6
    for j in range(len(q)):
        e = np.eye(len(q))[j] * h
        fd = (trunk_lean(fig, q + e)[0] - trunk_lean(fig, q - e)[0]) / (2 * h)
        np.testing.assert_allclose(grad[3, j], fd, atol=1e-6)


def test_the_upright_step_keeps_the_hand_and_raises_a_leaning_trunk(db):
    """upright_step moves a trunk leaning 20° back towards vertical in the null space of the
    hand (the hand moves far less than the joints)."""
    from sgm.figure import build_figure
    from sgm.planner.monitor import hand_point
    from sgm.planner.path import trunk_lean, upright_step

    fig = build_figure(agent_from_spec("M50", db=db), "sagittal")
    q = fig.posture({"hip": -12, "lumbar": -8, "shoulder": 90})
    lean0 = trunk_lean(fig, q)[0]
    assert np.degrees(lean0) < -15
    hand, jac = hand_point(fig, q, ("grip",))
    dq = upright_step(jac, *trunk_lean(fig, q), 0.5, np.ones(len(q)), 1e-4)
    assert trunk_lean(fig, q + dq)[0] > lean0 + 0.01
    moved = np.linalg.norm(hand_point(fig, q + dq, ("grip",))[0] - hand)
    assert moved < 0.05 * np.linalg.norm(dq)
    upright = fig.posture({"shoulder": 90})
    still = upright_step(jac, *trunk_lean(fig, upright), 0.5, np.ones(len(q)), 1e-4)
    assert np.allclose(still, 0.0)


def test_no_goal_directed_step_leans_the_trunk_past_the_limit(db):
    """strategies.upright: a candidate beyond back_lean_limit_deg behind vertical is refused
    unless it leans back less than the posture it leaves; the paper's rules set no limit."""
    from sgm.planner.path import trunk_lean
    from sgm.planner.strategies import upright

    assert PlannerOptions.paper_rules().back_lean_limit_deg == 180.0
    r = plan(load_task("lift-bottom-shelf"), agent_from_spec("M50", db=db), max_steps=1)
    fig = r.figure

    def lean(**deg):
        return trunk_lean(fig, fig.posture(deg)[None], gradient=False)

    class Ctx:
        opt = PlannerOptions()

    Ctx.fig = fig
    assert np.degrees(lean(hip=-15)[0]) < -10.0 < np.degrees(lean(hip=-8)[0])
    candidates = np.stack([fig.posture({"hip": -4}), fig.posture({"hip": -15})])[:, None]
    assert upright(Ctx, candidates, lean(hip=-8)).tolist() == [[True], [False]]
    back = fig.posture({"hip": -12})[None, None]
    assert upright(Ctx, back, lean(hip=-20))[0, 0]  # leaning back less than now
    assert not upright(Ctx, back, lean(hip=-8))[0, 0]


def test_the_seat_off_margin_is_the_balance_margin_where_the_seat_lets_go(db):
    """seat_off_margin_m: the centre of mass's margin inside the feet at the first point the
    seat carries nothing; NaN for a standing figure and for a body that stays seated."""
    r = plan("rise-from-chair", agent_from_spec("M50", db=db))
    k = int(r.steps[0])
    off = int(np.argmax(r.seat_N[0, : k + 1] <= 0))
    assert 0 < off < k and np.all(r.seat_N[0, :off] > 0)
    assert seat_off_margin_m(r)[0] == r.balance_margin_m[0, off]
    seated = plan("rise-from-chair", agent_from_spec("M50", db=db), max_steps=2)
    assert np.isnan(seat_off_margin_m(seated)[0])
    assert np.isnan(seat_off_margin_m(plan("lift-middle-shelf", "M50", max_steps=1))[0])


def test_the_chair_rise_at_cl_05_ends_standing_with_the_com_over_the_feet(db):
    """Issue 14: at the paper's cl = 0.5 the chair rise ends standing (knee and hip within
    10° of upright) with the centre of mass at least 2 cm inside the base of support at
    seat-off; the feet drawn back let F05 and F50 rise too (rise-from-chair.toml)."""
    agents = stack([agent_from_spec(a, db=db) for a in ("F05", "F50", "M50", "M95")])
    r = plan("rise-from-chair", agents)
    m = motion_measures(r)
    assert (r.comfort_level == 0.5).all() and (m["status"] == "reached").all()
    assert (m["max_comfort"] <= 0.5 + 1e-9).all()
    assert (m[["end_knee_deg", "end_hip_deg"]].abs() <= 10.0).all().all()
    assert (m["seat_off_margin_m"] >= 0.02).all()


def test_the_centre_of_pressure_counts_the_load_in_the_hands():
    """Hand-derived: a 700 N body with its centre of mass 2 cm behind the ankle holding a
    100 N load 40 cm in front presses on the floor at (700·(−0.02) + 100·0.40) / 800 =
    3.25 cm in front of the ankle; without the load, at the centre of mass."""
    from sgm.kinematics import centre_of_pressure_x

    assert centre_of_pressure_x(-0.02, 700.0, 100.0, 0.40) == pytest.approx(0.0325)
    assert centre_of_pressure_x(-0.02, 700.0) == pytest.approx(-0.02)


def test_lifts_keep_the_centre_of_pressure_in_the_functional_base_of_support(db):
    """Issue 14 (balance, Forth et al. 2011): with ``balance_reserve`` 0.2 the centre of
    pressure stays at least a fifth of the half-foot inside the heel and the toe at every
    point of the bottom- and middle-shelf lifts (each starts further inside); with the
    reserve at 0, M50 and M95 come within 1.5-1.9 cm of the heel on the middle-shelf lifts,
    closer than their reserve (on the bottom shelf, with the progress pace, M95 stays 0.1 cm
    outside its reserve even without it, so that shelf checks the reserve only)."""
    agents = stack([agent_from_spec(a, db=db) for a in ("F05", "F50", "M50", "M95")])
    for task, reserves in (
        ("lift-bottom-shelf", (0.2,)),
        ("lift-bottom-shelf-two-hands", (0.2,)),
        ("lift-middle-shelf", (0.2, 0.0)),
        ("lift-middle-shelf-two-hands", (0.2, 0.0)),
    ):
        for reserve in reserves:
            r = plan(task, agents, PlannerOptions(balance_reserve=reserve))
            heel, toe = r.figure.support_x[..., 0], r.figure.support_x[..., 1]
            fifth = 0.2 * 0.5 * (toe - heel)
            lowest = np.where(r.valid, r.balance_margin_m, np.inf).min(axis=1)
            assert np.all(r.balance_margin_m[:, 0] > fifth)
            if reserve:
                assert np.all(lowest >= fifth - 1e-6)
            else:
                assert np.all(lowest[2:] < fifth[2:])
