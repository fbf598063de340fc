"""Static assessment of a posture: required torques against strength, as 3DSSPP reports it.

For each joint: the torque the actuators must produce to hold the posture (gravity of the
segments and the load, ``g(q) − Jᵀ F``; g = 0 for a figure without ``segment_weight``, the
paper's eq. 17), the muscle group that must act (from the torque's
sign), that group's τmax at this posture (own and neighbour angles, the agent's scaling,
handedness and fatigue, times the number of limbs the joint stands for), the ratio, and the
percent of the agent's sex capable of it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from sass.agent import percent_capable

from .dynamics import GRAVITY, holding_torques_at, inverse_dynamics
from .figure import Figure
from .kinematics import balance, forward_kinematics, point_position, world_point

UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class PostureAssessment:
    """Per-joint results (arrays (..., n)) and whole-body results for one posture.

    Attributes
    ----------
    joints, strength_dofs
        The names of the figure's joints and the strength-database DOF of each.
    tau
        Required joint torque [N·m], in each DOF's sign convention.
    group
        Database index of the resisting muscle group of each joint, (..., n);
        :attr:`group_names` gives the names.
    tau_max
        τmax of that group [N·m]. ratio = |tau| / tau_max [-].
    percent_capable
        Share of the agent's sex whose strength exceeds the requirement [%].
    hand_position, com
        End-effector (mean of the load points) and whole-body COM positions [m].
    balanced, margin_m
        Whether the static centre of pressure (the COM, moved by the load in the hands:
        :func:`sgm.kinematics.centre_of_pressure_x`) lies inside the feet (or the seat
        carries weight), and its margin inside the feet [m].
    seat_force_N
        Vertical force the seat carries [N] (0 when there is no seat or after lift-off).
    extrapolated
        True where an angle (own or neighbour) lay outside the angles the strength source
        measured, so τmax was extrapolated (docs/sass.md).
    outside_rom
        True where the joint's angle lay outside its range of motion (a posture error).
    """

    figure: str
    joints: tuple[str, ...]
    strength_dofs: tuple[str, ...]
    tau: np.ndarray
    group: np.ndarray
    group_names_db: tuple[str, ...]
    tau_max: np.ndarray
    ratio: np.ndarray
    percent_capable: np.ndarray
    hand_position: np.ndarray
    com: np.ndarray
    balanced: np.ndarray
    margin_m: np.ndarray
    seat_force_N: np.ndarray
    extrapolated: np.ndarray
    outside_rom: np.ndarray

    @property
    def group_names(self) -> np.ndarray:
        """Names of the resisting muscle groups, (..., n)."""
        return np.array(self.group_names_db)[self.group]

    @property
    def clamped(self) -> np.ndarray:
        """``extrapolated | outside_rom``."""
        return self.extrapolated | self.outside_rom

    def worst_ratio(self) -> dict[str, np.ndarray]:
        """Per strength DOF, the worse of its joints' ratios (the two arms of a two-handed
        figure are evaluated separately; the weaker side decides)."""
        out: dict[str, np.ndarray] = {}
        for i, dof in enumerate(self.strength_dofs):
            r = self.ratio[..., i]
            out[dof] = np.maximum(out[dof], r) if dof in out else r
        return out


class JointStrength(NamedTuple):
    """Per joint (..., n): τmax, population mean and SD [N·m] of the group resisting the
    required torque, that group's index in the database, and whether its value was
    extrapolated or its angle lay outside the range of motion."""

    tau_max: np.ndarray
    mean: np.ndarray
    sd: np.ndarray
    group: np.ndarray
    extrapolated: np.ndarray
    outside_rom: np.ndarray


def resisting(both: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Pick, per joint, the column of a (..., n, 2) array that belongs to the muscle group
    producing ``tau`` (column 1 for τ ≥ 0, column 0 for τ < 0)."""
    tau = np.asarray(tau)
    both = np.broadcast_to(both, (*np.broadcast_shapes(both.shape[:-1], tau.shape), 2))
    return np.where(tau >= 0, both[..., 1], both[..., 0])


def joint_strength(fig: Figure, q: np.ndarray, tau: np.ndarray, qdot=None) -> JointStrength:
    """Strength of the group resisting ``tau`` (chosen by its sign) at each joint."""
    s = fig.strength(q, qdot)
    return JointStrength(
        *(resisting(a, tau) for a in (s.tau_max, s.mean, s.sd)),
        resisting(fig.group_index, tau),
        *(resisting(a, tau) for a in (s.extrapolated, s.outside_rom)),
    )


