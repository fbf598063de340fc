"""The motion strategies (§7, Appendix A.2-A.3), one function per family.

Each returns joint weights ``w`` (n per member) or a joint increment, for the path planning
scheme. Added Joints, Recoil and Jerk (eq. 22-23) is the fourth family: the condition monitor
reserves its code, and it is planned for the next issue.
"""

from __future__ import annotations

import numpy as np

from ..figure import Figure
from ..posture import required_torques, resisting
from .monitor import Condition

__all__ = [
    "available_torque",
    "most_stressed",
    "pull_back",
    "ratio_gradient",
    "reducing_moment",
    "virtual_displacements",
]


def _unit_max(x: np.ndarray) -> np.ndarray:
    """x / max|x| over the joints (0 where all are 0)."""
    m = np.max(np.abs(x), axis=-1, keepdims=True)
    return np.where(m > 0, x / np.where(m > 0, m, 1.0), 0.0)


def available_torque(
    cond: Condition, goal_dir: np.ndarray, active: np.ndarray, sign: str = "goal"
) -> np.ndarray:
    """w1 (eq. 16) with the stress lock of A.2.2.

    ``w1_i = (τmax_i − |τ_i|) / max_n τmax_n``: the joint with more torque available moves
    more. Stress-locked and inactive joints get 0. The paper gives the size of w1, not its
    sign; ``sign="goal"`` (default) moves each joint the way that brings the hand towards the
    goal (the sign of (Jᵀ ĝ)_i); ``sign`` is kept as the place for other readings.
    """
    avail = np.maximum(cond.tau_max - np.abs(cond.tau), 0.0)
    top = np.max(cond.tau_max, axis=-1, keepdims=True)
    w = avail / np.where(top > 0, top, 1.0)
    if sign == "goal":
        direction = np.sign(np.einsum("...ij,...i->...j", cond.jac, goal_dir))
    else:
        raise ValueError(f"w1 sign {sign!r}; expected 'goal'")
    return np.where(active & ~cond.locked, w * direction, 0.0)


def _perturbed(q: np.ndarray, delta: np.ndarray, lower, upper) -> np.ndarray:
    """Postures (2, n, ..., n): q with joint i moved by +delta_i (row 0) or −delta_i (row 1),
    clipped to the joint limits."""
    n = q.shape[-1]
    eye = np.eye(n)
    step = delta[..., None, :] * eye  # (..., n, n): row i moves joint i
    plus = np.clip(q[..., None, :] + step, lower, upper)
    minus = np.clip(q[..., None, :] - step, lower, upper)
    # move the perturbation axis to the front so that it broadcasts against the body batch
    return np.moveaxis(np.stack([plus, minus]), -2, 1)


def most_stressed(cond: Condition, active: np.ndarray) -> np.ndarray:
    """Index of the active joint with the highest ratio, (...)."""
    return np.argmax(np.where(active, cond.ratio, -1.0), axis=-1)


def virtual_displacements(
    fig: Figure, q: np.ndarray, cond: Condition, delta_rad: float
) -> tuple[np.ndarray, np.ndarray]:
    """The virtual displacements of eq. 18: postures (2, n, ..., n) with joint i moved by
    ±δ [rad] (clipped to its limits) and their static torques [N·m] (2, n, ..., n) under the
    condition's load and seat force."""
    pq = _perturbed(q, np.full(q.shape, delta_rad), fig.body.lower, fig.body.upper)
    return pq, required_torques(fig, pq, cond.load_N, cond.seat_N)


