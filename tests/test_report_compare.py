"""sgm.report.compare: one lockstep batch equals each agent planned alone; the frames; the
load sweep and the maximum acceptable load; CSV and xlsx bytes; the PDF read back."""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
import pytest

import sgm
from sgm.report import compare as c
from sgm.report import tables
from sgm.report.pdf import ReportHeader, page_titles, read_header, report_pdf

AGENTS = ["F05", "F50", "M50", "M95"]
TASK = "lift-middle-shelf"


@pytest.fixture(scope="module")
def cmp():
    return c.compare_agents(TASK, AGENTS, load_N=20.0)


@pytest.mark.parametrize("i", range(len(AGENTS)))
def test_each_member_equals_its_plan_alone(cmp, i):
    """Lockstep batching changes no member: status and steps equal, path length and max
    comfort to 1e-9 relative."""
    alone = sgm.plan(TASK, AGENTS[i], load_N=20.0).summary().iloc[0]
    row = c.summary_frame(cmp).iloc[i]
    assert row.agent == AGENTS[i]
    assert row.status == alone.status and row.steps == alone.steps
    assert row.path_length_m == pytest.approx(alone.path_length_m, rel=1e-9)
    assert row.max_comfort == pytest.approx(alone.max_comfort, rel=1e-9)
    assert row.duration_s == pytest.approx(alone.duration_s, rel=1e-9)


def test_frames_have_one_row_per_member_and_the_agents(cmp):
    s = c.summary_frame(cmp)
    assert s.agent.tolist() == AGENTS and s.member.tolist() == [0, 1, 2, 3]
    for col in ("sex", "percentile", "stature_m", "mass_kg", "age", "hand", "fatigue"):
        assert col in s
    assert s.sex.tolist() == ["F", "F", "M", "M"]
    steps = c.steps_frame(cmp)
    assert len(steps) == int(np.sum(cmp.result.steps + 1)) * len(cmp.result.joints)
    cap = c.capable_frame(cmp)
    assert len(cap) == 4 * len(cmp.result.joints)
    assert (cap.max_ratio >= 0).all()
    a = c.agents_frame(cmp.agents)
    assert a.percentile.tolist() == pytest.approx([5, 50, 50, 95])


def test_provenance_names_every_workbook_with_its_hash(cmp):
    p = c.provenance_frame(cmp.database)
    assert set(p.workbook) == set(cmp.database.files)
    assert all(len(h) == 64 for h in p.sha256)
    params = c.parameters_frame(cmp, {"analyst": "Ann"})
    values = dict(zip(params.parameter, params.value, strict=True))
    assert values["analyst"] == "Ann" and values["task"] == TASK
    assert values["toolkit_version"] == c.toolkit_version()


def test_sweep_is_agent_major_and_equals_single_loads():
    sw = c.compare_agents(TASK, ["M50", "F50"], loads_N=[10.0, 30.0])
    s = c.summary_frame(sw)
    assert s.agent.tolist() == ["M50", "M50", "F50", "F50"]
    assert s.nominal_load_N.tolist() == [10.0, 30.0, 10.0, 30.0]
    alone = sgm.plan(TASK, "F50", load_N=30.0).summary().iloc[0]
    assert s.iloc[3].steps == alone.steps and s.iloc[3].status == alone.status
    f = c.sweep_frame(sw)
    assert f.agent.tolist() == ["M50", "F50"]
    assert sw.label(1) == "M50 @ 30 N"


def test_max_acceptable_load_brackets_reached_and_not_reached():
    task = sgm.load_task(TASK)
    agents = c._as_agents(["M50"], None)
    ml = c.max_acceptable_load(task, agents, tol_N=4.0)
    lo, hi = float(ml.max_load_N[0]), float(ml.failed_load_N[0])
    assert hi - lo <= 4.0
    assert sgm.plan(task.with_(load_N=lo), "M50").status[0] == "reached"
    assert sgm.plan(task.with_(load_N=hi), "M50").status[0] != "reached"


def test_max_load_page_of_one_compared_load_draws_the_maxima():
    """With one compared load, the sweep page shows each agent's maximum acceptable load as
    a bar with its value (a ratio-against-load curve would be one point per agent)."""
    import dataclasses

    from pypdf import PdfReader

    one = c.compare_agents(TASK, ["F50", "M50"], load_N=20.0)
    ml = c.max_acceptable_load(one.task, one.agents, tol_N=4.0)
    cmp = dataclasses.replace(one, max_load=ml)
    titles = page_titles(cmp)
    page = next(i for i, t in enumerate(titles) if "maximum acceptable load" in t.lower())
    text = PdfReader(io.BytesIO(report_pdf(cmp))).pages[page].extract_text()
    assert "Maximum acceptable load (cl 0.5)" in text
    for x in ml.max_load_N:
        assert f"{x:.1f} N" in text


