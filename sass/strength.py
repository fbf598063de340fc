"""Pure, vectorised strength functions: curve shapes, the velocity factor, grid tables.

All angles in radians, velocities in rad/s, torques in N·m. Every function broadcasts over
leading axes, so a population of agents in their own postures is one call.
"""

from __future__ import annotations

import numpy as np

from .interp import pchip

G = 9.81  # [m/s²] the normalisation constant of Anderson et al. 2007 (c1 is per m·g·h)


def curve_shape(theta, c2, c3, gaussian) -> np.ndarray:
    """Active torque–angle shape, 1 at the peak angle ``c3``.

    ``max(0, cos(c2 (θ − c3)))`` (Anderson et al. 2007) or, where ``gaussian`` is True,
    ``exp(−(c2 (θ − c3))² / 2)`` (the RBDL gymnast set, ``c2 = 1/width``). [-]
    """
    u = c2 * (theta - c3)
    return np.where(gaussian, np.exp(-0.5 * u * u), np.maximum(np.cos(u), 0.0))


def size_moments(body: dict) -> tuple[float, float]:
    """Mean and variance of m·g·h [N·m] over a population of one sex.

    Stature and mass are normal and move together (one z, as agents are built):
    ``m·h = (m̄ + z·s_m)(h̄ + z·s_h) = a + b·z + c·z²`` with ``a = m̄h̄``, ``b = m̄s_h + h̄s_m``,
    ``c = s_m s_h``, so ``E = g(a + c)`` and ``Var = g²(b² + 2c²)``.

    Parameters
    ----------
    body
        ``stature_mean``, ``stature_sd`` [m] and ``mass_mean``, ``mass_sd`` [kg].
    """
    m, sm = body["mass_mean"], body["mass_sd"]
    h, sh = body["stature_mean"], body["stature_sd"]
    a, b, c = m * h, m * sh + h * sm, sm * sh
    return G * (a + c), G * G * (b * b + 2 * c * c)


def velocity_factor(omega, c4, c5, c6) -> np.ndarray:
    """Torque–velocity factor f_v(ω) of Anderson et al. 2007. [-]

    Concentric (ω ≥ 0, shortening): ``(2c4c5 + ω(c5 − 3c4)) / (2c4c5 + ω(2c5 − 4c4))``, clipped
    at 0 (the published ankle curves never reach 0; RBDL takes the absolute value instead).
    Eccentric (ω < 0): ``1 + (p − 1) tanh(−ω / c4)`` rising to the plateau ``p = 1.1 + 0.2 c6``
    of RBDL, a modelling choice because the paper's eccentric formula was not read.

    Parameters
    ----------
    omega
        Joint velocity in the direction of the group's torque [rad/s].
    c4, c5
        Velocities at which f_v = 0.75 and 0.5 [rad/s].
    c6
        Eccentric slope parameter [-].
    """
    omega = np.asarray(omega, dtype=float)
    w = np.maximum(omega, 0.0)
    conc = (2 * c4 * c5 + w * (c5 - 3 * c4)) / (2 * c4 * c5 + w * (2 * c5 - 4 * c4))
    conc = np.maximum(conc, 0.0)
    ecc = 1.0 + (0.1 + 0.2 * c6) * np.tanh(np.maximum(-omega, 0.0) / c4)
    return np.where(omega >= 0, conc, ecc)


def grid_eval(own_axis, nb_axis, values, theta, theta_nb) -> tuple[np.ndarray, np.ndarray]:
    """Tensor-product PCHIP of a grid table at (θ, θ_neighbour), clamped at the edges.

    Parameters
    ----------
    own_axis, nb_axis
        Grid axes [rad], shapes (k,) and (m,); ``m == 1`` means no neighbour dependence.
    values
        Table values, shape (m, k).
    theta, theta_nb
        Query angles [rad], broadcasting shapes.

    Returns
    -------
    values, clamped
        Interpolated values and True where either angle lay outside its axis.
    """
    theta = np.asarray(theta, dtype=float)
    along_own, c1 = pchip(own_axis, values, theta[..., None])  # (..., m)
    if nb_axis.size == 1:
        return along_own[..., 0], c1[..., 0]
    out, c2 = pchip(nb_axis, along_own, np.asarray(theta_nb, dtype=float))
    return out, c1[..., 0] | c2


def passive_moment(terms, q: dict[str, np.ndarray]) -> np.ndarray:
    """Passive joint moment [N·m] as a sum of exponential and constant terms.

    Riener & Edrich (1999): ``Σ sign·exp(a0 + Σ_j coef_j θ_j[deg]) + Σ constants``, positive in
    the DOF's positive direction. ``q`` maps "ankle", "knee" and "hip" to angles [rad].
    """
    total = 0.0
    for t in terms:
        sign = 1.0 if t["sign"] == "+" else -1.0
        if t["term"] == "const":
            total = total + sign * t["value"]
            continue
        # the coefficients were converted from per-degree to per-radian on loading, so they
        # multiply radians here; the product equals coef_deg × angle_deg.
        exponent = t["a0"]
        for dof in ("ankle", "knee", "hip"):
            c = t.get(f"{dof}_coef")
            if c:
                exponent = exponent + c * q[dof]
        total = total + sign * np.exp(exponent)
    return np.asarray(total, dtype=float)
