"""Builders of test bodies: random sagittal chains, random 3-D trees, textbook mechanisms."""

from __future__ import annotations

import numpy as np

from sgm.body import Body

SAGITTAL_NAMES = ("ankle", "knee", "hip", "lumbar", "shoulder", "elbow", "wrist")
# Nominal segment vectors (parent joint -> joint) of a standing figure with hanging arms [m].
_SAGITTAL_ORIGINS = np.array(
    [
        [0.0, 0.0, 0.08],
        [0.0, 0.0, 0.42],
        [0.0, 0.0, 0.42],
        [0.0, 0.0, 0.10],
        [0.0, 0.18, 0.45],
        [0.0, 0.0, -0.30],
        [0.0, 0.0, -0.26],
    ]
)
_SAGITTAL_MASSES = np.array([3.5, 3.0, 2.5, 12.0, 24.0, 1.8, 1.2])

# Two arms, a neck/head and a separate leg chain on the base; not depth-first ordered, so
# pinocchio's joint order differs from ours and the name mapping is exercised.
TREE_NAMES = (
    "lumbar", "thorax", "l_shoulder", "r_shoulder", "l_elbow", "r_elbow",
    "l_wrist", "r_wrist", "neck", "hip", "knee", "head",
)  # fmt: skip
TREE_PARENT = (-1, 0, 1, 1, 2, 3, 4, 5, 1, -1, 9, 8)


def random_inertia(rng: np.random.Generator, shape: tuple[int, ...], scale: float) -> np.ndarray:
    """Physically consistent SPD inertias (triangle inequality holds), random orientation."""
    second_moments = rng.uniform(0.1, 1.0, (*shape, 3)) * scale
    principal = second_moments.sum(axis=-1, keepdims=True) - second_moments
    q, r = np.linalg.qr(rng.normal(size=(*shape, 3, 3)))
    q = q * np.sign(np.diagonal(r, axis1=-2, axis2=-1))[..., None, :]
    return q @ (principal[..., :, None] * np.swapaxes(q, -1, -2))


def random_sagittal_chain(rng: np.random.Generator, batch: tuple[int, ...] = ()) -> Body:
    """A 7-joint ankle-to-wrist chain, all axes +-y, with randomised anthropometry."""
    n = len(SAGITTAL_NAMES)
    scale = rng.uniform(0.8, 1.2, (*batch, n, 1))
    origin = _SAGITTAL_ORIGINS * scale + rng.normal(0.0, 0.02, (*batch, n, 3)) * [1, 0, 1]
    segment = np.roll(origin, -1, axis=-2)
    segment[..., -1, :] = [0.0, 0.0, -0.08]
    com = 0.45 * segment + rng.normal(0.0, 0.01, (*batch, n, 3))
    mass = _SAGITTAL_MASSES * rng.uniform(0.8, 1.2, (*batch, n))
    axis = np.zeros((n, 3))
    axis[:, 1] = rng.choice([-1.0, 1.0], n)
    hand = 1.1 * segment[..., -1, :]
    return Body(
        names=SAGITTAL_NAMES,
        parent=tuple(range(-1, n - 1)),
        axis=axis,
        origin=origin,
        mass=mass,
        com=com,
        inertia=random_inertia(rng, (*batch, n), 0.05),
        lower=rng.uniform(-2.5, -0.5, n),
        upper=rng.uniform(0.5, 2.5, n),
        points={"hand": (n - 1, hand), "shoulder": (4, np.zeros(3))},
        base_mass=rng.uniform(1.0, 2.0, batch),
        base_com=np.stack(
            [rng.uniform(0.0, 0.1, batch), np.zeros(batch), np.full(batch, 0.03)], axis=-1
        ),
    )


