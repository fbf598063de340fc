"""The time-optimal pass of rate control (``rate._controlled``) against a bisection reference.

The backward pass finds each point's largest controllable σ̇² in closed form; the reference
below finds it by bisection on the feasibility of σ̈ (the pass the code used before), and the
forward pass is the same. On random torque models both must give the same speeds, every
point's torques must fit its limits, and the motion must run from rest to rest.
"""

from __future__ import annotations

import numpy as np
import pytest

from sgm.planner.rate import _controlled


def _feasible(a, b, c, lo, hi, x, two, nxt):
    """Whether some σ̈ fits every joint at σ̇² = x and keeps the next point controllable."""
    u_lo, u_hi = np.full(x.shape, -np.inf), np.full(x.shape, np.inf)
    for j in range(a.shape[-1]):
        aj, rest_lo, rest_hi = a[..., j], lo[..., j] - c[..., j] - b[..., j] * x, hi[..., j]
        rest_hi = rest_hi - c[..., j] - b[..., j] * x
        up = np.where(aj > 0, rest_hi, rest_lo) / aj
        down = np.where(aj > 0, rest_lo, rest_hi) / aj
        u_lo, u_hi = np.maximum(u_lo, down), np.minimum(u_hi, up)
    u_lo, u_hi = np.maximum(u_lo, -x / two), np.minimum(u_hi, (nxt - x) / two)
    return u_lo <= u_hi


def _reference(a, b, c, lo, hi, dsig, cap, halvings=60):
    """Speeds σ̇² (K, B) by bisection backward and the greedy forward pass."""
    k_pts = a.shape[0]
    reach = np.zeros(a.shape[:-1])
    for k in range(k_pts - 2, -1, -1):
        x_lo, x_hi = np.zeros(a.shape[1:-1]), np.full(a.shape[1:-1], cap**2)
        two = 2 * dsig[k]
        top = _feasible(a[k], b[k], c[k], lo[k], hi[k], x_hi, two, reach[k + 1])
        for _ in range(halvings):
            mid = 0.5 * (x_lo + x_hi)
            ok = _feasible(a[k], b[k], c[k], lo[k], hi[k], mid, two, reach[k + 1])
            x_lo, x_hi = np.where(ok, mid, x_lo), np.where(ok, x_hi, mid)
        reach[k] = np.where(top, cap**2, x_lo)
    x = np.zeros(a.shape[:-1])
    for k in range(k_pts - 1):
        rest = np.where(a[k] > 0, hi[k], lo[k]) - c[k] - b[k] * x[k][..., None]
        u_hi = np.min(rest / a[k], axis=-1)
        two = 2 * dsig[k]
        u = np.maximum(np.minimum(u_hi, (reach[k + 1] - x[k]) / two), -x[k] / two)
        x[k + 1] = np.maximum(x[k] + two * u, 0.0)
    return x


def _model(seed, k_pts=12, batch=5, n=4):
    """A random torque model τ = a σ̈ + b σ̇² + c whose static torques fit (x = 0 fits)."""
    rng = np.random.default_rng(seed)
    a = rng.choice([-1.0, 1.0], (k_pts, batch, n)) * rng.uniform(0.2, 3.0, (k_pts, batch, n))
    b = rng.normal(0.0, 2.0, (k_pts, batch, n))
    strength = rng.uniform(20.0, 80.0, (k_pts, batch, n))
    c = rng.uniform(-0.7, 0.7, (k_pts, batch, n)) * strength
    dsig = rng.uniform(0.01, 0.08, (k_pts, batch))
    return a, b, c, -strength, strength, dsig


@pytest.mark.parametrize("seed", range(6))
def test_the_closed_form_pass_matches_bisection(seed):
    a, b, c, lo, hi, dsig = _model(seed)
    x, _ = _controlled(a, b, c, lo, hi, dsig, speed_cap=6.0)
    np.testing.assert_allclose(x, _reference(a, b, c, lo, hi, dsig, 6.0), rtol=1e-8, atol=1e-9)
    assert x.max() > 0.0  # the models are not all at rest


