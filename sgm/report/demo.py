"""``sgm demo``: the paper's §9 examples (Lee, Wei, Zhao & Badler 1990, Figures A1-A11), the
Figure-2 strength page and a four-agent comparison, as one PDF.

Every run is planned in a few lockstep batches (:func:`run_demo`): the six shelf lifts of
each model as one batch, the chair rise alone (another figure), the comparison as one
batch. :func:`figure_frame` is the measured table a figure page shows; :func:`demo_pdf`
draws the pages (reports never re-run physics).

The three models:

- ``paper``: the paper's agent ``paper1990`` (the M50 body with the upper limb of Figure 2)
  under the paper's torque model (:meth:`PlannerOptions.lee1990`: the paper's rules, no
  segment weight), the box held with both hands, as ``tests/test_paper_scenarios.py`` runs it;
- ``rules``: M50 under the full torque model with the paper's rules
  (:meth:`PlannerOptions.paper_rules`), the reproduction;
- ``default``: M50 with the human-like default (:class:`PlannerOptions`), beside it.
"""

from __future__ import annotations

import io
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from sass.agent import agent_from_spec, stack
from sass.database import Database, load_database

from ..planner import PlannerOptions, TaskError, load_task, plan
from .compare import Comparison, compare_agents, provenance_frame, toolkit_version

__all__ = [
    "COMPARISON_AGENTS",
    "FIGURES",
    "MODELS",
    "RUNS",
    "Demo",
    "DemoFigure",
    "DemoModel",
    "claims_frame",
    "demo_pdf",
    "figure_frame",
    "page_titles",
    "run_demo",
]

SOURCE = "Lee, Wei, Zhao & Badler (1990), Strength Guided Motion, Computer Graphics 24(4)"


@dataclass(frozen=True)
class DemoModel:
    """One way of planning the paper's examples: an agent under planner options."""

    key: str
    label: str
    agent: str
    options: Callable[[], PlannerOptions]
    task_suffix: str
    description: str


MODELS = (
    DemoModel(
        "paper",
        "paper1990, paper's torque model",
        "paper1990",
        PlannerOptions.lee1990,
        "-two-hands",
        "the paper's agent (the M50 body with the upper-limb strengths of Figure 2) under the "
        "paper's rules and torque model (PlannerOptions.lee1990(): eq. 4 and 17, no segment "
        "weight), the box held with both hands (the Figure-2 wrist is the weakest group)",
    ),
    DemoModel(
        "rules",
        "M50, full model, paper's rules",
        "M50",
        PlannerOptions.paper_rules,
        "",
        "the standard 50th-percentile man under the full torque model (segment weights, "
        "balance) with the paper's rules (PlannerOptions.paper_rules()): the reproduction",
    ),
    DemoModel(
        "default",
        "M50, full model, human-like default",
        "M50",
        PlannerOptions,
        "",
        "the same man with the human-like default planner (PlannerOptions(): postural "
        "preference, anticipation, smoothing, minimum-jerk timing), beside the reproduction",
    ),
)

#: The paper's runs: key → (task without the hands suffix, load [N], pe, the paper's legend).
RUNS = {
    "bottom10": ("lift-bottom-shelf", 10.0, 0.3, "bottom shelf, 10 N, pe 0.3"),
    "bottom20": ("lift-bottom-shelf", 20.0, 0.3, "bottom shelf, 20 N, pe 0.3"),
    "middle20": ("lift-middle-shelf", 20.0, 0.3, "middle shelf, 20 N, pe 0.3"),
    "middle30": ("lift-middle-shelf", 30.0, 0.15, "middle shelf, 30 N, pe 0.15"),
    "top30": ("lift-top-shelf", 30.0, 0.15, "top shelf, 30 N, pe 0.15"),
    "top45": ("lift-top-shelf", 45.0, 0.15, "top shelf, 45 N, pe 0.15"),
    "chair": ("rise-from-chair", 0.0, 0.3, "rising from a chair (body weight)"),
}


