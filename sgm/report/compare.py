"""Compare agents on one task: one lockstep batch plan, and the tidy frames every report
table is written from (CSV, xlsx and the PDF's tables).

A :class:`Comparison` holds the batch result and what it was planned from; the frame
functions only read it (reports never re-run physics). Members are agent-major: with
``loads_N`` of length L, member ``m`` is agent ``m // L`` at load ``m % L``.
"""

from __future__ import annotations

import datetime as _dt
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np
import pandas as pd

from sass.agent import Agent, agent_from_spec, stack
from sass.database import Database

from ..planner import PlannerOptions, PlanResult, Task, load_task, plan

__all__ = [
    "Comparison",
    "agents_frame",
    "capable_frame",
    "compare_agents",
    "max_acceptable_load",
    "max_load_rounds",
    "parameters_frame",
    "provenance_frame",
    "steps_frame",
    "summary_frame",
    "sweep_frame",
    "toolkit_version",
]

#: The summary fields a report table shows, in order.
REPORT_FIELDS = (
    "status",
    "duration_s",
    "path_length_m",
    "max_comfort",
    "limiting_joint",
    "pull_back_steps",
    "reason",
)


def toolkit_version() -> str:
    """The installed toolkit's version (``0+unknown`` in a checkout without an install)."""
    try:
        return version("strength-guided-motion")
    except PackageNotFoundError:
        return "0+unknown"


@dataclass(frozen=True, eq=False)
class Comparison:
    """A batch of agents planned together on one task (at one or several loads).

    Attributes
    ----------
    result
        The batch :class:`~sgm.planner.PlanResult`, agent-major over ``loads_N``.
    task
        The task as planned at the first load (options applied).
    agents
        The agents, a population of shape (A,).
    loads_N
        The loads [N], (L,); one entry when no sweep was asked for.
    options
        The planner options.
    population
        True when the agents were sampled (the report shows distributions).
    max_load
        Per agent, the heaviest load reached (:func:`max_acceptable_load`), or None.
    """

    result: PlanResult
    task: Task
    agents: Agent
    loads_N: tuple[float, ...]
    options: PlannerOptions
    population: bool = False
    max_load: pd.DataFrame | None = None

    @property
    def database(self) -> Database:
        """The database the agents were built from."""
        return self.agents.db

    @property
    def n_agents(self) -> int:
        return len(self.agents)

    @property
    def sweep(self) -> bool:
        """True when several loads were planned."""
        return len(self.loads_N) > 1

    def member(self, agent: int, load: int = 0) -> int:
        """The member index of agent ``agent`` at load ``load``."""
        return agent * len(self.loads_N) + load

    def label(self, m: int) -> str:
        """A member's label: the agent's name, and the load in a sweep."""
        name = str(self.result.agent[m])
        if self.sweep:
            return f"{name} @ {self.result.nominal_load_N[m]:g} N"
        return name


def _as_agents(agents, db: Database | None) -> Agent:
    if isinstance(agents, Agent):
        return agents if agents.shape else stack([agents])
    if isinstance(agents, str):
        agents = [a for a in agents.split(",") if a.strip()]
    built = [a if isinstance(a, Agent) else agent_from_spec(a, db=db) for a in agents]
    return stack(built)


def compare_agents(
    task: Task | str | os.PathLike,
    agents: Agent | str | Sequence[Agent | str],
    options: PlannerOptions | None = None,
    *,
    loads_N: Sequence[float] | None = None,
    db: Database | None = None,
    population: bool = False,
    **overrides,
) -> Comparison:
    """Plan every agent on ``task`` in one lockstep batch (at each of ``loads_N``).

    Parameters
    ----------
    task
        A :class:`~sgm.planner.Task`, a shipped task name or a TOML path.
    agents
        A population (:func:`sass.sample_population`), agents, or specs (``"F05,M95"``).
    options
        Planner options (default :class:`~sgm.planner.PlannerOptions`).
    loads_N
        Loads to sweep [N]; None: the task's own (or ``load_N`` of ``overrides``).
    db
        The database that specs are built from (default: the shipped one).
    population
        Mark the agents as a sampled population (the report shows distributions).
    **overrides
        Task fields, as :meth:`~sgm.planner.Task.with_` takes them (``load_N``,
        ``perceived_exertion``, ``comfort_level``, ``hands``, ``mode``).

    Returns
    -------
    Comparison
        Each member's result equals planning it alone.
    """
    base = task if isinstance(task, Task) else load_task(task)
    base = base.with_(**overrides) if overrides else base
    agents = _as_agents(agents, db)
    if loads_N is None:
        loads = (float(base.load.nominal_N),)
        tasks = [base]
    else:
        loads = tuple(float(x) for x in loads_N)
        tasks = [base.with_(load_N=x) for x in loads]
    opt = PlannerOptions() if options is None else options
    result = plan(tasks, agents, opt)
    return Comparison(result, tasks[0], agents, loads, opt, population)


