"""Rigid multibody description of a figure: a kinematic tree of revolute joints.

Conventions (shared by every module of :mod:`sgm`): SI units and radians; world origin on
the floor, x anterior, y left, z up. At ``q = 0`` every link frame is aligned with the world,
so joint axes and offsets are given in world directions for the zero posture. Joint ``i``
rotates link ``i`` relative to link ``parent[i]`` (or to the fixed base link, the foot, when
``parent[i] == -1``) and its frame is the frame of link ``i``.

All geometric and inertial arrays may carry leading batch axes (different bodies sharing one
topology); they broadcast against each other and against the batch axes of ``q``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

__all__ = ["Body"]

_UNIT_TOL = 1e-9
_SYM_TOL = 1e-9


def _frozen(value) -> np.ndarray:
    array = np.array(value, dtype=float)  # always a private copy
    array.setflags(write=False)
    return array


def _check_trailing(name: str, array: np.ndarray, trailing: tuple[int, ...]) -> tuple:
    k = len(trailing)
    if array.ndim < k or array.shape[array.ndim - k :] != trailing:
        raise ValueError(
            f"{name} must have shape (..., {', '.join(map(str, trailing))}), got {array.shape}"
        )
    return array.shape[: array.ndim - k]


@dataclass(frozen=True, eq=False)
class Body:
    """A fixed-base tree of 1-DOF revolute joints.

    Parameters
    ----------
    names : tuple of str, length n
        Joint names; link ``i`` is the link moved by joint ``i``.
    parent : tuple of int, length n
        Parent joint of each joint, ``-1`` for joints on the base; parents precede children.
    axis : array_like, shape (n, 3)
        Unit rotation axes in the parent frame (equal to the world frame at ``q = 0``).
        Positive angles rotate counter-clockwise about the axis (right-hand rule).
    origin : array_like, shape (..., n, 3)
        Joint position in the parent link frame at ``q = 0`` [m]; world frame for roots.
    mass : array_like, shape (..., n)
        Link masses [kg], positive.
    com : array_like, shape (..., n, 3)
        Link centres of mass in the link frame [m].
    inertia : array_like, shape (..., n, 3, 3)
        Link inertia tensors about the link COM, in the link frame [kg m^2], SPD.
    lower, upper : array_like, shape (n,)
        Finite joint limits [rad].
    points : mapping of str to (int, array_like (..., 3)), optional
        Named points (hands, head, contacts): link index and offset in that link's frame [m].
    base_mass : array_like, shape (...), optional
        Mass of the fixed base link (the foot) [kg], non-negative; only used for the COM.
    base_com : array_like, shape (..., 3), optional
        Base-link COM in world coordinates [m].

    Attributes
    ----------
    support : ndarray of bool, shape (n, n)
        ``support[i, j]`` is True when joint ``j`` lies on the path from the base to link
        ``i`` (``i`` included); its transpose selects each joint's subtree.
    """

    names: tuple[str, ...]
    parent: tuple[int, ...]
    axis: np.ndarray
    origin: np.ndarray
    mass: np.ndarray
    com: np.ndarray
    inertia: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    points: Mapping[str, tuple[int, np.ndarray]] = field(default_factory=dict)
    base_mass: np.ndarray = 0.0
    base_com: np.ndarray = (0.0, 0.0, 0.0)
    support: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        names, parent = _check_topology(self.names, self.parent)
        n = len(names)
        axis = _check_axes(self.axis, names)
        origin, mass, com, inertia, base_mass, base_com, shapes = _check_inertial(
            n, self.origin, self.mass, self.com, self.inertia, self.base_mass, self.base_com
        )
        lower, upper = _check_limits(self.lower, self.upper, names)
        points = _check_points(self.points, n, shapes)
        try:
            np.broadcast_shapes(*shapes)
        except ValueError:
            raise ValueError(
                f"batch shapes of the body arrays do not broadcast: {shapes}"
            ) from None

        for name, value in [
            ("names", names),
            ("parent", parent),
            ("axis", axis),
            ("origin", origin),
            ("mass", mass),
            ("com", com),
            ("inertia", inertia),
            ("lower", lower),
            ("upper", upper),
            ("points", MappingProxyType(points)),
            ("base_mass", base_mass),
            ("base_com", base_com),
            ("support", _support(parent)),
        ]:
            object.__setattr__(self, name, value)

    def __reduce__(self):
        # rebuilt (and checked) from its definition: the read-only points view does not pickle
        args = (self.names, self.parent, self.axis, self.origin, self.mass, self.com)
        rest = (self.inertia, self.lower, self.upper, dict(self.points))
        return (type(self), (*args, *rest, self.base_mass, self.base_com))

    @property
    def n_dof(self) -> int:
        """Number of joints (degrees of freedom)."""
        return len(self.names)

    @property
    def total_mass(self) -> np.ndarray:
        """The whole body's mass [kg] (batch shape): the links and the base."""
        return self.mass.sum(axis=-1) + self.base_mass

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Broadcast shape of the leading (per-body) axes of all arrays."""
        return np.broadcast_shapes(
            self.origin.shape[:-2],
            self.mass.shape[:-1],
            self.com.shape[:-2],
            self.inertia.shape[:-3],
            self.base_mass.shape,
            self.base_com.shape[:-1],
            *(offset.shape[:-1] for _, offset in self.points.values()),
        )

    def index(self, name: str) -> int:
        """Position of the joint called ``name``."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no joint named {name!r}; joints are {self.names}") from None

    def take(self, index, batch_shape: tuple[int, ...] | None = None) -> Body:
        """Bodies selected by a NumPy ``index`` over the batch axes.

        Parameters
        ----------
        index : int, slice, array or tuple of those
            Any NumPy index (basic, integer-array or boolean) into the batch axes.
        batch_shape : tuple of int, optional
            Shape the batch is broadcast to before indexing; default ``self.batch_shape``.
        """
        shape = self.batch_shape if batch_shape is None else tuple(batch_shape)
        index = index if isinstance(index, tuple) else (index,)

        def pick(array: np.ndarray, trailing: int) -> np.ndarray:
            core = array.shape[array.ndim - trailing :]
            full = np.broadcast_to(array, shape + core)
            return full[(*index, *(slice(None),) * trailing)]

        return Body(
            names=self.names,
            parent=self.parent,
            axis=self.axis,
            origin=pick(self.origin, 2),
            mass=pick(self.mass, 1),
            com=pick(self.com, 2),
            inertia=pick(self.inertia, 3),
            lower=self.lower,
            upper=self.upper,
            points={k: (link, pick(offset, 1)) for k, (link, offset) in self.points.items()},
            base_mass=pick(self.base_mass, 0),
            base_com=pick(self.base_com, 1),
        )

    def member(self, index: int | tuple[int, ...]) -> Body:
        """The single body (empty batch shape) at integer ``index`` of the batch."""
        index = (index,) if np.ndim(index) == 0 else tuple(index)
        if len(index) != len(self.batch_shape):
            raise IndexError(
                f"index {index} does not address a member of batch shape {self.batch_shape}"
            )
        return self.take(tuple(int(i) for i in index))