@dataclass(frozen=True)
class DemoFigure:
    """A page of the demo: the paper's figures, their caption (quoted) and the runs."""

    figures: str
    title: str
    caption: str
    runs: tuple[str, ...]


# The captions are quoted from §9 of the paper (the figures' own legends in brackets).
FIGURES = (
    DemoFigure(
        "A1-A3",
        "Figures A1-A3: a 10 N object from the bottom shelf",
        "In Figure A1 the body (pe = 0.3), shown in its initial position, is instructed to pick "
        "an object, which weighs 10N, from the lowest shelf. [...] In Figure A2, because the "
        "object is light, a fast motion is predicted and the solution resembles a minimum time "
        "path. Figure A3 shows the hand reaching the target goal.",
        ("bottom10",),
    ),
    DemoFigure(
        "A4-A5",
        "Figures A4-A5: 20 N from the bottom shelf, beside 10 N",
        "In Figure A4, the same body is lifting a 20N object from the same starting position "
        "as in Figure A1. The heavier weight draws the hand closer to the body. The paths are "
        "rough because they are at the boundary of a solution determined by Available Torque "
        "and Reducing Moment. Figure A5 shows the complete behavior for lifting the 20N "
        "weight. Also the path from the 10N lift is included for comparison.",
        ("bottom20", "bottom10"),
    ),
    DemoFigure(
        "A6",
        "Figure A6: 20 N from the middle shelf",
        "In Figure A6 the body (pe = 0.3) picks an object (20N) from the middle shelf. It "
        "started in a more comfortable position and as a result, the motion is less jagged "
        "than the one in Figure A4 even though the task involves the same load.",
        ("middle20", "bottom20"),
    ),
    DemoFigure(
        "A7",
        "Figure A7: 30 N from the middle shelf, beside 20 N",
        "Figure A7 shows the path (left curve, curve for the task described in Figure A6 is "
        "on the right) for the same task as the one depicted in Figure A6 but with a heavier "
        "load (30N, pe = 0.15). The body immediately executes Pull Back. In this case, the "
        "body pulled back to a region of high comfort and so the approach to the goal is "
        "smooth.",
        ("middle30", "middle20"),
    ),
    DemoFigure(
        "A8",
        "Figure A8: 45 N from the top shelf, beside 30 N",
        "In Figure A8 the body (pe = 0.15) lifts from the top shelf [...]. The curve on the "
        "right is for a 30N object. The left curve, representing a task of moving a 45N "
        "object, the body has to pull back more because the object is much heavier. [...] The "
        "larger external force requires greater path deviation along this boundary.",
        ("top45", "top30"),
    ),
    DemoFigure(
        "A9-A11",
        "Figures A9-A11: rising from a chair",
        "Figure A9 to A11 shows a body rising from a chair. A force trajectory represents its "
        "body weight. Figure A10 shows the body leaning forward to balance his weight (a "
        "consequence of Reducing Moment) and to reach a goal, the position of his upper torso "
        "when standing.",
        ("chair",),
    ),
)

FIGURE2_CAPTION = (
    "A sample SASS spreadsheet screen showing a portion of the right upper limb strength data "
    "is shown in Figure 2. [Figure 2: Sample display page from SASS showing right upper limb "
    "strength data.]"
)

COMPARISON_AGENTS = ("F05", "F50", "M50", "M95")
COMPARISON_TASK = ("lift-middle-shelf", 20.0)


@dataclass(frozen=True, eq=False)
class RunBatch(Comparison):
    """A :class:`Comparison` of one agent on several runs (tasks), labelled by run."""

    labels: tuple[str, ...] = ()

    def label(self, m: int) -> str:
        return self.labels[m] if self.labels else super().label(m)


@dataclass(frozen=True, eq=False)
class Demo:
    """Every run of the demo.

    Attributes
    ----------
    batches
        Model key → the run key → (batch, member) of each run planned.
    skipped
        Model key → run key → why it was not planned (the chair rise under the paper's
        torque model, which leaves out the body weight that loads it).
    comparison
        The four agents on the middle shelf (default planner).
    db
        The database.
    plan_time_s
        Wall time of all planning [s].
    """

    runs: dict[str, dict[str, tuple[RunBatch, int]]]
    skipped: dict[str, dict[str, str]]
    comparison: Comparison
    db: Database
    plan_time_s: float
    batches: list[RunBatch] = field(default_factory=list)


