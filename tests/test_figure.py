"""Shipped figures sized for agents: masses, geometry, hand-derived torques, pinocchio."""

from __future__ import annotations

import numpy as np
import pytest

from sass import agent_from_spec, sample_population
from sgm.dynamics import gravity_torques, inverse_dynamics
from sgm.errors import SgmError
from sgm.export import to_urdf
from sgm.figure import build_figure, seated_posture
from sgm.ik import solve_ik
from sgm.kinematics import center_of_mass, point_position
from sgm.posture import assess_posture

FIGURES = ("sagittal", "sagittal-two-hands", "seated")


@pytest.mark.parametrize("name", FIGURES)
def test_segment_masses_sum_to_body_mass(db, name):
    """de Leva 1996 Table 4 fractions sum to the whole body (± rounding of the table)."""
    for spec in ("F05", "M95"):
        fig = build_figure(agent_from_spec(spec, db), name)
        total = fig.body.mass.sum() + fig.body.base_mass
        assert total == pytest.approx(float(fig.agent.mass), rel=2e-3)


def test_zero_posture_is_upright_standing(db):
    fig = build_figure(agent_from_spec("F50", db), "sagittal")
    stature = float(fig.agent.stature)
    head = point_position(fig.body, np.zeros(7), "head")
    np.testing.assert_allclose(head, [0, 0, stature], atol=1e-12)
    grip = point_position(fig.body, np.zeros(7), "grip")
    assert grip[0] == 0 and grip[2] < 0.5 * stature  # the arm hangs at the side
    # ANSUR II female acromial height / stature = 0.8198 (data-sources.md §3.3a)
    assert fig.landmarks["shoulder_h"][2] / stature == pytest.approx(0.8198)


def test_shoulder_torque_by_hand(db):
    """M50 upright, arm horizontal forward (shoulder 90°), 45 N in the hand.

    Lengths from ANSUR II ratios (upper arm 0.1909, forearm 0.1525) and de Leva's hand
    (0.0862 m of 1.741 m) for stature 1.7562 m: 0.33526, 0.26782, 0.08695 m; hand at
    x = 0.69003 m. Masses 2.71, 1.62, 0.61 % of body mass with COMs at 57.72, 45.74, 79.00 %
    (x = 0.19351, 0.45776, 0.67177 m) give Σ (share · x) = 0.016758 m, so
    τ = 45·0.69003 + 9.81·M·0.016758 at every joint from the ankle to the shoulder (all
    other segments stand vertically above the ankle): 44.917 N·m for M50's 84.345 kg (the
    log-normal median of ANSUR II), 45.107 N·m for 85.5 kg.
    """
    fig = build_figure(agent_from_spec("M50", db), "sagittal")
    r = assess_posture(fig, fig.posture({"shoulder": 90}), 45.0)
    assert r.hand_position[0] == pytest.approx(0.69003, abs=2e-5)
    mass = float(fig.agent.mass_kg)
    np.testing.assert_allclose(np.abs(r.tau[:5]), 45 * 0.69003 + 9.81 * mass * 0.016758, atol=2e-3)
    assert mass == pytest.approx(84.345, abs=1e-3)
    assert r.group_names[4] == "shoulder_flexion" and r.group_names[0] == "ankle_plantarflexion"
    assert r.tau[4] > 0 and r.tau[0] < 0


def test_more_load_more_torque_and_lower_capability(db):
    fig = build_figure(agent_from_spec("M50", db), "sagittal")
    q = fig.posture({"hip": 40, "lumbar": 20, "shoulder": 60, "elbow": 30})
    light, heavy = assess_posture(fig, q, 20.0), assess_posture(fig, q, 200.0)
    assert np.all(np.abs(heavy.tau) >= np.abs(light.tau) - 1e-12)
    assert np.all(heavy.percent_capable <= light.percent_capable + 1e-12)


def test_balance_lost_when_leaning_far_forward(db):
    fig = build_figure(agent_from_spec("M50", db), "sagittal")
    upright = assess_posture(fig, fig.posture({}), 0.0)
    lean = assess_posture(fig, fig.posture({"ankle": 15, "hip": 60, "shoulder": 90}), 150.0)
    assert bool(upright.balanced) and not bool(lean.balanced)


def test_two_hands_share_the_load_and_handedness_matters(db):
    right = build_figure(agent_from_spec("M50", db), "sagittal-two-hands")
    q = right.posture({"shoulder": 90, "elbow": 20})
    assert q[right.dofs.index("shoulder_r")] == q[right.dofs.index("shoulder_l")]
    r = assess_posture(right, q, 60.0)
    i, j = right.dofs.index("wrist_r"), right.dofs.index("wrist_l")
    assert r.tau[i] == pytest.approx(r.tau[j])
    assert r.ratio[j] > r.ratio[i]  # the non-dominant left wrist is weaker (Petersen 1989)
    one = assess_posture(
        build_figure(agent_from_spec("M50", db), "sagittal"),
        np.radians([0, 0, 0, 0, 90, 20, 0]),
        30.0,
    )
    assert r.tau[i] == pytest.approx(one.tau[6])  # each hand carries half


def test_seated_seat_carries_weight(db):
    fig = build_figure(agent_from_spec("F50", db), "seated")
    r = assess_posture(fig, fig.posture({"knee": 90, "hip": 90}), 0.0)
    weight = 9.81 * float(fig.agent.mass)
    assert 0.4 * weight < float(r.seat_force_N) <= weight
    assert bool(r.balanced)
    seat = point_position(fig.body, fig.posture({"knee": 90, "hip": 90}), "seat")
    # seated upright: the seat point lies below the hip, at knee height minus the thigh drop
    assert seat[2] == pytest.approx(
        fig.landmarks["knee"][2] - (fig.landmarks["hip"][2] - fig.landmarks["seat"][2])
    )


