"""The rate control process (§6.3, A.1): time stamps for the planned path.

Torque limits are τc = cl·τmax (eq. 3), for both muscle groups of each joint. In dynamic mode
the path q(σ) is parameterised by its joint-space arc length σ [rad] (the hand path of eq. 5
re-parameterised; σ stays regular where Pull Back moves joints with the hand nearly still),
so that eq. 9 reads per joint

    τ = a(σ) σ̈ + b(σ) σ̇² + c(σ),   a = M q',  b = M q'' + C(q, q') q',  c = g(q) − Jᵀ F,

(g = 0 without the figure's segment weight, the paper's eq. 4)

and eq. 12-15 bound σ̈ between the largest lower and the smallest upper joint limit, A(σ, σ̇).
A forward pass accelerates at min A (eq. 15) from rest; a backward pass at the largest
deceleration brings the motion to rest at the goal. In static mode (heavy, slow lifts) the
hand speed follows the headroom: ``v = static_speed · max(1 − comfort, 0.1)``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..figure import Figure
from ..motion import time_derivative
from ..posture import required_torques
from .path import interp_columns, moving_average

__all__ = [
    "PROFILES",
    "Timing",
    "dynamic_timing",
    "profile_timing",
    "static_timing",
    "torque_limits",
]

SMOOTH_SEGMENTS = 7  # window of the path-tangent average (keyframes interpolated, §9)
CREEP_RAD_S = 0.05  # slowest joint-path speed inside a path, so every step ends in time
MAX_RAD_S = 6.0  # joint-path speed cap [rad/s] (fast human arm motion, ~350°/s)
DISCOMFORT_MARGIN = 0.05  # extra band of τmax where the static torque already exceeds τc
REFINE = 4  # grid points per step of the time-optimal profile (8 or 16: durations within 1 %)
SPEED_FLOOR = 0.1  # share of its peak below which the smoothed optimum never falls inside
SMOOTH_TIME_SHARE = 0.05  # share of its duration the time-optimal speed is averaged over
MIN_JERK_SMOOTHING = 0.1  # share of the path's length a minimum-jerk timing smooths over
HAND_PER_RAD_M = 0.02  # path length a joint's turn adds while the hand stands [m/rad]


class Timing(NamedTuple):
    """Per member and path point: time [s], joint rates [rad/s], accelerations [rad/s²] and
    torques [N·m] (static torques in static mode)."""

    t: np.ndarray
    qdot: np.ndarray
    qddot: np.ndarray
    tau: np.ndarray


def torque_limits(tau_max_both: np.ndarray, cl) -> tuple[np.ndarray, np.ndarray]:
    """τc (eq. 3): the lower and upper torque limits [N·m], −cl·τmax⁻ and +cl·τmax⁺."""
    cl = np.asarray(cl, dtype=float)[..., None]
    return -cl * tau_max_both[..., 0], cl * tau_max_both[..., 1]


def per_point(cl) -> np.ndarray:
    """The comfort level per member (B,) or per member and path point (B, K+1) (a jerk's
    points allow more), as (1, B) or (K+1, B) against the path's point-major arrays."""
    cl = np.asarray(cl, dtype=float)
    return cl[None] if cl.ndim == 1 else np.moveaxis(cl, -1, 0)


def _segments(q: np.ndarray) -> np.ndarray:
    """Joint-space length of each step [rad], (..., K)."""
    return np.linalg.norm(np.diff(q, axis=-2), axis=-1)


def static_timing(q, hand, comfort, valid, tau, static_speed_m_s: float) -> Timing:
    """Static mode: hand speed from the headroom, joint speed capped at MAX_RAD_S."""
    ds = np.linalg.norm(np.diff(hand, axis=-2), axis=-1)
    dsig = _segments(q)
    v = static_speed_m_s * np.maximum(1.0 - np.maximum(comfort[..., :-1], comfort[..., 1:]), 0.1)
    dt = np.maximum(ds / v, dsig / MAX_RAD_S)
    dt = np.where(valid[..., 1:], dt, 0.0)
    t = np.concatenate([np.zeros((*dt.shape[:-1], 1)), np.cumsum(dt, axis=-1)], axis=-1)
    qdot = time_derivative(q, t)
    qddot = time_derivative(qdot, t)
    return Timing(t, qdot, qddot, tau)


