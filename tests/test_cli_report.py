"""``sgm compare``: the outputs as a set, --force, the exit codes and one-line errors."""

from __future__ import annotations

import io
import json

import pandas as pd
import pytest
from click.testing import CliRunner

from sgm.cli.main import main

AGENTS = "F50,M50"
TASK = "lift-middle-shelf"


def run(*args):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    d = tmp_path_factory.mktemp("cmp")
    args = ["compare", TASK, "--agents", AGENTS, "--load", "20N", "--quiet"]
    args += ["--report", str(d / "r.pdf"), "--csv", str(d / "r.csv"), "--xlsx", str(d / "r.xlsx")]
    r = run(*args, "--analyst", "Ann Alyst", "--company", "ACME")
    return d, r, args


def test_compare_writes_pdf_csv_summary_and_xlsx(written):
    d, r, _ = written
    assert r.exit_code in (0, 3), r.output
    for name in ("r.pdf", "r.csv", "r-summary.csv", "r.xlsx"):
        assert (d / name).stat().st_size > 0
    assert not [p for p in d.iterdir() if p.name.startswith(".")]  # no temporary files left
    steps = pd.read_csv(d / "r.csv")
    for col in (
        "agent",
        "step",
        "t_s",
        "strategy",
        "joint",
        "q_deg",
        "tau_Nm",
        "tau_max_Nm",
        "ratio",
        "percent_capable",
    ):
        assert col in steps
    summary = pd.read_csv(d / "r-summary.csv")
    assert summary.agent.tolist() == ["F50", "M50"]
    book = pd.read_excel(d / "r.xlsx", sheet_name=None)
    pd.testing.assert_series_equal(book["summary"].steps, summary.steps)
    pd.testing.assert_series_equal(book["steps"].ratio, steps.ratio, rtol=1e-12)
    assert r.exit_code == (0 if (summary.status == "reached").all() else 3)


def test_compare_pdf_has_the_agents_and_header(written):
    from pypdf import PdfReader

    d, _, _ = written
    reader = PdfReader(d / "r.pdf")
    assert len(reader.pages) >= 5
    cover = reader.pages[0].extract_text()
    for word in ("Ann Alyst", "ACME", "F50", "M50", "Traceability", "strength.xlsx"):
        assert word in cover


def test_compare_pdf_document_information(written):
    """The PDF's metadata: the task in the title, the analyst as author, what it compares as
    subject, and the toolkit with its version as creator."""
    from pypdf import PdfReader

    from sgm.report.compare import toolkit_version

    d, _, _ = written
    info = PdfReader(d / "r.pdf").metadata
    assert info.title == f"Strength Guided Motion: {TASK}"
    assert info.author == "Ann Alyst"
    assert info.subject == f"comparison of agents on {TASK}"
    assert info.creator == f"sgm {toolkit_version()}"


def test_compare_refuses_existing_outputs_without_force(written):
    d, _, args = written
    before = (d / "r.pdf").read_bytes()
    r = run(*args)
    assert r.exit_code == 2 and "exists; pass --force" in r.output
    assert (d / "r.pdf").read_bytes() == before
    r = run(*args, "--force")
    assert r.exit_code in (0, 3), r.output


def test_compare_json_rows_equal_sgm_plan(tmp_path):
    r = run("compare", TASK, "--agents", "M50", "--load", "20N", "--json", "--quiet")
    rows = json.loads(r.output)
    out = tmp_path / "p"
    run("plan", TASK, "--agent", "M50", "--load", "20N", "--out", str(out))
    alone = json.loads((out / "summary.json").read_text())
    assert rows[0]["steps"] == alone["steps"] and rows[0]["status"] == alone["status"]
    assert rows[0]["path_length_m"] == pytest.approx(alone["path_length_m"], rel=1e-9)
    assert rows[0]["max_comfort"] == pytest.approx(alone["max_comfort"], rel=1e-9)


@pytest.mark.parametrize(
    "extra, message",
    [
        ([], "nothing to write"),
        (["--json", "--agents", "M50", "--population", "3"], "either --agents or --population"),
        (["--json", "--agents", "M50", "--load", "-3N"], "must not be negative"),
        (["--json", "--agents", "M50", "--loads", "10N..5N:1N"], "LO <= HI"),
        (["--json", "--agents", "M50", "--pe", "nan"], "--pe"),
        (["--json", "--agents", "nobody"], "nobody"),
    ],
)
def test_compare_bad_input_is_one_message_and_exit_2(extra, message):
    r = run("compare", TASK, *extra)
    assert r.exit_code == 2, r.output
    assert message in r.output
    assert "Traceback" not in r.output