def test_xlsx_holds_the_csv_numbers(cmp):
    sheets = tables.xlsx_sheets(cmp, {"analyst": "Ann"})
    book = pd.read_excel(io.BytesIO(tables.xlsx_bytes(sheets)), sheet_name=None)
    assert set(book) == {"summary", "steps", "parameters"}
    from_csv = pd.read_csv(io.BytesIO(tables.csv_bytes(c.steps_frame(cmp))))
    np.testing.assert_allclose(book["steps"].tau_Nm, from_csv.tau_Nm, rtol=1e-12)
    summary = pd.read_csv(io.BytesIO(tables.csv_bytes(c.summary_frame(cmp))))
    np.testing.assert_allclose(book["summary"].max_comfort, summary.max_comfort, rtol=1e-12)
    from openpyxl import load_workbook

    wb = load_workbook(io.BytesIO(tables.xlsx_bytes(sheets)))
    assert wb["steps"].freeze_panes == "A2"


def test_summary_path_sits_beside_the_csv(tmp_path):
    assert tables.summary_path(tmp_path / "r.csv") == tmp_path / "r-summary.csv"


def test_pdf_pages_hold_agents_and_summary_numbers(cmp):
    from pypdf import PdfReader

    pdf = report_pdf(cmp, ReportHeader(analyst="Ann Alyst", company="ACME", comment="c1"))
    reader = PdfReader(io.BytesIO(pdf))
    titles = page_titles(cmp)
    assert len(reader.pages) == len(titles) > 4
    text = [p.extract_text() for p in reader.pages]
    cover = text[0]
    for word in ("Ann Alyst", "ACME", TASK, "Contents", "sha256", *AGENTS):
        assert word in cover, word
    for name in cmp.database.files:
        assert name in cover
    s = c.summary_frame(cmp)
    summary_page = text[1]
    for _, row in s.iterrows():
        assert f"{row.duration_s:.2f}" in summary_page
        assert f"{row.path_length_m:.2f}" in summary_page
    for n, t in enumerate(text, start=1):
        assert f"page {n} of {len(text)}" in t
    assert "ankle" in text[titles.index("Ratio against time per joint")]


def test_pdf_of_an_agent_that_cannot_start():
    """F05 needs 1.25 of her shoulder strength at the top shelf's start with 30 N: aborted at
    step 0, she still gets her rows, her status on the timeline and her reason."""
    from pypdf import PdfReader

    cmp = c.compare_agents("lift-top-shelf", ["F05", "M95"], load_N=30.0)
    assert cmp.result.steps[0] == 0 and cmp.result.status[0] == "aborted"
    titles = page_titles(cmp)
    text = [p.extract_text() for p in PdfReader(io.BytesIO(report_pdf(cmp))).pages]
    assert len(text) == len(titles)
    assert "aborted (0 steps)" in text[titles.index("Strategy timeline")]
    assert "1.25" in text[1] and "shoulder" in text[1]


def test_population_report_shows_distributions():
    from pypdf import PdfReader

    import sass

    pop = sass.sample_population(12, seed=3)
    cmp = c.compare_agents(TASK, pop, population=True, load_N=20.0)
    titles = page_titles(cmp)
    assert "Population distributions" in titles
    reader = PdfReader(io.BytesIO(report_pdf(cmp)))
    assert len(reader.pages) == len(titles)
    assert (
        "status of 12 agents"
        in reader.pages[titles.index("Population distributions")].extract_text()
    )


def test_header_config(tmp_path):
    f = tmp_path / "h.toml"
    f.write_text('[report]\nanalyst = "Ann"\ndate = 2024-05-01\n')
    h = read_header(f, company="ACME", comment=None)
    assert (h.analyst, h.company, h.date) == ("Ann", "ACME", "2024-05-01")
    f.write_text('nope = "x"\n')
    with pytest.raises(ValueError, match="unknown key 'nope'"):
        read_header(f)


def test_held_percent_capable_is_the_static_assessment():
    """In static mode the timing adds no inertia, so the held postures' percent capable is
    the path's; with the default timing each agent moves as fast as its own strength allows,
    so M95's ankle peaks at max(cl, peak_level) and percent capable with the inertial terms
    falls far below the held one (reported alone, it made the strongest man look the least
    capable)."""
    static = sgm.plan(TASK, ["M50", "M95"], sgm.PlannerOptions(), load_N=20.0, mode="static")
    np.testing.assert_allclose(
        static.held_percent_capable[static.valid], static.percent_capable[static.valid]
    )
    cmp = c.compare_agents(TASK, ["M50", "M95"], load_N=20.0)
    frame = c.capable_frame(cmp)
    ankle = frame[frame.joint == "ankle"].set_index("agent")
    s = cmp.result.summary().set_index("agent")
    assert s.loc["M95", "max_comfort"] == pytest.approx(0.8, abs=0.01)
    m95 = ankle.loc["M95"]
    assert m95.min_percent_capable < 50 < m95.min_held_percent_capable
    assert s.min_held_percent_capable.tolist() == pytest.approx(
        frame.groupby("agent").min_held_percent_capable.min()[s.index].tolist()
    )