def _smooth(slope: np.ndarray, weight: np.ndarray, window: int) -> np.ndarray:
    """Arc-length-weighted moving average of the tangent over ``window`` segments.

    The planner's path zig-zags where strategies alternate (the paper's "jagged" paths, §9);
    differentiating that zig-zag twice would make every corner a stop. The rate control
    times the path as keyframes interpolated through it, i.e. with its tangent averaged over
    a few steps (a modelling choice, docs/algorithm.md).
    """
    if window <= 1 or slope.shape[-2] < 2:
        return slope
    k = slope.shape[-2]
    pad = window // 2

    def run(x):
        # zero padding carries zero weight: a member's ends see only its own segments
        zeros = np.zeros((*x.shape[:-1], pad))
        xp = np.concatenate([zeros, x, zeros], -1)
        c = np.cumsum(np.concatenate([np.zeros_like(xp[..., :1]), xp], -1), -1)
        return (c[..., window:] - c[..., :-window])[..., :k]

    wsum = run(weight)
    num = np.stack([run(weight * slope[..., j]) for j in range(slope.shape[-1])], -1)
    avg = num / np.where(wsum > 0, wsum, 1.0)[..., None]
    return np.where((weight > 0)[..., None], avg, 0.0)


def _lines(a, b, c, lo, hi):
    """The bounds of σ̈ at a point as lines in x = σ̇² with one slope per joint:
    low + slope·x ≤ σ̈ ≤ high + slope·x (..., n) (unbounded where a ≈ 0), and the largest x at
    which those joints' torques c + b·x still fit (...,), from τ = a·σ̈ + b·x + c within
    [lo, hi]."""
    small = np.abs(a) < 1e-9
    safe = np.where(small, 1.0, a)
    slope = np.where(small, 0.0, -b / safe)
    high = np.where(small, np.inf, (np.where(a > 0, hi, lo) - c) / safe)
    low = np.where(small, -np.inf, (np.where(a > 0, lo, hi) - c) / safe)
    with np.errstate(divide="ignore", invalid="ignore"):
        fit = np.where(b > 0, (hi - c + 1e-9) / b, np.where(b < 0, (lo - c - 1e-9) / b, np.inf))
    return low, high, slope, np.min(np.where(small, fit, np.inf), axis=-1)


def _controlled(a, b, c, lo, hi, dsig, speed_cap=MAX_RAD_S):
    """Time-optimal σ̇² = x and σ̈ = u at every point, from rest to rest (TOPP by
    reachability: Pham & Pham 2018, "A new approach to time-optimal path parameterization
    based on reachability analysis", IEEE T-RO 34(3)).

    Backward, the largest x at point k from which the path can still be brought to rest: every
    bound of σ̈ (the joints', and the step's into the next point's controllable set) is a
    line in x, so the x at which σ̈'s interval closes is the smallest crossing of a lower
    bound rising above an upper one, in closed form (the set of such x is an interval
    containing 0, because standing still, u = 0, always fits the widened limits), with no
    bisection. Forward, each point takes the largest σ̈ that its own joint limits
    allow and that keeps the next point controllable, so every point's torques a·u + b·x + c
    respect τc at that point.
    """
    n_pts = a.shape[0]
    mvc_x = np.broadcast_to(np.asarray(speed_cap, dtype=float) ** 2, a.shape[:-1])
    reach = np.zeros(a.shape[:-1])  # largest controllable x per point; 0 at the last
    # the joints' upper bounds at each point, kept for the forward pass
    highs, slopes = [None] * n_pts, [None] * n_pts
    for k in range(n_pts - 2, -1, -1):
        low, high, slope, x_max = _lines(a[k], b[k], c[k], lo[k], hi[k])
        highs[k], slopes[k] = high, slope
        two = 2.0 * dsig[k]
        moving = two > 0
        inv = np.where(moving, 1.0 / np.where(moving, two, 1.0), 0.0)
        # the step's own bounds: x + 2Δσ·u stays in [0, reach] (a zero-length step keeps x)
        low = np.concatenate([low, np.where(moving, 0.0, -np.inf)[..., None]], -1)
        high = np.concatenate([high, np.where(moving, reach[k + 1] * inv, np.inf)[..., None]], -1)
        slope = np.concatenate([slope, -inv[..., None]], -1)
        x_max = np.minimum(x_max, np.where(moving, np.inf, reach[k + 1]))
        # lower bound m against upper bound n: low_m + slope_m x ≤ high_n + slope_n x
        rise = slope[..., :, None] - slope[..., None, :]
        with np.errstate(invalid="ignore"):
            gap = high[..., None, :] - low[..., :, None]  # ≥ 0: x = 0 fits
            cross = np.where(rise > 1e-15, gap / np.where(rise > 1e-15, rise, 1.0), np.inf)
        x_max = np.minimum(x_max, np.min(cross, axis=(-2, -1)))
        reach[k] = np.clip(x_max, 0.0, mvc_x[k])
    x = np.zeros(a.shape[:-1])
    u = np.zeros(a.shape[:-1])
    for k in range(n_pts - 1):
        u_hi = np.min(highs[k] + slopes[k] * x[k][..., None], axis=-1)
        two = 2.0 * dsig[k]
        cap = (reach[k + 1] - x[k]) / np.where(two > 0, two, 1.0)
        uk = np.maximum(np.minimum(u_hi, cap), -x[k] / np.where(two > 0, two, 1.0))
        u[k] = np.where(two > 0, uk, 0.0)
        x[k + 1] = np.maximum(np.where(two > 0, x[k] + two * u[k], x[k]), 0.0)
    return x, u


