"""Inverse kinematics: reachable targets, limits, frozen joints, unreachable targets, errors."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from _chains import planar_two_link, random_q, random_sagittal_chain, random_tree
from sgm.errors import InfeasibleTaskError, SgmError, UnreachableTargetError
from sgm.ik import solve_ik
from sgm.kinematics import point_position

N_TARGETS = 200


def _reachable(body, point, rng, shape):
    """Targets produced by forward kinematics of random postures within the limits."""
    return point_position(body, random_q(rng, body, shape), point)


def _mid_range(body, shape):
    return np.broadcast_to((body.lower + body.upper) / 2, (*shape, body.n_dof))


def test_sagittal_chain_reaches_every_reachable_target_within_limits():
    rng = np.random.default_rng(10)
    body = random_sagittal_chain(rng, batch=(N_TARGETS,))
    target = _reachable(body, "hand", rng, (N_TARGETS,))
    result = solve_ik(body, _mid_range(body, (N_TARGETS,)), target, "hand")
    assert result.converged.all()
    reached = point_position(body, result.q, "hand")
    assert np.linalg.norm(reached - target, axis=-1).max() < 1e-4  # well inside 1 mm
    np.testing.assert_allclose(result.position, reached, atol=1e-15)
    np.testing.assert_allclose(result.error_m, np.linalg.norm(target - reached, axis=-1))
    assert np.all((result.q >= body.lower) & (result.q <= body.upper))


def test_random_tree_reaches_reachable_targets():
    """Random axes and tight random limits make small feasible pockets; a few targets may
    be missed by the local solver even after restarts, never silently."""
    rng = np.random.default_rng(11)
    body = random_tree(rng)
    target = _reachable(body, "right_hand", rng, (N_TARGETS,))
    result = solve_ik(body, np.zeros(body.n_dof), target, "right_hand", strict=False)
    assert result.converged.mean() >= 0.99
    reached = point_position(body, result.q, "right_hand")
    error = np.linalg.norm(reached - target, axis=-1)
    np.testing.assert_allclose(error, result.error_m, atol=1e-15)
    assert np.all(error[result.converged] <= 1e-4)
    assert np.all((result.q >= body.lower) & (result.q <= body.upper))


def test_single_body_single_target():
    body = planar_two_link(lengths=(0.35, 0.3))
    target = np.array([0.2, 0.0, 1.4 + 0.4])
    result = solve_ik(body, np.array([0.3, 0.3]), target, "hand")
    assert result.q.shape == (2,) and result.error_m.shape == ()
    assert result.converged and result.error_m <= 1e-4
    np.testing.assert_allclose(point_position(body, result.q, "hand"), target, atol=1e-4)


def test_frozen_joints_do_not_move():
    rng = np.random.default_rng(12)
    body = random_sagittal_chain(rng)
    q0 = _mid_range(body, ())
    target = point_position(body, q0 + np.array([0, 0, 0.3, 0.2, -0.4, 0.3, 0.1]), "hand")
    weights = np.array([0.0, 0.0, 1.0, 1.0, 2.0, 1.0, 0.5])
    by_weight = solve_ik(body, q0, target, "hand", weights=weights)
    assert by_weight.converged
    np.testing.assert_array_equal(by_weight.q[:2], q0[:2])
    active = np.array([True, True, True, False, True, True, True])
    by_mask = solve_ik(body, q0, target, "hand", active=active)
    assert by_mask.converged
    assert by_mask.q[3] == q0[3]
    assert np.any(by_mask.q != q0)


def test_each_member_follows_its_own_target_and_body():
    rng = np.random.default_rng(13)
    body = random_sagittal_chain(rng, batch=(4,))
    target = _reachable(body, "hand", rng, (3, 4))
    result = solve_ik(body, np.zeros(7), target, "hand")
    assert result.q.shape == (3, 4, 7)
    for i in range(3):
        for j in range(4):
            reached = point_position(body.member(j), result.q[i, j], "hand")
            assert np.linalg.norm(reached - target[i, j]) <= 1e-4


def test_unreachable_target_reports_distance_short():
    body = planar_two_link(lengths=(0.35, 0.3))
    shoulder = np.array([0.0, 0.0, 1.4])
    target = shoulder + np.array([1.0, 0.0, 0.0])  # arm spans 0.65 m
    with pytest.raises(UnreachableTargetError) as failure:
        solve_ik(body, np.array([0.5, 0.5]), target, "hand")
    error = failure.value
    # The stretched arm is singular, so the last fraction of a millimetre converges slowly.
    np.testing.assert_allclose(error.distance_short_m, 0.35, atol=1e-3)
    np.testing.assert_allclose(error.reached, shoulder + np.array([0.65, 0.0, 0.0]), atol=1e-3)
    np.testing.assert_allclose(error.distance_short_m, np.linalg.norm(target - error.reached))
    assert f"{1e3 * error.distance_short_m:.1f} mm short" in str(error)
    assert " 350." in str(error)

    relaxed = solve_ik(body, np.array([0.5, 0.5]), target, "hand", strict=False)
    assert not relaxed.converged
    np.testing.assert_allclose(relaxed.error_m, error.distance_short_m)


def test_batched_failure_reports_only_the_failed_members():
    body = planar_two_link(lengths=(0.35, 0.3))
    target = np.array([[0.3, 0.0, 1.6], [0.0, 0.0, 3.0], [0.2, 0.0, 1.2]])
    with pytest.raises(UnreachableTargetError) as failure:
        solve_ik(body, np.zeros(2), target, "hand")
    np.testing.assert_array_equal(failure.value.target, target[1:2])
    np.testing.assert_allclose(failure.value.distance_short_m, [1.6 - 0.65], atol=1e-4)
    assert "1 targets not reached: up to 950.0 mm short" in str(failure.value)


def test_iterations_are_bounded():
    body = planar_two_link()
    far = np.array([[5.0, 0.0, 1.4], [0.0, 0.0, 9.0]])
    result = solve_ik(body, np.zeros(2), far, "hand", max_iter=7, restarts=3, strict=False)
    assert np.all(result.iterations <= 7 * 4)
    assert not result.converged.any()


def test_bad_options_are_rejected():
    body = planar_two_link()
    with pytest.raises(ValueError, match="non-negative"):
        solve_ik(body, np.zeros(2), [0.3, 0, 1.4], "hand", weights=[1.0, -1.0])
    with pytest.raises(ValueError, match="damping"):
        solve_ik(body, np.zeros(2), [0.3, 0, 1.4], "hand", damping=0.0)


def test_errors_are_picklable_and_typed():
    error = UnreachableTargetError([0.0, 0.1, 1.0], [0.0, 0.1, 0.9], 0.1)
    clone = pickle.loads(pickle.dumps(error))
    assert isinstance(clone, SgmError) and isinstance(clone, ValueError)
    assert str(clone) == str(error) and "100.0 mm short" in str(clone)
    np.testing.assert_array_equal(clone.reached, error.reached)
    assert clone.distance_short_m == 0.1
    batch = UnreachableTargetError(np.zeros((2, 3)), np.ones((2, 3)), [0.002, 0.004])
    assert "2 targets not reached: up to 4.0 mm short" in str(pickle.loads(pickle.dumps(batch)))
    infeasible = pickle.loads(pickle.dumps(InfeasibleTaskError("too heavy")))
    assert isinstance(infeasible, SgmError) and str(infeasible) == "too heavy"
