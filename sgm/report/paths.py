"""Drawings of planned paths in the sagittal plane, like the paper's Figures A2-A11."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure as MplFigure
from matplotlib.lines import Line2D

from ..kinematics import forward_kinematics, point_position
from ..planner.monitor import STRATEGIES
from ..planner.result import PlanResult

__all__ = ["PathView", "animate_path", "path_figure", "paths_overlay"]

MEASURED_COLOUR = "#4d4d4d"
COMPARE_COLOURS = ("#2c7fb8", "#7fbc41", "#8073ac")

STRATEGY_COLOURS = {
    "available_torque": "#1b7837",
    "reducing_moment": "#e08214",
    "pull_back": "#c51b7d",
    "added_joints": "#542788",
    "recoil": "#35978f",
    "jerk": "#fdb863",
}
LABELS = {
    "available_torque": "Available Torque",
    "reducing_moment": "Reducing Moment",
    "pull_back": "Pull Back",
    "added_joints": "Added Joints",
    "recoil": "Recoil",
    "jerk": "Jerk",
}


def effector_label(end_effectors) -> str:
    """``hand`` for grips, else the end effector's name in words (``upper trunk``)."""
    names = tuple(end_effectors)
    if not names or any(n.startswith("grip") for n in names):
        return "hand"
    return names[0].replace("_", " ")


@dataclass(frozen=True, eq=False)
class PathView:
    """What a path drawing needs of one motion: a plan's member, a saved plan, or a measured
    motion.

    Attributes
    ----------
    joint_xyz, point_xyz
        Joint positions (S, n, 3) and body points' positions (S, p, 3) [m].
    parent, points
        Each joint's parent (−1 on the foot); the body points' (name, link).
    hand
        Hand position (S, 3) [m].
    strategy
        The strategy name of each point (``start`` first), or None (one colour).
    goal
        The goal (3,) [m], or None.
    seat_height_m
        Height of the seat surface [m], NaN without a seat.
    effector
        What the path is of, for the legend: ``hand``, or the end effector's name (the chair
        rise's ``upper trunk``).
    """

    joint_xyz: np.ndarray
    point_xyz: np.ndarray
    parent: tuple[int, ...]
    points: tuple[tuple[str, int], ...]
    hand: np.ndarray
    strategy: np.ndarray | None = None
    goal: np.ndarray | None = None
    seat_height_m: float = float("nan")
    effector: str = "hand"

    @property
    def steps(self) -> int:
        """The last point's index."""
        return len(self.hand) - 1

    @classmethod
    def from_result(cls, r: PlanResult, i: int = 0) -> PathView:
        """Member ``i`` of a plan."""
        k = int(r.steps[i]) + 1
        names = np.array([*STRATEGIES, "start"])[r.strategy[i, :k]]
        return cls(
            r.joint_xyz[i, :k],
            r.point_xyz[i, :k],
            r.parent,
            r.points,
            r.hand[i, :k],
            names,
            r.goal[i],
            float(r.seat_height_m[i]),
            effector_label(r.figure.end_effectors),
        )

    @classmethod
    def from_figure(cls, fig, q, strategy=None, goal=None) -> PathView:
        """Postures ``q`` [rad] (S, n) of a sized figure (a batch of one), e.g. a measured
        :class:`~sgm.motion.Motion` (``motion.q[0]``)."""
        body = fig.body
        q = np.asarray(q, dtype=float)
        qb = q[:, None, :] if body.batch_shape else q
        s = len(q)
        joints = np.asarray(forward_kinematics(body, qb).p).reshape(s, -1, 3)
        pts = np.stack(
            [np.asarray(point_position(body, qb, p)).reshape(s, 3) for p in body.points], 1
        )
        hand = np.mean(
            [np.asarray(point_position(body, qb, e)).reshape(s, 3) for e in fig.end_effectors],
            axis=0,
        )
        seat = fig.seat_height_m
        seat = float(np.asarray(seat).reshape(-1)[0]) if seat is not None else float("nan")
        return cls(
            joints,
            pts,
            tuple(int(p) for p in body.parent),
            tuple((p, int(v[0])) for p, v in body.points.items()),
            hand,
            None if strategy is None else np.asarray(strategy),
            goal,
            seat,
            effector_label(fig.end_effectors),
        )


