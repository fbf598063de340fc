"""Batched forward kinematics, Jacobians and balance of a :class:`~sgm.body.Body`.

Every function accepts joint angles ``q`` of shape (..., n); the leading axes broadcast against
``body.batch_shape``. Spatial vectors used internally are expressed in the world frame about
the world origin, ordered (linear; angular) for motions and (force; moment) for forces.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from sass.strength import G
from sgm.body import Body

__all__ = [
    "Balance",
    "Frames",
    "balance",
    "center_of_mass",
    "centre_of_pressure_x",
    "forward_kinematics",
    "jacobian",
    "jdot_qdot",
    "link_com_positions",
    "link_coms",
    "point_jacobian",
    "point_position",
    "world_point",
]

# A point on the body: a name from ``body.points`` or ``(link, offset (..., 3) [m])``.
PointSpec = str | tuple[int, ArrayLike]


@dataclass(frozen=True, eq=False)
class Frames:
    """World poses of all link (= joint) frames.

    Attributes
    ----------
    R : ndarray, shape (..., n, 3, 3)
        Link-to-world rotations.
    p : ndarray, shape (..., n, 3)
        World positions of the joint origins [m].
    """

    R: np.ndarray
    p: np.ndarray


@dataclass(frozen=True, eq=False)
class Balance:
    """Static balance of a posture over a base of support.

    Attributes
    ----------
    com : ndarray, shape (..., 3)
        Whole-body centre of mass [m].
    margin_m : ndarray, shape (...)
        Smallest signed distance from the static centre of pressure (the floor projection of
        the COM, moved by a held load) to the bounds of the support interval(s) [m];
        positive inside.
    balanced : ndarray of bool, shape (...)
        ``margin_m >= 0``.
    """

    com: np.ndarray
    margin_m: np.ndarray
    balanced: np.ndarray


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    # Cheaper than np.cross, which moves and broadcasts axes on every call.
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=-1)


def _matvec(a: np.ndarray, x: np.ndarray) -> np.ndarray:
    # Three broadcast products beat einsum and matmul on stacks of 3x3 matrix-vector
    # products, by 2x when one operand is broadcast (per-body data against a q batch).
    return a[..., 0] * x[..., 0, None] + a[..., 1] * x[..., 1, None] + a[..., 2] * x[..., 2, None]


def _axis_skews(body: Body) -> tuple[np.ndarray, np.ndarray]:
    """[a]x and [a]x² of every joint axis: constant per body, so computed once."""
    cached = body.__dict__.get("_axis_skews")
    if cached is None:
        k = _skew(body.axis)
        cached = (k, k @ k)
        object.__setattr__(body, "_axis_skews", cached)  # a cache, not state: Body stays frozen
    return cached


def _skew(v: np.ndarray) -> np.ndarray:
    zero = np.zeros_like(v[..., 0])
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return np.stack(
        (
            np.stack((zero, -z, y), axis=-1),
            np.stack((z, zero, -x), axis=-1),
            np.stack((-y, x, zero), axis=-1),
        ),
        axis=-2,
    )


def _joint_array(body: Body, value, name: str) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.ndim == 0 or array.shape[-1] != body.n_dof:
        raise ValueError(f"{name} must have shape (..., {body.n_dof}), got {array.shape}")
    return array


def _resolve_point(body: Body, point: PointSpec) -> tuple[int, np.ndarray]:
    if isinstance(point, str):
        try:
            return body.points[point]
        except KeyError:
            raise KeyError(f"no point named {point!r}; points are {list(body.points)}") from None
    link, offset = int(point[0]), np.asarray(point[1], dtype=float)
    if not 0 <= link < body.n_dof:
        raise IndexError(f"link {link} out of range for {body.n_dof} links")
    if offset.shape[-1:] != (3,):
        raise ValueError(f"a point offset must have shape (..., 3), got {offset.shape}")
    return link, offset


def _link_and_offset(body: Body, link: int | str, offset) -> tuple[int, np.ndarray]:
    if isinstance(link, str):
        if offset is not None:
            raise TypeError("give either a point name or a link index with an offset")
        return _resolve_point(body, link)
    return _resolve_point(body, (link, np.zeros(3) if offset is None else offset))


def forward_kinematics(body: Body, q: ArrayLike) -> Frames:
    """World poses of every link frame.

    Parameters
    ----------
    body : Body
    q : array_like, shape (..., n)
        Joint angles [rad].

    Returns
    -------
    Frames
        Rotations (..., n, 3, 3) and joint positions (..., n, 3) [m].
    """
    q = _joint_array(body, q, "q")
    batch = np.broadcast_shapes(q.shape[:-1], body.batch_shape)
    # Rodrigues: exp(theta [a]x) = 1 + sin(theta) [a]x + (1 - cos(theta)) [a]x^2.
    k, k2 = _axis_skews(body)
    local = np.eye(3) + np.sin(q)[..., None, None] * k + (1.0 - np.cos(q))[..., None, None] * k2
    R = np.empty((*batch, body.n_dof, 3, 3))
    p = np.empty((*batch, body.n_dof, 3))
    for i, parent in enumerate(body.parent):
        if parent < 0:
            R[..., i, :, :] = local[..., i, :, :]
            p[..., i, :] = body.origin[..., i, :]
        else:
            np.matmul(R[..., parent, :, :], local[..., i, :, :], out=R[..., i, :, :])
            p[..., i, :] = p[..., parent, :] + _matvec(
                R[..., parent, :, :], body.origin[..., i, :]
            )
    return Frames(R=R, p=p)


def _world_axes(body: Body, frames: Frames) -> np.ndarray:
    # A joint's rotation leaves its own axis fixed, so R_i a_i = R_parent a_i.
    return _matvec(frames.R, body.axis)


def _motion_subspace(body: Body, frames: Frames) -> np.ndarray:
    """Joint motion vectors (..., n, 6) in the world frame about the world origin."""
    z = _world_axes(body, frames)
    return np.concatenate((_cross(frames.p, z), z), axis=-1)


def _crm(v: np.ndarray, m: np.ndarray) -> np.ndarray:
    """Spatial motion cross product v x m, (linear; angular) order."""
    lin = _cross(v[..., 3:], m[..., :3]) + _cross(v[..., :3], m[..., 3:])
    return np.concatenate((lin, _cross(v[..., 3:], m[..., 3:])), axis=-1)


def _crf(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Spatial force cross product v x* f, (force; moment) order."""
    moment = _cross(v[..., 3:], f[..., 3:]) + _cross(v[..., :3], f[..., :3])
    return np.concatenate((_cross(v[..., 3:], f[..., :3]), moment), axis=-1)