def random_tree(
    rng: np.random.Generator,
    batch: tuple[int, ...] = (),
    parent: tuple[int, ...] = TREE_PARENT,
    names: tuple[str, ...] | None = None,
) -> Body:
    """A branching tree with random unit axes, geometry and inertia.

    Points ``left_hand``/``right_hand`` sit on the wrists of the default topology; for other
    topologies ``tip`` sits on the last link.
    """
    n = len(parent)
    names = names or (TREE_NAMES if parent == TREE_PARENT else tuple(f"j{i}" for i in range(n)))
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
    direction = rng.normal(size=(*batch, n, 3))
    direction /= np.linalg.norm(direction, axis=-1, keepdims=True)
    origin = direction * rng.uniform(0.05, 0.4, (*batch, n, 1))
    if parent == TREE_PARENT:
        points = {
            "left_hand": (6, rng.uniform(-0.15, 0.15, (*batch, 3))),
            "right_hand": (7, rng.uniform(-0.15, 0.15, (*batch, 3))),
        }
    else:
        points = {"tip": (n - 1, rng.uniform(-0.15, 0.15, (*batch, 3)))}
    return Body(
        names=names,
        parent=parent,
        axis=axis,
        origin=origin,
        mass=rng.uniform(0.5, 10.0, (*batch, n)),
        com=rng.uniform(-0.15, 0.15, (*batch, n, 3)),
        inertia=random_inertia(rng, (*batch, n), 0.1),
        lower=rng.uniform(-3.0, -0.2, n),
        upper=rng.uniform(0.2, 3.0, n),
        points=points,
        base_mass=rng.uniform(0.5, 2.0, batch),
        base_com=rng.uniform(-0.1, 0.1, (*batch, 3)),
    )


def random_parent(rng: np.random.Generator, n: int) -> tuple[int, ...]:
    """A random topologically ordered forest on the base (several roots allowed)."""
    return (-1, *(int(rng.integers(-1, i)) for i in range(1, n)))


def random_q(rng: np.random.Generator, body: Body, shape: tuple[int, ...] = ()) -> np.ndarray:
    """Joint angles uniformly within the limits, shape (*shape, n) [rad]."""
    return rng.uniform(body.lower, body.upper, (*shape, body.n_dof))


def pendulum(
    mass: float = 2.0,
    l_com: float = 0.6,
    inertia_com: tuple[float, float, float] = (0.05, 0.07, 0.02),
    pivot_height: float = 1.5,
) -> Body:
    """A pendulum on a +y hinge at ``pivot_height``, hanging straight down at q = 0.

    Positive q swings the COM towards -x (right-hand rule about +y).
    """
    return Body(
        names=("hinge",),
        parent=(-1,),
        axis=[[0.0, 1.0, 0.0]],
        origin=[[0.0, 0.0, pivot_height]],
        mass=[mass],
        com=[[0.0, 0.0, -l_com]],
        inertia=[np.diag(inertia_com)],
        lower=[-np.pi],
        upper=[np.pi],
        points={"bob": (0, np.array([0.0, 0.0, -2.0 * l_com]))},
    )


def planar_two_link(
    masses: tuple[float, float] = (2.0, 1.5),
    lengths: tuple[float, float] = (0.35, 0.3),
    l_coms: tuple[float, float] = (0.16, 0.13),
    inertias_yy: tuple[float, float] = (0.02, 0.012),
) -> Body:
    """A two-link arm in the x-z plane, links along +x at q = 0, both hinges about -y.

    With axes -y, positive angles lift the links: link k points along
    (cos(q1 + ... + qk), 0, sin(q1 + ... + qk)).
    """
    inertia = np.zeros((2, 3, 3))
    inertia[:, 1, 1] = inertias_yy
    inertia[:, 0, 0] = 1e-3
    inertia[:, 2, 2] = np.asarray(inertias_yy) + 1e-3
    return Body(
        names=("shoulder", "elbow"),
        parent=(-1, 0),
        axis=[[0.0, -1.0, 0.0], [0.0, -1.0, 0.0]],
        origin=[[0.0, 0.0, 1.4], [lengths[0], 0.0, 0.0]],
        mass=masses,
        com=[[l_coms[0], 0.0, 0.0], [l_coms[1], 0.0, 0.0]],
        inertia=inertia,
        lower=[-np.pi, -np.pi],
        upper=[np.pi, np.pi],
        points={"hand": (1, np.array([lengths[1], 0.0, 0.0]))},
    )