class PathTerms(NamedTuple):
    """The torque along a path as a function of the path speed: τ = a σ̈ + b σ̇² + c at each
    point (K+1, B, n), for the joint-space path length σ [rad]; ``qp``, ``qpp`` are q' and
    q'' (K+1, B, n), ``dsig`` the steps' lengths (B, K), ``lo``, ``hi`` the torque limits
    cl·τmax, widened where the static torque already exceeds them (discomfort)."""

    dsig: np.ndarray
    qp: np.ndarray
    qpp: np.ndarray
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    lo: np.ndarray
    hi: np.ndarray


def path_terms(
    fig: Figure,
    q,
    load_N,
    seat_N,
    tau_max_both,
    cl,
    valid,
    static_tau,
    smooth_share=None,
    lengths=None,
    at=None,
) -> PathTerms:
    """The coefficients of eq. 9-15 along a recorded path (B, K+1, ...): inverse dynamics at
    each point with q' and q'' by smoothed differences of the path (tangents averaged over
    SMOOTH_SEGMENTS steps, or, with ``smooth_share``, the path smoothed over that share of
    its length: :func:`_arc_tangents`). ``lengths`` (B, K) measures the path in other units
    than joint space (the default). ``at`` (B, K+1, n): the postures the torques are taken
    at, when they are not ``q``'s (the smoothed path that the tangents belong to, with
    ``static_tau`` its static torques)."""
    dsig = np.where(valid[..., 1:], _segments(q) if lengths is None else lengths, 0.0)  # (B, K)
    if smooth_share is not None:
        qp, qpp = _arc_tangents(q, dsig, smooth_share)
        pose = q if at is None else at
        return _terms(fig, pose, qp, qpp, dsig, load_N, seat_N, tau_max_both, cl, static_tau)
    moving = dsig > 1e-9
    safe = np.where(moving, dsig, 1.0)[..., None]
    slope = np.where(moving[..., None], np.diff(q, axis=-2) / safe, 0.0)  # q' per segment
    slope = _smooth(slope, dsig, SMOOTH_SEGMENTS)
    qp = np.zeros_like(q)
    qp[..., :-1, :] += slope
    qp[..., 1:, :] += slope
    count = np.zeros(q.shape[:-1])
    count[..., :-1] += moving
    count[..., 1:] += moving
    qp = qp / np.maximum(count, 1)[..., None]
    qpp = np.zeros_like(q)
    span = 0.5 * (dsig[..., 1:] + dsig[..., :-1])
    ok = moving[..., 1:] & moving[..., :-1]
    qpp[..., 1:-1, :] = np.where(
        ok[..., None], np.diff(slope, axis=-2) / np.where(ok, span, 1.0)[..., None], 0.0
    )
    return _terms(fig, q, qp, qpp, dsig, load_N, seat_N, tau_max_both, cl, static_tau)


