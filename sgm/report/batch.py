"""``sgm batch``: scenarios from a spreadsheet, planned in lockstep groups.

A scenario workbook has one row per scenario: ``agent, task, load_N, pe, cl, hands, notes``
(an empty cell keeps the task's own value). :func:`read_scenarios` reads every sheet (but
``lists``, the template's drop-down values) into :class:`Scenario` rows and :class:`BadRow`
rows, each named ``file!sheet!row``; :func:`run_batch` plans the rows that share a task and
its options as one lockstep batch (:func:`~sgm.report.compare.compare_agents`), a group that
cannot be planned becoming bad rows; :func:`summary_frame` and :func:`steps_frame` are the
CSVs; :func:`batch_pdf` the report, one section per group. :func:`template_bytes` writes an
empty workbook with data validation on its columns.
"""

from __future__ import annotations

import io
import math
import os
import zipfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from sass.database import Database, load_database
from sass.errors import NumberError, SassError
from sass.numbers import Bounds, parse_number

from ..errors import SgmError
from ..planner import PlannerOptions, load_task, shipped_tasks
from . import compare

__all__ = [
    "COLUMNS",
    "BadRow",
    "Batch",
    "Group",
    "Scenario",
    "ScenarioFileError",
    "batch_pdf",
    "read_scenarios",
    "run_batch",
    "steps_frame",
    "summary_frame",
    "template_bytes",
]

#: The columns of a scenario sheet, in order.
COLUMNS = ("agent", "task", "load_N", "pe", "cl", "hands", "notes")
#: The sheet of the template's drop-down values (not read as scenarios).
LISTS_SHEET = "lists"
SCENARIO_SHEET = "scenarios"
#: Rows the cover of the report lists.
COVER_ROWS = 30
#: Rows the template's validation covers.
TEMPLATE_ROWS = 500
LOAD_N = Bounds(0.0, 5000.0, "N")
UNIT = Bounds(0.0, 1.0, "")
G = 9.80665


class ScenarioFileError(SgmError, ValueError):
    """The scenarios file is not a workbook that can be read."""


@dataclass(frozen=True)
class Scenario:
    """One valid row: where it is, and what it asks for (None: the task's own value)."""

    where: str
    agent: str
    task: str
    load_N: float | None
    pe: float | None
    cl: float | None
    hands: int | None
    notes: str

    @property
    def key(self) -> tuple:
        """Rows with equal keys run as one lockstep batch."""
        return (self.task, self.load_N, self.pe, self.cl, self.hands)


@dataclass(frozen=True)
class BadRow:
    """A row that cannot be planned: ``where`` (``file!sheet!row``) and the reason."""

    where: str
    reason: str
    agent: str = ""
    task: str = ""
    notes: str = ""


@dataclass(frozen=True, eq=False)
class Group:
    """Scenarios that share a task and its options, planned as one batch."""

    number: int
    rows: tuple[Scenario, ...]
    comparison: compare.Comparison

    @property
    def title(self) -> str:
        s = self.rows[0]
        t = self.comparison.task
        return (
            f"Group {self.number}: {s.task}, {t.load.nominal_N:g} N, pe "
            f"{t.perceived_exertion:g}, cl {t.comfort_level:g}"
        )


@dataclass(frozen=True, eq=False)
class Batch:
    """The planned groups and the bad rows of a scenario workbook."""

    source: str
    groups: tuple[Group, ...]
    bad: tuple[BadRow, ...]
    order: tuple[str, ...]

    @property
    def exit_code(self) -> int:
        """2 if any row was bad, 3 if any plan did not reach the goal, else 0."""
        if self.bad:
            return 2
        if any((g.comparison.result.status != "reached").any() for g in self.groups):
            return 3
        return 0


# -- reading --------------------------------------------------------------------------------
def _blank(x) -> bool:
    return x is None or (isinstance(x, float) and math.isnan(x)) or str(x).strip() == ""