def _view(r, i: int) -> PathView:
    return r if isinstance(r, PathView) else PathView.from_result(r, i)


def _skeleton(ax, v: PathView, k: int, colour: str, alpha: float, lw: float) -> None:
    """The stick figure at point k: joints to parents, points to their link."""
    j = v.joint_xyz[k][:, [0, 2]]
    p = v.point_xyz[k][:, [0, 2]]
    foot = np.array([[j[0, 0], 0.0], j[0]])
    ax.plot(*foot.T, color=colour, alpha=alpha, lw=lw, solid_capstyle="round")
    for c, parent in enumerate(v.parent):
        if parent >= 0:
            ax.plot(*np.array([j[parent], j[c]]).T, color=colour, alpha=alpha, lw=lw)
    for (name, link), xy in zip(v.points, p, strict=True):
        ax.plot(*np.array([j[link], xy]).T, color=colour, alpha=alpha, lw=lw)
        if name == "head":  # the vertex: the head's circle hangs below it, along the neck
            up = xy - j[link]
            up = up / max(float(np.hypot(*up)), 1e-9)
            ax.add_patch(_circle(xy - 0.09 * up, 0.09, colour, alpha))
    ax.plot(*j.T, "o", color=colour, alpha=alpha, ms=2.5)


def _circle(xy, radius, colour, alpha):
    from matplotlib.patches import Circle

    return Circle(xy, radius, fill=False, color=colour, alpha=alpha, lw=1.2)


def _hand_path(ax, v: PathView, lw: float = 2.0, single_colour: str | None = None, upto=None):
    k = v.steps if upto is None else upto
    xz = v.hand[: k + 1][:, [0, 2]]
    if v.strategy is None or single_colour is not None:
        ax.plot(
            xz[:, 0],
            xz[:, 1],
            color=single_colour or MEASURED_COLOUR,
            lw=lw,
            solid_capstyle="round",
        )
        return xz
    for s in range(k):
        name = str(v.strategy[s + 1])
        ax.plot(
            xz[s : s + 2, 0],
            xz[s : s + 2, 1],
            color=STRATEGY_COLOURS.get(name, MEASURED_COLOUR),
            lw=lw,
            solid_capstyle="round",
        )
    return xz


def _seat(ax, v: PathView) -> None:
    """A chair: the seat surface behind the knees at its height, and its legs."""
    h = float(v.seat_height_m)
    if not np.isfinite(h):
        return
    names = [p for p, _ in v.points]
    seat_x = v.point_xyz[0, names.index("seat"), 0] if "seat" in names else 0
    x0, x1 = seat_x - 0.22, seat_x + 0.2
    ax.plot([x0, x1], [h, h], color="0.35", lw=3, solid_capstyle="butt")
    for x in (x0 + 0.02, x1 - 0.02):
        ax.plot([x, x], [0, h], color="0.55", lw=1.5)
    ax.plot([x0 + 0.02, x0 + 0.02], [h, h + 0.45], color="0.55", lw=1.5)


def _frame(ax, views: Sequence[PathView]) -> None:
    pts = np.concatenate(
        [v.joint_xyz.reshape(-1, 3) for v in views]
        + [v.point_xyz.reshape(-1, 3) for v in views]
        + [v.goal[None] for v in views if v.goal is not None]
    )
    lo, hi = pts[:, [0, 2]].min(0), pts[:, [0, 2]].max(0)
    if np.isfinite(views[0].seat_height_m):  # the chair drawn behind the seat point
        lo[0] = min(lo[0], float(views[0].point_xyz[0, :, 0].min()) - 0.25)
    pad = 0.12
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(0.0 - 0.03, hi[1] + pad)
    ax.axhline(0.0, color="0.4", lw=1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x, anterior [m]")
    ax.set_ylabel("z, height [m]")
    ax.grid(True, color="0.92", lw=0.6)
    ax.set_axisbelow(True)


def _frame_all(ax, results) -> None:
    """Axes that hold every result's path and postures (the later ones may reach further)."""
    _frame(ax, [_view(results[0][0], results[0][1])])
    for r, m, _ in results[1:]:
        v = _view(r, m)
        pts = np.concatenate([v.joint_xyz.reshape(-1, 3), v.point_xyz.reshape(-1, 3)])
        (x0, x1), (_, z1) = ax.get_xlim(), ax.get_ylim()
        ax.set_xlim(min(x0, pts[:, 0].min() - 0.12), max(x1, pts[:, 0].max() + 0.12))
        ax.set_ylim(-0.03, max(z1, pts[:, 2].max() + 0.12))


def _legend(ax, handles, ncol: int = 2) -> None:
    """Below the drawing, so that it never hides the path or the goal."""
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.09),
        ncol=ncol,
        fontsize=8,
        frameon=False,
    )