def _terms(fig, q, qp, qpp, dsig, load_N, seat_N, tau_max_both, cl, static_tau) -> PathTerms:
    """a, b, c and the torque limits at every point, from the path's q' and q''."""
    # per point: c (static), a = M q', b = M q'' + C(q, q') q' via inverse dynamics
    qq, qpt, qppt = (np.moveaxis(x, -2, 0) for x in (q, qp, qpp))  # (K+1, B, n)
    load, seat = (np.moveaxis(x, -1, 0) for x in (load_N, seat_N))
    c = np.moveaxis(static_tau, -2, 0)
    a = required_torques(fig, qq, load, seat, qddot=qpt) - c
    b = required_torques(fig, qq, load, seat, qdot=qpt, qddot=qppt) - c
    lo, hi = torque_limits(np.moveaxis(tau_max_both, -3, 0), per_point(cl))
    strength = np.moveaxis(tau_max_both, -3, 0)
    # where the static torque already exceeds τc (discomfort), allow a small band beyond it
    lo = np.where(c < lo, c - DISCOMFORT_MARGIN * strength[..., 0], lo)
    hi = np.where(c > hi, c + DISCOMFORT_MARGIN * strength[..., 1], hi)
    return PathTerms(dsig, qpt, qppt, a, b, c, lo, hi)


def dynamic_timing(fig: Figure, q, load_N, seat_N, tau_max_both, cl, valid, static_tau) -> Timing:
    """Dynamic mode: σ̈ ≤ min A(σ, σ̇) (eq. 9-15), forward and backward passes.

    Arrays are (B, K+1, ...) with a batch of B members over K+1 path points; ``valid`` masks
    the points each member reached (the rest repeat its last posture).
    """
    dsig, qpt, qppt, a, b, c, lo, hi = path_terms(
        fig, q, load_N, seat_N, tau_max_both, cl, valid, static_tau
    )
    dsig_t = np.moveaxis(dsig, -1, 0)  # (K, B)
    x, u = _controlled(a, b, c, lo, hi, dsig_t)
    speed = np.sqrt(x)
    seg = speed[:-1] + speed[1:]
    dt = np.where(
        dsig_t > 0,
        np.where(seg > 0, 2.0 * dsig_t / np.where(seg > 0, seg, 1.0), dsig_t / CREEP_RAD_S),
        0.0,
    )
    tau = a * u[..., None] + b * x[..., None] + c
    t = np.concatenate([np.zeros_like(x[:1]), np.cumsum(dt, axis=0)])
    qdot = qpt * speed[..., None]
    qddot = qpt * u[..., None] + qppt * x[..., None]
    back = (np.moveaxis(v, 0, -1 if v.ndim == 2 else -2) for v in (t, qdot, qddot, tau))
    return Timing(*back)