def _number(x, name: str, bounds: Bounds) -> float | None:
    if _blank(x):
        return None
    if isinstance(x, bool):
        raise ValueError(f"{name} = {x!r}; expected a number in [{bounds.lo:g}, {bounds.hi:g}]")
    if isinstance(x, int | float):
        x = repr(float(x))
    try:
        return parse_number(str(x), name, bounds)
    except NumberError as exc:
        raise ValueError(str(exc)) from None


def _load(x) -> float | None:
    """A load cell: a number of newtons, or text such as ``20N`` or ``2kg``."""
    if isinstance(x, str) and x.strip().lower().endswith("kg"):
        kg = _number(x.strip()[:-2], "load_N", Bounds(0.0, LOAD_N.hi / G, "kg"))
        return None if kg is None else kg * G
    if isinstance(x, str) and x.strip().lower().endswith("n"):
        x = x.strip()[:-1]
    return _number(x, "load_N", LOAD_N)


def _hands(x) -> int | None:
    if _blank(x):
        return None
    text = str(x).strip().lower()
    if text in ("one", "1", "1.0"):
        return 1
    if text in ("two", "2", "2.0"):
        return 2
    raise ValueError(f"hands = {x!r}; expected one or two")


def _row(where: str, cells: dict, db: Database) -> Scenario | BadRow:
    agent = "" if _blank(cells.get("agent")) else str(cells["agent"]).strip()
    task = "" if _blank(cells.get("task")) else str(cells["task"]).strip()
    notes = "" if _blank(cells.get("notes")) else str(cells["notes"])
    try:
        if not agent:
            raise ValueError("no agent; expected an agent spec such as M50 or female:5")
        if not task:
            raise ValueError(f"no task; expected one of {', '.join(shipped_tasks())}")
        from sass.agent import agent_from_spec

        agent_from_spec(agent, db=db)
        load_task(task)
        cl = _number(cells.get("cl"), "cl", UNIT)
        if cl is not None and cl <= 0:
            raise ValueError(f"cl = {cl:g}; expected a comfort level in (0, 1]")
        return Scenario(
            where,
            agent,
            task,
            _load(cells.get("load_N")),
            _number(cells.get("pe"), "pe", UNIT),
            cl,
            _hands(cells.get("hands")),
            notes,
        )
    except (ValueError, SassError, SgmError, OSError) as exc:
        return BadRow(where, str(exc), agent, task, notes)


def read_scenarios(path, db: Database | None = None) -> list[Scenario | BadRow]:
    """Every scenario row of the workbook at ``path``, in sheet and row order; blank rows
    are skipped. A sheet without the columns ``agent`` and ``task`` is one bad row."""
    path = Path(path)
    db = load_database() if db is None else db
    try:
        sheets = pd.read_excel(path, sheet_name=None, dtype=object, engine="openpyxl")
    except (ValueError, KeyError, zipfile.BadZipFile) as exc:
        # a TOML, CSV or renamed file: pandas' own message names neither the file nor the fix
        raise ScenarioFileError(
            f"{path}: not a scenario workbook ({exc}); expected an .xlsx file such as "
            "'sgm batch --template FILE' writes"
        ) from None
    out: list[Scenario | BadRow] = []
    for sheet, frame in sheets.items():
        if sheet == LISTS_SHEET:
            continue
        frame.columns = [str(c).strip() for c in frame.columns]
        cols = {c: ("load_N" if c in ("load", "load [N]") else c) for c in frame.columns}
        frame = frame.rename(columns=cols)
        missing = [c for c in ("agent", "task") if c not in frame.columns]
        if missing:
            out.append(
                BadRow(
                    f"{path.name}!{sheet}!1",
                    f"no column {', '.join(missing)}; expected the header {', '.join(COLUMNS)}",
                )
            )
            continue
        for i, rec in enumerate(frame.to_dict("records")):
            if all(_blank(v) for v in rec.values()):
                continue
            out.append(_row(f"{path.name}!{sheet}!{i + 2}", rec, db))
    return out