def world_point(frames: Frames, link: int, offset: np.ndarray) -> np.ndarray:
    """World position of a point fixed on a link, from precomputed frames.

    Parameters
    ----------
    frames : Frames
        ``forward_kinematics(body, q)``.
    link : int
        Link index.
    offset : ndarray, shape (..., 3)
        The point in the link frame [m].

    Returns
    -------
    ndarray, shape (..., 3)
        Position [m].
    """
    return frames.p[..., link, :] + _matvec(frames.R[..., link, :, :], offset)


def point_position(body: Body, q: ArrayLike, point: PointSpec) -> np.ndarray:
    """World position of a body point.

    Parameters
    ----------
    body : Body
    q : array_like, shape (..., n)
        Joint angles [rad].
    point : str or (int, array_like (..., 3))
        A name in ``body.points`` or a link index and an offset in that link's frame [m].

    Returns
    -------
    ndarray, shape (..., 3)
        Position [m].

    Examples
    --------
    A two-link arm hanging from a shoulder 1.5 m up; a flexion of 90° about +y swings it
    to horizontal, pointing backwards (−x):

    >>> import numpy as np
    >>> from sgm.body import Body
    >>> arm = Body(
    ...     names=("shoulder", "elbow"), parent=(-1, 0), axis=[[0, 1, 0], [0, 1, 0]],
    ...     origin=[[0, 0, 1.5], [0, 0, -0.3]], mass=[2.0, 1.5],
    ...     com=[[0, 0, -0.15], [0, 0, -0.12]], inertia=np.tile(0.01 * np.eye(3), (2, 1, 1)),
    ...     lower=[-3.0, 0.0], upper=[3.0, 2.5], points={"hand": (1, [0, 0, -0.25])},
    ... )
    >>> point_position(arm, [0.0, 0.0], "hand").tolist()
    [0.0, 0.0, 0.95]
    >>> point_position(arm, [[np.pi / 2, 0.0]], "hand").round(6).tolist()
    [[-0.55, 0.0, 1.5]]
    """
    link, offset = _resolve_point(body, point)
    return world_point(forward_kinematics(body, q), link, offset)