def _arc_tangents(q: np.ndarray, dsig: np.ndarray, share: float, grid: int = 256):
    """q' and q'' [per rad of path] (B, K+1, n) of the path ``q`` (B, K+1, n) smoothed over
    ``share`` of its joint-space length: resampled at ``grid`` even steps of length, averaged
    over a window of that share (the planner's steps jitter where strategies alternate; a
    person's path is smooth at the scale of the motion), differentiated and read back at the
    points. A modelling choice (docs/algorithm.md)."""
    qp, qpp = np.zeros_like(q), np.zeros_like(q)
    for i in np.ndindex(q.shape[:-2]):  # per member: each has its own length
        sigma = np.concatenate([[0.0], np.cumsum(dsig[i])])
        total = sigma[-1]
        if total <= 1e-9:
            continue
        u = np.linspace(0.0, total, grid)
        smooth = moving_average(interp_columns(u, sigma, q[i]), round(share * grid) // 2)
        d1 = np.gradient(smooth, u, axis=0)
        d2 = np.gradient(d1, u, axis=0)
        qp[i] = interp_columns(sigma, u, d1)
        qpp[i] = interp_columns(sigma, u, d2)
    return qp, qpp


def _min_jerk(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The minimum-jerk profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its first two derivatives."""
    s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    s1 = 30.0 * tau**2 * (1.0 - tau) ** 2
    s2 = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
    return s, s1, s2


def _min_jerk_profile(terms: PathTerms, _level, _strength, _cap) -> tuple[np.ndarray, ...]:
    """The minimum-jerk profile σ(τ) = Σ s(τ) at the path's points: phase τ ∈ [0, 1] per
    point (B, K+1), and σ' = dσ/dτ, σ'' = d²σ/dτ² (K+1, B)."""
    total = terms.dsig.sum(-1)  # Σ (B,)
    sigma = np.concatenate([np.zeros_like(total)[..., None], np.cumsum(terms.dsig, -1)], -1)
    share = np.where(total[..., None] > 0, sigma / np.where(total > 0, total, 1.0)[..., None], 1.0)
    grid = np.linspace(0.0, 1.0, 2001)
    phase = np.interp(share, _min_jerk(grid)[0], grid)  # s⁻¹: the phase of each point (B, K+1)
    _, s1, s2 = _min_jerk(phase)
    rate, accel = (np.moveaxis(x, -1, 0) for x in (total[..., None] * s1, total[..., None] * s2))
    return phase, rate, accel


def _path_times(sigma: np.ndarray, speed: np.ndarray) -> np.ndarray:
    """Times [s] at the points of a path of lengths ``sigma`` run at ``speed`` (one member)."""
    seg = speed[:-1] + speed[1:]
    ds = np.diff(sigma)
    dt = np.where(seg > 0, 2.0 * ds / np.where(seg > 0, seg, 1.0), ds / CREEP_RAD_S)
    return np.concatenate([[0.0], np.cumsum(np.where(ds > 0, dt, 0.0))])


def _smoothed_in_time(sigma: np.ndarray, speed: np.ndarray, share: float, grid: int = 512):
    """The speed profile averaged in time over ``share`` of its duration (two passes: a
    triangular kernel, so that the acceleration is continuous): the time grid [s], the length
    run s(t) [m or rad] (one member)."""
    t = _path_times(sigma, speed)
    half = share * t[-1] / 2  # each pass widens the support by half
    tt = np.linspace(-half, t[-1] + half, grid)
    v = np.interp(tt, t, speed, left=0.0, right=0.0)
    taps = max(1, round(half / (tt[1] - tt[0])))
    for _ in range(2):
        v = np.convolve(v, np.ones(taps) / taps, mode="same")
    s = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(tt))])
    return tt, s * (sigma[-1] / s[-1])  # the averages keep the length to rounding


def _refined(v: np.ndarray, fine: int) -> np.ndarray:
    """``v`` (K+1, ...) at ``fine`` points per step, linear along each step ((K·fine + 1, ...))."""
    w = (np.arange(fine) / fine).reshape((1, fine) + (1,) * (v.ndim - 1))
    inner = v[:-1, None] * (1.0 - w) + v[1:, None] * w
    return np.concatenate([inner.reshape((-1, *v.shape[1:])), v[-1:]])


def _slope_at_points(sigma: np.ndarray, y: np.ndarray) -> np.ndarray:
    """dy/dσ at the points (K+1,): the mean of the slopes of the steps either side (zero-length
    steps, where a member stands, have none)."""
    ds, dy = np.diff(sigma), np.diff(y)
    moving = ds > 0
    slope = np.where(moving, dy / np.where(moving, ds, 1.0), 0.0)
    total = np.pad(slope, (1, 0)) + np.pad(slope, (0, 1))
    count = np.pad(moving, (1, 0)).astype(float) + np.pad(moving, (0, 1))
    return total / np.maximum(count, 1.0)