def required_torques(
    fig: Figure, q: np.ndarray, load_N=0.0, seat_force_N=0.0, qdot=None, qddot=None, frames=None
) -> np.ndarray:
    """Actuator torques [N·m]: ``M q̈ + C q̇ + g(q) − Σ Jᵀ F`` for a weight ``load_N`` [N]
    shared by the end effectors and an upward seat force [N] at the seat point.

    ``g(q)``, the segments' weight, is 0 when ``fig.segment_weight`` is False (the paper's
    eq. 4 and 17, where only the force trajectory F loads the joints).

    With ``qdot`` and ``qddot`` [rad/s, rad/s²] omitted (zero) this is the static torque;
    ``frames`` (``forward_kinematics(fig.body, q)``), if given, saves a kinematics pass.
    """
    body = fig.body
    q = np.asarray(q, dtype=float)
    share = np.asarray(load_N, dtype=float) / len(fig.end_effectors)
    f_ext = [(e, -share[..., None] * UP) for e in fig.end_effectors]
    if fig.seat is not None:
        f_ext.append((fig.seat, np.asarray(seat_force_N, dtype=float)[..., None] * UP))
    gravity = GRAVITY if fig.segment_weight else (0.0, 0.0, 0.0)
    if qdot is None and qddot is None:
        frames = forward_kinematics(body, q) if frames is None else frames
        return holding_torques_at(body, frames, gravity, f_ext=f_ext)
    zero = np.zeros(np.broadcast_shapes(q.shape, (*body.batch_shape, body.n_dof)))
    qdot = zero if qdot is None else qdot
    qddot = zero if qddot is None else qddot
    return inverse_dynamics(body, q, qdot, qddot, gravity, f_ext=f_ext)


def seat_force(
    fig: Figure, q: np.ndarray, load_N=0.0, contact_m: float = 1e-3, frames=None
) -> np.ndarray:
    """The upward seat force [N] that best relieves the joints, between 0 and the weight
    that loads the body: the body's and the load's (the load's alone without
    ``fig.segment_weight``).

    Feet and seat together make the seated figure statically indeterminate; while the seat
    point touches the seat surface (within ``contact_m`` [m], 1 mm by default) we take the
    seat force that minimises Σ(τᵢ/τmaxᵢ)² (a modelling choice: people share load to stay
    comfortable). Once the seat point has risen off the seat (lift-off) the force is 0.
    """
    frames = forward_kinematics(fig.body, q) if frames is None else frames
    tau0 = required_torques(fig, q, load_N, 0.0, frames=frames)
    a = tau0 - required_torques(fig, q, load_N, 1.0, frames=frames)  # τ(F) = τ0 − F·a
    w = 1.0 / np.maximum(resisting(fig.tau_max(q), tau0), 1e-6) ** 2
    f = np.sum(w * tau0 * a, -1) / np.maximum(np.sum(w * a * a, -1), 1e-12)
    # the feet must still push down, not pull: at most the weight that loads the body
    body_weight = -GRAVITY[2] * fig.body.total_mass
    weight = (body_weight if fig.segment_weight else 0.0) + np.asarray(load_N)
    link, offset = fig.body.points[fig.seat]
    gap = world_point(frames, link, offset)[..., 2] - fig.seat_height_m
    touching = gap <= contact_m
    return np.where(touching, np.clip(f, 0.0, weight), 0.0)


def assess_posture(fig: Figure, q, load_N: float | np.ndarray = 0.0) -> PostureAssessment:
    """Required torques, strength, ratios, percent capable and balance at posture ``q`` [rad].

    ``load_N`` is the weight [N] hanging from the end effector(s), shared equally.
    """
    q = np.asarray(q, dtype=float)
    load = np.asarray(load_N, dtype=float)
    batch = np.broadcast_shapes(q.shape[:-1], fig.body.batch_shape, load.shape)
    seat = seat_force(fig, q, load) if fig.seat is not None else np.zeros(batch)
    tau = required_torques(fig, q, load, seat)
    tau_max, mean, sd, group, extrapolated, outside_rom = joint_strength(fig, q, tau)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(tau_max > 0, np.abs(tau) / tau_max, np.inf)
    ratio = np.where(tau == 0, 0.0, ratio)  # nothing required: no strain even without strength
    hand = np.mean([point_position(fig.body, q, e) for e in fig.end_effectors], axis=0)
    support = (fig.support_x[..., 0], fig.support_x[..., 1])
    bal = balance(fig.body, q, support, load_N=load, load_x=hand[..., 0])
    return PostureAssessment(
        figure=fig.name,
        joints=fig.joint_names,
        tau=tau,
        group=group,
        group_names_db=tuple(g.name for g in fig.agent.db.groups),
        strength_dofs=tuple(j.strength_dof for j in fig.joints),
        tau_max=tau_max,
        ratio=ratio,
        # the distribution sample_population draws (skewed for curve groups), issue 16 item 8
        percent_capable=percent_capable(
            tau, mean, sd, db=fig.agent.db, sex=np.asarray(fig.agent.sex)[..., None], group=group
        ),
        hand_position=hand,
        com=bal.com,
        balanced=bal.balanced | (seat > 0),
        margin_m=bal.margin_m,
        seat_force_N=seat,
        extrapolated=extrapolated,
        outside_rom=outside_rom,
    )
