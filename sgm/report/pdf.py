"""The comparison report: A4 pages written with matplotlib's ``PdfPages`` (vector).

Pages: a cover (header fields, task and parameters, agents, traceability, and the contents
on reports longer than four pages), the summary table, percent capable per joint, the load
sweep or the population's distributions where asked for, the hand paths overlaid, keyframe
strips, ratio against time per joint and strategy timelines. Every table is drawn from a
frame of :mod:`sgm.report.compare`.
"""

from __future__ import annotations

import datetime as _dt
import io
import re
import textwrap
import tomllib
from collections.abc import Callable
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure as MplFigure

from .compare import (
    Comparison,
    agents_frame,
    capable_frame,
    provenance_frame,
    summary_frame,
    sweep_frame,
    toolkit_version,
)
from .drawing import (
    agent_colours,
    draw_comfort,
    draw_distributions,
    draw_keyframes,
    draw_max_load,
    draw_overlay,
    draw_ratio,
    draw_sweep,
    draw_timeline,
    strip_width,
)

__all__ = [
    "A4",
    "ReportHeader",
    "comparison_pages",
    "page_titles",
    "read_header",
    "report_pdf",
]

#: A4 portrait [inch].
A4 = (8.27, 11.69)
#: Reports with more pages than this get a table of contents on the cover.
TOC_AFTER = 4
ROWS_PER_PAGE = 28
#: Up to this many members, the summary and percent-capable tables share a page.
SHORT_TABLES = 8
STRIPS_PER_PAGE = 4
TIMELINES_PER_PAGE = 24
#: Above this many members, per-member pages (strips, timelines) are left out.
MAX_DRAWN_MEMBERS = 24


class HeaderError(ValueError):
    """A header config file that cannot be read; names the file and the key."""


@dataclass(frozen=True)
class ReportHeader:
    """The header fields of a report (those users of 3DSSPP expect).

    Attributes
    ----------
    analyst, company, date, task_name, comment
        Free text; ``date`` defaults to today (ISO), ``task_name`` to the task's name.
    """

    analyst: str = ""
    company: str = ""
    date: str = ""
    task_name: str = ""
    comment: str = ""

    def filled(self, task_name: str) -> ReportHeader:
        """With today's date and the task's name where they are empty."""
        return replace(
            self,
            date=self.date or _dt.date.today().isoformat(),
            task_name=self.task_name or task_name,
        )

    def as_dict(self) -> dict[str, str]:
        return asdict(self)

    def pdf_metadata(self, subject: str) -> dict[str, str]:
        """The PDF's document information: title from the task, author the analyst, subject
        the header's comment or ``subject``, creator this toolkit and its version."""
        return {
            "Title": f"Strength Guided Motion: {self.task_name}",
            "Author": self.analyst or "sgm",
            "Subject": self.comment or subject,
            "Creator": f"sgm {toolkit_version()}",
        }


def read_header(path, **overrides) -> ReportHeader:
    """Header fields from a small TOML file (a ``[report]`` table, or top-level keys
    ``analyst``, ``company``, ``date``, ``task_name``, ``comment``), then ``overrides``
    (those that are not None).

    Raises
    ------
    HeaderError
        For a file that is not TOML, an unknown key or a value that is not text.
    """
    values: dict[str, str] = {}
    if path is not None:
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except tomllib.TOMLDecodeError as exc:
            raise HeaderError(f"{path}: not a TOML file ({exc})") from None
        data = data.get("report", data)
        known = [f.name for f in fields(ReportHeader)]
        for key, value in data.items():
            if key not in known:
                raise HeaderError(f"{path}: unknown key {key!r}; expected one of {known}")
            if isinstance(value, _dt.date):
                value = value.isoformat()
            if not isinstance(value, str):
                raise HeaderError(f"{path}: {key} = {value!r}; expected text in quotes")
            values[key] = value
    values |= {k: v for k, v in overrides.items() if v is not None}
    return ReportHeader(**values)


# -- tables ---------------------------------------------------------------------------------
def _wrap(text: str, width: int) -> str:
    """``text`` wrapped at ``width`` characters; an agent spec (no spaces, such as
    ``male:50,stature=1.8034,mass=72.6``) breaks after a comma, not inside a number."""
    mark = "\x1f"  # a break allowed after each comma, then taken out again
    spaced = re.sub(r",(?! )", f",{mark} ", str(text))
    lines = textwrap.wrap(spaced, width)
    return "\n".join(line.replace(f"{mark} ", "").replace(mark, "") for line in lines) or ""


