"""Drawings of a comparison, each into a given matplotlib Axes: the hand paths overlaid with
the workplace, keyframe strips (the paper's Figures A1-A3), ratio against time per joint,
strategy timelines, load sweeps and population distributions.

Every function reads a :class:`~sgm.report.compare.Comparison` (or its result) and draws;
nothing re-runs physics.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle

from ..planner.monitor import STRATEGIES
from .compare import Comparison
from .paths import LABELS, STRATEGY_COLOURS, PathView, _frame, _hand_path, _seat, _skeleton

__all__ = [
    "agent_colours",
    "draw_comfort",
    "draw_distributions",
    "draw_keyframes",
    "draw_max_load",
    "draw_overlay",
    "draw_ratio",
    "draw_sweep",
    "draw_timeline",
    "strategy_handles",
    "strip_width",
]

#: Colours of up to ten members (matplotlib's tab10, colour-blind friendlier than jet).
TAB10 = (
    "#1f77b4",
    "#ff7f0e",
    "#2ca02c",
    "#d62728",
    "#9467bd",
    "#8c564b",
    "#e377c2",
    "#7f7f7f",
    "#bcbd22",
    "#17becf",
)
SHELF_COLOUR = "#8c6d31"


def agent_colours(n: int) -> list[str]:
    """``n`` distinct colours (tab10, repeated beyond ten)."""
    return [TAB10[i % len(TAB10)] for i in range(n)]


def strategy_handles(used: Sequence[str] | None = None) -> list[Patch]:
    """Legend patches for the strategies (those in ``used``, or all)."""
    return [
        Patch(color=STRATEGY_COLOURS[s], label=LABELS[s])
        for s in STRATEGIES
        if used is None or s in used
    ]


def _shelf(ax, hand_xz, colour="0.45") -> None:
    """A shelf board under the start hand (the load rests there at the start)."""
    x, z = hand_xz
    ax.add_patch(
        Rectangle((x - 0.18, z - 0.06), 0.36, 0.025, color=SHELF_COLOUR, alpha=0.35, lw=0)
    )


def draw_overlay(
    ax, cmp: Comparison, members: Sequence[int] | None = None, planned: bool = True
) -> None:
    """Hand paths of ``members`` (default all) over the first member's start posture, each
    member's end posture faint, its Pull Back steps marked, the shelf under each start hand
    and each goal (the paper's Figure A5).

    ``planned=False`` draws a measured motion (``sgm assess --report``): it had no
    workplace, goal or planner, so no shelf, goal or Pull Back is drawn; the path's end is
    marked instead.
    """
    r = cmp.result
    members = list(range(len(r))) if members is None else list(members)
    colours = agent_colours(len(members))
    views = [PathView.from_result(r, m) for m in members]
    many = len(members) > 10
    _seat(ax, views[0])
    _skeleton(ax, views[0], 0, "0.55", 0.8, 1.6)
    for v, m, colour in zip(views, members, colours, strict=True):
        if planned:
            _shelf(ax, v.hand[0][[0, 2]])
        if not many:
            _skeleton(ax, v, v.steps, colour, 0.35, 1.0)
        _hand_path(ax, v, lw=1.0 if many else 1.8, single_colour=colour)
        k = v.steps
        pb = np.flatnonzero(r.strategy[m, 1 : k + 1] == STRATEGIES.index("pull_back")) + 1
        if len(pb) and not many:
            ax.plot(*r.hand[m, pb][:, [0, 2]].T, "x", color=colour, ms=4, alpha=0.8)
        ax.plot(*v.hand[0][[0, 2]], "o", color=colour, ms=4, mec="k", mew=0.5)
        if planned:
            ax.plot(*r.goal[m][[0, 2]], marker="*", ms=12, color="gold", mec=colour, zorder=5)
        else:
            ax.plot(*v.hand[k][[0, 2]], "s", color=colour, ms=4, mec="k", mew=0.5, zorder=5)
    _frame(ax, views)
    handles = (
        []
        if many
        else [_member_handle(cmp, m, c, planned) for m, c in zip(members, colours, strict=True)]
    )
    start = f"start posture of {cmp.label(members[0])}"
    handles += [*_overlay_keys(planned), Line2D([], [], color="0.55", lw=1.6, label=start)]
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.07),
        ncol=1,
        fontsize=8,
        frameon=False,
    )


def _member_handle(cmp: Comparison, m: int, colour: str, planned: bool) -> Line2D:
    """The overlay's legend line of member ``m``: status, steps, duration, Pull Back (for a
    measured motion its frames and duration)."""
    s = cmp.result._summary_row(m)
    if planned:
        text = f"{s['status']}, {s['steps']} steps, {s['duration_s']:.1f} s, "
        text += f"{s['pull_back_steps']} Pull Back"
    else:
        text = f"{s['status']}, {s['steps'] + 1} frames, {s['duration_s']:.2f} s"
    return Line2D([], [], color=colour, lw=2, label=f"{cmp.label(m)}: {text}")


def _overlay_keys(planned: bool) -> list:
    """The overlay's legend keys for its markers: the workplace and the planner's marks for
    a plan, the path's start and end for a measured motion."""
    if not planned:
        return [
            Line2D(
                [], [], marker="o", ls="", ms=4, color="0.5", mec="k", label="hand at the start"
            ),
            Line2D([], [], marker="s", ls="", ms=4, color="0.5", mec="k", label="hand at the end"),
        ]
    return [
        Line2D([], [], marker="*", ls="", ms=11, color="gold", mec="k", label="goal"),
        Patch(color=SHELF_COLOUR, alpha=0.35, label="shelf (under the start hand)"),
        Line2D([], [], marker="x", ls="", color="k", label="Pull Back steps"),
    ]