def reducing_moment(
    fig: Figure,
    q: np.ndarray,
    cond: Condition,
    active: np.ndarray,
    delta_rad: float,
    measure: str = "own",
    displaced: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """w2 (eq. 17-19): move the joints whose own moment a small displacement reduces most.

    For each joint i and each sign, τ_dθi = τ(θ ± δθ_i) (eq. 18, with the whole static
    torque: segments included, as the paper's τ_static of eq. 17 generalised to a body with
    mass, unless ``fig.segment_weight`` is False, which is eq. 17 itself), and
    τ_dif,i = |τ_static,i| − |τ_dθi,i|. The sign with the larger reduction is kept:
    ``w2_i = ± τ_dif,i / max_n τ_dif,n`` (eq. 19); joints no displacement relieves get 0. All
    active joints are investigated (the paper names those proximal to the locked joint).

    ``measure="limiting"`` instead scores each displacement by how much it lowers the ratio
    of the most stressed joint (the moment of the stress-locked joint, reduced by any joint).
    ``displaced``, :func:`virtual_displacements` at this posture, saves computing them.
    """
    _, tau = displaced or virtual_displacements(fig, q, cond, delta_rad)
    if measure == "own":
        own = np.diagonal(np.moveaxis(tau, 1, -2), axis1=-2, axis2=-1)  # (2, ..., n)
        dif = np.abs(cond.tau) - np.abs(own)
    elif measure == "limiting":
        worst = most_stressed(cond, active)
        pick = np.broadcast_to(worst[None, None, ..., None], (*tau.shape[:-1], 1))
        t_worst = np.take_along_axis(tau, pick, -1)[..., 0]  # (2, n, ...)
        now = np.take_along_axis(cond.tau, worst[..., None], -1)[..., 0]
        tmax = np.take_along_axis(cond.tau_max, worst[..., None], -1)[..., 0]
        dif = np.moveaxis((np.abs(now) - np.abs(t_worst)) / np.maximum(tmax, 1e-9), 1, -1)
    else:
        raise ValueError(f"reducing-moment measure {measure!r}; expected 'own' or 'limiting'")
    best = np.argmax(dif, axis=0)  # 0: +δ, 1: −δ
    size = np.max(dif, axis=0)
    w = np.where(best == 0, 1.0, -1.0) * np.maximum(size, 0.0)
    return _unit_max(np.where(active, w, 0.0))


def ratio_gradient(
    fig: Figure,
    q: np.ndarray,
    cond: Condition,
    active: np.ndarray,
    delta_rad: float,
    displaced: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """Gradient [1/rad] (..., n) of the most stressed active joint's ratio r = |τ|/τmax, by
    the virtual displacements ±δθ_i of eq. 18 with both τ and τmax recomputed (central
    differences; one-sided at a joint limit); inactive joints get 0. ``displaced``, as for
    :func:`reducing_moment`, saves computing the displacements again."""
    pq, tau = displaced or virtual_displacements(fig, q, cond, delta_rad)
    r = np.abs(tau) / np.maximum(resisting(fig.tau_max(pq), tau), 1e-9)
    worst = most_stressed(cond, active)
    pick = np.broadcast_to(worst[None, None, ..., None], (*r.shape[:-1], 1))
    r_worst = np.moveaxis(np.take_along_axis(r, pick, -1)[..., 0], 1, -1)  # (2, ..., n)
    moved = np.diagonal(pq - q, axis1=1, axis2=-1)  # (2, ..., n): +δ and −δ, as clipped
    span = moved[0] - moved[1]
    grad = np.where(span > 0, (r_worst[0] - r_worst[1]) / np.where(span > 0, span, 1.0), 0.0)
    return np.where(active, grad, 0.0)


def pull_back(
    fig: Figure,
    q: np.ndarray,
    cond: Condition,
    active: np.ndarray,
    step_rad: float,
    effector_links: tuple[int, ...],
) -> tuple[np.ndarray, np.ndarray]:
    """Pull Back (eq. 20-21): joint increments that raise the ultimate available torque.

    The weak joints run from the most stressed active joint to the end effector. Beginning
    with the most stressed, each weak joint tries ±δθ_i and takes the sign that improves its
    ultimate available torque τu = τmax(θ ± δθ_i) − |τ(θ ± δθ_i)| (eq. 20-21) over the current
    value; the next joint towards the end effector does the same from the displaced posture.
    δθ_i = ``step_rad`` · r_i / r_max, so the most stressed joint moves most (A.3.1).

    Returns
    -------
    dq, weak
        Joint increments [rad] (..., n) and the weak-joint mask (..., n).
    """
    body = fig.body
    r = np.where(active, np.minimum(cond.ratio, 1e3), -1.0)
    worst = np.argmax(r, axis=-1)
    path = np.any(body.support[list(effector_links)], axis=0)  # joints on a path to an effector
    below = body.support[:, worst]  # (n, ...): joint j lies at or beyond the worst joint
    weak = active & path & np.moveaxis(below, 0, -1)
    r_max = np.take_along_axis(r, worst[..., None], -1)
    size = step_rad * np.clip(r / np.where(r_max > 0, r_max, 1.0), 0.0, 1.0)
    qd = np.array(q, dtype=float)
    eye = np.eye(q.shape[-1])
    for j in range(q.shape[-1]):  # topological order: parents precede children
        if not weak[..., j].any():
            continue
        step = size[..., j, None] * eye[j]
        trial = np.stack([qd, qd + step, qd - step])  # (3, ..., n)
        trial = np.clip(trial, body.lower, body.upper)
        tau = required_torques(fig, trial, cond.load_N, cond.seat_N)
        tmax = resisting(fig.tau_max(trial), tau)
        ultimate = tmax[..., j] - np.abs(tau[..., j])  # (3, ...)
        pick = np.argmax(ultimate, axis=0)  # 0 keeps the joint where it is
        moved = np.take_along_axis(trial, pick[None, ..., None], 0)[0]
        qd = np.where(weak[..., j, None], moved, qd)
    return qd - q, weak