def _plan_runs(model: DemoModel, keys, db) -> RunBatch:
    agent = agent_from_spec(model.agent, db=db)
    tasks = []
    for k in keys:
        name, load, pe, _ = RUNS[k]
        task = load_task(name if k == "chair" else name + model.task_suffix)
        if k != "chair":
            task = task.with_(load_N=load, perceived_exertion=pe)
        tasks.append(task)
    opt = model.options()
    r = plan(tasks, agent, opt)
    labels = tuple(f"{RUNS[k][3].split(' (')[0]}" for k in keys)
    return RunBatch(
        r, tasks[0], stack([agent]), tuple(t.load.nominal_N for t in tasks), opt, labels=labels
    )


def run_demo(db: Database | None = None, progress: Callable[[int], None] | None = None) -> Demo:
    """Plan every run of the demo: per model, the shelf lifts as one lockstep batch and the
    chair rise as another; the four-agent comparison as one batch. ``progress`` is called
    with 1 after each batch (:data:`N_BATCHES` in all)."""
    db = load_database() if db is None else db
    clock = time.perf_counter()
    shelves = [k for k in RUNS if k != "chair"]
    runs: dict[str, dict[str, tuple[RunBatch, int]]] = {}
    skipped: dict[str, dict[str, str]] = {}
    batches = []
    for model in MODELS:
        runs[model.key], skipped[model.key] = {}, {}
        for keys in (shelves, ["chair"]):
            try:
                b = _plan_runs(model, keys, db)
            except TaskError as exc:
                for k in keys:
                    skipped[model.key][k] = str(exc).split(": ", 1)[-1]
            else:
                batches.append(b)
                for m, k in enumerate(keys):
                    runs[model.key][k] = (b, m)
            if progress is not None:
                progress(1)
    name, load = COMPARISON_TASK
    cmp = compare_agents(name, list(COMPARISON_AGENTS), PlannerOptions(), db=db, load_N=load)
    if progress is not None:
        progress(1)
    return Demo(runs, skipped, cmp, db, time.perf_counter() - clock, batches)


N_BATCHES = 2 * len(MODELS) + 1


def figure_frame(demo: Demo, fig: DemoFigure) -> pd.DataFrame:
    """What the runs of ``fig`` measured, one row per model × run: ``model, run, status,
    steps, pull_back_steps, first_pull_back_step, strategy_switches, path_ratio`` (hand path
    length over the straight line to the goal), ``max_comfort, duration_s, reason``."""
    rows = []
    for model in MODELS:
        for k in fig.runs:
            if k in demo.skipped[model.key]:
                rows.append(
                    {"model": model.label, "run": RUNS[k][3], "status": "not planned"}
                    | {"reason": demo.skipped[model.key][k]}
                )
                continue
            b, m = demo.runs[model.key][k]
            s = b.result._summary_row(m)
            straight = float(s["straight_line_m"])
            rows.append(
                {
                    "model": model.label,
                    "run": RUNS[k][3],
                    "status": s["status"],
                    "steps": int(s["steps"]),
                    "pull_back_steps": int(s["pull_back_steps"]),
                    "first_pull_back_step": s["first_pull_back_step"],
                    "strategy_switches": int(s["strategy_switches"]),
                    "path_ratio": float(s["path_length_m"]) / straight if straight else np.nan,
                    "max_comfort": float(s["max_comfort"]),
                    "duration_s": float(s["duration_s"]),
                    "reason": s["reason"],
                }
            )
    cols = [
        "model",
        "run",
        "status",
        "steps",
        "pull_back_steps",
        "first_pull_back_step",
        "strategy_switches",
        "path_ratio",
        "max_comfort",
        "duration_s",
        "reason",
    ]
    return pd.DataFrame(rows).reindex(columns=cols)