def _table(ax, frame: pd.DataFrame, widths, wrap=None, fontsize: float = 7.5, top=1.0):
    """Draw ``frame`` (already text) as a table filling the axes' width from ``top`` down:
    bold header, shaded alternate rows, cells wrapped at ``wrap`` characters (name →
    width)."""
    ax.axis("off")
    wrap = wrap or {}
    cells = [
        [_wrap(v, wrap[c]) if c in wrap else str(v) for c, v in row.items()]
        for _, row in frame.iterrows()
    ]
    lines = [max(1, *(c.count("\n") + 1 for c in row)) for row in cells]
    line_h = fontsize / 72 / (ax.get_position().height * ax.figure.get_figheight()) * 1.45
    heights = [0.0] + [line_h * n + line_h * 0.3 for n in lines]
    axes_w = ax.get_position().width * ax.figure.get_figwidth() * 72  # [pt]
    labels = [
        _wrap(c, max(4, int(w * axes_w / (fontsize * 0.62))))
        for c, w in zip(frame.columns, widths, strict=False)
    ]
    header_h = line_h * (1.3 + max(lab.count("\n") for lab in labels))
    heights[0] = header_h
    total = sum(heights)
    if total > top:  # shrink to fit the axes
        heights = [h * top / total for h in heights]
    tab = ax.table(
        cellText=cells or [[""] * len(frame.columns)],
        colLabels=labels,
        colWidths=list(widths),
        cellLoc="left",
        colLoc="left",
        bbox=None,
        loc="upper left",
    )
    tab.auto_set_font_size(False)
    tab.set_fontsize(fontsize)
    for (row, _col), cell in tab.get_celld().items():
        cell.set_height(heights[row] if row < len(heights) else line_h)
        cell.set_edgecolor("0.8")
        cell.set_linewidth(0.4)
        cell.PAD = 0.02
        if row == 0:
            cell.set_text_props(weight="bold")
            cell.set_facecolor("#e8e8e8")
        elif row % 2 == 0:
            cell.set_facecolor("#f6f6f6")
        cell.get_text().set_verticalalignment("center")
    return tab


def _fmt(x, spec: str) -> str:
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "–"
    return format(x, spec)


def summary_table(cmp: Comparison) -> pd.DataFrame:
    """The PDF's summary table (text): member label, load, status, duration, path length,
    max comfort, limiting joint, Pull Back steps, the peak L5/S1 compression and reason, from
    :func:`summary_frame`."""
    s = summary_frame(cmp)
    return pd.DataFrame(
        {
            "agent": [cmp.label(m) for m in range(len(s))],
            "load [N]": [_fmt(x, "g") for x in s.nominal_load_N],
            "status": s.status,
            "duration [s]": [_fmt(x, ".2f") for x in s.duration_s],
            "path [m]": [_fmt(x, ".2f") for x in s.path_length_m],
            "held comfort": [_fmt(x, ".2f") for x in s.max_held_comfort],
            "max comfort": [_fmt(x, ".2f") for x in s.max_comfort],
            "limiting joint": s.limiting_joint,
            "Pull Back steps": [  # a measured motion had no planner: none to count
                "–" if st == "measured" else str(n)
                for st, n in zip(s.status, s.pull_back_steps, strict=True)
            ],
            "L5/S1 peak [N]": [_fmt(x, ".0f") for x in s.peak_l5s1_compression_N],
            "reason": s.reason,
        }
    )


def lowback_table(cmp: Comparison) -> pd.DataFrame:
    """Per member (text): the peak L5/S1 moment, compression and shear along the path and
    the shares of the path above the NIOSH action and maximum permissible limits, from
    :meth:`PlanResult.lowback <sgm.planner.result.PlanResult.lowback>` and the summary."""
    r, s = cmp.result, summary_frame(cmp)
    valid = r.valid
    lb = r.lowback

    def peak(x):
        return np.where(valid, np.abs(x), -np.inf).max(axis=1)

    return pd.DataFrame(
        {
            "agent": [cmp.label(m) for m in range(len(r))],
            "peak moment [N·m]": [_fmt(float(x), ".0f") for x in peak(lb.moment_Nm)],
            "peak compression [N]": [_fmt(x, ".0f") for x in s.peak_l5s1_compression_N],
            "peak shear [N]": [_fmt(float(x), ".0f") for x in peak(lb.shear_N)],
            "above AL [% of path]": [_fmt(100 * x, ".0f") for x in s.share_above_action_limit],
            "above MPL [% of path]": [_fmt(100 * x, ".0f") for x in s.share_above_mpl],
        }
    )