def test_compare_csv_that_is_a_folder_is_refused(tmp_path):
    r = run("compare", TASK, "--agents", "M50", "--csv", str(tmp_path))
    assert r.exit_code == 2


def test_compare_header_config_and_loads_sweep(tmp_path):
    h = tmp_path / "h.toml"
    h.write_text('[report]\ncompany = "Config Co"\n')
    pdf = tmp_path / "s.pdf"
    r = run(
        "compare",
        TASK,
        "--agents",
        "M50",
        "--loads",
        "10N,30N",
        "--header",
        str(h),
        "--report",
        str(pdf),
        "--quiet",
    )
    assert r.exit_code in (0, 3), r.output
    assert "M50 @ 10 N" in r.output and "M50 @ 30 N" in r.output
    from pypdf import PdfReader

    text = [p.extract_text() for p in PdfReader(io.BytesIO(pdf.read_bytes())).pages]
    assert "Config Co" in text[0]
    assert any("Load sweep" in t for t in text)


# -- --max-load: a scan first, then a bisection below the first failure (issue 15) ----------
def _fake_planner(monkeypatch, rules):
    """Replace the planner behind max_acceptable_load by ``rules`` (agent → reached(load)),
    recording each batch as (agents, loads)."""
    from types import SimpleNamespace

    import numpy as np

    from sgm.report import compare

    batches = []

    def fake(tasks, agents, options):
        loads = [float(t.load.nominal_N) for t in tasks]
        names = [str(a) for a in np.atleast_1d(agents.name)]
        batches.append((names, loads))
        status = [
            "reached" if rules[a](x) else "aborted" for a in names for x in loads
        ]  # agent-major, as sgm.plan
        return SimpleNamespace(status=np.array(status))

    monkeypatch.setattr(compare, "plan", fake)
    return batches


def test_max_load_scans_then_bisects_below_the_first_failure(monkeypatch):
    import numpy as np

    from sass import make_agent, stack
    from sgm.planner import load_task
    from sgm.report import compare

    rules = {
        "gap": lambda x: x <= 12.3 or 25 <= x <= 35,  # reached at 10 and 30 N, not at 20 N
        "plain": lambda x: x <= 47.2,
        "strong": lambda x: True,
        "weak": lambda x: False,
    }
    batches = _fake_planner(monkeypatch, rules)
    agents = stack([make_agent(name=n) for n in rules])
    ml = compare.max_acceptable_load(load_task(TASK), agents, cap_N=400.0).set_index("agent")
    grid = [float(x) for x in range(0, 101, 10)]
    assert batches[0] == (list(rules), grid)  # the scan: every agent at every load, one batch
    # the scan grows for the agent that reached 100 N only (span doubling, same step count)
    assert batches[1] == (["strong"], [float(x) for x in range(110, 201, 10)])
    assert batches[2] == (["strong"], [float(x) for x in range(220, 401, 20)])
    gap, plain = ml.loc["gap"], ml.loc["plain"]
    assert 12.3 - 1.0 < gap.max_load_N <= 12.3 < gap.failed_load_N <= gap.max_load_N + 1.0
    assert not gap.monotone and gap.reached_above_N == 30.0
    assert gap.note == (
        "not monotone: not reached at 20 N but reached at 30 N; the maximum is taken below "
        "the first failure"
    )
    assert 46.2 < plain.max_load_N <= 47.2 < plain.failed_load_N <= plain.max_load_N + 1.0
    assert plain.monotone and np.isnan(plain.reached_above_N) and plain.note == ""
    assert ml.loc["strong"].max_load_N == 400.0 and np.isnan(ml.loc["strong"].failed_load_N)
    assert np.isnan(ml.loc["weak"].max_load_N) and ml.loc["weak"].failed_load_N == 0.0
    # bisection rounds plan only the open agents, each at its own trial load
    for names, loads in batches[3:]:
        assert set(names) <= {"gap", "plain"} and len(loads) <= len(names)
    assert (ml.rounds == len(batches)).all()
    assert ml.loc["gap"].scanned_N.startswith("0, 10, 20, ") and ml.loc["gap"].scanned_N.endswith(
        ", 380, 400"
    )
    # the PDF's sweep table stars the non-monotone agent and the note under it says why
    from sgm.report.pdf import max_load_cells, max_load_notes

    frame = ml.reset_index()
    cells = max_load_cells(frame)
    assert cells == [f"{gap.max_load_N:.1f} *", f"{plain.max_load_N:.1f}", "≥ 400.0", "–"]
    notes = " ".join(max_load_notes(frame).split())  # wrapped for the page
    assert notes.startswith(
        "Maximum acceptable load: every agent planned at 0, 10, 20, ..., 400 N"
    )
    assert "bisected to 1 N between the heaviest load reached below" in notes
    assert "* gap: not monotone: not reached at 20 N but reached at 30 N" in notes
    assert "plain:" not in notes and notes.count("* ") == 1