def _check_topology(names, parent) -> tuple[tuple[str, ...], tuple[int, ...]]:
    """Joint names (unique, at least one) and parents (each before its child)."""
    names = tuple(str(name) for name in names)
    parent = tuple(int(p) for p in parent)
    n = len(names)
    if n == 0:
        raise ValueError("a Body needs at least one joint")
    if len(set(names)) != n:
        raise ValueError(f"joint names must be unique, got {names}")
    if len(parent) != n:
        raise ValueError(f"parent has {len(parent)} entries for {n} joints")
    for i, p in enumerate(parent):
        if not -1 <= p < i:
            raise ValueError(
                f"parent[{i}] = {p}: parents must precede their children (-1 <= parent < i)"
            )
    return names, parent


def _check_axes(value, names: tuple[str, ...]) -> np.ndarray:
    """Joint axes, (n, 3) unit vectors."""
    n = len(names)
    axis = _frozen(value)
    if axis.shape != (n, 3):
        raise ValueError(f"axis must have shape ({n}, 3), got {axis.shape}")
    norms = np.linalg.norm(axis, axis=-1)
    if np.any(np.abs(norms - 1.0) > _UNIT_TOL):
        bad = [names[i] for i in np.flatnonzero(np.abs(norms - 1.0) > _UNIT_TOL)]
        raise ValueError(f"joint axes must be unit vectors; not unit: {bad}")
    return axis