def capable_table(cmp: Comparison, value: str = "min_percent_capable") -> pd.DataFrame:
    """Members × joints (text): the lowest percent capable [%] (or the highest ratio) along
    the path, from :func:`capable_frame`."""
    c = capable_frame(cmp)
    wide = c.pivot(index="member", columns="joint", values=value)[list(cmp.result.joints)]
    spec = ".1f" if "percent_capable" in value else ".2f"
    out = wide.map(lambda x: _fmt(float(x), spec))
    out.insert(0, "agent", [cmp.label(m) for m in wide.index])
    return out.reset_index(drop=True)


# -- pages ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Page:
    title: str
    draw: Callable[[MplFigure], None]


def _chunks(n: int, size: int) -> list[range]:
    return [range(a, min(a + size, n)) for a in range(0, n, size)] or [range(0)]


def _pages(cmp: Comparison, header: ReportHeader, planned: bool = True) -> list[_Page]:
    """The pages of the report; ``planned=False`` for a measured motion (no workplace or
    planner drawn, see :func:`comparison_pages`)."""
    r = cmp.result
    b = len(r)
    pages = [_Page("Cover: task, agents, traceability", lambda f: _cover(f, cmp, header))]
    summ = summary_table(cmp)
    # percent capable of the held postures: the task's demand, not how fast each agent moves
    pc, mr = capable_table(cmp, "min_held_percent_capable"), capable_table(cmp, "max_ratio")
    if b <= SHORT_TABLES:
        pages.append(
            _Page(
                "Summary and percent capable per joint",
                lambda f: _summary_page(f, cmp, summ, range(b), pc, mr, planned),
            )
        )
    for k, rows in enumerate(_chunks(b, ROWS_PER_PAGE) if b > SHORT_TABLES else []):
        part = "" if b <= ROWS_PER_PAGE else f" ({k + 1})"
        pages.append(
            _Page(
                f"Summary{part}",
                lambda f, rows=rows: _summary_page(f, cmp, summ, rows, planned=planned),
            )
        )
    for k, rows in enumerate(_chunks(b, ROWS_PER_PAGE) if b > SHORT_TABLES else []):
        part = "" if b <= ROWS_PER_PAGE else f" ({k + 1})"
        pages.append(
            _Page(
                f"Percent capable and highest ratio per joint{part}",
                lambda f, rows=rows: _capable_page(f, cmp, pc, mr, rows),
            )
        )
    if cmp.sweep or cmp.max_load is not None:
        title = "Load sweep" + (" and maximum acceptable load" if cmp.max_load is not None else "")
        pages.append(_Page(title, lambda f: _sweep_page(f, cmp)))
    if cmp.population:
        pages.append(_Page("Population distributions", lambda f: _population_page(f, cmp)))
    paths = "Hand paths of all agents" if planned else "Hand path of the measured motion"
    pages.append(_Page(paths, lambda f: _overlay_page(f, cmp, planned)))
    if b <= MAX_DRAWN_MEMBERS:
        for k, rows in enumerate(_chunks(b, STRIPS_PER_PAGE)):
            part = "" if b <= STRIPS_PER_PAGE else f" ({k + 1})"
            pages.append(
                _Page(
                    f"Keyframes{part}",
                    lambda f, rows=rows: _strips_page(f, cmp, rows, planned),
                )
            )
    pages.append(_Page("Ratio against time per joint", lambda f: _ratio_page(f, cmp)))
    pages.append(_Page("Low-back load (L5/S1) against time", lambda f: _lowback_page(f, cmp)))
    if b <= MAX_DRAWN_MEMBERS * 2:
        for k, rows in enumerate(_chunks(b, TIMELINES_PER_PAGE)):
            part = "" if b <= TIMELINES_PER_PAGE else f" ({k + 1})"
            pages.append(
                _Page(
                    f"Strategy timeline{part}", lambda f, rows=rows: _timeline_page(f, cmp, rows)
                )
            )
    return pages


