"""Figures sized for agents: a :class:`~sgm.body.Body` plus what the strength model needs.

The topology, landmarks and masses come from ``figures.xlsx`` through :mod:`sass.figure`; here
they become a batched ``Body`` (one member per agent of a population).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from sass import Agent
from sass.errors import UnknownNameError
from sass.figure import Joint, size_figure

from .body import Body


@dataclass(frozen=True, eq=False)
class Figure:
    """A figure for one agent or a population (the body's batch shape is the agents' shape)."""

    name: str
    agent: Agent
    body: Body
    joints: tuple[Joint, ...]
    end_effectors: tuple[str, ...]
    seat: str | None
    support_x: np.ndarray  # (..., 2) heel and toe x [m]
    landmarks: Mapping[str, np.ndarray]

    @property
    def dofs(self) -> tuple[str, ...]:
        return self.body.names

    def posture(self, degrees: Mapping[str, float]) -> np.ndarray:
        """Joint angles [rad] from degrees by joint name or by strength DOF name.

        A strength DOF name (``shoulder``) sets every joint of that DOF (both arms of a
        two-handed figure); joints not named are 0.
        """
        q = np.zeros(len(self.joints))
        names = {j.name for j in self.joints} | {j.strength_dof for j in self.joints}
        for key, value in degrees.items():
            if key not in names:
                raise UnknownNameError(f"DOF of figure {self.name!r}", key, sorted(names))
            for i, j in enumerate(self.joints):
                if key in (j.name, j.strength_dof):
                    q[i] = np.radians(value)
        return q

    def strength_q(self, q: np.ndarray, side: str) -> np.ndarray:
        """The posture in the strength database's DOF order, seen from one side of the body.

        DOFs the figure lacks are 0 (their neighbour effects take the table's value there).
        """
        q = np.asarray(q, dtype=float)
        db = self.agent.db
        cols = []
        for dof in db.dofs:
            idx = [
                i
                for i, j in enumerate(self.joints)
                if j.strength_dof == dof and j.side in (side, "none")
            ]
            cols.append(q[..., idx[0]] if idx else np.zeros(q.shape[:-1]))
        return np.stack(cols, axis=-1)


def build_figure(agent: Agent, name: str = "sagittal") -> Figure:
    """Size figure ``name`` of the agent's database for the agent (or population)."""
    db = agent.db
    if name not in db.figures:
        raise UnknownNameError("figure", name, list(db.figures))
    spec = db.figures[name]
    arrays = size_figure(db, spec, agent.sex, agent.stature, agent.mass)
    body = Body(
        names=arrays["names"],
        parent=arrays["parent"],
        axis=arrays["axis"],
        origin=arrays["origin"],
        mass=arrays["mass"],
        com=arrays["com"],
        inertia=arrays["inertia"],
        lower=arrays["lower"],
        upper=arrays["upper"],
        points=arrays["points"],
        base_mass=arrays["base_mass"],
        base_com=arrays["base_com"],
    )
    return Figure(
        name,
        agent,
        body,
        arrays["joints"],
        arrays["end_effectors"],
        arrays["seat"],
        arrays["support_x"],
        arrays["landmarks"],
    )