@pytest.mark.parametrize("seed", range(6))
def test_every_point_fits_and_the_motion_runs_rest_to_rest(seed):
    a, b, c, lo, hi, dsig = _model(seed)
    x, u = _controlled(a, b, c, lo, hi, dsig, speed_cap=6.0)
    tau = a * u[..., None] + b * x[..., None] + c
    scale = hi.max()
    assert np.all(tau[:-1] <= hi[:-1] + 1e-9 * scale)
    assert np.all(tau[:-1] >= lo[:-1] - 1e-9 * scale)
    assert np.all(x >= 0.0) and np.all(x <= 36.0 + 1e-9)
    np.testing.assert_array_equal(x[0], 0.0)
    np.testing.assert_allclose(x[-1], 0.0, atol=1e-9)


def test_the_odd_reflected_average_keeps_ends_and_straight_lines():
    """moving_average pads by odd reflection: a straight path comes back unchanged (ends,
    tangent and all), and a bend is rounded without moving the ends."""
    from sgm.planner.path import moving_average

    u = np.linspace(0.0, 1.0, 50)
    line = np.stack([2.0 * u - 1.0, -0.5 * u], -1)
    np.testing.assert_allclose(moving_average(line, 7), line, atol=1e-12)
    bend = np.stack([u, np.abs(u - 0.5)], -1)
    smooth = moving_average(bend, 7)
    np.testing.assert_allclose(smooth[[0, -1]], bend[[0, -1]], atol=1e-12)
    assert smooth[25, 1] > bend[25, 1] + 0.01  # the corner at u = 0.5 is cut
    np.testing.assert_array_equal(moving_average(bend, 0), bend)


def test_the_refined_grid_is_linear_along_each_step_and_keeps_the_points():
    from sgm.planner.rate import _refined, _slope_at_points

    v = np.array([[0.0, 1.0], [4.0, 1.0], [2.0, 3.0]])  # (K+1 = 3, B = 2)
    fine = _refined(v, 4)
    assert fine.shape == (9, 2)
    np.testing.assert_array_equal(fine[::4], v)
    np.testing.assert_allclose(fine[:5, 0], [0.0, 1.0, 2.0, 3.0, 4.0])
    # the slope at a point is the mean of its steps' slopes; a standing step has none
    sigma = np.array([0.0, 1.0, 1.0, 3.0])
    y = np.array([0.0, 2.0, 2.0, 0.0])
    np.testing.assert_allclose(_slope_at_points(sigma, y), [2.0, 2.0, -1.0, -1.0])


def test_the_smooth_profile_never_runs_faster_than_the_optimum(monkeypatch):
    """The time-averaged speed is capped by the time-optimal one (on the refined grid, the
    floor inside included), so at every point the profile, at its own duration, is no faster
    than the optimum; it runs from rest to rest with its phase rising from 0 to 1."""
    from sgm.planner import rate

    durations = []  # each member's own duration: the last path time computed for it
    path_times = rate._path_times
    monkeypatch.setattr(
        rate,
        "_path_times",
        lambda s, v: durations.append(path_times(s, v)[-1]) or path_times(s, v),
    )
    a, b, c, lo, hi, dsig = _model(3, k_pts=30, batch=2)
    dsig = dsig[:-1]  # (K, B): one length per step between the 30 points
    terms = rate.PathTerms(dsig.T, None, None, a, b, c, lo, hi)
    phase, rate_tau, _ = rate._smooth_optimal_profile(terms, 1.0, np.stack([-lo, hi], -1), 6.0)
    fine = [rate._refined(v, rate.REFINE) for v in (a, b, c, lo, hi)]
    steps = np.repeat(dsig / rate.REFINE, rate.REFINE, axis=0)
    optimum = np.sqrt(rate._controlled(*fine, steps, speed_cap=6.0)[0])
    optimum[1:-1] = np.maximum(optimum[1:-1], rate.SPEED_FLOOR * optimum.max(0))
    own = durations[2 - 1 :: 2]  # per member: the smoothing's path times, then the profile's
    for i in range(2):
        assert phase[i, 0] == 0.0 and phase[i, -1] == 1.0
        assert np.all(np.diff(phase[i]) > 0)
        assert rate_tau[0, i] == rate_tau[-1, i] == 0.0
        speed = rate_tau[:, i] / own[i]  # σ̇ = (dσ/dτ) / T
        assert np.all(speed <= optimum[:: rate.REFINE, i] * (1 + 1e-9))
        assert speed.max() > 0.5 * optimum[:, i].max()  # capped, not stalled