def page_titles(cmp: Comparison) -> list[str]:
    """The titles of the report's pages, in order (the table of contents)."""
    return [p.title for p in _pages(cmp, ReportHeader())]


def comparison_pages(
    cmp: Comparison, header: ReportHeader | None = None, planned: bool = True
) -> list[tuple[str, Callable[[MplFigure], None]]]:
    """The report's pages as ``(title, draw)`` pairs, for a document that embeds a
    comparison (``sgm demo``): ``draw(fig)`` draws the page's body into an A4 figure; the
    caller adds the title and page numbers.

    ``planned=False`` for a measured motion (``sgm assess --report``): the hand-path and
    keyframe pages draw no workplace (shelf, goal) and no planner marks, and the texts speak
    of the motion and its frames rather than a plan.
    """
    header = (header or ReportHeader()).filled(cmp.task.name)
    return [(p.title, p.draw) for p in _pages(cmp, header, planned)]


def _page_frame(fig: MplFigure, title: str, n: int, total: int, header: ReportHeader) -> None:
    fig.text(0.06, 0.965, title, fontsize=13, weight="bold", va="top")
    fig.text(
        0.06,
        0.025,
        f"{header.task_name} · {header.date}" + (f" · {header.analyst}" if header.analyst else ""),
        fontsize=7,
        color="0.35",
    )
    fig.text(0.94, 0.025, f"page {n} of {total}", fontsize=7, color="0.35", ha="right")


def _cover(fig: MplFigure, cmp: Comparison, header: ReportHeader, toc=None) -> None:
    t, r = cmp.task, cmp.result
    y = 0.93
    fig.text(0.06, y, "Strength Guided Motion: comparison of agents", fontsize=16, weight="bold")
    y -= 0.035
    fields_ = [
        ("Task name", header.task_name),
        ("Analyst", header.analyst),
        ("Company", header.company),
        ("Date", header.date),
        ("Comment", header.comment),
    ]
    for label, value in fields_:
        fig.text(0.06, y, f"{label}:", fontsize=9, weight="bold")
        fig.text(
            0.22,
            y,
            _wrap(value or "–", 95),
            fontsize=9,
            va="top" if "\n" in _wrap(value or "", 95) else "baseline",
        )
        y -= 0.02 * max(1, _wrap(value or "", 95).count("\n") + 1)
    y -= 0.012
    fig.text(0.06, y, "Task and parameters", fontsize=11, weight="bold")
    y -= 0.022
    loads = ", ".join(f"{x:g}" for x in cmp.loads_N)
    task_lines = [
        f"{t.name}: {t.description}" if t.description else t.name,
        f"task file: {t.source}",
        f"figure {t.figure} · load {loads} N · perceived exertion pe {t.perceived_exertion:g}"
        f" · comfort level cl {t.comfort_level:g} · rate control {t.mode} · torque model "
        f"{cmp.options.torque_model}",
        f"hand step {t.step_m:g} m · goal tolerance {t.tolerance_m:g} m · step cap "
        f"{t.max_steps} · planned in {r.compute_time_s:.1f} s",
    ]
    for line in task_lines:
        fig.text(0.06, y, _wrap(line, 120), fontsize=8, va="top")
        y -= 0.016 * (_wrap(line, 120).count("\n") + 1)
    y -= 0.012
    agents = agents_frame(cmp.agents)
    fig.text(0.06, y, f"Agents ({len(agents)})", fontsize=11, weight="bold")
    y -= 0.008
    if len(agents) <= 12:
        shown = pd.DataFrame(
            {
                "agent": agents.agent,
                "sex": agents.sex,
                "strength percentile": [f"{x:.1f}" for x in agents.percentile],
                "stature percentile": [f"{x:.1f}" for x in agents.stature_percentile],
                "stature [m]": [f"{x:.3f}" for x in agents.stature_m],
                "mass [kg]": [f"{x:.1f}" for x in agents.mass_kg],
                "age": agents.age,
                "hand": agents.hand,
                "fatigue [%]": [f"{100 * x:.0f}" for x in agents.fatigue],
            }
        )
    else:
        shown = _population_table(agents)
    h = 0.0175 * (len(shown) + 1.4)
    ax = fig.add_axes((0.06, y - h, 0.88, h))
    _table(
        ax,
        shown,
        [0.14, 0.06, 0.14, 0.14, 0.11, 0.1, 0.08, 0.08, 0.11][: len(shown.columns)]
        if len(agents) <= 12
        else [0.2, 0.2, 0.2, 0.2, 0.2],
    )
    y -= h + 0.025
    prov = _with_lowback(provenance_frame(cmp.database), cmp)
    fig.text(0.06, y, "Traceability", fontsize=11, weight="bold")
    y -= 0.02
    fig.text(0.06, y, f"toolkit version {toolkit_version()} · task file {t.source}", fontsize=7.5)
    y -= 0.015
    folders = {str(Path(p).parent) for p in prov.path}
    if len(folders) == 1:
        fig.text(0.06, y, f"workbooks in {folders.pop()}", fontsize=7.5)
        y -= 0.008
        table = prov.drop(columns="path")
        widths = [0.18, 0.55, 0.27]
    else:
        table = prov
        widths = [0.14, 0.3, 0.38, 0.18]
    h = 0.0165 * (len(table) + 1.4)
    ax = fig.add_axes((0.06, y - h, 0.88, h))
    _table(ax, table, widths, wrap={"path": 48}, fontsize=6.5)
    y -= h + 0.025
    if toc:
        fig.text(0.06, y, "Contents", fontsize=11, weight="bold")
        y -= 0.02
        for n, title in toc:
            fig.text(0.08, y, title, fontsize=8.5)
            fig.text(0.7, y, f"page {n}", fontsize=8.5)
            y -= 0.0165