def strip_width(cmp: Comparison) -> float:
    """The spacing [m] of the postures of a keyframe strip: the widest member's reach plus
    a margin, so that every strip of a report has one scale."""
    r = cmp.result
    widths = []
    for m in range(len(r)):
        v = PathView.from_result(r, m)
        pts = np.concatenate([v.joint_xyz.reshape(-1, 3), v.point_xyz.reshape(-1, 3)])
        widths.append(float(np.ptp(pts[:, 0])))
    return max(widths) + 0.35


def draw_keyframes(
    ax,
    cmp: Comparison,
    m: int,
    frames: int = 6,
    width: float | None = None,
    min_width=0.9,
    planned: bool = True,
) -> None:
    """A strip of ``frames`` postures of member ``m`` side by side, evenly spaced in steps,
    each coloured by the strategy that produced it and labelled with its time and strategy
    (the paper's Figures A1-A3).

    ``planned=False`` draws a measured motion: no shelf or goal (it had no workplace), and
    each posture labelled with its frame and time (no strategy produced it).
    """
    r = cmp.result
    v = PathView.from_result(r, m)
    ks = np.unique(np.linspace(0, v.steps, frames).round().astype(int))
    pts = np.concatenate([v.joint_xyz.reshape(-1, 3), v.point_xyz.reshape(-1, 3)])
    width = max(float(np.ptp(pts[:, 0])) + 0.35, min_width) if width is None else width
    top = float(max(pts[:, 2].max(), r.goal[m][2] if planned else 0.0)) + 0.1
    for i, k in enumerate(ks):
        dx = i * width
        shift = np.array([dx, 0.0, 0.0])
        shifted = PathView(
            v.joint_xyz + shift,
            v.point_xyz + shift,
            v.parent,
            v.points,
            v.hand + shift,
            v.strategy,
            None,
            v.seat_height_m,
        )
        name = str(v.strategy[k])
        colour = STRATEGY_COLOURS.get(name, "0.2")
        _seat(ax, shifted)
        if planned:
            _shelf(ax, shifted.hand[0][[0, 2]])
            goal = r.goal[m][[0, 2]] + np.array([dx, 0.0])
            ax.plot(*goal, "*", ms=9, color="gold", mec="k", mew=0.5)
        ax.plot(*shifted.hand[: k + 1][:, [0, 2]].T, color="0.6", lw=0.8)
        _skeleton(ax, shifted, k, colour, 0.95, 1.6)
        # a strategy's name on two lines: side by side, "Reducing Moment"s would run together
        label = "start" if k == 0 else LABELS.get(name, name).replace(" ", "\n", 1)
        text = (
            f"step {k}\nt = {r.t[m, k]:.2f} s\n{label}"
            if planned
            else (f"frame {k + 1}\nt = {r.t[m, k]:.2f} s")
        )
        ax.text(
            dx + float(v.joint_xyz[0, 0, 0]),
            -0.06,
            text,
            ha="center",
            va="top",
            fontsize=6.5,
        )
    # room on the left for the first label, centred on the ankle
    ax.set_xlim(float(pts[:, 0].min()) - 0.3, float(pts[:, 0].min()) + width * len(ks))
    ax.set_ylim(-0.42 if planned else -0.3, top)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.set_xticks([])
    ax.set_yticks([0, 0.5, 1.0, 1.5, 2.0])
    ax.set_ylabel("z [m]", fontsize=7)
    ax.tick_params(labelsize=6)
    for side in ("top", "right", "bottom"):
        ax.spines[side].set_visible(False)
    s = r._summary_row(m)
    steps = f" in {s['steps']} steps" if planned else f", {s['steps'] + 1} frames"
    ax.set_title(
        f"{cmp.label(m)}: {s['status']}{steps}, {s['duration_s']:.2f} s, "
        f"max comfort {s['max_comfort']:.2f}",
        fontsize=8,
        loc="left",
    )