def _smooth_optimal_profile(terms: PathTerms, level, strength, cap) -> tuple[np.ndarray, ...]:
    """The time-optimal profile within ``level``·τmax and the speed caps (eq. 9-15's passes,
    :func:`_controlled`, on a grid REFINE times finer than the steps, a, b, c and the limits
    linear along each step), its speed averaged in time over SMOOTH_TIME_SHARE of its
    duration and never above the optimum, as phase τ per point (B, K+1) and σ', σ'' in τ
    (K+1, B).

    The optimum slows where the path turns (from the legs' extension to the arms' raise, say)
    and speeds up where it runs straight, as a person does; a single bell (minimum jerk)
    would cross a turn at full speed. The averaging rounds the bang-bang optimum's switches,
    so that the acceleration is continuous. Where the average would run faster than the
    optimum (into a narrow dip, where a joint's speed-dependent torque binds), the optimum's
    own speed is kept, so that one local bound does not slow the whole motion through the
    scaling of :func:`profile_timing`. On the steps' own grid the optimum would brake to
    rest inside the path where one step's speed-dependent torque binds, and creep on from
    there; REFINE points per step resolve the braking."""
    lo, hi = -level * strength[..., 0], level * strength[..., 1]
    lo = np.where(terms.c < lo, terms.c - DISCOMFORT_MARGIN * strength[..., 0], lo)
    hi = np.where(terms.c > hi, terms.c + DISCOMFORT_MARGIN * strength[..., 1], hi)
    dsig_t = np.moveaxis(terms.dsig, -1, 0)  # (K, B)
    cap = np.broadcast_to(np.asarray(cap, dtype=float), terms.a.shape[:-1])
    fine = [_refined(v, REFINE) for v in (terms.a, terms.b, terms.c, lo, hi, cap)]
    x = _controlled(*fine[:5], np.repeat(dsig_t / REFINE, REFINE, axis=0), speed_cap=fine[5])[0]
    optimum = np.sqrt(x)
    # the discrete optimum may stop at a point inside the path (and creep on from there); the
    # motion never stops inside, its speed is floored, and the scaling below makes it fit
    start = np.zeros((1, *dsig_t.shape[1:]))
    sigma = _refined(np.concatenate([start, np.cumsum(dsig_t, 0)]), REFINE)  # (K·REFINE+1, B)
    inside = (sigma > 0) & (sigma < sigma[-1])  # a member's own points, not its ends
    optimum = np.where(inside, np.maximum(optimum, SPEED_FLOOR * optimum.max(0)), optimum)
    phase, rate, accel = (np.zeros_like(optimum) for _ in range(3))
    for i in range(optimum.shape[1]):  # per member: each has its own duration
        sig = sigma[:, i]
        if sig[-1] <= 1e-12 or not np.any(optimum[:, i] > 0):
            continue
        tt, s = _smoothed_in_time(sig, optimum[:, i], SMOOTH_TIME_SHARE)
        keep = np.concatenate([[True], np.diff(s) > 1e-12 * sig[-1]])
        averaged = np.interp(sig, s[keep], np.gradient(s, tt)[keep])
        speed = np.where(inside[:, i], np.minimum(averaged, optimum[:, i]), 0.0)
        t = _path_times(sig, speed)
        duration = t[-1]
        phase[:, i] = t / duration
        rate[:, i] = speed * duration
        accel[:, i] = _slope_at_points(sig, 0.5 * speed**2) * duration**2
        accel[~inside[:, i], i] = 0.0  # at rest at both ends exactly
    return phase[::REFINE].T, rate[::REFINE], accel[::REFINE]


PROFILES = {"min_jerk": _min_jerk_profile, "smooth": _smooth_optimal_profile}


