"""``sgm assess --report``: a measured motion in the PDF pages of ``sgm compare``.

The compare report is drawn from a :class:`~sgm.report.compare.Comparison` (a batch
:class:`~sgm.planner.PlanResult` and what it was planned from). :func:`measured_comparison`
builds one for a measured motion, a batch of one member: its angles, the assessment's
torques, τmax, ratios and percent capable, the hand path and the balance, with status
``measured``, no strategy (every frame is the ``start`` point, so no planner strategy is
claimed) and a task whose goal is the last hand position. :func:`assess_report_pdf` writes
the compare report's pages for it (:func:`sgm.report.pdf.comparison_pages`), with a cover
of its own (the source, mapping, filter and the flagged frames) in place of the compare
cover, and a page of flagged frames in place of the strategy timeline.
"""

from __future__ import annotations

import dataclasses
import io
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure as MplFigure

from sass.agent import stack

from ..figure import build_figure
from ..planner import PlannerOptions, PlanResult, load_task
from .compare import Comparison, toolkit_version
from .paths import PathView
from .pdf import A4, ReportHeader, comparison_pages

__all__ = ["assess_report_pdf", "measured_comparison", "measured_result"]

#: The compare pages left out: a measured motion has no planner strategy.
SKIPPED_PAGES = ("Cover", "Strategy timeline")


def _wide(table: pd.DataFrame, column: str, joints) -> np.ndarray:
    """(1, S, n) of one column of the tidy assessment table, joints in figure order."""
    wide = table.pivot(index="step", columns="joint", values=column)
    return wide[list(joints)].to_numpy()[None]


def measured_result(measured, table: pd.DataFrame, traj: pd.DataFrame, row: dict, agent):
    """A :class:`~sgm.planner.PlanResult` of one member holding a measured motion.

    Parameters
    ----------
    measured
        The :class:`~sgm.io.measured.MeasuredMotion`.
    table, traj, row
        Its assessment (:func:`~sgm.io.measured.assess_measured`), per-frame table
        (:func:`~sgm.io.measured.trajectory_table`) and summary
        (:func:`~sgm.io.measured.measured_summary`).
    agent
        The :class:`~sass.agent.Agent` the figure was sized for.
    """
    m = measured.motion
    fig = build_figure(stack([agent]), m.figure.name)
    joints = m.joints
    s = len(traj)
    view = PathView.from_figure(m.figure, m.q[0])
    ratio = _wide(table, "ratio", joints)
    hand = traj[["hand_x_m", "hand_y_m", "hand_z_m"]].to_numpy()
    one = np.ones((1, s))
    flags = f"{row['frames_flagged']} of {s} frames flagged"
    reason = f"measured motion {Path(measured.source).name}: {flags}" + (
        f" ({row['frames_feet_off_floor']} feet off the floor)"
        if row["frames_feet_off_floor"]
        else ""
    )
    if row["missing_joints"]:
        reason += f"; missing joints {row['missing_joints']}"
    return PlanResult(
        figure=fig,
        task=np.array([Path(measured.source).name]),
        agent=np.array([row["agent"]]),
        mode=np.array([row["mode"]]),
        status=np.array(["measured"]),
        reason=np.array([reason]),
        reason_code=np.array(["reached"]),
        nominal_load_N=np.array([row["load_N"]]),
        pe=np.array([np.nan]),
        comfort_level=np.array([np.nan]),
        goal=hand[-1][None],
        steps=np.array([s - 1]),
        t=m.t - m.t[:, :1],  # a plan starts at 0 s (its summary reads duration off t)
        q=m.q,
        qdot=m.qdot,
        qddot=m.qddot,
        hand=hand[None],
        load_N=traj["load_N"].to_numpy()[None],
        seat_N=np.zeros((1, s)),
        tau=_wide(table, "tau_Nm", joints),
        tau_max=_wide(table, "tau_max_Nm", joints),
        ratio=ratio,
        comfort=ratio.max(-1),
        percent_capable=_wide(table, "percent_capable", joints),
        strategy=-one.astype(int),
        balance_margin_m=traj["balance_margin_m"].to_numpy()[None],
        limiting_joint=np.array([list(joints).index(row["limiting_joint"])]),
        abort_step=np.array([-1]),
        joint_xyz=view.joint_xyz[None],
        point_xyz=view.point_xyz[None],
        options=PlannerOptions(segment_weight=bool(m.figure.segment_weight)),
        compute_time_s=0.0,
    )


