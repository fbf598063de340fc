"""Muscle fatigue: the three-compartment controller model (3CC-r).

Xia & Frey-Law (2008); joint-specific F and R from Frey-Law et al. (2012); recovery multiplied
by r during rest (Looft et al. 2018). The state is (M_A, M_R, M_F), fractions of maximum that
sum to 1; the residual capacity of a muscle group is ``1 − M_F``, which scales its τmax.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LD = LR = 10.0  # [1/s] tracking gains ("arbitrary constant tracking factor", Xia 2008)


@dataclass(frozen=True)
class FatigueState:
    """Active, resting and fatigued fractions, arrays of one shape."""

    active: np.ndarray
    resting: np.ndarray
    fatigued: np.ndarray

    @classmethod
    def rested(cls, shape=()) -> FatigueState:
        return cls(np.zeros(shape), np.ones(shape), np.zeros(shape))

    @property
    def residual(self) -> np.ndarray:
        """Residual capacity 1 − M_F [-]."""
        return 1.0 - self.fatigued


def step(state: FatigueState, target, F, R, r, dt: float) -> FatigueState:
    """Advance the 3CC-r model by ``dt`` [s] at target load ``target`` (fraction of MVC).

    Explicit Euler on the published equations, vectorised; F and R in [1/s].
    """
    ma, mr, mf = state.active, state.resting, state.fatigued
    tl = np.asarray(target, dtype=float)
    c = np.where(
        ma < tl,
        np.where(mr > tl - ma, LD * (tl - ma), LD * mr),
        LR * (tl - ma),
    )
    rest = tl < ma  # recovery is r times faster while the load is below the activation
    rec = np.where(rest, r * R, R) * mf
    ma2 = ma + dt * (c - F * ma)
    mr2 = mr + dt * (-c + rec)
    mf2 = mf + dt * (F * ma - rec)
    return FatigueState(ma2, mr2, mf2)


def endurance_time(target, F, R, r=15.0, *, dt: float = 0.01, t_max: float = 3600.0) -> np.ndarray:
    """Time [s] until a sustained ``target`` (fraction of MVC) can no longer be met.

    Failure is ``M_A + M_R < target`` (Frey-Law et al. 2012). Bounded by ``t_max``; a target
    still met then returns ``inf``.
    """
    target = np.asarray(target, dtype=float)
    shape = np.broadcast_shapes(target.shape, np.shape(F), np.shape(R))
    state = FatigueState.rested(shape)
    et = np.full(shape, np.inf)
    for k in range(1, round(t_max / dt) + 1):
        state = step(state, target, F, R, r, dt)
        failed = (state.active + state.resting < target) & np.isinf(et)
        et = np.where(failed, k * dt, et)
        if np.all(np.isfinite(et)):
            break
    return et


def power_endurance_time(fraction, b0, b1) -> np.ndarray:
    """Endurance time [s] of the Frey-Law & Avin (2010) power model, ET = b0 · f^b1."""
    return b0 * np.asarray(fraction, dtype=float) ** b1