def test_population_figure_is_one_batch(db):
    pop = sample_population(64, seed=5, db=db)
    fig = build_figure(pop, "sagittal")
    assert fig.body.batch_shape == (64,)
    rng = np.random.default_rng(2)
    q = rng.uniform(fig.body.lower, fig.body.upper, (64, 7))
    tau = gravity_torques(fig.body, q)
    one = np.array(
        [gravity_torques(build_figure(pop[k], "sagittal").body, q[k]) for k in range(64)]
    )
    np.testing.assert_allclose(tau, one, rtol=1e-12, atol=1e-12)
    assert center_of_mass(fig.body, q).shape == (64, 3)


@pytest.mark.parametrize("name", ["sagittal", "sagittal-two-hands"])
def test_figures_against_pinocchio(db, name):
    """The shipped figures, exported to URDF and loaded by pinocchio: gravity torques and the
    full inverse dynamics with hand loads agree to 1e-9 over 1,000 random states
    (5 agents × 200 states)."""
    pin = pytest.importorskip("pinocchio")
    rng = np.random.default_rng(11)
    for spec in ("F05", "F50", "M50", "M95", "male:70,age=>65,hand=left"):
        fig = build_figure(agent_from_spec(spec, db), name)
        body = fig.body
        model = pin.buildModelFromXML(to_urdf(body, name="check"))
        data = model.createData()
        idx = [model.joints[model.getJointId(n)].idx_q for n in body.names]
        q = rng.uniform(body.lower, body.upper, (200, body.n_dof))
        qd = rng.normal(0, 2, q.shape)
        qdd = rng.normal(0, 5, q.shape)
        ours = inverse_dynamics(body, q, qd, qdd)
        grav = gravity_torques(body, q)
        for k in range(200):
            qq, vv, aa = (np.zeros(model.nq) for _ in range(3))
            qq[idx], vv[idx], aa[idx] = q[k], qd[k], qdd[k]
            ref = pin.rnea(model, data, qq, vv, aa)[idx]
            np.testing.assert_allclose(ours[k], ref, rtol=0, atol=1e-9)
            refg = pin.computeGeneralizedGravity(model, data, qq)[idx]
            np.testing.assert_allclose(grav[k], refg, rtol=0, atol=1e-9)


def test_ik_reaches_a_shelf(db):
    """IK takes the grip of M50 to a point 0.45 m in front at 1.2 m within 1 mm."""
    fig = build_figure(agent_from_spec("M50", db), "sagittal")
    target = np.array([0.45, float(point_position(fig.body, np.zeros(7), "grip")[1]), 1.2])
    res = solve_ik(fig.body, np.zeros(7), target, "grip")
    assert np.linalg.norm(point_position(fig.body, res.q, "grip") - target) < 1e-3
    assert np.all(res.q >= fig.body.lower - 1e-12) and np.all(res.q <= fig.body.upper + 1e-12)


@pytest.mark.parametrize("height", [0.38, 0.45, 0.60])
def test_seated_posture_puts_the_seat_at_the_height(db, height):
    fig = build_figure(agent_from_spec("M50", db), "seated")
    q = seated_posture(fig, height)
    assert point_position(fig.body, q, "seat")[2] == pytest.approx(height, abs=1e-12)
    upper = point_position(fig.body, q, "upper_trunk") - point_position(fig.body, q, "seat")
    assert upper[0] == pytest.approx(0.0, abs=1e-12)  # the trunk stays upright
    with pytest.raises(SgmError, match="out of reach"):
        seated_posture(fig, 2.0)


def test_figure_strength_equals_the_group_by_group_loop(db):
    """The resolved, all-groups-at-once path gives each group's Agent.strength exactly, on its
    joint's side and times its limbs (two arms: handedness differs by side)."""
    rng = np.random.default_rng(3)
    for name in ("sagittal", "sagittal-two-hands", "seated"):
        fig = build_figure(agent_from_spec("dancer", db), name)
        q = rng.uniform(fig.body.lower, fig.body.upper, (6, len(fig.joints)))
        both = fig.strength(q)
        for i, j in enumerate(fig.joints):
            side = "right" if j.side == "none" else j.side
            for col, gi in enumerate(fig.group_index[i]):
                g = db.groups[gi]
                ref = fig.agent.strength(
                    g.dof, g.direction, fig.strength_q(q, side), side=side, warn=False
                )
                np.testing.assert_allclose(both.tau_max[:, i, col], j.limbs * ref.tau_max)
                np.testing.assert_allclose(both.sd[:, i, col], j.limbs * ref.sd)
                np.testing.assert_array_equal(both.extrapolated[:, i, col], ref.extrapolated)


def test_batched_assessment_equals_the_member_loop(db):
    """assess_posture over a population of bodies and postures = one call per member."""
    from sass import sample_population

    pop = sample_population(12, seed=5, db=db)
    fig = build_figure(pop, "sagittal")
    rng = np.random.default_rng(2)
    q = rng.uniform(fig.body.lower, fig.body.upper, (12, len(fig.joints)))
    load = rng.uniform(0, 60, 12)
    batch = assess_posture(fig, q, load)
    for i in range(12):
        one = assess_posture(build_figure(pop[i], "sagittal"), q[i], load[i])
        np.testing.assert_allclose(batch.tau[i], one.tau, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(batch.tau_max[i], one.tau_max, rtol=1e-12)
        np.testing.assert_array_equal(batch.group[i], one.group)
        np.testing.assert_allclose(batch.percent_capable[i], one.percent_capable, atol=1e-9)
        assert batch.balanced[i] == one.balanced