def test_max_load_in_the_summary_csv_and_the_text(tmp_path):
    """The real planner: the maximum found is reached when planned alone, the failure above it
    is not; the summary CSV carries the search's columns, and the text says monotone or not."""
    import sgm

    out, pdf = tmp_path / "r.csv", tmp_path / "r.pdf"
    r = run(
        "compare", TASK, "--agents", "F05", "--max-load", "--quiet", "--csv", str(out),
        "--report", str(pdf),
    )  # fmt: skip
    assert r.exit_code in (0, 3), r.output
    s = pd.read_csv(tmp_path / "r-summary.csv")
    cols = ["max_load_N", "max_load_failed_N", "max_load_monotone", "max_load_note"]
    assert list(s.columns[-4:]) == cols
    task = sgm.load_task(TASK)
    for _, row in s.iterrows():
        lo, hi = float(row.max_load_N), float(row.max_load_failed_N)
        assert 0.0 < hi - lo <= 1.0
        assert sgm.plan(task.with_(load_N=lo), row.agent).status[0] == "reached"
        assert sgm.plan(task.with_(load_N=hi), row.agent).status[0] != "reached"
        line = f"{row.agent}: heaviest load reached {lo:.1f} N"
        assert line in r.output
        if not row.max_load_monotone:
            assert f"{line} (not monotone: " in r.output
    # the PDF's sweep page: the search named as it is, the maximum per agent, the notes
    from pypdf import PdfReader

    pages = [" ".join(p.extract_text().split()) for p in PdfReader(pdf).pages]
    page = next(t for t in pages if "(scan, then bisection)" in t)
    assert "Maximum acceptable load: every agent planned at 0, 10, 20" in page
    for _, row in s.iterrows():
        star = "" if row.max_load_monotone else " *"
        assert f"{float(row.max_load_N):.1f}{star}" in page
        assert (f"* {row.agent}: not monotone" in page) != bool(row.max_load_monotone)


def test_compare_takes_full_agent_specs(tmp_path):
    """``--agents`` splits as ``sass show`` does: a key=value part belongs to the spec before
    it, so an older worker is compared by name; an empty list is one usage error."""
    out = tmp_path / "old.csv"
    r = run("compare", TASK, "--agents", "M50,male:50,age=55-65", "--csv", str(out), "--quiet")
    assert r.exit_code == 0, r.output
    summary = pd.read_csv(tmp_path / "old-summary.csv")
    assert summary.agent.tolist() == ["M50", "male:50,age=55-65"]
    assert summary.age.tolist() == ["18-25", "55-65"]
    r = CliRunner().invoke(main, ["compare", TASK, "--agents", "", "--csv", str(out)])
    assert r.exit_code == 2 and "--agents" in r.output and "Traceback" not in r.output


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--report", "r.txt"], "--report r.txt: expected a file name ending in .pdf"),
        (["--csv", "r.dat"], "--csv r.dat: expected a file name ending in .csv"),
        (["--csv", "r.csv", "--load", "10N", "--loads", "10N,20N"], "not both"),
    ],
)
def test_compare_refuses_a_misnamed_output_or_two_loads(tmp_path, monkeypatch, extra, message):
    monkeypatch.chdir(tmp_path)
    r = CliRunner().invoke(main, ["compare", TASK, "--agents", "M50", *extra])
    assert r.exit_code == 2 and message in r.output and "Traceback" not in r.output
    assert list(tmp_path.iterdir()) == []