def runs_frame(demo: Demo) -> pd.DataFrame:
    """Every run planned, one row per model × run (:func:`figure_frame` over all runs)."""
    every = DemoFigure("all", "", "", tuple(RUNS))
    return figure_frame(demo, every)


# -- the paper's claims, checked ------------------------------------------------------------
def _get(demo: Demo, model: str, run: str):
    """(result, member, summary row) of a run, or None when it was not planned."""
    if run not in demo.runs[model]:
        return None
    b, m = demo.runs[model][run]
    return b.result, m, b.result._summary_row(m)


def _mean_reach(r, m, s) -> float:
    return float(r.hand[m, : int(s["steps"]) + 1, 0].mean())


def _lean_deg(r, m, s):
    k = int(s["steps"])
    j = list(r.joints)
    return np.degrees(r.q[m, : k + 1, j.index("hip")] + r.q[m, : k + 1, j.index("lumbar")])


def _claim_a1(g):
    r, m, s = g["bottom10"]
    ok = s["status"] == "reached" and s["pull_back_steps"] == 0
    ok = ok and abs(s["max_comfort"] - float(r.comfort_level[m])) < 1e-3
    return ok, f"{s['status']}, max comfort {s['max_comfort']:.2f}, {s['pull_back_steps']} PB"


def _claim_a4(g):
    (r2, m2, s2), (r1, m1, s1) = g["bottom20"], g["bottom10"]
    a, b = _mean_reach(r2, m2, s2), _mean_reach(r1, m1, s1)
    return a < b - 0.001, f"mean reach {a:.3f} m vs {b:.3f} m"


def _claim_a4_rough(g):
    s = g["bottom20"][2]
    n = int(s["strategy_switches"])
    return n > 10 and s["reducing_moment_steps"] > 0, f"{n} switch{'es' * (n != 1)}"


def _claim_a6(g):
    sm, sb = g["middle20"][2], g["bottom20"][2]
    a, b = int(sm["strategy_switches"]), int(sb["strategy_switches"])
    return a < b, f"{a} vs {b} switches"


def _claim_a6_start(g):
    (rm, mm, _), (rb, mb, _) = g["middle20"], g["bottom20"]
    a, b = float(rm.comfort[mm, 0]), float(rb.comfort[mb, 0])
    return a < b, f"start comfort {a:.2f} vs {b:.2f}"


def _claim_a7(g):
    s = g["middle30"][2]
    first = s["first_pull_back_step"]
    ok = s["status"] == "reached" and first == 1
    none = first is None or not np.isfinite(float(first))
    shown = "none" if none else f"step {float(first):.0f}"
    return ok, f"{s['status']}, first Pull Back {shown}"


def _claim_a8(g):
    s45, s30 = g["top45"][2], g["top30"][2]
    a, b = int(s45["pull_back_steps"]), int(s30["pull_back_steps"])
    return a > b, f"{a} vs {b} Pull Back steps"


def _claim_a8_path(g):
    s45, s30 = g["top45"][2], g["top30"][2]
    a = s45["path_length_m"] / s45["straight_line_m"]
    b = s30["path_length_m"] / s30["straight_line_m"]
    return a > b, f"path ratio {a:.2f} vs {b:.2f}"


def _claim_chair(g):
    r, m, s = g["chair"]
    lean = _lean_deg(r, m, s)
    peak = int(np.argmax(lean))
    ok = s["status"] == "reached" and lean[peak] > lean[0] + 15 and lean[-1] < lean[peak] - 15
    return ok, f"hip + lumbar flexion {lean[0]:.0f}° → {lean[peak]:.0f}° → {lean[-1]:.0f}°"