# -- planning -------------------------------------------------------------------------------
def run_batch(
    path,
    db: Database | None = None,
    options: PlannerOptions | None = None,
    progress: Callable[[int], None] | None = None,
) -> Batch:
    """Read the scenarios at ``path`` and plan each group (rows sharing a task and its
    options) as one lockstep batch; ``progress`` is called with the rows of each group."""
    db = load_database() if db is None else db
    rows = read_scenarios(path, db)
    bad = [r for r in rows if isinstance(r, BadRow)]
    keys: dict[tuple, list[Scenario]] = {}
    for r in rows:
        if isinstance(r, Scenario):
            keys.setdefault(r.key, []).append(r)
    groups = []
    for members in keys.values():
        s = members[0]
        overrides = {
            k: v
            for k, v in {
                "load_N": s.load_N,
                "perceived_exertion": s.pe,
                "comfort_level": s.cl,
                "hands": s.hands,
            }.items()
            if v is not None
        }
        try:
            cmp = compare.compare_agents(
                s.task, [m.agent for m in members], options, db=db, **overrides
            )
        except (SassError, SgmError, ValueError) as exc:
            bad += [BadRow(m.where, str(exc), m.agent, m.task, m.notes) for m in members]
        else:
            groups.append(Group(len(groups) + 1, tuple(members), cmp))
        if progress is not None:
            progress(len(members))
    order = tuple(r.where for r in rows)
    return Batch(str(path), tuple(groups), tuple(bad), order)


# -- frames ---------------------------------------------------------------------------------
SUMMARY_COLUMNS = (
    "scenario",
    "group",
    "agent",
    "task",
    "nominal_load_N",
    "pe",
    "comfort_level",
    "hands",
    "notes",
    "status",
    "reason",
    "steps",
    "duration_s",
    "path_length_m",
    "max_comfort",
    "limiting_joint",
    "pull_back_steps",
)


def summary_frame(batch: Batch) -> pd.DataFrame:
    """One row per scenario row, in the workbook's order: ``scenario`` (``file!sheet!row``),
    ``group`` (0 for a bad row), the agent and task, then every field of the comparison's
    summary (:func:`sgm.report.compare.summary_frame`); a bad row has status ``bad row`` and
    the reason ``file!sheet!row: reason``."""
    rows: dict[str, dict] = {}
    for g in batch.groups:
        s = compare.summary_frame(g.comparison)
        for m, sc in enumerate(g.rows):
            rec = s.iloc[m].to_dict()
            rec |= {
                "scenario": sc.where,
                "group": g.number,
                "hands": 1 if g.comparison.task.figure.count("two") == 0 else 2,
                "notes": sc.notes,
            }
            rows[sc.where] = rec
    for b in batch.bad:
        rows[b.where] = {
            "scenario": b.where,
            "group": 0,
            "agent": b.agent,
            "task": b.task,
            "notes": b.notes,
            "status": "bad row",
            "reason": f"{b.where}: {b.reason}",
        }
    frame = pd.DataFrame([rows[w] for w in batch.order if w in rows])
    rest = [c for c in frame.columns if c not in SUMMARY_COLUMNS]
    frame = frame.reindex(columns=[*SUMMARY_COLUMNS, *rest])
    # counts stay whole numbers where a bad row leaves them empty (NaN would make them floats)
    counts = [
        c
        for c in frame.columns
        if c in ("group", "member", "hands", "steps", "strategy_switches", "first_pull_back_step")
        or c.endswith("_steps")
    ]
    return frame.astype({c: "Int64" for c in counts})


def steps_frame(batch: Batch) -> pd.DataFrame:
    """The tidy per-step table of every planned scenario (``PlanResult.to_frame``), with
    ``scenario`` and ``group`` in front."""
    parts = []
    for g in batch.groups:
        f = compare.steps_frame(g.comparison)
        where = np.array([sc.where for sc in g.rows])
        f.insert(0, "group", g.number)
        f.insert(0, "scenario", where[f["member"].to_numpy()])
        parts.append(f)
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=["scenario"])