def _member_title(r: PlanResult, i: int) -> str:
    s = r._summary_row(i)
    # a member that fell back from the default's coordinated pace says so
    legs_first = s["pace"] == "fixed" and r.options.posture_pace == "progress"
    return (
        f"{s['agent']} · {s['task']} · {s['nominal_load_N']:g} N · pe {s['pe']:g} · cl "
        f"{s['comfort_level']:g}\n{s['status']} in {s['steps']} steps, {s['duration_s']:.2f} s "
        f"({s['mode']}{', legs first' if legs_first else ''}), comfort held "
        f"{s['max_held_comfort']:.2f}, moving "
        f"{s['max_comfort']:.2f}, limiting {s['limiting_joint']}"
    )


def path_figure(
    r: PlanResult | PathView,
    member: int = 0,
    ghosts: int = 4,
    *,
    title: str | None = None,
    compare: Sequence[tuple[PathView, str]] = (),
) -> MplFigure:
    """The figure at its start and end, a few postures between, and the hand path coloured by
    strategy (the paper's Figures A2-A8).

    ``r`` is a plan (member ``member``) or a :class:`PathView` (a measured motion: one
    colour); ``compare`` adds other hand paths, e.g. a measured lift beside the plan, each
    with its label.
    """
    v = _view(r, member)
    fig = MplFigure(figsize=(6.4, 7.6), layout="constrained")
    ax = fig.add_subplot()
    k = v.steps
    _seat(ax, v)
    for g in np.linspace(0, k, ghosts + 2)[1:-1].round().astype(int):
        _skeleton(ax, v, g, "0.65", 0.5, 1.0)
    _skeleton(ax, v, 0, "#2166ac", 0.9, 2.0)
    _skeleton(ax, v, k, "#b2182b", 0.9, 2.0)
    _hand_path(ax, v)
    handles = [
        Line2D([], [], color="#2166ac", lw=2, label="start posture"),
        Line2D([], [], color="#b2182b", lw=2, label="end posture"),
    ]
    if v.goal is not None:
        ax.plot(*v.goal[[0, 2]], marker="*", ms=14, color="gold", mec="k", zorder=5)
        handles.append(
            Line2D([], [], marker="*", ls="", ms=12, color="gold", mec="k", label="goal")
        )
    for (other, label), colour in zip(compare, COMPARE_COLOURS, strict=False):
        _hand_path(ax, other, lw=1.6, single_colour=colour)
        handles.append(Line2D([], [], color=colour, lw=1.6, ls="-", label=label))
    _frame(ax, [v, *(o for o, _ in compare)])
    if v.strategy is None:
        handles.append(Line2D([], [], color=MEASURED_COLOUR, lw=2, label=f"{v.effector} path"))
    else:
        used = {str(s) for s in v.strategy[1:]}
        handles += [
            Line2D([], [], color=STRATEGY_COLOURS[s], lw=2, label=f"{v.effector}: {LABELS[s]}")
            for s in STRATEGIES
            if s in used
        ]
    _legend(ax, handles)
    if title is None and not isinstance(r, PathView):
        title = _member_title(r, member)
    if title:
        ax.set_title(title, fontsize=9)
    return fig