#: :func:`max_acceptable_load`'s scan step and bisection tolerance [N].
MAX_LOAD_STEP_N = 10.0
MAX_LOAD_TOL_N = 1.0


def max_load_rounds(step_N: float = MAX_LOAD_STEP_N, tol_N: float = MAX_LOAD_TOL_N) -> int:
    """The batches :func:`max_acceptable_load` plans without extending its scan: the scan,
    then the bisection rounds that narrow one scan step to ``tol_N``."""
    return 1 + max(0, math.ceil(math.log2(step_N / tol_N)))


def max_acceptable_load(
    task: Task,
    agents: Agent,
    options: PlannerOptions | None = None,
    *,
    hi_N: float = 100.0,
    step_N: float = MAX_LOAD_STEP_N,
    tol_N: float = MAX_LOAD_TOL_N,
    cap_N: float = 2000.0,
    progress: Callable[[int], None] | None = None,
) -> pd.DataFrame:
    """The heaviest load [N] each agent moves to the goal at the task's cl: a scan, then a
    bisection below the scan's first failure.

    Success need not fall monotonically with the load (a heavier load can change the
    strategies and reach where a lighter one did not), so a bisection alone could settle on
    either side of a gap. First every agent is planned at every load of a grid (0, ``step_N``,
    ..., ``hi_N``) in one lockstep batch; while an agent reaches the grid's heaviest load,
    the grid is extended (the span doubling, up to ``cap_N``). Each agent's bracket is then
    [the heaviest load reached below its first failure, that failure], bisected to
    ``tol_N``; each round plans every open agent at its own trial load in one batch.

    Returns
    -------
    DataFrame
        One row per agent: ``agent``; ``max_load_N``, the heaviest load reached below the
        first failure (NaN when even no load is reached); ``failed_load_N``, the lightest
        load not reached above it (NaN when ``cap_N`` was reached); ``monotone``, False when
        the scan reached a load heavier than the first failure; ``reached_above_N``, the
        heaviest such load (NaN when monotone); ``note``, the non-monotone case in words;
        ``scanned_N``, the scan's loads; ``rounds``, the batches planned.
    """
    opt = PlannerOptions() if options is None else options
    agents = agents if agents.shape else stack([agents])
    rounds = 0

    def status(loads: Sequence[float], who: np.ndarray) -> np.ndarray:
        """(len(who), len(loads)): reached, for each agent of ``who`` at each load."""
        nonlocal rounds
        r = plan([task.with_(load_N=float(x)) for x in loads], agents[who], opt)
        rounds += 1
        if progress is not None:
            progress(1)
        return (np.asarray(r.status) == "reached").reshape(len(who), len(loads))

    loads, ok = _scan(status, len(agents), hi_N, step_N, cap_N)
    lo, hi, above = _brackets(loads, ok)
    lo, hi = _bisect(status, lo, hi, tol_N)
    monotone = np.isnan(above)
    failed = np.isfinite(hi)
    return pd.DataFrame(
        {
            "agent": [str(a) for a in np.atleast_1d(agents.name)],
            "max_load_N": lo,
            "failed_load_N": np.where(failed, hi, np.nan),
            "monotone": monotone,
            "reached_above_N": above,
            "note": [
                ""
                if m
                else f"not monotone: not reached at {loads[np.argmin(row)]:g} N but reached "
                f"at {a:g} N; the maximum is taken below the first failure"
                for m, row, a in zip(monotone, ok, above, strict=True)
            ],
            "scanned_N": ", ".join(f"{x:g}" for x in loads),
            "rounds": rounds,
        }
    )