#: Per figure group: (the paper's claim, the runs it needs, the check).
CLAIMS = {
    "A1-A3": [("reaches, no Pull Back, rides the limit cl", ("bottom10",), _claim_a1)],
    "A4-A5": [
        ("20 N draws the hand closer than 10 N", ("bottom20", "bottom10"), _claim_a4),
        ("rough: many switches, Reducing Moment", ("bottom20",), _claim_a4_rough),
    ],
    "A6": [
        (
            "starts more comfortable than the bottom shelf",
            ("middle20", "bottom20"),
            _claim_a6_start,
        ),
        ("less jagged than A4 (fewer switches)", ("middle20", "bottom20"), _claim_a6),
    ],
    "A7": [("immediately Pull Back, then reaches", ("middle30",), _claim_a7)],
    "A8": [
        ("45 N pulls back more than 30 N", ("top45", "top30"), _claim_a8),
        ("45 N deviates more (path ratio)", ("top45", "top30"), _claim_a8_path),
    ],
    "A9-A11": [("leans forward, then straightens and stands", ("chair",), _claim_chair)],
}


def claims_frame(demo: Demo, fig: DemoFigure) -> pd.DataFrame:
    """The paper's claims for ``fig`` checked on each model's runs: ``claim``, then per
    model ``yes``/``no`` with the numbers compared (``–`` where a run was not planned)."""
    rows = []
    for claim, needs, check in CLAIMS.get(fig.figures, []):
        row = {"the paper's claim": claim}
        for model in MODELS:
            got = {k: _get(demo, model.key, k) for k in needs}
            if any(v is None for v in got.values()):
                row[model.label] = "–"
                continue
            ok, text = check(got)
            row[model.label] = f"{'yes' if ok else 'no'}: {text}"
        rows.append(row)
    return pd.DataFrame(rows)


# -- the PDF --------------------------------------------------------------------------------
def _pages(demo: Demo):
    from . import pdf

    pages = [("Cover: the paper's examples", None, "")]
    title = "Figure 2: strength data of the right upper limb"
    pages.append((title, _figure2_page, title))
    for f in FIGURES:
        pages.append((f.title, lambda fig, f=f: _figure_page(fig, demo, f), f.title))
    name, load = COMPARISON_TASK
    header = pdf.ReportHeader(
        task_name=f"four agents on {name}, {load:g} N",
        comment="the human-like default planner (sgm demo)",
    )
    for title, draw in pdf.comparison_pages(demo.comparison, header):
        if title.startswith("Cover"):
            pages.append(("Four agents: task, agents, traceability", draw, ""))
        else:
            pages.append((f"Four agents: {title}", draw, f"Four agents: {title}"))
    return pages


def page_titles(demo: Demo) -> list[str]:
    """The demo's page titles, in order (its table of contents)."""
    return [t for t, _, _ in _pages(demo)]


def _header():
    from .pdf import ReportHeader

    return ReportHeader(
        analyst="",
        task_name="sgm demo: Lee et al. 1990, §9",
        comment="the paper's examples and a comparison of four agents",
    ).filled("sgm demo")