def link_coms(body: Body, frames: Frames) -> np.ndarray:
    """World positions of the link centres of mass, from precomputed frames.

    Parameters
    ----------
    body : Body
    frames : Frames
        ``forward_kinematics(body, q)``.

    Returns
    -------
    ndarray, shape (..., n, 3)
        Positions [m]; :func:`link_com_positions` computes the frames itself.
    """
    return frames.p + _matvec(frames.R, body.com)


def link_com_positions(body: Body, q: ArrayLike) -> np.ndarray:
    """World positions of the link centres of mass, shape (..., n, 3) [m]."""
    return link_coms(body, forward_kinematics(body, q))


def center_of_mass(body: Body, q: ArrayLike) -> np.ndarray:
    """Whole-body centre of mass including the base link, shape (..., 3) [m]."""
    links = np.einsum("...n,...ni->...i", body.mass, link_com_positions(body, q))
    base = body.base_mass[..., None] * body.base_com
    total = body.total_mass
    return (links + base) / total[..., None]


def point_jacobian(
    body: Body, frames: Frames, link: int, offset: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Position of a link point and its Jacobian columns, from precomputed frames.

    Parameters
    ----------
    body : Body
    frames : Frames
        ``forward_kinematics(body, q)``.
    link : int
        Link index.
    offset : ndarray, shape (..., 3)
        The point in the link frame [m].

    Returns
    -------
    x : ndarray, shape (..., 3)
        World position of the point [m].
    linear : ndarray, shape (..., n, 3)
        Point velocity per joint rate, one row per joint [m/rad].
    angular : ndarray, shape (..., n, 3)
        Link angular velocity per joint rate [rad/rad]. Rows of joints not on the path from
        the base to ``link`` are zero in both. (:func:`jacobian` returns the transpose.)
    """
    x = world_point(frames, link, offset)
    z = _world_axes(body, frames)
    on_path = body.support[link][:, None]
    linear = np.where(on_path, _cross(z, x[..., None, :] - frames.p), 0.0)
    angular = np.where(on_path, z, 0.0)
    return x, linear, angular


def jacobian(
    body: Body,
    q: ArrayLike,
    link: int | str,
    offset: ArrayLike | None = None,
    kind: str = "linear",
) -> np.ndarray:
    """Geometric Jacobian of a body point in the world frame.

    Parameters
    ----------
    body : Body
    q : array_like, shape (..., n)
        Joint angles [rad].
    link : int or str
        Link index, or a point name from ``body.points`` (then ``offset`` must be None).
    offset : array_like, shape (..., 3), optional
        Point offset in the link frame [m]; default the link origin.
    kind : {"linear", "full"}
        ``"linear"``: (..., 3, n) point velocity per joint rate [m/rad].
        ``"full"``: (..., 6, n), rows 0-2 the linear velocity of the point and rows 3-5 the
        angular velocity of the link [rad/rad], both in world coordinates.

    Returns
    -------
    ndarray, shape (..., 3, n) or (..., 6, n)
        Columns of joints not on the path from the base to ``link`` are zero.
    """
    if kind not in ("linear", "full"):
        raise ValueError(f"kind must be 'linear' or 'full', got {kind!r}")
    link, offset = _link_and_offset(body, link, offset)
    _, linear, angular = point_jacobian(body, forward_kinematics(body, q), link, offset)
    columns = linear if kind == "linear" else np.concatenate((linear, angular), axis=-1)
    return np.swapaxes(columns, -1, -2)


def jdot_qdot(
    body: Body,
    q: ArrayLike,
    qdot: ArrayLike,
    link: int | str,
    offset: ArrayLike | None = None,
    kind: str = "linear",
) -> np.ndarray:
    """Velocity-product acceleration ``dJ/dt qdot`` of a body point (its acceleration at qddot=0).

    This is the classical acceleration (second time derivative of the point position), not
    the spatial acceleration.

    Parameters
    ----------
    body : Body
    q, qdot : array_like, shape (..., n)
        Joint angles [rad] and rates [rad/s].
    link, offset, kind
        As in :func:`jacobian`.

    Returns
    -------
    ndarray, shape (..., 3) or (..., 6)
        Linear acceleration [m/s^2], followed for ``kind="full"`` by the angular
        acceleration [rad/s^2], in world coordinates.
    """
    if kind not in ("linear", "full"):
        raise ValueError(f"kind must be 'linear' or 'full', got {kind!r}")
    link, offset = _link_and_offset(body, link, offset)
    qdot = _joint_array(body, qdot, "qdot")
    frames = forward_kinematics(body, q)
    x = world_point(frames, link, offset)
    path = body.support[link].astype(float)
    s_qdot = _motion_subspace(body, frames) * qdot[..., None]
    # Only joints on the path contribute; each joint's own velocity v_j enters v_j x S_j qdot_j.
    v_links = body.support.astype(float) @ s_qdot
    v = np.einsum("j,...ja->...a", path, s_qdot)
    a = np.einsum("j,...ja->...a", path, _crm(v_links, s_qdot))
    omega, omega_dot = v[..., 3:], a[..., 3:]
    x_dot = v[..., :3] + _cross(omega, x)
    linear = a[..., :3] + _cross(omega_dot, x) + _cross(omega, x_dot)
    return linear if kind == "linear" else np.concatenate((linear, omega_dot), axis=-1)


def centre_of_pressure_x(
    com_x: ArrayLike, body_weight_N: ArrayLike, load_N: ArrayLike = 0.0, load_x: ArrayLike = 0.0
) -> np.ndarray:
    """Where the floor's reaction acts in a static posture, x [m]: the body's weight at its
    centre of mass ``com_x`` and a load's weight ``load_N`` [N] hanging at ``load_x`` [m]
    (the hands) balanced about the floor, (W·x_com + F·x_load) / (W + F). A load held in
    front moves it forward: the body must lean back to keep it over the feet."""
    w, f = np.asarray(body_weight_N, dtype=float), np.asarray(load_N, dtype=float)
    return (w * np.asarray(com_x) + f * np.asarray(load_x)) / (w + f)


def balance(
    body: Body,
    q: ArrayLike,
    support_x: tuple[ArrayLike, ArrayLike],
    support_y: tuple[ArrayLike, ArrayLike] | None = None,
    load_N: ArrayLike = 0.0,
    load_x: ArrayLike = 0.0,
) -> Balance:
    """Whether the static centre of pressure (the floor projection of the COM, moved by a
    held load: :func:`centre_of_pressure_x`) lies inside a base of support.

    Parameters
    ----------
    body : Body
    q : array_like, shape (..., n)
        Joint angles [rad].
    support_x : (lower, upper), floats or arrays (...)
        Base-of-support interval along x, e.g. (heel, toe) [m]; may differ per member.
    support_y : (lower, upper), optional
        Interval along y [m]; unbounded when omitted (sagittal analysis).
    load_N, load_x : float or array (...), optional
        Weight of a held load [N] and the x of the hands holding it [m].

    Returns
    -------
    Balance
    """
    com = center_of_mass(body, q)
    weight = G * body.total_mass
    x = centre_of_pressure_x(com[..., 0], weight, load_N, load_x)
    lo, hi = support_x
    margin = np.minimum(x - lo, hi - x)
    if support_y is not None:
        lo, hi = support_y
        margin = np.minimum(margin, np.minimum(com[..., 1] - lo, hi - com[..., 1]))
    return Balance(com=com, margin_m=margin, balanced=margin >= 0)