def measured_comparison(measured, table, traj, row, agent) -> Comparison:
    """A :class:`~sgm.report.compare.Comparison` of one member, the measured motion, for
    the compare report's pages; its task (a shipped task renamed, goal at the last hand
    position) only carries the names and numbers the pages print."""
    r = measured_result(measured, table, traj, row, agent)
    base = load_task("lift-middle-shelf")
    hand = r.hand[0]
    task = dataclasses.replace(
        base,
        name=Path(measured.source).stem,
        figure=measured.motion.figure.name,
        goal=(float(hand[-1, 0]), float(hand[-1, 2])),
        description=f"measured motion ({row['mode']} assessment)",
        source=str(measured.source),
    ).with_(load_N=float(row["load_N"]))
    return Comparison(r, task, stack([agent]), (float(row["load_N"]),), r.options)


def _cover(fig: MplFigure, cmp: Comparison, row: dict, header: ReportHeader, toc) -> None:
    """The cover: what was assessed, how, and what was flagged."""
    r = cmp.result
    lines = [
        ("Task name", header.task_name),
        ("Analyst", header.analyst or "–"),
        ("Company", header.company or "–"),
        ("Date", header.date),
        ("Comment", header.comment or "–"),
        ("Motion file", row["source"]),
        ("Mapping", row["mapping"]),
        ("Agent", f"{row['agent']} (figure {row['figure']})"),
        ("Load", f"{row['load_N']:g} N"),
        ("Assessment", f"{row['mode']} (torques {r.options.torque_model})"),
        (
            "Filter",
            "none" if not row["cutoff_hz"] else f"zero-lag Butterworth, {row['cutoff_hz']:g} Hz",
        ),
        ("Frames", f"{row['frames']} over {row['duration_s']:.2f} s"),
        ("Max comfort", f"{row['max_comfort']:.2f} at {row['max_comfort_t_s']:.2f} s"),
        ("Limiting joint", row["limiting_joint"]),
        ("Min balance margin", f"{row['min_balance_margin_m']:.3f} m"),
        ("Feet off the floor", f"{row['frames_feet_off_floor']} frames"),
        ("Missing joints", row["missing_joints"] or "none"),
        ("Notes", row["notes"] or "–"),
        ("Toolkit", f"sgm {toolkit_version()}"),
    ]
    fig.text(
        0.06,
        0.93,
        "Strength Guided Motion: assessment of a measured motion",
        fontsize=15,
        weight="bold",
    )
    y = 0.89
    for label, value in lines:
        text = str(value)
        wrapped = "\n".join(text[i : i + 90] for i in range(0, max(len(text), 1), 90))
        fig.text(0.06, y, f"{label}:", fontsize=9, weight="bold", va="top")
        fig.text(0.26, y, wrapped, fontsize=8.5, va="top")
        y -= 0.021 * (wrapped.count("\n") + 1)
    if toc:
        y -= 0.02
        fig.text(0.06, y, "Contents", fontsize=11, weight="bold")
        for n, title in toc:
            y -= 0.0165
            fig.text(0.08, y, title, fontsize=8.5)
            fig.text(0.7, y, f"page {n}", fontsize=8.5)