def _cover(fig, demo: Demo, toc) -> None:
    from .pdf import _table, _with_lowback, _wrap

    y = 0.93
    fig.text(0.06, y, "Strength Guided Motion: the paper's examples", fontsize=16, weight="bold")
    y -= 0.03
    fig.text(0.06, y, SOURCE + ", §9 and Figures A1-A11", fontsize=9)
    y -= 0.035
    intro = (
        "Each figure page quotes the paper's caption and shows what the planner measured on "
        "the same task: steps, Pull Back steps (and the first), strategy switches, the path "
        "ratio (hand path length over the straight line from start to goal), the highest "
        "comfort ratio |τ|/τmax and the duration, under three models:"
    )
    fig.text(0.06, y, _wrap(intro, 110), fontsize=8.5, va="top")
    y -= 0.016 * (_wrap(intro, 110).count("\n") + 1) + 0.01
    for model in MODELS:
        text = f"{model.label}: {model.description}."
        fig.text(0.08, y, _wrap(text, 106), fontsize=8, va="top")
        y -= 0.015 * (_wrap(text, 106).count("\n") + 1) + 0.006
    name, load = COMPARISON_TASK
    more = (
        f"The last pages compare {', '.join(COMPARISON_AGENTS)} on {name} at {load:g} N with "
        "the default planner (the pages of 'sgm compare'). The tasks are the shipped task "
        "files (data/tasks); the paper's rate control, comfort level cl 0.5 for the lifts, "
        f"0.8 for the chair rise. All runs were planned in {demo.plan_time_s:.1f} s "
        f"({len(demo.batches) + 1} lockstep batches)."
    )
    fig.text(0.06, y, _wrap(more, 110), fontsize=8.5, va="top")
    y -= 0.016 * (_wrap(more, 110).count("\n") + 1) + 0.015
    prov = _with_lowback(provenance_frame(demo.db), demo.comparison).drop(columns="path")
    fig.text(0.06, y, "Traceability", fontsize=11, weight="bold")
    y -= 0.018
    folder = {str(p.rsplit("/", 1)[0]) for p in provenance_frame(demo.db).path}
    fig.text(
        0.06,
        y,
        f"toolkit version {toolkit_version()} · workbooks in {', '.join(sorted(folder))}",
        fontsize=7.5,
    )
    y -= 0.008
    h = 0.0165 * (len(prov) + 1.4)
    ax = fig.add_axes((0.06, y - h, 0.88, h))
    _table(ax, prov, [0.18, 0.55, 0.27], fontsize=6.5)
    y -= h + 0.03
    fig.text(0.06, y, "Contents", fontsize=11, weight="bold")
    y -= 0.02
    for n, title in toc:
        fig.text(0.08, y, title, fontsize=8.5)
        fig.text(0.86, y, f"page {n}", fontsize=8.5)
        y -= 0.0155


def _figure2_page(fig) -> None:
    from sass.report import paper1990_rows

    from .pdf import _table, _wrap

    db = load_database()
    rows = pd.DataFrame(paper1990_rows(db))
    fig.text(0.06, 0.92, _wrap(f"“{FIGURE2_CAPTION}”", 110), fontsize=9, va="top", style="italic")
    fig.text(
        0.06,
        0.875,
        "The table as published (50th percentile, right upper limb); the posture of each "
        "measurement in degrees, '-' where the paper gives none. 'sgm sass show --dataset "
        "paper1990' prints it; the agent paper1990 takes its upper-limb strengths from it.",
        fontsize=8,
        va="top",
        wrap=True,
    )
    table = rows.rename(
        columns={
            "shoulder_x_deg": "shoulder x [deg]",
            "shoulder_y_deg": "shoulder y [deg]",
            "shoulder_z_deg": "shoulder z [deg]",
            "elbow_y_deg": "elbow y [deg]",
            "wrist_x_deg": "wrist x [deg]",
            "wrist_y_deg": "wrist y [deg]",
            "wrist_z_deg": "wrist z [deg]",
            "strength_ftlb": "strength [ft·lb]",
            "strength_Nm": "strength [N·m]",
        }
    )
    for c in ("strength [ft·lb]", "strength [N·m]"):
        table[c] = [f"{x:.2f}" for x in table[c]]
    # the narrow last column: "percentile" would break inside the word
    table["percentile"] = [f"{x:g}" for x in table["percentile"]]
    table = table.rename(columns={"percentile": "%ile"})
    n = len(table.columns)
    widths = [0.1, 0.15] + [0.75 / (n - 2)] * (n - 2)
    h = 0.022 * (len(table) + 2)
    ax = fig.add_axes((0.04, 0.83 - h, 0.92, h))
    _table(ax, table, widths, fontsize=7)


def _fmt(x, spec):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "–"
    return format(x, spec)


def _measured_table(frame: pd.DataFrame) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "model": frame.model,
            "run": frame.run,
            "status": frame.status,
            "steps": [_fmt(x, ".0f") for x in frame.steps],
            "Pull Back steps (first)": [
                "–"
                if not np.isfinite(p)
                else f"{p:.0f}" + (f" (step {f:.0f})" if np.isfinite(f) else "")
                for p, f in zip(
                    frame.pull_back_steps.astype(float),
                    frame.first_pull_back_step.astype(float),
                    strict=True,
                )
            ],
            "strategy switches": [_fmt(x, ".0f") for x in frame.strategy_switches],
            "path ratio": [_fmt(x, ".2f") for x in frame.path_ratio],
            "max comfort": [_fmt(x, ".2f") for x in frame.max_comfort],
            "duration [s]": [_fmt(x, ".1f") for x in frame.duration_s],
        }
    )


