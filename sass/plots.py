"""Strength-curve plots like Figure 1 of Lee et al. (1990)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .agent import Agent, make_agent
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
    beyond = np.zeros(theta.size, dtype=bool)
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
            beyond |= np.asarray(st.extrapolated, dtype=bool)
    if beyond.any():  # one legend entry for the bands, in grey: each takes its line's colour
        ax.fill_between([], [], [], color="0.5", alpha=0.2, lw=0, label="beyond measured angles")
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


#: The band drawn under several agents: each sex's (and age group's) population between
#: these strength percentiles [%].
BAND_PERCENTILES = (5.0, 95.0)
_SEX_COLOURS = {"F": "Reds", "M": "Blues"}  # colour says the sex, shade the percentile


def agents_strength_curves(
    agents: Sequence[Agent], dof: str, q: np.ndarray, path: str | Path
) -> Path:
    """Plot ``agents`` over both muscle groups of ``dof`` (see :func:`agents_curve_figure`)
    and save to ``path``, atomically."""
    fig = agents_curve_figure(agents, dof, q)
    path = Path(path)
    return write_atomic(path, fig.savefig, suffix=path.suffix or ".png")


def agents_curve_figure(agents: Sequence[Agent], dof: str, q: np.ndarray):
    """A matplotlib figure of several agents' strength over the range of motion of ``dof``.

    One panel per muscle group of ``dof`` (the + direction first), one line per agent in each
    (the other DOFs, neighbours included, held at ``q`` [rad]), and under the lines each
    sex's population band between the 5th and 95th strength percentile
    (:data:`BAND_PERCENTILES`) of its age group: right-handed, unfatigued agents made by
    :func:`sass.agent.make_agent` at those percentiles, so ``F05`` lies on the female band's
    lower edge. A grey span marks angles beyond every source's measured range.
    """
    # a Figure of its own, not pyplot: the caller's backend and open figures stay as they were
    from matplotlib import colormaps
    from matplotlib.figure import Figure

    db = agents[0].db
    lo, hi = db.rom[dof]
    theta = np.linspace(lo, hi, 241)
    Q = np.repeat(np.asarray(q, dtype=float)[None, :], theta.size, axis=0)
    Q[:, db.dof_index(dof)] = theta
    groups = sorted((g for g in db.groups if g.dof == dof), key=lambda g: -g.sign)
    bands = _band_agents(agents)
    colours = _agent_colours(agents)
    fig = Figure(figsize=(10.5, 4.8), dpi=130)
    axes = fig.subplots(1, len(groups), sharex=True, sharey=True, squeeze=False)[0]
    x = np.degrees(theta)
    for ax, g in zip(axes, groups, strict=True):
        for (sex, age), (weak, strong) in bands.items():
            edge = [a.strength(dof, g.direction, Q, warn=False).tau_max for a in (weak, strong)]
            name = "female" if sex == "F" else "male"
            p_lo, p_hi = BAND_PERCENTILES
            band = f"{name} {age}: P{p_lo:g}–P{p_hi:g} of the population"
            ax.fill_between(
                x, *edge, color=colormaps[_SEX_COLOURS[sex]](0.55), alpha=0.16, lw=0, label=band
            )
        beyond = np.zeros(theta.size, dtype=bool)
        for k, a in enumerate(agents):
            st = a.strength(dof, g.direction, Q, warn=False)
            beyond |= np.asarray(st.extrapolated, dtype=bool)
            ax.plot(
                x,
                st.tau_max,
                color=colours[k],
                ls=("-", "--", "-.", ":")[k % 4],
                lw=1.8,
                label=_agent_label(a),
            )
        if beyond.any():
            ax.fill_between(
                x,
                0,
                1,
                where=beyond,
                transform=ax.get_xaxis_transform(),
                color="0.5",
                alpha=0.10,
                lw=0,
                label="beyond the measured angles",
            )
        ax.set_title(f"{dof} {g.direction}")
        ax.set_xlabel(f"{dof} angle [deg]  (+ = {db.positive_motion[dof]})")
        ax.set_xlim(x[0], x[-1])
        ax.grid(alpha=0.3)
    axes[0].set_ylim(bottom=0)  # once every panel is drawn: the shared scale fits them all
    axes[0].set_ylabel("maximum isometric torque τmax [N·m]")
    held = _held_angles(db, dof, groups, q, list(bands))
    fig.suptitle(
        f"{dof.capitalize()} strength of {', '.join(_name(a) for a in agents)}"
        + (f"  ({held})" if held else ""),
        fontsize=11,
    )
    legend: dict[str, object] = {}  # label → handle, over both panels, in drawing order
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            legend.setdefault(label, handle)
    handles, labels = list(legend.values()), list(legend)
    fig.legend(
        handles,
        labels,
        loc="outside lower center",
        ncol=min(4, len(labels)),
        frameon=False,
        fontsize=8.5,
    )
    fig.set_layout_engine("constrained")
    return fig


def _name(agent: Agent) -> str:
    return str(agent.describe()["name"])


def _agent_label(agent: Agent) -> str:
    d = agent.describe()
    return f"{d['name']} ({'female' if d['sex'] == 'F' else 'male'}, P{d['percentile']:g})"


def _band_agents(agents: Sequence[Agent]) -> dict[tuple[str, str], tuple[Agent, Agent]]:
    """(sex, age group) of the agents → the population's agents at the band's percentiles."""
    out = {}
    for a in agents:
        d = a.describe()
        key = (str(d["sex"]), str(d["age"]))
        if key not in out:
            out[key] = tuple(
                make_agent(db=a.db, sex=key[0], age=key[1], percentile=p, name=f"P{p:g}")
                for p in BAND_PERCENTILES
            )
    return out


def _agent_colours(agents: Sequence[Agent]) -> list:
    """A colour per agent: the sex's colour map, darker for a stronger percentile."""
    from matplotlib import colormaps

    return [
        colormaps[_SEX_COLOURS[str(a.describe()["sex"])]](
            0.45 + 0.5 * float(a.describe()["percentile"]) / 100.0
        )
        for a in agents
    ]


def _held_angles(db, dof: str, groups, q: np.ndarray, keys) -> str:
    """The neighbour DOFs the plotted strength depends on (for the (sex, age group) ``keys``
    drawn), and the angles they are held at."""
    deps: list[str] = []
    for g in groups:
        names = [f.neighbour for f in db.neighbours.get(g.name, ())]
        names += [getattr(db.resolved[(g.name, *k)].model, "neighbour", None) for k in keys]
        deps += [n for n in names if n and n != dof and n not in deps]
    return ", ".join(f"{n} held at {np.degrees(q[db.dof_index(n)]):.0f}°" for n in deps)