def _flags_page(fig: MplFigure, measured, traj: pd.DataFrame) -> None:
    """Per frame: the comfort (largest ratio) and the flagged frames (feet off the floor,
    a missing joint) shaded, so that the torques of those frames are read with the flags."""
    ax = fig.add_axes((0.1, 0.55, 0.82, 0.33))
    t = traj["t_s"].to_numpy() - traj["t_s"].iloc[0]  # from 0 s, as on the other pages
    ax.plot(t, traj["comfort"], color="k", lw=1.2, label="comfort (largest ratio)")
    off = measured.feet_off_floor
    ax.fill_between(
        t,
        0,
        1,
        where=off,
        color="C3",
        alpha=0.25,
        step="mid",
        transform=ax.get_xaxis_transform(),
        label="feet off the floor",
    )
    ax.set_xlabel("t [s]")
    ax.set_ylabel("ratio [-]")
    ax.grid(True, color="0.92", lw=0.6)
    ax.legend(fontsize=8, loc="upper right")
    missing = [
        j for j, col in zip(measured.motion.joints, measured.missing.T, strict=True) if col.any()
    ]
    fig.text(
        0.1, 0.47, f"frames with the feet off the floor: {int(off.sum())} of {len(t)}", fontsize=9
    )
    fig.text(
        0.1,
        0.445,
        "joints the source lacks (held at 0, never filled): " + (", ".join(missing) or "none"),
        fontsize=9,
    )


def assess_report_pdf(measured, table, traj, row, agent, header: ReportHeader | None = None):
    """The compare report's pages for a measured motion, as PDF bytes (A4, searchable).

    Parameters
    ----------
    measured, table, traj, row
        The motion and its assessment (see :func:`measured_result`).
    agent
        The :class:`~sass.agent.Agent` of the figure.
    header
        Analyst, company, date, task name, comment (the task name defaults to the file's).
    """
    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages

    cmp = measured_comparison(measured, table, traj, row, agent)
    header = (header or ReportHeader()).filled(cmp.task.name)
    missing = [
        j for j, col in zip(measured.motion.joints, measured.missing.T, strict=True) if col.any()
    ]
    pages = [
        (title, _marking_missing(draw, missing) if title.startswith("Ratio") else draw)
        for title, draw in comparison_pages(cmp, header, planned=False)
        if not title.startswith(SKIPPED_PAGES)
    ]
    pages.append(("Flagged frames", lambda f: _flags_page(f, measured, traj)))
    titles = ["Cover: measured motion, assessment, flags", *(t for t, _ in pages)]
    toc = list(enumerate(titles, start=1))
    buf = io.BytesIO()
    meta = header.pdf_metadata(f"assessment of {Path(measured.source).name}")
    with matplotlib.rc_context({"pdf.fonttype": 42, "font.size": 8}):
        with PdfPages(buf, metadata=meta) as pdf:
            fig = MplFigure(figsize=A4)
            _cover(fig, cmp, row, header, toc)
            _footer(fig, header, 1, len(titles))
            pdf.savefig(fig)
            for n, (title, draw) in enumerate(pages, start=2):
                fig = MplFigure(figsize=A4)
                draw(fig)
                fig.text(0.06, 0.965, title, fontsize=13, weight="bold", va="top")
                _footer(fig, header, n, len(titles))
                pdf.savefig(fig)
    return buf.getvalue()


def _marking_missing(draw, missing: list[str]):
    """``draw`` (the ratio page), with the panel of each joint the source lacks titled so:
    its ratio is of the joint held at 0, not of a measured angle."""

    def marked(fig: MplFigure) -> None:
        draw(fig)
        for ax in fig.axes:
            if ax.get_title() in missing:
                ax.set_title(f"{ax.get_title()} (not in the source: held at 0)", fontsize=9)

    return marked


def _footer(fig: MplFigure, header: ReportHeader, n: int, total: int) -> None:
    who = f" · {header.analyst}" if header.analyst else ""
    fig.text(0.06, 0.025, f"{header.task_name} · {header.date}{who}", fontsize=7, color="0.4")
    fig.text(0.94, 0.025, f"page {n} of {total}", fontsize=7, color="0.4", ha="right")