def _not_reached_notes(demo: Demo, f: DemoFigure) -> list[str]:
    notes = []
    for m in MODELS:
        for k in f.runs:
            if k in demo.skipped[m.key]:
                notes.append(f"{m.label} · {RUNS[k][3]}: not planned: {demo.skipped[m.key][k]}")
            elif k in demo.runs[m.key]:
                b, i = demo.runs[m.key][k]
                if b.result.status[i] != "reached":
                    notes.append(f"{m.label} · {RUNS[k][3]}: {b.result.reason[i]}")
    return notes


def _figure_page(fig, demo: Demo, f: DemoFigure) -> None:
    from matplotlib.lines import Line2D

    from .drawing import agent_colours, draw_keyframes, draw_overlay
    from .pdf import _table, _wrap

    fig.text(0.06, 0.93, _wrap(f"“{f.caption}”", 112), fontsize=8.5, va="top", style="italic")
    lines = _wrap(f.caption, 112).count("\n") + 1
    y = 0.93 - 0.0145 * lines - 0.012
    table = _measured_table(figure_frame(demo, f))
    h = 0.0175 * (len(table) + 2.2)
    ax = fig.add_axes((0.04, y - h, 0.92, h))
    widths = [0.19, 0.17, 0.08, 0.06, 0.12, 0.09, 0.07, 0.08, 0.08]
    _table(ax, table, widths, wrap={"model": 24, "run": 24}, fontsize=7)
    y -= h + 0.01
    claims = claims_frame(demo, f)
    if len(claims):
        h = 0.0175 * (len(claims) * 1.5 + 1.8)
        ax = fig.add_axes((0.04, y - h, 0.92, h))
        _table(
            ax,
            claims,
            [0.27, 0.23, 0.23, 0.23],
            wrap={c: 32 for c in claims.columns[1:]} | {claims.columns[0]: 36},
            fontsize=7,
        )
        y -= h + 0.01
    for note in _not_reached_notes(demo, f):
        text = _wrap(note, 125)
        fig.text(0.04, y, text, fontsize=7, va="top", color="#b2182b")
        y -= 0.012 * (text.count("\n") + 1) + 0.003
    # the hand paths, one panel per model
    models = [m for m in MODELS if f.runs[0] in demo.runs[m.key]]
    width = 0.92 / len(models)
    ph = 0.22
    top = y - 0.015
    for i, model in enumerate(models):
        b, _ = demo.runs[model.key][f.runs[0]]
        members = [demo.runs[model.key][k][1] for k in f.runs if k in demo.runs[model.key]]
        ax = fig.add_axes((0.06 + i * width, top - ph, width - 0.04, ph))
        draw_overlay(ax, b, members)
        _no_shelf(ax, f)
        ax.get_legend().remove()
        ax.set_title(model.label, fontsize=8)
        ax.tick_params(labelsize=6)
        ax.xaxis.label.set_size(7)
        ax.yaxis.label.set_size(7)
        handles = [
            Line2D([], [], color=c, lw=2, label=b.label(m))
            for m, c in zip(members, agent_colours(len(members)), strict=True)
        ]
        ax.legend(
            handles=handles,
            fontsize=6.5,
            loc="upper center",
            bbox_to_anchor=(0.5, -0.12),
            frameon=False,
        )
    fig.text(
        0.06,
        top - ph - 0.075,
        "Paths of the end effector (the hand; the upper trunk for the chair rise; x: Pull Back "
        "steps, star: goal, grey: the start posture, faint: the end "
        "posture).\nBelow: keyframes of the first run, coloured by the strategy that produced "
        "each posture.",
        fontsize=7,
        color="0.3",
    )
    # keyframes of the figure's first run under the first two models
    y = top - ph - 0.085
    strips = models[:2]
    sh = (y - 0.05) / len(strips)
    for i, model in enumerate(strips):
        b, m = demo.runs[model.key][f.runs[0]]
        ax = fig.add_axes((0.07, y - (i + 1) * sh + 0.04, 0.88, sh - 0.05))
        draw_keyframes(ax, b, m, frames=5, width=_strip_width(demo, f))
        _no_shelf(ax, f)
        r = b.result
        ax.set_title(
            f"{model.label} · {b.label(m)}: {r.status[m]} in {int(r.steps[m])} steps, "
            f"{r.t[m, int(r.steps[m])]:.1f} s",
            fontsize=7.5,
            loc="left",
        )
        for text in ax.texts:
            text.set_fontsize(5.5)


