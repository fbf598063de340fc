"""Exceptions raised by the kinematics/dynamics core."""

from __future__ import annotations

import numpy as np

__all__ = ["InfeasibleTaskError", "SgmError", "UnreachableTargetError"]


class SgmError(Exception):
    """Base class of all errors raised by :mod:`sgm`."""


class InfeasibleTaskError(SgmError):
    """A task cannot be performed (e.g. required torque exceeds the available strength)."""


class UnreachableTargetError(SgmError, ValueError):
    """An inverse-kinematics target could not be reached within tolerance.

    Parameters
    ----------
    target : array_like, shape (..., 3)
        Requested point position [m].
    reached : array_like, shape (..., 3)
        Closest position reached by the solver [m].
    distance_short_m : float or array_like, shape (...)
        ``|target - reached|`` [m]. When a batched solve fails, the three fields hold only
        the members that failed, stacked along the first axis.
    """

    def __init__(self, target, reached, distance_short_m) -> None:
        # Passing the fields to Exception keeps pickling (which replays ``args``) exact.
        super().__init__(target, reached, distance_short_m)
        self.target = np.asarray(target, dtype=float)
        self.reached = np.asarray(reached, dtype=float)
        self.distance_short_m = (
            float(distance_short_m)
            if np.ndim(distance_short_m) == 0
            else np.asarray(distance_short_m, dtype=float)
        )

    def __str__(self) -> str:
        short_mm = 1e3 * np.asarray(self.distance_short_m)
        if short_mm.ndim == 0:
            return (
                f"target {np.round(self.target, 4).tolist()} m is unreachable: "
                f"{short_mm:.1f} mm short (closest reached {np.round(self.reached, 4).tolist()} m)"
            )
        return (
            f"{short_mm.size} targets not reached: up to {short_mm.max():.1f} mm short "
            f"(median {np.median(short_mm):.1f} mm)"
        )