def paths_overlay(results: Sequence[tuple[PlanResult, int, str]], title: str) -> MplFigure:
    """Hand paths of several plans over the start posture of the first (the paper's
    Figures A5, A7, A8: two loads compared). ``results`` holds (result, member, label)."""
    fig = MplFigure(figsize=(6.4, 7.6), layout="constrained")
    ax = fig.add_subplot()
    colours = ["#2166ac", "#b2182b", "#1b7837", "#762a83"]
    r0, m0, _ = results[0]
    v0 = _view(r0, m0)
    _seat(ax, v0)
    _skeleton(ax, v0, 0, "0.5", 0.8, 1.6)
    handles = []
    for (r, m, label), colour in zip(results, colours, strict=False):
        k = int(r.steps[m])
        v = _view(r, m)
        _skeleton(ax, v, k, colour, 0.45, 1.2)
        _hand_path(ax, v, lw=2.0, single_colour=colour)
        pb = np.flatnonzero(r.strategy[m, 1 : k + 1] == STRATEGIES.index("pull_back")) + 1
        if len(pb):
            ax.plot(*r.hand[m, pb][:, [0, 2]].T, "x", color=colour, ms=4, alpha=0.8)
        s = r._summary_row(m)
        handles.append(
            Line2D(
                [],
                [],
                color=colour,
                lw=2,
                label=f"{label}: {s['status']}, {s['steps']} steps, {s['duration_s']:.1f} s, "
                f"{s['pull_back_steps']} pull-back",
            )
        )
    ax.plot(*r0.goal[m0][[0, 2]], marker="*", ms=14, color="gold", mec="k", zorder=5)
    handles.append(Line2D([], [], marker="x", ls="", color="k", label="Pull Back steps"))
    _frame_all(ax, results)
    _legend(ax, handles, ncol=1)
    ax.set_title(title, fontsize=10)
    return fig


def animate_path(
    v: PathView,
    t,
    out,
    *,
    load_N=None,
    fps: float = 15.0,
    title: str = "",
) -> None:
    """Write an animation of ``v`` at times ``t`` [s] (S,) to ``out`` (``.gif`` with Pillow,
    ``.mp4`` with ffmpeg): the stick figure coloured by the current strategy, the load at the
    hand (``load_N`` [N], (S,)), the goal and seat, the hand path so far and a time stamp.

    Raises
    ------
    RuntimeError
        For ``.mp4`` where matplotlib finds no ffmpeg, or another suffix.
    """
    from pathlib import Path

    from matplotlib import animation

    out = Path(out)
    suffix = out.suffix.lower()
    if suffix == ".gif":
        # a GIF's frame delay is in hundredths of a second: take the nearest rate it can
        # hold, so that the motion plays in real time (15 fps would play at 16.7)
        cs = max(round(100.0 / fps), 1)
        fps = 100.0 / cs
        # the writer truncates 1000/fps to whole milliseconds (29.99 → 29, which Pillow then
        # stores as 2 hundredths): a hair above the delay keeps it at cs hundredths
        writer = animation.PillowWriter(fps=100.0 / (cs + 1e-7))
    elif suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise RuntimeError(
                "writing .mp4 needs ffmpeg, which matplotlib did not find on this machine; "
                "install ffmpeg or write a .gif"
            )
        writer = animation.FFMpegWriter(fps=fps)
    else:
        raise RuntimeError(f"unknown animation type {suffix!r}; expected .gif or .mp4")
    t = np.asarray(t, dtype=float)
    frames = np.searchsorted(t, t[0] + np.arange(0.0, t[-1] - t[0] + 1e-9, 1.0 / fps))
    frames = np.clip(frames, 0, len(t) - 1)
    load = None if load_N is None else np.broadcast_to(np.asarray(load_N, float), t.shape)
    fig = MplFigure(figsize=(5.6, 6.4), layout="constrained")
    ax = fig.add_subplot()

    def draw(k: int) -> None:
        ax.clear()
        _seat(ax, v)
        name = None if v.strategy is None else str(v.strategy[k])
        colour = STRATEGY_COLOURS.get(name, MEASURED_COLOUR)
        _hand_path(ax, v, lw=1.6, upto=k)
        _skeleton(ax, v, k, colour, 0.95, 2.2)
        if v.goal is not None:
            ax.plot(*v.goal[[0, 2]], marker="*", ms=14, color="gold", mec="k", zorder=5)
        if load is not None and load[k] > 0:
            ax.plot(
                *v.hand[k][[0, 2]],
                marker="s",
                ms=6 + np.sqrt(load[k]),
                color="#8c510a",
                mec="k",
                zorder=6,
            )
        _frame(ax, [v])
        label = LABELS.get(name, name or "measured")
        ax.set_title(f"{title}\nt = {t[k]:.2f} s · {label}", fontsize=9)

    anim = animation.FuncAnimation(fig, draw, frames=frames, interval=1000.0 / fps)
    anim.save(str(out), writer=writer)