# -- the PDF --------------------------------------------------------------------------------
def _cover(fig, batch: Batch, summary: pd.DataFrame, toc) -> None:
    from .pdf import _table, _wrap

    y = 0.93
    fig.text(0.06, y, "Strength Guided Motion: scenario batch", fontsize=16, weight="bold")
    y -= 0.03
    fig.text(0.06, y, _wrap(f"scenarios: {batch.source}", 110), fontsize=8.5, va="top")
    y -= 0.03
    n_bad = len(batch.bad)
    fig.text(
        0.06,
        y,
        f"{len(summary)} rows: {len(summary) - n_bad} planned in {len(batch.groups)} lockstep "
        f"groups, {n_bad} bad · toolkit version {compare.toolkit_version()}",
        fontsize=8.5,
    )
    y -= 0.02
    shown = pd.DataFrame(
        {
            "scenario": summary.scenario,
            "group": summary.group.astype(str),
            "agent": summary.agent.fillna(""),
            "task": summary.task.fillna(""),
            "status": summary.status,
            "max comfort": [
                "–" if not np.isfinite(x) else f"{x:.2f}"
                for x in summary.max_comfort.astype(float)
            ],
            "reason": summary.reason.fillna(""),
        }
    )
    if len(shown) > COVER_ROWS:
        fig.text(
            0.06,
            y - 0.004,
            f"the first {COVER_ROWS} of {len(shown)} rows; summary.csv holds them all",
            fontsize=7.5,
            color="0.3",
            va="top",
        )
        y -= 0.018
        shown = shown.head(COVER_ROWS)
    lines = sum(max(1, len(_wrap(x, 42).splitlines())) for x in shown.reason)
    h = min(0.55, 0.0145 * (lines + len(shown) * 0.3 + 2))
    ax = fig.add_axes((0.04, y - h, 0.92, h))
    _table(
        ax,
        shown,
        [0.2, 0.06, 0.1, 0.17, 0.08, 0.08, 0.31],
        wrap={"reason": 42, "scenario": 26, "task": 20},
        fontsize=6.5,
    )
    y -= h + 0.03
    fig.text(0.06, y, "Contents", fontsize=11, weight="bold")
    y -= 0.02
    room = max(1, int((y - 0.06) / 0.0145))
    if len(toc) > room:  # the groups only
        toc = [(n, t) for n, t in toc if not t.startswith(" ")]
    if len(toc) > room:
        left = len(toc) - (room - 1)
        toc = [*toc[: room - 1], (toc[room - 1][0], f"... and {left} more (page numbers on)")]
    for n, title in toc:
        fig.text(0.08, y, title, fontsize=8)
        fig.text(0.86, y, f"page {n}", fontsize=8)
        y -= 0.0145


def batch_pages(batch: Batch):
    """The report's pages as ``(toc title, draw, page title)``; the cover's draw is None."""
    from .pdf import ReportHeader, comparison_pages

    pages = [("Cover: scenarios and summary", None, "")]
    for g in batch.groups:
        header = ReportHeader(task_name=g.title)
        for title, draw in comparison_pages(g.comparison, header):
            if title.startswith("Cover"):
                pages.append((g.title, draw, ""))
            else:
                pages.append((f"    {title}", draw, f"Group {g.number} · {title}"))
    return pages


