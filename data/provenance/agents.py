"""agents.xlsx: the named agents (``--agent NAME``).

Where the numbers come from: the percentile agents are ANSUR II percentiles (ansur2012,
``docs/data-sources.md`` §3.3); the dancer and the pianist are the two agents that Lee et al.
1990 §5 names, with multipliers that are labelled modelling choices (no data); the paper1990
agent's multipliers are computed from lee1990 Figure 2 (the ``paper1990`` sheet of
strength.xlsx) by :func:`paper1990_multipliers`.
"""

from __future__ import annotations

from functools import partial
from pathlib import Path

from common import MC  # first: it puts the repository root on sys.path for sass

from sass.write import SheetData


def paper1990_multipliers(folder: Path) -> dict[str, float]:
    """Multipliers that make M50's tau_max at each Figure 2 posture equal Figure 2's value.

    For every Figure 2 row whose muscle group exists in the database, multiplier =
    strength(Figure 2) / tau_max(M50 at that row's posture, sass.report.paper1990_posture),
    evaluated on the default curves just written to ``folder`` [computed].
    """
    from sass import agent_from_spec, load_database
    from sass.report import paper1990_posture

    db = load_database(folder)
    m50 = agent_from_spec("M50", db=db)
    names = {g.name for g in db.groups}
    out = {}
    for r in db.paper1990:
        name = f"{r['joint']}_{r['motion']}"
        if name in names:
            q = paper1990_posture(db, r)
            tau = float(m50.tau_max(r["joint"], r["motion"], q, warn=False))
            out[name] = round(r["strength"] / tau, 6)
    return out


def multiplier_columns(groups) -> list[str]:
    """One <dof>_<direction>_ratio column per muscle group, in the order of muscle_groups."""
    return [f"{d}_{g}_ratio" for d, g, *_ in groups]


def agent_row(mult, name, sex, pct, note, source, **m):
    """An agents row: 18-25, right-handed, rested; the multipliers ``m`` by <dof>_<direction>
    (a group not named gets 1)."""
    vals = {**{k: 1.0 for k in mult}, **{f"{k}_ratio": v for k, v in m.items()}}
    return [
        name,
        sex,
        pct,
        None,
        None,
        "18-25",
        "right",
        0.0,
        *[vals[k] for k in mult],
        source,
        note,
    ]


def named_agents(mult) -> list[list]:
    """The percentile agents F05, F50, M50, M95 and Lee et al. 1990's dancer and pianist."""
    row = partial(agent_row, mult)
    rows = [
        row(
            "F05",
            "F",
            5,
            "5th-percentile woman (ANSUR II), 18-25, right-handed, rested",
            "ansur2012",
        ),
        row("F50", "F", 50, "50th-percentile woman (ANSUR II)", "ansur2012"),
        row("M50", "M", 50, "50th-percentile man (ANSUR II)", "ansur2012"),
        row("M95", "M", 95, "95th-percentile man (ANSUR II)", "ansur2012"),
        row(
            "dancer",
            "F",
            50,
            "modelling choice: Lee et al. 1990 section 5 names a dancer vs "
            "a pianist; no data: stronger lower limb and trunk (x1.2-1.3), arms unchanged",
            MC,
            ankle_plantarflexion=1.3,
            ankle_dorsiflexion=1.2,
            knee_extension=1.3,
            knee_flexion=1.2,
            hip_extension=1.3,
            hip_flexion=1.2,
            lumbar_extension=1.2,
            lumbar_flexion=1.2,
        ),
        row(
            "pianist",
            "M",
            50,
            "modelling choice: Lee et al. 1990 section 5; no data: stronger "
            "wrist and elbow flexors (x1.2), weaker lower limb and trunk (x0.9)",
            MC,
            wrist_flexion=1.2,
            wrist_extension=1.2,
            elbow_flexion=1.1,
            ankle_plantarflexion=0.9,
            knee_extension=0.9,
            hip_extension=0.9,
            lumbar_extension=0.9,
        ),
    ]
    return rows


def paper1990_agent(mult, paper: dict[str, float]) -> list:
    """The M50 body with the upper-limb multipliers that reproduce lee1990 Figure 2."""
    return agent_row(
        mult,
        "paper1990",
        "M",
        50,
        "modelling choice derived from lee1990 Figure 2: the M50 body with each "
        "upper-limb group that Figure 2 lists and the database has (shoulder, elbow, "
        "wrist flexion and extension) scaled so that its tau_max at Figure 2's posture "
        "(shoulder, elbow, wrist = the Figure 2 y angles; other DOFs 0) equals Figure "
        "2's strength; multiplier = Figure 2 value / M50 tau_max there [computed by "
        "paper1990_multipliers]",
        MC,
        **paper,
    )


def agents_sheet(groups, paper: dict[str, float] | None = None) -> SheetData:
    mult = multiplier_columns(groups)
    rows = named_agents(mult)
    if paper:
        rows.append(paper1990_agent(mult, paper))
    head = [
        "name",
        "sex",
        "percentile_pct",
        "stature_percentile_pct",
        "strength_percentile_pct",
        "age_group",
        "hand",
        "fatigue_ratio",
        *mult,
        "source",
        "note",
    ]
    return SheetData("agents", head, rows)


def agents_workbook(groups, paper: dict[str, float] | None = None) -> list[SheetData]:
    return [agents_sheet(groups, paper)]


README_AGENTS = [
    "agents.xlsx: named agents, usable as --agent NAME",
    "",
    "percentile_pct sets both body size and strength; stature_percentile_pct and "
    "strength_percentile_pct, when filled, override it for one of them. fatigue_ratio is the "
    "fatigued fraction (1 - residual capacity) of every muscle group. The <dof>_<direction>_ratio "
    "columns multiply one muscle group's strength; a missing column means 1.",
]
