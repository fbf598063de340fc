"""Strength-curve plots like Figure 1 of Lee et al. (1990)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .agent import Agent
from .write import write_atomic


def strength_curves(
    agent: Agent, dof: str, q: np.ndarray, path: str | Path, n_lines: int = 3
) -> Path:
    """Plot both muscle groups of ``dof`` (see :func:`curve_figure`) and save to ``path``,
    atomically."""
    fig = curve_figure(agent, dof, q, n_lines)
    path = Path(path)
    return write_atomic(path, fig.savefig, suffix=path.suffix or ".png")


def curve_figure(agent: Agent, dof: str, q: np.ndarray, n_lines: int = 3):
    """A matplotlib figure of both muscle groups of ``dof`` over its range of motion.

    Where a group's strength depends on a neighbouring DOF, one line is drawn for each of
    ``n_lines`` neighbour angles spread over the neighbour's table (other DOFs stay at ``q``).
    Pale shading under a line marks angles beyond the source's measured range (extrapolated).
    """
    # a Figure of its own, not pyplot: the caller's backend and open figures stay as they were
    from matplotlib.figure import Figure

    db = agent.db
    lo, hi = db.rom[dof]
    theta = np.linspace(lo, hi, 241)
    i = db.dof_index(dof)
    fig = Figure(figsize=(7.5, 4.6), dpi=130)
    ax = fig.subplots()
    colours = {+1: "tab:blue", -1: "tab:red"}
    for g in (x for x in db.groups if x.dof == dof):
        factors = db.neighbours.get(g.name, ())
        res = db.resolved[(g.name, str(agent.sex), str(agent.age_group))]
        nb = factors[0].neighbour if factors else getattr(res.model, "neighbour", None)
        if nb:
            nb_axis = factors[0].angle if factors else res.model.nb
            angles = np.linspace(nb_axis[0], nb_axis[-1], n_lines)
        else:
            angles = [None]
        styles = ["-", "--", ":", "-."]
        drawn: list[tuple[np.ndarray, object]] = []  # (curve, line) so equal curves share one
        for a in angles:
            Q = np.repeat(q[None, :], theta.size, axis=0)
            Q[:, i] = theta
            label = f"{g.direction}"
            if a is not None:
                Q[:, db.dof_index(nb)] = a
                label += f", {nb} {np.degrees(a):.0f}°"
            st = agent.strength(g.dof, g.direction, Q, warn=False)
            tau = st.tau_max
            same = next((line for t, line in drawn if np.allclose(t, tau)), None)
            if same is not None:
                same.set_label(f"{same.get_label()} (= {np.degrees(a):.0f}°)")
                continue
            (line,) = ax.plot(
                np.degrees(theta),
                tau,
                styles[len(drawn) % 4],
                color=colours[g.sign],
                label=label,
                lw=1.8,
            )
            drawn.append((tau, line))
            # beyond the measured angles: a pale band under the line (not a line itself)
            ax.fill_between(
                np.degrees(theta), 0, tau, where=st.extrapolated, color=colours[g.sign], alpha=0.07
            )
    d = agent.describe()
    ax.set_xlabel(f"{dof} angle [deg]  (+ = {db.positive_motion[dof]})")
    ax.set_ylabel("maximum isometric torque τmax [N·m]")
    ax.set_title(
        f"{dof.capitalize()} strength: {d['name']} ({d['sex']}, "
        f"{d['percentile']:g}th pct, {d['age']})"
    )
    ax.set_xlim(np.degrees(lo), np.degrees(hi))
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(frameon=False, fontsize=9)
    fig.tight_layout()
    return fig