def _with_lowback(prov: pd.DataFrame, cmp: Comparison) -> pd.DataFrame:
    """The traceability rows plus the low-back model's workbook (path, SHA-256, time)."""
    from ..lowback import model_for

    model = model_for(cmp.result.figure)
    p = Path(model.path)
    mtime = _dt.datetime.fromtimestamp(p.stat().st_mtime, tz=_dt.UTC)
    row = {
        "workbook": p.name,
        "path": str(p),
        "sha256": model.sha256,
        "modified": mtime.isoformat(timespec="seconds"),
    }
    return pd.concat([prov, pd.DataFrame([row])[list(prov.columns)]], ignore_index=True)


def _population_table(agents: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for sex, g in [("all", agents), *agents.groupby("sex")]:
        rows.append(
            {
                "group": f"{sex} ({len(g)})",
                "stature [m]": f"{g.stature_m.min():.2f}–{g.stature_m.max():.2f} "
                f"(median {g.stature_m.median():.2f})",
                "mass [kg]": f"{g.mass_kg.min():.0f}–{g.mass_kg.max():.0f} "
                f"(median {g.mass_kg.median():.0f})",
                "strength percentile": f"{g.percentile.min():.0f}–{g.percentile.max():.0f}",
                "left-handed": f"{int((g.hand == 'left').sum())}",
            }
        )
    return pd.DataFrame(rows)


def _summary_page(
    fig, cmp, summ: pd.DataFrame, rows: range, pc=None, mr=None, planned: bool = True
) -> None:
    part = summ.iloc[list(rows)]
    lines = sum(max(1, len(_wrap(x, 38).splitlines())) for x in part.reason)
    h = 0.84 if pc is None else 0.0145 * (lines + len(part) * 0.3 + 3)
    ax = fig.add_axes((0.04, 0.92 - h, 0.92, h))
    _table(
        ax,
        part,
        [0.1, 0.05, 0.08, 0.07, 0.06, 0.07, 0.07, 0.08, 0.07, 0.07, 0.28],
        wrap={"reason": 38, "agent": 14},
        fontsize=7,
    )
    note_y = 0.1 if pc is None else 0.92 - h - 0.012
    fig.text(
        0.04,
        note_y,
        f"duration: of the {'planned' if planned else 'measured'} motion; path: length of "
        "the hand path; held comfort: the highest ratio |τ|/τmax of a held posture (static\n"
        "torques); max comfort: the same with the motion's inertial terms"
        + (
            f" (the timing lets their peaks rise to {cmp.result.options.peak_level:g}·τmax)"
            if planned
            else " (from its rates, filtered)"
        )
        + ";\nlimiting joint: the joint of that "
        "ratio; Pull Back steps: steps taken away from the goal to relieve a joint;\nL5/S1 "
        "peak: the highest disc compression at L5/S1 along the path (Chaffin's "
        "single-equivalent-muscle model; NIOSH action limit 3400 N).",
        fontsize=7,
        color="0.3",
        va="top",
    )
    if pc is not None:
        _capable_page(fig, cmp, pc, mr, rows, top=note_y - 0.05)


def _capable_page(fig, cmp, pc, mr, rows: range, top: float = 0.92) -> None:
    n = len(rows)
    h = min(0.4, 0.018 * (n + 1.5))
    widths = [0.16] + [0.84 / (len(pc.columns) - 1)] * (len(pc.columns) - 1)
    held = cmp.result.held_percent_capable is not None
    fig.text(
        0.06,
        top,
        (
            "Lowest percent capable of the held postures [%]"
            if held
            else "Lowest percent capable along the path [%]: the share of the agent's "
            "population (sex, age) strong enough at every step"
        ),
        fontsize=8.5,
        va="top",
    )
    if held:
        fig.text(
            0.06,
            top - 0.018,
            "The share of the agent's population (sex, age) strong enough to hold every "
            "posture of the path: its static torques, as a static assessment (3DSSPP)\n"
            "judges them. The inertial peaks grow with the speed each agent's own strength "
            "allows; they are in the ratios below.",
            fontsize=7,
            va="top",
            color="0.35",
        )
        top -= 0.035
    ax = fig.add_axes((0.06, top - 0.02 - h, 0.88, h))
    _table(ax, pc.iloc[list(rows)], widths, wrap={"agent": 20}, fontsize=7.5)
    y = top - 0.02 - h - 0.04
    cl = float(cmp.result.comfort_level[0])  # NaN for a measured motion: no cl to quote
    fig.text(
        0.06,
        y,
        "Highest ratio |τ|/τmax along the path"
        + (", inertia included" if held else "")
        + (f" (comfort level cl {cl:g})" if np.isfinite(cl) else ""),
        fontsize=8.5,
        va="top",
    )
    ax = fig.add_axes((0.06, y - 0.02 - h, 0.88, h))
    _table(ax, mr.iloc[list(rows)], widths, wrap={"agent": 20}, fontsize=7.5)
    if np.isnan(capable_frame(cmp).min_percent_capable).all():
        fig.text(
            0.06,
            y - h - 0.05,
            "Percent capable is not defined under the paper's torque model (no segment weight).",
            fontsize=8,
        )


def _sweep_page(fig, cmp) -> None:
    ax = fig.add_axes((0.1, 0.55, 0.82, 0.35))
    cl = float(cmp.result.comfort_level[0])
    if len(cmp.loads_N) == 1 and cmp.max_load is not None:
        # one load compared: a ratio-against-load curve would be one point per agent
        draw_max_load(ax, cmp)
        ax.set_title(f"Maximum acceptable load (cl {cl:g})", fontsize=10)
    else:
        draw_sweep(ax, cmp)
        ax.set_title(f"Highest held ratio against load (cl {cl:g})", fontsize=10)
    table = sweep_frame(cmp).rename(
        columns={
            "max_swept_load_N": "heaviest swept load reached [N]",
            "reached_N": "loads reached [N]",
            "not_reached_N": "loads not reached [N]",
        }
    )
    table = table.astype(object).where(table.notna(), "–")
    if cmp.max_load is not None:
        table[MAX_LOAD_COLUMN] = max_load_cells(cmp.max_load)
    h = 0.02 * (len(table) + 1.5)
    ax = fig.add_axes((0.06, 0.46 - h, 0.88, h))
    n = len(table.columns)
    _table(ax, table, [0.12] + [0.88 / (n - 1)] * (n - 1), wrap={"loads reached [N]": 40})
    if cmp.max_load is not None:
        fig.text(0.06, 0.46 - h - 0.02, max_load_notes(cmp.max_load), fontsize=8, va="top")


#: The sweep table's column for ``--max-load`` (the search is a scan, then a bisection).
MAX_LOAD_COLUMN = "maximum acceptable load [N] (scan, then bisection)"


def max_load_cells(ml: pd.DataFrame) -> list[str]:
    """The sweep table's maximum-load cells: ``max_load_N`` to 0.1 N, starred (``*``) where
    the scan reached a heavier load above the first failure (``monotone`` False), so that a
    reader looks for the note below the table; "≥" where no load failed up to the scan's
    cap (the maximum is then a bound, not a value)."""
    capped = ml.max_load_N.notna() & ml.failed_load_N.isna()
    return [
        ("≥ " if c else "") + _fmt(float(x), ".1f") + ("" if m else " *")
        for x, m, c in zip(ml.max_load_N, ml.monotone, capped, strict=True)
    ]


def max_load_notes(ml: pd.DataFrame) -> str:
    """The text under the sweep table: how the maximum acceptable load was searched (the
    scan's loads, then the bisection below each agent's first failure), and one starred line
    per agent whose success was not monotone in the load (``note`` of
    :func:`sgm.report.compare.max_acceptable_load`)."""
    import textwrap

    from .compare import MAX_LOAD_TOL_N

    scanned = str(ml.scanned_N.iloc[0]).split(", ") if len(ml) else []
    if len(scanned) > 6:  # an extended scan lists dozens of loads: its ends say enough
        scanned = [*scanned[:3], "...", scanned[-1]]
    text = (
        f"Maximum acceptable load: every agent planned at {', '.join(scanned)} N (the scan), "
        f"then bisected to {MAX_LOAD_TOL_N:g} N between the heaviest load reached below its "
        "first failure and that failure."
    )
    lines = textwrap.wrap(text, 120)
    for agent, note in zip(ml.agent, ml.note, strict=True):
        if note:
            lines += textwrap.wrap(f"* {agent}: {note}", 120, subsequent_indent="   ")
    return "\n".join(lines)


def _population_page(fig, cmp) -> None:
    axes = [fig.add_axes((x, y, 0.36, 0.3)) for y in (0.55, 0.13) for x in (0.1, 0.58)]
    draw_distributions(axes, cmp)


def _overlay_page(fig, cmp, planned: bool = True) -> None:
    ax = fig.add_axes((0.1, 0.3, 0.8, 0.62))
    draw_overlay(ax, cmp, planned=planned)


def _strips_page(fig, cmp, rows: range, planned: bool = True) -> None:
    width = strip_width(cmp)
    for k, m in enumerate(rows):
        ax = fig.add_axes((0.07, 0.92 - (k + 1) * 0.215 + 0.035, 0.88, 0.165))
        draw_keyframes(ax, cmp, m, width=width, planned=planned)


def _ratio_page(fig, cmp) -> None:
    r = cmp.result
    n = len(r.joints)
    cols = 2
    rows_ = (n + 1 + cols - 1) // cols
    h = 0.84 / rows_
    axes = []
    for j in range(n):
        row, col = divmod(j, cols)
        ax = fig.add_axes((0.09 + col * 0.46, 0.91 - (row + 1) * h + 0.035, 0.38, h - 0.06))
        draw_ratio(ax, cmp, j)
        axes.append(ax)
    row, col = divmod(n, cols)
    leg = fig.add_axes((0.09 + col * 0.46, 0.91 - (row + 1) * h + 0.035, 0.38, h - 0.06))
    leg.axis("off")
    from matplotlib.lines import Line2D

    if len(r) <= 10:
        handles = [
            Line2D([], [], color=c, lw=1.5, label=cmp.label(m))
            for m, c in enumerate(agent_colours(len(r)))
        ]
    else:
        handles = [Line2D([], [], color="#2166ac", lw=1, alpha=0.5, label=f"{len(r)} agents")]
    if np.isfinite(r.comfort_level).any():  # a measured motion has none
        handles.append(Line2D([], [], color="k", ls="--", lw=1, label="comfort level cl"))
    leg.legend(handles=handles, loc="center", fontsize=8, frameon=False)


def _draw_lowback(ax, cmp: Comparison, limits) -> None:
    """L5/S1 compression against time per member, with the NIOSH limits as horizontal
    lines."""
    r = cmp.result
    comp = r.lowback.compression_N
    many = len(r) > 10
    for m, colour in zip(range(len(r)), agent_colours(len(r)), strict=True):
        k = int(r.steps[m])
        ax.plot(
            r.t[m, : k + 1],
            comp[m, : k + 1],
            color="#2166ac" if many else colour,
            lw=0.6 if many else 1.3,
            alpha=0.3 if many else 1.0,
            label=None if many else cmp.label(m),
        )
    al, mpl = limits
    ax.axhline(al, color="k", ls="--", lw=1.0, label=f"NIOSH action limit {al:.0f} N")
    ax.axhline(mpl, color="k", ls="-", lw=1.4, label=f"NIOSH maximum permissible {mpl:.0f} N")
    top = float(np.nanmax(np.where(r.valid, comp, np.nan))) if np.isfinite(comp).any() else 0
    ax.set_ylim(0, max(mpl * 1.08, top * 1.05))
    ax.set_xlabel("t [s]", fontsize=8)
    ax.set_ylabel("L5/S1 disc compression [N]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(True, color="0.92", lw=0.6)
    # below the axes: inside, the legend would cover the limit lines it names
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=3, frameon=False)


def _lowback_page(fig, cmp) -> None:
    from ..lowback import model_for

    model = model_for(cmp.result.figure)
    ax = fig.add_axes((0.1, 0.52, 0.84, 0.38))
    _draw_lowback(ax, cmp, (model.action_limit_N, model.max_permissible_limit_N))
    table = lowback_table(cmp)
    rows = min(len(table), ROWS_PER_PAGE - 8)
    h = 0.0165 * (rows + 1.4)
    tab = fig.add_axes((0.06, 0.44 - h, 0.88, h))
    _table(tab, table.iloc[:rows], [0.16, 0.17, 0.19, 0.14, 0.17, 0.17], fontsize=7)
    fig.text(
        0.06,
        0.43 - h - 0.01,
        "Moment at L5/S1 (on the pelvis, "
        f"{1000 * model.l5s1_above_hip_men_m:.0f} mm (men), "
        f"{1000 * model.l5s1_above_hip_women_m:.0f} mm (women) above the hip joint) of "
        "everything above it and the load, inertia\nincluded in dynamic plans; "
        f"compression = moment / {100 * model.muscle_arm_m:g} cm (the erector spinae arm of "
        "Chaffin's single equivalent muscle) + the force along the trunk;\nshear = the force "
        "across it. Limits: NIOSH 1981 Work Practices Guide. Parameters: "
        f"{Path(model.path).name} (SHA-256 {model.sha256[:12]}…).",
        fontsize=7,
        color="0.3",
        va="top",
    )


def _timeline_page(fig, cmp, rows: range) -> None:
    n = len(rows)
    h = min(0.8, 0.04 + 0.03 * n)
    ax = fig.add_axes((0.16, 0.9 - h, 0.78, h))
    draw_timeline(ax, cmp, list(rows))
    # the comfort of every member or of none: on the last page of a long timeline a few
    # members' curves would read as the whole comparison's
    if n <= 12 and n == len(cmp.result):
        hc = min(0.38, 0.9 - h - 0.25)
        ax = fig.add_axes((0.16, 0.9 - h - 0.13 - hc, 0.78, hc))
        draw_comfort(ax, cmp, list(rows))


def report_pdf(
    cmp: Comparison,
    header: ReportHeader | None = None,
    progress: Callable[[int], None] | None = None,
) -> bytes:
    """The report as PDF bytes (A4 pages, vector, TrueType text so it can be searched).

    Parameters
    ----------
    cmp
        The comparison.
    header
        The header fields (analyst, company, date, task name, comment).
    progress
        Called with 1 after each page.
    """
    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages

    header = (header or ReportHeader()).filled(cmp.task.name)
    pages = _pages(cmp, header)
    total = len(pages)
    toc = [(n, p.title) for n, p in enumerate(pages, start=1)] if total > TOC_AFTER else None
    buf = io.BytesIO()
    metadata = header.pdf_metadata(f"comparison of agents on {cmp.task.name}")
    with matplotlib.rc_context({"pdf.fonttype": 42, "font.size": 8}):
        with PdfPages(buf, metadata=metadata) as pdf:
            for n, page in enumerate(pages, start=1):
                fig = MplFigure(figsize=A4)
                if n == 1:
                    _cover(fig, cmp, header, toc)
                else:
                    page.draw(fig)
                    _page_frame(fig, page.title, n, total, header)
                if n == 1:
                    _page_frame(fig, "", n, total, header)
                pdf.savefig(fig)
                if progress is not None:
                    progress(1)
    return buf.getvalue()
