"""The condition monitor (§6.1): the state of the body at a posture, for every batch member.

Torques and strength come from the same path as ``sgm body torques``
(:func:`sgm.posture.required_torques`, :meth:`sgm.figure.Figure.strength`), so a planner step
and a posture assessment agree by construction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sass.strength import G

from ..figure import Figure, JointStrengths
from ..kinematics import (
    centre_of_pressure_x,
    forward_kinematics,
    link_coms,
    point_jacobian,
    world_point,
)
from ..motion import ratios
from ..posture import required_torques, resisting, seat_force

__all__ = ["STRATEGIES", "Condition", "condition", "hand_point"]

# Strategy codes, in the order of increasing discomfort (§7). The fourth family: a step that
# activates joints (``added_joints``, no motion), Recoil of only those joints (eq. 22-23) and
# a short Jerk within τmax (sgm.planner.added).
STRATEGIES = ("available_torque", "reducing_moment", "pull_back", "added_joints", "recoil", "jerk")
AVAILABLE_TORQUE, REDUCING_MOMENT, PULL_BACK, ADDED_JOINTS, RECOIL, JERK = range(6)


@dataclass(frozen=True, eq=False)
class Condition:
    """The body's state at one posture, arrays over the batch (...).

    Attributes
    ----------
    hand, jac
        End-effector position (mean of the effector points) [m], (..., 3), and its Jacobian
        [m/rad], (..., 3, n).
    load_N, seat_N
        The load and the seat force at this posture [N].
    tau
        Required actuator torque [N·m], (..., n).
    strength
        τmax, mean and SD of both muscle groups, (..., n, 2).
    tau_max
        τmax of the group that must act (chosen by the sign of ``tau``) [N·m], (..., n).
    ratio, comfort
        r = |τ|/τmax per joint, and the comfort, max r over the body (§4) [-].
    locked
        Stress-locked joints: r ≥ stress_lock · cl (A.2.2).
    margin_m
        Balance: how far the static centre of pressure (the centre of mass, moved forward by
        the load in the hands: :func:`~sgm.kinematics.centre_of_pressure_x`) lies inside the
        feet [m] (< 0: outside).
    """

    hand: np.ndarray
    jac: np.ndarray
    load_N: np.ndarray
    seat_N: np.ndarray
    tau: np.ndarray
    strength: JointStrengths
    tau_max: np.ndarray
    ratio: np.ndarray
    comfort: np.ndarray
    locked: np.ndarray
    margin_m: np.ndarray

    @property
    def limiting(self) -> np.ndarray:
        """Index of the joint with the highest ratio, (...)."""
        return np.argmax(self.ratio, axis=-1)


def hand_point(
    fig: Figure, q, effectors: tuple[str, ...], frames=None
) -> tuple[np.ndarray, np.ndarray]:
    """Mean position [m] (..., 3) and mean linear Jacobian [m/rad] (..., 3, n) of the points,
    from one forward-kinematics pass (``frames``, if already computed)."""
    frames = forward_kinematics(fig.body, q) if frames is None else frames
    xs, jacs = [], []
    for e in effectors:
        link, offset = fig.body.points[e]
        x, linear, _ = point_jacobian(fig.body, frames, link, offset)
        xs.append(x)
        jacs.append(np.swapaxes(linear, -1, -2))
    return np.mean(xs, axis=0), np.mean(jacs, axis=0)


def condition(
    fig: Figure,
    q,
    load_N,
    *,
    comfort_level,
    stress_lock: float,
    effectors: tuple[str, ...],
    seat_N=None,
    seat_contact_m: float = 1e-3,
    with_jacobian: bool = True,
) -> Condition:
    """Monitor the body at posture ``q`` [rad] (..., n) under the weight ``load_N`` [N].

    The required torques are static (gravity of the segments, unless ``fig.segment_weight``
    is False, and the load through Jᵀ); the rate control process adds the inertial terms in
    dynamic mode. A seated figure's seat
    force is solved here (:func:`sgm.posture.seat_force`) unless ``seat_N`` is given.
    """
    q = np.asarray(q, dtype=float)
    load = np.asarray(load_N, dtype=float)
    body = fig.body
    frames = forward_kinematics(body, q)  # one kinematics pass serves everything below
    if seat_N is None:
        batch = np.broadcast_shapes(q.shape[:-1], body.batch_shape, load.shape)
        seat_N = (
            seat_force(fig, q, load, seat_contact_m, frames)
            if fig.seat is not None
            else np.zeros(batch)
        )
    tau = required_torques(fig, q, load, seat_N, frames=frames)
    strength = fig.strength(q)
    tau_max = resisting(strength.tau_max, tau)
    r = ratios(tau, tau_max)
    if with_jacobian:
        hand, jac = hand_point(fig, q, effectors, frames)
    else:
        hand = np.mean([world_point(frames, *body.points[e]) for e in effectors], axis=0)
        jac = np.zeros((*hand.shape, body.n_dof))
    links = np.einsum("...n,...ni->...i", body.mass, link_coms(body, frames))
    mass = body.total_mass
    com = (links + body.base_mass[..., None] * body.base_com) / mass[..., None]
    weight = G * mass
    x = centre_of_pressure_x(com[..., 0], weight, load, hand[..., 0])
    lo, hi = fig.support_x[..., 0], fig.support_x[..., 1]
    margin = np.minimum(x - lo, hi - x)
    cl = np.asarray(comfort_level, dtype=float)
    return Condition(
        hand=hand,
        jac=jac,
        load_N=np.broadcast_to(load, tau.shape[:-1]),
        seat_N=np.broadcast_to(seat_N, tau.shape[:-1]),
        tau=tau,
        strength=strength,
        tau_max=tau_max,
        ratio=r,
        comfort=r.max(axis=-1),
        locked=r >= stress_lock * cl[..., None],
        margin_m=margin,
    )