def _scan(status, n: int, hi_N: float, step_N: float, cap_N: float):
    """Loads (G,) [N] and reached (n, G): the grid 0..``hi_N`` by ``step_N`` in one batch,
    extended (span doubling, same step count) while some agent reaches its heaviest load."""
    loads = np.arange(0.0, hi_N + 0.5 * step_N, step_N)
    per_span = len(loads)  # each extension plans as many loads as the first grid, less one
    ok = status(loads, np.arange(n))
    while ok[:, -1].any() and loads[-1] < cap_N:
        top = loads[-1]
        more = np.linspace(top, min(2.0 * top, cap_N), per_span)[1:]
        who = np.flatnonzero(ok[:, -1])
        grown = np.zeros((n, more.size), dtype=bool)  # who failed before: not planned again
        grown[who] = status(more, who)
        loads, ok = np.concatenate([loads, more]), np.hstack([ok, grown])
    return loads, ok


def _brackets(loads: np.ndarray, ok: np.ndarray):
    """Per agent: the heaviest load reached below the first failure (NaN: none reached),
    the first failure (inf: none up to the scan's end), and the heaviest load reached above
    the first failure (NaN: none, the scan was monotone)."""
    n = len(ok)
    first = np.where(ok.all(axis=1), loads.size, np.argmin(ok, axis=1))
    lo = np.where(first > 0, loads[np.maximum(first - 1, 0)], np.nan)
    hi = np.where(first < loads.size, loads[np.minimum(first, loads.size - 1)], np.inf)
    later = ok & (np.arange(loads.size)[None, :] > first[:, None])
    above = np.array([loads[later[a]].max() if later[a].any() else np.nan for a in range(n)])
    return lo, hi, above


def _bisect(status, lo: np.ndarray, hi: np.ndarray, tol_N: float):
    """Bisect each bracket [lo, hi] (lo reached, hi not) to ``tol_N``; agents with the same
    trial load share its task, so one round is one batch of (open agents × distinct loads)."""
    lo, hi = lo.copy(), hi.copy()
    open_ = np.isfinite(lo) & np.isfinite(hi) & (hi - lo > tol_N)
    while open_.any():
        who = np.flatnonzero(open_)
        mid = 0.5 * (lo[who] + hi[who])
        trial, col = np.unique(mid, return_inverse=True)
        ok = status(trial, who)[np.arange(who.size), col]
        lo[who] = np.where(ok, mid, lo[who])
        hi[who] = np.where(ok, hi[who], mid)
        open_[who] = hi[who] - lo[who] > tol_N
    return lo, hi


# -- frames ---------------------------------------------------------------------------------
def agents_frame(agents: Agent) -> pd.DataFrame:
    """One row per agent: ``agent, sex, percentile, stature_percentile, stature_m, mass_kg,
    age, hand, fatigue`` (fatigue: the mean fatigued share of the muscle groups, 1 −
    residual)."""
    rows = []
    for i in range(len(agents)):
        d = agents.describe(i)
        d["agent"] = d.pop("name")
        d["fatigue"] = round(float(1.0 - np.mean(agents.residual[i])), 4)
        rows.append(d)
    cols = ["agent", "sex", "percentile", "stature_percentile", "stature_m", "mass_kg"]
    return pd.DataFrame(rows)[[*cols, "age", "hand", "fatigue"]]


def summary_frame(cmp: Comparison) -> pd.DataFrame:
    """The flat summary (:meth:`PlanResult.summary`), one row per member, with ``member``
    and the agent's sex, percentile, stature, mass, age, hand and fatigue in front; with a
    maximum-load search (``cmp.max_load``), its agent's ``max_load_N``,
    ``max_load_failed_N``, ``max_load_monotone`` and ``max_load_note`` at the end."""
    s = cmp.result.summary()
    agent_of = np.arange(len(s)) // len(cmp.loads_N)
    who = agents_frame(cmp.agents).drop(columns="agent")
    who = who.iloc[agent_of].reset_index(drop=True)
    head = pd.DataFrame({"member": np.arange(len(s))})
    order = ["agent", "task", "nominal_load_N"]
    rest = s.drop(columns=order)
    parts = [head, s[order], who, rest]
    if cmp.max_load is not None:
        ml = cmp.max_load.iloc[agent_of].reset_index(drop=True)
        parts.append(
            pd.DataFrame(
                {
                    "max_load_N": ml.max_load_N,
                    "max_load_failed_N": ml.failed_load_N,
                    "max_load_monotone": ml.monotone,
                    "max_load_note": ml.note,
                }
            )
        )
    return pd.concat(parts, axis=1)