def profile_timing(
    fig: Figure,
    q,
    hand,
    load_N,
    seat_N,
    tau_max_both,
    cl,
    valid,
    static_tau,
    peak_hand_m_s,
    peak_level,
    profile: str = "smooth",
    planned=None,
) -> Timing:
    """Smooth timing: the path followed with a profile σ(t) = σ(t/T) of one shape, the
    time-optimal one smoothed in time (``smooth``: :func:`_smooth_optimal_profile`) or a
    single bell in the hand's path length (``min_jerk``, Flash & Hogan 1985), scaled to the
    shortest duration T at which the torques with
    the inertial terms stay within max(cl, ``peak_level``)·τmax (the planner holds each
    posture within cl·τmax; the brief inertial peaks of a movement may use part of the
    reserve, never all of it), no joint turns faster than MAX_RAD_S and the hand moves no
    faster than ``peak_hand_m_s`` [m/s].

    Along the profile τ = a σ̈ + b σ̇² + c = (a σ'' + b σ'²)/T² + c, so the torque limit
    gives T in closed form at every point; the duration is the largest of these bounds.
    Arrays are (B, K+1, ...) as for :func:`dynamic_timing`. ``planned`` (B, K+1, n): the
    planned path whose smoothing over MIN_JERK_SMOOTHING ``q`` is (``result.realised``);
    the tangents are then the derivatives of the curve ``q`` lies on, and the torques are
    taken at ``q`` (None: ``q``'s own smoothing, at ``q``).
    """
    shape = q if planned is None else planned
    # for the bell, the path's length is the hand's, so that the hand's speed is the bell; a
    # joint turning while the hand stands counts HAND_PER_RAD_M per radian, so the length
    # always grows. The smoothed optimum runs in joint-space length, where the path is regular
    lengths = None
    if profile == "min_jerk":
        lengths = np.linalg.norm(np.diff(hand, axis=-2), axis=-1)
        lengths = lengths + HAND_PER_RAD_M * _segments(shape)
    terms = path_terms(
        fig, shape, load_N, seat_N, tau_max_both, cl, valid, static_tau, MIN_JERK_SMOOTHING,
        lengths, at=None if planned is None else q,
    )  # fmt: skip
    level = np.maximum(per_point(cl), peak_level)[..., None]
    strength = np.moveaxis(tau_max_both, -3, 0)
    ds = np.linalg.norm(np.diff(hand, axis=-2), axis=-1)  # hand path per step (B, K)
    grad = np.where(terms.dsig > 1e-9, ds / np.where(terms.dsig > 1e-9, terms.dsig, 1.0), 0.0)
    # the path speed σ̇ [m/s] at which the hand or a joint reaches its cap, per point
    hand_grad = np.moveaxis(
        np.maximum(
            np.pad(grad, [(0, 0)] * (grad.ndim - 1) + [(0, 1)]),
            np.pad(grad, [(0, 0)] * (grad.ndim - 1) + [(1, 0)]),
        ),
        -1,
        0,
    )
    joint_grad = np.max(np.abs(terms.qp), axis=-1)
    cap = np.minimum(
        peak_hand_m_s / np.maximum(hand_grad, 1e-9), MAX_RAD_S / np.maximum(joint_grad, 1e-9)
    )
    # where the path barely moves, the caps are loose: bound them by every joint at its cap,
    # so that the optimum's bisection resolves the speed (1/2³⁰ of the cap's square)
    cap = np.minimum(cap, MAX_RAD_S * np.sqrt(q.shape[-1]))
    phase, rate, accel = PROFILES[profile](terms, level, strength, cap)
    need = terms.a * accel[..., None] + terms.b * (rate**2)[..., None]  # × 1/T² (K+1, B, n)
    # the posture is held within cl·τmax by the planner; the brief inertial peaks of a
    # movement may rise to peak_level·τmax (a band of DISCOMFORT_MARGIN·τmax at least, where
    # the static torque already sits there)
    room = np.where(
        need > 0,
        np.maximum(level * strength[..., 1] - terms.c, DISCOMFORT_MARGIN * strength[..., 1]),
        np.maximum(terms.c + level * strength[..., 0], DISCOMFORT_MARGIN * strength[..., 0]),
    )
    t_torque = np.sqrt(np.max(np.abs(need) / np.maximum(room, 1e-9), axis=(0, -1), initial=0.0))
    t_joint = np.max(np.abs(terms.qp) * rate[..., None], axis=(0, -1), initial=0.0) / MAX_RAD_S
    mid = 0.5 * (rate[:-1] + rate[1:])  # σ̇·T at the steps' middles (K, B)
    t_hand = np.max(np.moveaxis(grad, -1, 0) * mid, axis=0, initial=0.0) / peak_hand_m_s
    duration = np.maximum(np.maximum(t_torque, t_joint), t_hand)  # (B,)
    t = phase * duration[..., None]
    inv = np.where(duration > 0, 1.0 / np.where(duration > 0, duration, 1.0), 0.0)
    sdot, sddot = rate * inv, accel * inv**2  # (K+1, B)
    qdot = terms.qp * sdot[..., None]
    qddot = terms.qp * sddot[..., None] + terms.qpp * (sdot**2)[..., None]
    tau = terms.c + need * (inv**2)[..., None]
    back = (np.moveaxis(v, 0, -2) for v in (qdot, qddot, tau))
    return Timing(t, *back)