def _no_shelf(ax, f: DemoFigure) -> None:
    """The chair rise holds no load on a shelf: remove the shelf boards drawn under the
    start of its end effector (the upper trunk)."""
    from matplotlib.colors import to_rgb

    from .drawing import SHELF_COLOUR

    if "chair" not in f.runs:
        return
    for patch in list(ax.patches):
        if np.allclose(to_rgb(patch.get_facecolor()), to_rgb(SHELF_COLOUR)):
            patch.remove()


def _strip_width(demo: Demo, f: DemoFigure) -> float:
    """One spacing of the keyframes for every strip of a page."""
    from .paths import PathView

    widths = []
    for model in MODELS:
        if f.runs[0] in demo.runs[model.key]:
            b, m = demo.runs[model.key][f.runs[0]]
            v = PathView.from_result(b.result, m)
            pts = np.concatenate([v.joint_xyz.reshape(-1, 3), v.point_xyz.reshape(-1, 3)])
            widths.append(float(np.ptp(pts[:, 0])))
    return max(max(widths) + 1.0, 1.5)


def demo_pdf(demo: Demo, progress: Callable[[int], None] | None = None) -> bytes:
    """The demo as PDF bytes (A4, vector, searchable text): a cover with the contents, the
    Figure-2 page, a page per figure group of the paper and the comparison's pages, each
    numbered ``page n of N``."""
    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages
    from matplotlib.figure import Figure as MplFigure

    from .pdf import A4, _page_frame

    header = _header()
    pages = _pages(demo)
    total = len(pages)
    toc = [(n, t) for n, (t, _, _) in enumerate(pages, start=1)]
    buf = io.BytesIO()
    metadata = {
        "Title": "Strength Guided Motion: the paper's examples",
        "Author": "sgm demo",
        "Subject": SOURCE,
        "Creator": f"sgm {toolkit_version()}",
    }
    with matplotlib.rc_context({"pdf.fonttype": 42, "font.size": 8}):
        with PdfPages(buf, metadata=metadata) as out:
            for n, (_, draw, title) in enumerate(pages, start=1):
                fig = MplFigure(figsize=A4)
                if draw is None:
                    _cover(fig, demo, toc)
                    _page_frame(fig, "", n, total, header)
                else:
                    draw(fig)
                    _page_frame(fig, title, n, total, header)
                out.savefig(fig)
                if progress is not None:
                    progress(1)
    return buf.getvalue()


def summary_text(demo: Demo) -> list[str]:
    """One line per run: model, run, status, steps, Pull Back steps, switches, path ratio."""
    out = []
    for _, row in runs_frame(demo).iterrows():
        if row.status == "not planned":
            out.append(f"{row.model} · {row.run}: not planned")
            continue
        out.append(
            f"{row.model} · {row.run}: {row.status} in {row.steps:.0f} steps, "
            f"{row.pull_back_steps:.0f} Pull Back, {row.strategy_switches:.0f} "
            f"switch{'es' * (row.strategy_switches != 1)}, "
            f"path ratio {row.path_ratio:.2f}"
        )
    return out


__all__ += ["N_BATCHES", "RunBatch", "runs_frame", "summary_text"]