def steps_frame(cmp: Comparison) -> pd.DataFrame:
    """The tidy per-step table, one row per member × step × joint
    (:meth:`PlanResult.to_frame`)."""
    return cmp.result.to_frame()


def capable_frame(cmp: Comparison) -> pd.DataFrame:
    """One row per member × joint: the highest ratio and the lowest percent capable [%]
    along the path, inertia included, and the lowest percent capable of the held postures
    (columns ``member, agent, nominal_load_N, joint, max_ratio, min_percent_capable,
    min_held_percent_capable``)."""
    r = cmp.result
    valid = r.valid[..., None]
    max_ratio = np.where(valid, r.ratio, -np.inf).max(axis=1)
    b, n = max_ratio.shape
    return pd.DataFrame(
        {
            "member": np.repeat(np.arange(b), n),
            "agent": np.repeat(r.agent, n),
            "nominal_load_N": np.repeat(r.nominal_load_N, n),
            "joint": np.tile(r.joints, b),
            "max_ratio": max_ratio.ravel(),
            "min_percent_capable": _lowest(r.percent_capable, valid).ravel(),
            "min_held_percent_capable": _lowest(r._held_capable, valid).ravel(),
        }
    )


def _lowest(pc: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """The lowest percent capable over each member's valid points (B, n); NaN where none is
    defined (a figure without population statistics)."""
    pc = np.where(valid & ~np.isnan(pc), pc, np.inf).min(axis=1)
    return np.where(np.isinf(pc), np.nan, pc)


def sweep_frame(cmp: Comparison) -> pd.DataFrame:
    """Per agent, the heaviest swept load reached (``max_swept_load_N``, NaN when none), the
    loads reached and those not reached (text)."""
    s = cmp.result.summary()
    rows = []
    for a in range(cmp.n_agents):
        ms = [cmp.member(a, k) for k in range(len(cmp.loads_N))]
        ok = [cmp.loads_N[k] for k, m in enumerate(ms) if s.status[m] == "reached"]
        bad = [cmp.loads_N[k] for k, m in enumerate(ms) if s.status[m] != "reached"]
        rows.append(
            {
                "agent": str(cmp.result.agent[ms[0]]),
                "max_swept_load_N": max(ok) if ok else np.nan,
                "reached_N": ", ".join(f"{x:g}" for x in ok),
                "not_reached_N": ", ".join(f"{x:g}" for x in bad),
            }
        )
    return pd.DataFrame(rows)


def provenance_frame(db: Database) -> pd.DataFrame:
    """Every workbook behind the agents: ``workbook, path, sha256, modified`` (UTC, ISO)."""
    rows = []
    for name, path in sorted(db.files.items()):
        p = Path(path)
        mtime = _dt.datetime.fromtimestamp(p.stat().st_mtime, tz=_dt.UTC)
        rows.append(
            {
                "workbook": name,
                "path": str(p.resolve()),
                "sha256": db.digest.get(name, ""),
                "modified": mtime.isoformat(timespec="seconds"),
            }
        )
    return pd.DataFrame(rows, columns=["workbook", "path", "sha256", "modified"])


def parameters_frame(cmp: Comparison, header: dict | None = None) -> pd.DataFrame:
    """The run's parameters as ``parameter, value`` rows: the header fields, the task and
    its options, the toolkit version and every workbook (path, SHA-256, time)."""
    t, r = cmp.task, cmp.result
    rows = [(k, str(v)) for k, v in (header or {}).items() if v]
    rows += [
        ("toolkit_version", toolkit_version()),
        ("task", t.name),
        ("task_description", t.description),
        ("task_file", str(t.source)),
        ("figure", t.figure),
        ("loads_N", ", ".join(f"{x:g}" for x in cmp.loads_N)),
        ("perceived_exertion", f"{t.perceived_exertion:g}"),
        ("comfort_level", f"{t.comfort_level:g}"),
        ("mode", t.mode),
        ("torque_model", cmp.options.torque_model),
        ("step_m", f"{t.step_m:g}"),
        ("max_steps", str(t.max_steps)),
        ("agents", ", ".join(dict.fromkeys(str(a) for a in r.agent))),
        ("population", "sampled" if cmp.population else "named"),
    ]
    for _, w in provenance_frame(cmp.database).iterrows():
        rows.append((f"workbook {w.workbook}", f"{w.path} sha256 {w.sha256} {w.modified}"))
    return pd.DataFrame(rows, columns=["parameter", "value"])