def _check_inertial(n: int, origin, mass, com, inertia, base_mass, base_com) -> tuple:
    """Frozen geometry and inertia arrays, checked, and the list of their batch shapes."""
    origin, mass, com, inertia = _frozen(origin), _frozen(mass), _frozen(com), _frozen(inertia)
    base_mass, base_com = _frozen(base_mass), _frozen(base_com)
    shapes = [
        _check_trailing("origin", origin, (n, 3)),
        _check_trailing("mass", mass, (n,)),
        _check_trailing("com", com, (n, 3)),
        _check_trailing("inertia", inertia, (n, 3, 3)),
        base_mass.shape,
        _check_trailing("base_com", base_com, (3,)),
    ]
    for name, array in [("origin", origin), ("com", com), ("base_com", base_com)]:
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{name} must be finite")
    if not np.all(mass > 0):
        raise ValueError("link masses must be positive")
    if not np.all(base_mass >= 0):
        raise ValueError("base_mass must be non-negative")
    if np.any(np.abs(inertia - np.swapaxes(inertia, -1, -2)) > _SYM_TOL):
        raise ValueError("inertia tensors must be symmetric")
    if not np.all(np.linalg.eigvalsh(inertia) > 0):
        raise ValueError("inertia tensors must be positive definite")
    return origin, mass, com, inertia, base_mass, base_com, shapes


def _check_limits(lower, upper, names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Finite joint limits [rad], (n,) each, lower <= upper."""
    n = len(names)
    lower, upper = _frozen(lower), _frozen(upper)
    if lower.shape != (n,) or upper.shape != (n,):
        raise ValueError(f"lower and upper must have shape ({n},)")
    if not (np.all(np.isfinite(lower)) and np.all(np.isfinite(upper))):
        raise ValueError("joint limits must be finite")
    if np.any(lower > upper):
        bad = [names[i] for i in np.flatnonzero(lower > upper)]
        raise ValueError(f"lower limit above upper limit for {bad}")
    return lower, upper


def _check_points(value, n: int, shapes: list) -> dict[str, tuple[int, np.ndarray]]:
    """Named points (link, frozen offset (..., 3) [m]); appends the offsets' batch shapes to
    ``shapes``."""
    points = {}
    for pname, (link, offset) in dict(value).items():
        link = int(link)
        if not 0 <= link < n:
            raise ValueError(f"point {pname!r} refers to link {link} of {n}")
        offset = _frozen(offset)
        shapes.append(_check_trailing(f"points[{pname!r}] offset", offset, (3,)))
        if not np.all(np.isfinite(offset)):
            raise ValueError(f"points[{pname!r}] offset must be finite")
        points[str(pname)] = (link, offset)
    return points


def _support(parent: tuple[int, ...]) -> np.ndarray:
    """``support[i, j]``: joint ``j`` lies on the path from the base to link ``i``."""
    n = len(parent)
    support = np.zeros((n, n), dtype=bool)
    for i, p in enumerate(parent):
        if p >= 0:
            support[i] = support[p]
        support[i, i] = True
    support.setflags(write=False)
    return support
