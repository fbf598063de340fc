"""The path planning scheme (§6.2): hand direction from w (eq. 1-2), the perceived-exertion
cone, and the joint increments that realise the direction."""

from __future__ import annotations

import numpy as np

from ..ik import dls_step
from ..kinematics import forward_kinematics, point_jacobian, world_point

__all__ = [
    "angle_to",
    "cone_half_angle",
    "hand_direction",
    "joint_increment",
    "project_to_cone",
]


def angle_to(d: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Angle [rad] between displacements ``d`` and unit directions ``axis`` (..., 3)."""
    n = np.linalg.norm(d, axis=-1)
    cos = np.sum(d * axis, -1) / np.where(n > 0, n, 1.0)
    return np.where(n > 0, np.arccos(np.clip(cos, -1.0, 1.0)), 0.0)


def cone_half_angle(pe, max_deg: float = 80.0) -> np.ndarray:
    """Half-angle [rad] of the cone of allowable directions: ``pe · max_deg``.

    pe = 0 allows only the straight line to the goal; pe = 1 allows up to ``max_deg`` of
    deviation (kept below 90° so every direction in the cone still approaches the goal).
    """
    return np.radians(np.asarray(pe, dtype=float) * max_deg)


def _unit(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n > 0, n, 1.0), n[..., 0]


def project_to_cone(d: np.ndarray, axis: np.ndarray, half_angle) -> np.ndarray:
    """Unit direction: ``d`` if it lies within ``half_angle`` [rad] of the unit ``axis``,
    otherwise the nearest direction on the cone's surface (in the plane of d and the axis).
    A ``d`` of zero length gives the axis."""
    d, length = _unit(d)
    half = np.asarray(half_angle, dtype=float)
    cos_d = np.sum(d * axis, axis=-1)
    perp, plen = _unit(d - cos_d[..., None] * axis)
    on_cone = np.cos(half)[..., None] * axis + np.sin(half)[..., None] * perp
    inside = (cos_d >= np.cos(half)) & (length > 0)
    # d opposite the axis has no preferred side: the axis itself
    on_cone = np.where((plen > 1e-12)[..., None], on_cone, axis)
    return np.where(inside[..., None], d, on_cone)


def hand_direction(jac: np.ndarray, w: np.ndarray, goal_dir: np.ndarray, half_angle, relax):
    """dx̂ = J w (eq. 2), projected onto the cone around the goal direction unless relaxed.

    Returns the unit direction (..., 3) and |J w| (...).
    """
    v = np.einsum("...ij,...j->...i", jac, w)
    free, length = _unit(v)
    coned = project_to_cone(v, goal_dir, half_angle)
    return np.where(np.asarray(relax)[..., None], free, coned), length


def anticipate(d: np.ndarray, previous: np.ndarray, keep: float, axis, half_angle, relax):
    """The commanded direction with anticipation: the unit blend ``(1 − keep)·d + keep·p`` of
    the strategy's direction ``d`` and the previous step's hand direction ``p`` (unit, or 0
    at the start), kept in the cone of ``half_angle`` [rad] about ``axis`` unless relaxed; a
    strategy change then bends the path over a few steps instead of at one point."""
    if keep == 0:
        return d
    return blend_in_cone(d, previous, keep, axis, half_angle, relax)


def blend_in_cone(d: np.ndarray, other: np.ndarray, share, axis, half_angle, relax):
    """The unit blend ``(1 − share)·d + share·other`` (``share`` a number or (...,)), kept
    in the cone of ``half_angle`` [rad] about ``axis`` unless relaxed."""
    share = np.asarray(share, dtype=float)[..., None]
    blend = (1.0 - share) * d + share * other
    coned = project_to_cone(blend, axis, half_angle)
    return np.where(np.asarray(relax)[..., None], _unit(blend)[0], coned)


def posture_step(
    jac: np.ndarray, q: np.ndarray, neutral: np.ndarray, weight: np.ndarray, free, damping
) -> np.ndarray:
    """Joint increment [rad] (..., n) towards the neutral posture in the null space of the
    hand: ``weight·(neutral − q)`` less the part the hand would feel (a damped least-squares
    projection through the joints ``free`` may move), so the hand's step is kept to first
    order while the posture drifts towards neutral (Marler et al. 2009's joint-displacement
    discomfort, minimised along the hand task's null space)."""
    want = np.where(free > 0, weight * (neutral - q), 0.0)
    lam = np.full(np.shape(want)[:-1], damping)
    return want - dls_step(jac, free, np.einsum("...ij,...j->...i", jac, want), lam)


def trunk_lean(fig, q: np.ndarray, gradient: bool = True):
    """The trunk's forward lean from vertical [rad] (...,) (the line from the hip joint to the
    upper trunk, as :func:`sgm.measures.trunk_lean_deg`; negative behind vertical) and, with
    ``gradient``, its gradient over the joints [rad/rad] (..., n)."""
    body = fig.body
    frames = forward_kinematics(body, q)
    link, offset = body.points["upper_trunk"]
    offset = np.asarray(offset, dtype=float)
    hip = fig.joint_names.index("hip")
    if not gradient:
        d = world_point(frames, link, offset) - frames.p[..., hip, :]
        return np.arctan2(d[..., 0], d[..., 2])
    top, j_top, _ = point_jacobian(body, frames, link, offset)
    base, j_hip, _ = point_jacobian(body, frames, hip, np.zeros(3))
    d, jd = top - base, j_top - j_hip  # (..., 3), (..., n, 3)
    norm2 = np.maximum(d[..., 0] ** 2 + d[..., 2] ** 2, 1e-12)
    grad = (d[..., 2, None] * jd[..., 0] - d[..., 0, None] * jd[..., 2]) / norm2[..., None]
    return np.arctan2(d[..., 0], d[..., 2]), grad


def upright_step(jac, lean, grad, weight: float, free, damping) -> np.ndarray:
    """Joint increment [rad] (..., n) that brings a trunk leaning ``lean`` [rad] (...,)
    behind vertical back towards it, in the null space of the hand (as :func:`posture_step`):
    the gradient step of ``weight``·min(lean, 0)²/2, with the lean's gradient ``grad``
    (:func:`trunk_lean`). People reach up with the arms, not by arching back; the joint-angle
    preference alone lets knee flexion and hip extension add up to a backward lean of the
    trunk (a modelling choice, docs/algorithm.md)."""
    want = np.where(free > 0, -weight * np.minimum(lean, 0.0)[..., None] * grad, 0.0)
    lam = np.full(np.shape(want)[:-1], damping)
    return want - dls_step(jac, free, np.einsum("...ij,...j->...i", jac, want), lam)


def interp_columns(x: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """Each column of ``fp`` (k, n), sampled at ``xp`` (k,), interpolated at ``x`` (m,)."""
    return np.stack([np.interp(x, xp, fp[:, j]) for j in range(fp.shape[-1])], -1)


def moving_average(x: np.ndarray, half: int) -> np.ndarray:
    """Each column of ``x`` (m, n) averaged over the 2·``half`` + 1 samples centred on it,
    the ends padded by odd reflection about the end values: the average keeps both ends and
    their tangents (edge padding would flatten the ends into a spurious bend) and still
    smooths right up to them."""
    half = min(half, x.shape[0] - 1)
    if half < 1:
        return np.array(x, dtype=float)
    padded = np.concatenate([2 * x[0] - x[half:0:-1], x, 2 * x[-1] - x[-2 : -half - 2 : -1]])
    kernel = np.ones(2 * half + 1) / (2 * half + 1)
    return np.stack(
        [np.convolve(padded[:, j], kernel, mode="valid") for j in range(x.shape[-1])], -1
    )


def smooth_path(q: np.ndarray, valid: np.ndarray, share: float, grid: int = 256) -> np.ndarray:
    """Joint angles (B, S+1, n) of each member's path smoothed over ``share`` of its
    joint-space length, its first and last postures kept: the path resampled at ``grid``
    even steps of length, averaged over a window of that share (:func:`moving_average`), and
    read back at the points' own lengths. The planner's steps are then keyframes of a smooth
    motion, as the paper's were (§9); the corners where strategies alternate are rounded off."""
    out = np.array(q, dtype=float)
    for i in range(q.shape[0]):  # per member: each has its own length
        k = int(valid[i].sum())
        path = q[i, :k]
        sigma = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=-1))])
        if k < 3 or sigma[-1] <= 1e-9:
            continue
        u = np.linspace(0.0, sigma[-1], grid)
        even = interp_columns(u, sigma, path)
        smooth = moving_average(even, round(share * grid) // 2)
        back = interp_columns(sigma, u, smooth)
        out[i, :k] = back
        out[i, k:] = back[-1]
    return out


def cap_step(dq: np.ndarray, max_joint_step: float) -> np.ndarray:
    """``dq`` [rad] (..., n) scaled down, direction kept, so that no joint moves more than
    ``max_joint_step`` [rad]."""
    biggest = np.max(np.abs(dq), axis=-1, keepdims=True)
    return dq * np.minimum(1.0, max_joint_step / np.where(biggest > 0, biggest, 1.0))


def _blocked(q, dq, lo, hi, pair=None) -> np.ndarray:
    """Joints on a limit that ``dq`` (as ``pair`` projects it) would push past it; with a
    pair projection, every joint of a pair with a blocked member."""
    moved = dq if pair is None else dq @ pair.T
    blocked = ((q <= lo + 1e-9) & (moved < 0)) | ((q >= hi - 1e-9) & (moved > 0))
    return blocked if pair is None else (blocked.astype(float) @ pair) > 0


def joint_increment(
    jac: np.ndarray,
    w: np.ndarray,
    direction: np.ndarray,
    step_m,
    damping: float = 0.02,
    max_joint_step: float = 0.15,
    q: np.ndarray | None = None,
    limits: tuple[np.ndarray, np.ndarray] | None = None,
    pair: np.ndarray | None = None,
) -> np.ndarray:
    """Joint increments dθ [rad] that move the hand ``step_m`` [m] along ``direction``.

    dθ follows w itself (the headroom is proportional to dθ, eq. 2), scaled to the step, plus
    the smallest correction, weighted by |w|, that turns J dθ onto the planned direction
    (damped least squares, :func:`sgm.ik.dls_step`). Joints with w = 0 (stress-locked,
    inactive) do not move; with ``q`` and ``limits`` given, joints on a limit that the step
    would push past it are frozen and the step re-solved without them (with a ``pair``
    projection (n, n), the whole pair of a frozen joint). No joint moves more than
    ``max_joint_step`` [rad] in one step.
    """
    step = np.asarray(step_m, dtype=float)
    lam = np.full(step.shape, damping)

    def solve(w):
        v = np.einsum("...ij,...j->...i", jac, w)
        vlen = np.linalg.norm(v, axis=-1)
        scale = step / np.where(vlen > 1e-12, vlen, np.inf)
        top = np.max(np.abs(w), axis=-1, keepdims=True)
        weight = np.abs(w) / np.where(top > 0, top, 1.0)  # only the relative headroom
        wanted = step[..., None] * direction - scale[..., None] * v
        return scale[..., None] * w + dls_step(jac, weight, wanted, lam)

    dq = solve(w)
    if q is not None and limits is not None:
        lo, hi = limits
        blocked = _blocked(q, dq, lo, hi, pair)
        if blocked.any():
            dq = np.where(blocked.any(-1, keepdims=True), solve(np.where(blocked, 0.0, w)), dq)
    return cap_step(dq, max_joint_step)


def _stacked(jac: np.ndarray, gradient: np.ndarray) -> np.ndarray:
    """The hand rows (..., 3, n) with the gradient row (..., n) beneath, (..., 4, n)."""
    shape = np.broadcast_shapes(jac.shape[:-2], gradient.shape[:-1])
    hand = np.broadcast_to(jac, (*shape, *jac.shape[-2:]))
    row = np.broadcast_to(gradient, (*shape, gradient.shape[-1]))[..., None, :]
    return np.concatenate([hand, row], axis=-2)


def held_increment(
    jac: np.ndarray,
    gradient: np.ndarray,
    weight: np.ndarray,
    direction: np.ndarray,
    step_m,
    damping: float = 0.02,
    max_joint_step: float = 0.15,
    ratio_change=0.0,
    q: np.ndarray | None = None,
    limits: tuple[np.ndarray, np.ndarray] | None = None,
    pair: np.ndarray | None = None,
) -> np.ndarray:
    """Joint increments dθ [rad] that move the hand ``step_m`` [m] along ``direction`` while
    the most stressed joint's ratio changes by ``ratio_change`` [-] to first order
    (``gradient · dθ = ratio_change``; 0 holds it).

    Weighted damped least squares on the hand rows of ``jac`` [m/rad] stacked with the ratio
    ``gradient`` [1/rad] (..., n); ``weight`` (..., n) says which joints may move and how
    freely. With ``q`` and ``limits`` given, joints on a limit that the step would push past
    it are frozen (with ``pair``, their whole pair) and the step re-solved without them. No
    joint moves more than ``max_joint_step`` [rad].
    """
    step = np.asarray(step_m, dtype=float)
    step = np.broadcast_to(step, np.broadcast_shapes(step.shape, direction.shape[:-1]))
    change = np.broadcast_to(np.asarray(ratio_change, dtype=float), step.shape)
    # the ratio row scaled far above the damping, so that it holds as a constraint
    norm = np.linalg.norm(gradient, axis=-1)
    scale = np.where(norm > 0, 100.0 / np.where(norm > 0, norm, 1.0), 1.0)
    task = _stacked(jac, gradient * scale[..., None])  # (..., 4, n)
    want = np.concatenate([step[..., None] * direction, (change * scale)[..., None]], axis=-1)
    top = np.max(np.abs(weight), axis=-1, keepdims=True)
    free = np.abs(weight) / np.where(top > 0, top, 1.0)
    lam = np.full(step.shape, damping)
    dq = dls_step(task, free, want, lam)
    if q is not None and limits is not None:
        lo, hi = limits
        blocked = _blocked(q, dq, lo, hi, pair)
        if blocked.any():
            dq = dls_step(task, np.where(blocked, 0.0, free), want, lam)
    return cap_step(dq, max_joint_step)
