"""The path planning scheme (§6.2): hand direction from w (eq. 1-2), the perceived-exertion
cone, and the joint increments that realise the direction."""

from __future__ import annotations

import numpy as np

from ..ik import dls_step

__all__ = ["cone_half_angle", "hand_direction", "joint_increment", "project_to_cone"]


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


def joint_increment(
    jac: np.ndarray,
    w: np.ndarray,
    direction: np.ndarray,
    step_m,
    damping: float = 0.02,
    max_joint_step: float = 0.15,
) -> np.ndarray:
    """Joint increments dθ [rad] that move the hand ``step_m`` [m] along ``direction``.

    dθ follows w itself (the headroom is proportional to dθ, eq. 2), scaled to the step, plus
    the smallest correction, weighted by |w|, that turns J dθ onto the planned direction
    (damped least squares, :func:`sgm.ik.dls_step`). Joints with w = 0 (stress-locked,
    inactive) do not move. No joint moves more than ``max_joint_step`` [rad] in one step.
    """
    step = np.asarray(step_m, dtype=float)
    v = np.einsum("...ij,...j->...i", jac, w)
    vlen = np.linalg.norm(v, axis=-1)
    scale = step / np.where(vlen > 1e-12, vlen, np.inf)
    base = scale[..., None] * w
    wanted = step[..., None] * direction - scale[..., None] * v
    dq = base + dls_step(jac, np.abs(w), wanted, np.full(step.shape, damping))
    biggest = np.max(np.abs(dq), axis=-1, keepdims=True)
    return dq * np.minimum(1.0, max_joint_step / np.where(biggest > 0, biggest, 1.0))