def draw_ratio(ax, cmp: Comparison, joint: int, members: Sequence[int] | None = None) -> None:
    """The ratio |τ|/τmax of joint ``joint`` against time for ``members``, and the comfort
    level cl as a dashed line."""
    r = cmp.result
    members = list(range(len(r))) if members is None else list(members)
    many = len(members) > 10
    for m, colour in zip(members, agent_colours(len(members)), strict=True):
        k = int(r.steps[m])
        ax.plot(
            r.t[m, : k + 1],
            r.ratio[m, : k + 1, joint],
            color="#2166ac" if many else colour,
            lw=0.6 if many else 1.3,
            alpha=0.3 if many else 1.0,
            label=cmp.label(m),
        )
    for cl in np.unique(r.comfort_level[members]):
        if np.isfinite(cl):  # a measured motion has no comfort level
            ax.axhline(cl, color="k", ls="--", lw=1.0)
    ax.set_title(r.joints[joint], fontsize=9)
    ax.set_xlabel("t [s]", fontsize=8)
    ax.set_ylabel("ratio |τ|/τmax", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_ylim(0, max(1.05, float(np.nanmax(r.ratio[members, :, joint])) * 1.05))
    ax.grid(True, color="0.92", lw=0.6)


def draw_comfort(ax, cmp: Comparison, members: Sequence[int] | None = None) -> None:
    """Comfort (the highest ratio over the body) against time for ``members``, with the
    comfort level cl dashed."""
    r = cmp.result
    members = list(range(len(r))) if members is None else list(members)
    for m, colour in zip(members, agent_colours(len(members)), strict=True):
        k = int(r.steps[m])
        ax.plot(r.t[m, : k + 1], r.comfort[m, : k + 1], color=colour, lw=1.2, label=cmp.label(m))
    for cl in np.unique(r.comfort_level[members]):
        ax.axhline(cl, color="k", ls="--", lw=1.0, label=f"comfort level cl {cl:g}")
    ax.set_xlabel("t [s]", fontsize=8)
    ax.set_ylabel("comfort (highest ratio |τ|/τmax)", fontsize=8)
    ax.set_title("Comfort against time", fontsize=9)
    ax.set_ylim(0, max(1.05, float(np.nanmax(r.comfort[members])) * 1.05))
    ax.tick_params(labelsize=7)
    ax.grid(True, color="0.92", lw=0.6)
    ax.legend(fontsize=7, loc="lower right")


def draw_timeline(ax, cmp: Comparison, members: Sequence[int] | None = None) -> None:
    """One bar per member over time [s], coloured by the strategy of each step, with the
    member's status at its end."""
    r = cmp.result
    members = list(range(len(r))) if members is None else list(members)
    used = set()
    for row, m in enumerate(members):
        k = int(r.steps[m])
        t = r.t[m, : k + 1]
        strat = r.strategy[m, 1 : k + 1]
        # runs of one strategy; a member stopped at its start has none
        starts = np.r_[0, np.flatnonzero(np.diff(strat)) + 1] if k else np.array([], int)
        ends = np.r_[starts[1:], k] if k else np.array([], int)
        for a, b in zip(starts, ends, strict=True):
            name = STRATEGIES[int(strat[a])]
            used.add(name)
            ax.broken_barh(
                [(t[a], max(t[b] - t[a], 1e-3))],
                (row - 0.35, 0.7),
                color=STRATEGY_COLOURS[name],
            )
        ax.text(
            (t[-1] if k else 0.0) + 0.02 * max(float(np.max(r.t[members].max())), 1e-3),
            row,
            f"{r.status[m]} ({k} steps)",
            va="center",
            fontsize=7,
        )
    ax.set_yticks(range(len(members)), [cmp.label(m) for m in members], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("t [s]", fontsize=8)
    ax.tick_params(axis="x", labelsize=7)
    tmax = max(float(np.max([r.t[m, int(r.steps[m])] for m in members])), 1e-3)
    ax.set_xlim(0, tmax * 1.3)
    ax.grid(True, axis="x", color="0.92", lw=0.6)
    ax.set_axisbelow(True)
    ax.legend(
        handles=strategy_handles(used),
        loc="upper center",
        bbox_to_anchor=(0.5, -0.08 if len(members) > 6 else -0.2),
        ncol=4,
        fontsize=8,
        frameon=False,
    )


def draw_sweep(ax, cmp: Comparison) -> None:
    """The highest ratio of a held posture against load per agent (the moving peaks are held
    at max(cl, peak_level) by the timing, so they say little here), each point marked
    reached (o) or not (x), and the maximum acceptable load (``cmp.max_load``: a scan, then
    a bisection below the first failure) as a vertical dotted line."""
    r = cmp.result
    colours = agent_colours(cmp.n_agents)
    s = r.summary()
    for a, colour in enumerate(colours):
        ms = [cmp.member(a, k) for k in range(len(cmp.loads_N))]
        loads = np.array(cmp.loads_N)
        mc = s.max_held_comfort.to_numpy()[ms]
        ok = s.status.to_numpy()[ms] == "reached"
        ax.plot(loads, mc, color=colour, lw=1.2, label=str(r.agent[ms[0]]))
        ax.plot(loads[ok], mc[ok], "o", color=colour, ms=5)
        ax.plot(loads[~ok], mc[~ok], "x", color=colour, ms=7, mew=1.5)
        if cmp.max_load is not None:
            x = float(cmp.max_load.max_load_N.iloc[a])
            if np.isfinite(x):
                ax.axvline(x, color=colour, ls=":", lw=1.2)
    ax.axhline(float(r.comfort_level[0]), color="k", ls="--", lw=1.0)
    ax.set_xlabel("load [N]")
    ax.set_ylabel("highest ratio of a held posture")
    ax.grid(True, color="0.92", lw=0.6)
    handles, _ = ax.get_legend_handles_labels()
    handles += [
        Line2D([], [], marker="o", ls="", color="k", label="reached"),
        Line2D([], [], marker="x", ls="", color="k", label="not reached"),
        Line2D([], [], ls="--", color="k", label="comfort level cl"),
    ]
    if cmp.max_load is not None:
        handles.append(Line2D([], [], ls=":", color="k", label="maximum acceptable load"))
    ax.legend(handles=handles, fontsize=8, loc="best")


def draw_max_load(ax, cmp: Comparison) -> None:
    """Per agent, a bar to the maximum acceptable load [N] (``cmp.max_load``: a scan, then a
    bisection below the first failure), an x at the lightest load not reached above it, and
    the compared load as a vertical line."""
    ml = cmp.max_load
    colours = agent_colours(cmp.n_agents)
    rows = np.arange(len(ml))[::-1]  # the first agent on top
    best = ml.max_load_N.fillna(0.0).to_numpy()
    ax.barh(rows, best, color=colours, height=0.55)
    failed = ml.failed_load_N.to_numpy()
    ax.plot(failed, rows, "x", color="k", ms=7, mew=1.5, ls="", label="lightest load not reached")
    for y, x, fail in zip(rows, best, failed, strict=True):
        capped = np.isnan(fail)
        # the value beyond the x (the bisection leaves the two within a newton or so)
        ax.text(
            x if capped else max(x, fail), y, f"   {'≥ ' if capped else ''}{x:.1f} N",
            va="center", fontsize=8,
        )  # fmt: skip
    ax.axvline(float(cmp.loads_N[0]), color="0.4", ls="--", lw=1.0, label="compared load")
    ax.set_yticks(rows, [str(a) for a in ml.agent])
    ax.set_xlabel("load [N]")
    ax.set_xlim(0, max(1.2 * float(np.nanmax(np.r_[best, failed, cmp.loads_N[0]])), 1.0))
    ax.grid(True, axis="x", color="0.92", lw=0.6)
    ax.set_axisbelow(True)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, frameon=False)


def draw_distributions(axes, cmp: Comparison) -> None:
    """Four axes: the share that reaches the goal, and histograms of duration, max comfort
    and limiting joint over the population."""
    s = cmp.result.summary()
    a0, a1, a2, a3 = axes
    counts = s.status.value_counts()
    labels = [x for x in ("reached", "aborted", "step_limit") if x in counts]
    values = [int(counts[x]) for x in labels]
    colours = {"reached": "#1b7837", "aborted": "#b2182b", "step_limit": "#e08214"}
    a0.bar(labels, values, color=[colours[x] for x in labels])
    for i, v in enumerate(values):
        a0.text(i, v, f"{v} ({100 * v / len(s):.0f} %)", ha="center", va="bottom", fontsize=8)
    a0.set_title(f"status of {len(s)} agents", fontsize=9)
    a0.set_ylabel("agents")
    reached = s.status == "reached"
    a1.hist(
        [s.duration_s[reached], s.duration_s[~reached]],
        bins=_bins(s.duration_s),
        stacked=True,
        color=["#1b7837", "#b2182b"],
        label=["reached", "not reached"],
    )
    a1.set_xlabel("duration [s]")
    a1.set_ylabel("agents")
    a1.legend(fontsize=7)
    a1.set_title("duration", fontsize=9)
    a2.hist(s.max_held_comfort, bins=_bins(s.max_held_comfort), color="#2166ac")
    a2.axvline(float(s.comfort_level.iloc[0]), color="k", ls="--", lw=1.0, label="cl")
    a2.set_xlabel("highest ratio of a held posture")
    a2.set_ylabel("agents")
    a2.legend(fontsize=7)
    a2.set_title("held comfort", fontsize=9)
    lim = s.limiting_joint.value_counts()
    a3.bar(lim.index.tolist(), lim.to_numpy(), color="#762a83")
    a3.set_title("limiting joint", fontsize=9)
    a3.set_ylabel("agents")
    a3.tick_params(axis="x", labelsize=7, rotation=30)
    for ax in axes:
        ax.grid(True, axis="y", color="0.92", lw=0.6)
        ax.set_axisbelow(True)
        ax.tick_params(labelsize=7)


def _bins(values, most: int = 15):
    """Histogram bins: ``most`` over the values' range, or one bin 0.1 wide around values that
    are (nearly) all the same (a minimum-jerk plan rides its peak level)."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if len(x) == 0 or np.ptp(x) < 1e-6 * max(1.0, float(np.abs(x).max())):
        centre = float(x.mean()) if len(x) else 0.0
        return np.array([centre - 0.05, centre + 0.05])
    return most