def batch_pdf(batch: Batch, progress: Callable[[int], None] | None = None) -> bytes:
    """The batch report as PDF bytes: a cover with every row's outcome and the contents,
    then one section per group (the pages of ``sgm compare``)."""
    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages
    from matplotlib.figure import Figure as MplFigure

    from .pdf import A4, ReportHeader, _page_frame

    header = ReportHeader(task_name=f"sgm batch {os.path.basename(batch.source)}").filled("")
    summary = summary_frame(batch)
    pages = batch_pages(batch)
    toc = [(n, t) for n, (t, _, _) in enumerate(pages, start=1)]
    buf = io.BytesIO()
    meta = {"Title": f"sgm batch: {batch.source}", "Creator": f"sgm {compare.toolkit_version()}"}
    with matplotlib.rc_context({"pdf.fonttype": 42, "font.size": 8}):
        with PdfPages(buf, metadata=meta) as out:
            for n, (_, draw, title) in enumerate(pages, start=1):
                fig = MplFigure(figsize=A4)
                if draw is None:
                    _cover(fig, batch, summary, toc)
                else:
                    draw(fig)
                _page_frame(fig, title, n, len(pages), header)
                out.savefig(fig)
                if progress is not None:
                    progress(1)
    return buf.getvalue()


# -- the template ---------------------------------------------------------------------------


def template_bytes(db: Database | None = None) -> bytes:
    """An empty scenario workbook: the sheet ``scenarios`` (a bold, frozen header of
    :data:`COLUMNS`) with data validation on its first :data:`TEMPLATE_ROWS` rows (drop-down
    lists of the shipped tasks, agents and hands; number ranges for load, pe and cl) and
    the sheet ``lists`` of the drop-down values."""
    from openpyxl import Workbook
    from openpyxl.styles import Font
    from openpyxl.worksheet.datavalidation import DataValidation

    db = load_database() if db is None else db
    agents = list(db.agents)
    tasks = list(shipped_tasks())
    wb = Workbook()
    ws = wb.active
    ws.title = SCENARIO_SHEET
    ws.append(list(COLUMNS))
    for cell in ws[1]:
        cell.font = Font(bold=True)
    ws.freeze_panes = "A2"
    for col, width in zip("ABCDEFG", (16, 30, 10, 8, 8, 8, 40), strict=True):
        ws.column_dimensions[col].width = width
    lists = wb.create_sheet(LISTS_SHEET)
    lists.append(["tasks", "agents", "hands"])
    for i in range(max(len(tasks), len(agents), 2)):
        lists.append(
            [
                tasks[i] if i < len(tasks) else None,
                agents[i] if i < len(agents) else None,
                ("one", "two")[i] if i < 2 else None,
            ]
        )
    last = TEMPLATE_ROWS + 1

    def listed(col: str, n: int, column: str, strict: bool, prompt: str) -> None:
        dv = DataValidation(
            type="list",
            formula1=f"{LISTS_SHEET}!${col}$2:${col}${n + 1}",
            allow_blank=True,
            showErrorMessage=True,
            errorStyle="stop" if strict else "warning",
            promptTitle=column,
            prompt=prompt,
            showInputMessage=True,
        )
        ws.add_data_validation(dv)
        dv.add(f"{'ABCDEFG'[COLUMNS.index(column)]}2:{'ABCDEFG'[COLUMNS.index(column)]}{last}")

    listed("A", len(tasks), "task", True, "a shipped task")
    listed("B", len(agents), "agent", False, "a standard agent, or any spec: female:5,age=55-65")
    listed("C", 2, "hands", True, "one or two (empty: the task's)")
    for column, lo, hi, prompt in (
        ("load_N", 0, 5000, "the load [N] (empty: the task's)"),
        ("pe", 0, 1, "perceived exertion in [0, 1] (empty: the task's)"),
        ("cl", 0, 1, "comfort level in (0, 1] (empty: the task's)"),
    ):
        dv = DataValidation(
            type="decimal",
            operator="between",
            formula1=str(lo),
            formula2=str(hi),
            allow_blank=True,
            showErrorMessage=True,
            promptTitle=column,
            prompt=prompt,
            showInputMessage=True,
        )
        ws.add_data_validation(dv)
        letter = "ABCDEFG"[COLUMNS.index(column)]
        dv.add(f"{letter}2:{letter}{last}")
    buf = io.BytesIO()
    wb.save(buf)
    return buf.getvalue()
