"""``sgm batch``: scenarios from a spreadsheet; the template, a broken row, the outputs and
the exit codes. The workbooks are written by the tests from the template."""

from __future__ import annotations

import pandas as pd
import pytest
from click.testing import CliRunner
from openpyxl import load_workbook

from sgm.cli.main import main
from sgm.report import batch as batch_

pypdf = pytest.importorskip("pypdf")

ROWS = [
    ["M50", "lift-middle-shelf", 20, 0.3, None, None, "first of a group"],
    ["M95", "lift-middle-shelf", 20, 0.3, None, None, "same group"],
    ["X99", "lift-middle-shelf", 20, 0.3, None, None, "bad agent"],
    ["M50", "lift-top-shelf", "3kg", None, None, "two", "kg load, two hands"],
    ["M50", "lift-bottom-shelf", 20, 1.5, None, None, "bad pe"],
]


def invoke(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


@pytest.fixture(scope="module")
def template(tmp_path_factory):
    path = tmp_path_factory.mktemp("tpl") / "scenarios.xlsx"
    r = invoke("batch", "--template", path)
    assert r.exit_code == 0, r.output
    return path


def scenarios(template, path, rows):
    wb = load_workbook(template)
    for row in rows:
        wb["scenarios"].append(row)
    wb.save(path)
    return path


@pytest.fixture(scope="module")
def ran(template, tmp_path_factory):
    d = tmp_path_factory.mktemp("batch")
    src = scenarios(template, d / "s.xlsx", ROWS)
    r = invoke("batch", src, "--out", d / "out", "--quiet")
    return d / "out", r


def test_the_template_opens_with_pandas_and_has_drop_downs(template):
    frame = pd.read_excel(template)
    assert list(frame.columns) == list(batch_.COLUMNS)
    assert frame.empty
    ws = load_workbook(template)["scenarios"]
    kinds = {dv.type for dv in ws.data_validations.dataValidation}
    assert kinds == {"list", "decimal"}
    lists = pd.read_excel(template, sheet_name="lists")
    assert "lift-middle-shelf" in set(lists.tasks)
    assert "M50" in set(lists.agents)


def test_the_template_is_not_overwritten_without_force(template):
    r = invoke("batch", "--template", template)
    assert r.exit_code == 2
    assert "exists; pass --force" in r.output


def test_a_bad_row_is_reported_and_the_rest_go_on(ran):
    out, r = ran
    assert r.exit_code == 2, r.output
    assert sorted(p.name for p in out.iterdir()) == ["batch.pdf", "steps.csv", "summary.csv"]
    s = pd.read_csv(out / "summary.csv")
    assert list(s.scenario) == [f"s.xlsx!scenarios!{k}" for k in range(2, 7)]
    bad = s[s.status == "bad row"]
    assert list(bad.scenario) == ["s.xlsx!scenarios!4", "s.xlsx!scenarios!6"]
    assert bad.reason.iloc[0].startswith("s.xlsx!scenarios!4: agent 'X99'")
    assert "pe" in bad.reason.iloc[1] and "1.5" in bad.reason.iloc[1]
    assert "s.xlsx!scenarios!4: agent 'X99'" in r.output
    good = s[s.status != "bad row"]
    assert set(good.status) <= {"reached", "aborted", "step_limit"}
    assert good.steps.gt(0).all()
    # counts stay whole in the CSV although the bad rows leave them empty
    raw = pd.read_csv(out / "summary.csv", dtype=str)
    assert not raw.steps.dropna().str.contains(".", regex=False).any()
    assert s.steps.isna().sum() == len(bad)


def test_rows_sharing_task_and_options_are_one_group(ran):
    out, _ = ran
    s = pd.read_csv(out / "summary.csv")
    groups = s.set_index("notes").group
    assert groups["first of a group"] == groups["same group"] == 1
    assert groups["kg load, two hands"] == 2
    row = s.set_index("notes").loc["kg load, two hands"]
    assert row.nominal_load_N == pytest.approx(3 * 9.80665)
    assert row.hands == 2


def test_the_steps_csv_and_the_pdf(ran):
    out, _ = ran
    steps = pd.read_csv(out / "steps.csv")
    s = pd.read_csv(out / "summary.csv")
    planned = s[s.status != "bad row"]
    assert set(steps.scenario) == set(planned.scenario)
    for _, row in planned.iterrows():
        mine = steps[steps.scenario == row.scenario]
        assert mine.step.max() == row.steps
    reader = pypdf.PdfReader(out / "batch.pdf")
    text = [" ".join(p.extract_text().split()) for p in reader.pages]
    assert "s.xlsx!scenarios!4" in text[0]
    assert "Group 1: lift-middle-shelf" in text[0] and "Group 2: lift-top-shelf" in text[0]
    assert f"page 1 of {len(text)}" in text[0]
    assert any("M95" in t for t in text[1:])


def test_an_existing_output_needs_force(ran, tmp_path):
    out, _ = ran
    r = invoke("batch", out.parent / "s.xlsx", "--out", out, "--quiet")
    assert r.exit_code == 2
    assert "--force" in r.output


def test_all_good_rows_exit_0_or_3(template, tmp_path):
    src = scenarios(template, tmp_path / "g.xlsx", [ROWS[0]])
    r = invoke("batch", src, "--out", tmp_path / "out", "--quiet")
    assert r.exit_code == 0, r.output
    src = scenarios(template, tmp_path / "h.xlsx", [["F05", "lift-bottom-shelf", 10]])
    r = invoke("batch", src, "--out", tmp_path / "out2", "--quiet")
    s = pd.read_csv(tmp_path / "out2" / "summary.csv")
    assert r.exit_code == (0 if (s.status == "reached").all() else 3)


def test_usage_errors(tmp_path):
    assert invoke("batch").exit_code == 2
    r = invoke("batch", "--template", tmp_path / "t.xlsx", "--out", tmp_path / "o")
    assert r.exit_code == 2


def test_a_group_that_cannot_be_planned_and_a_sheet_without_the_columns(template, tmp_path):
    src = scenarios(
        template,
        tmp_path / "e.xlsx",
        [
            ["M50", "rise-from-chair", None, None, None, "two", "two hands on a chair"],
            ["M50", "lift-middle-shelf", None, None, 0, None, "cl 0"],
            ["M50", "lift-middle-shelf", None, None, None, None, "good"],
        ],
    )
    wb = load_workbook(src)
    other = wb.create_sheet("other")
    other.append(["who", "what"])
    other.append(["M50", "x"])
    wb.save(src)
    b = batch_.run_batch(src)
    s = batch_.summary_frame(b).set_index("scenario")
    assert "two-handed" in s.loc["e.xlsx!scenarios!2", "reason"]
    assert "cl = 0" in s.loc["e.xlsx!scenarios!3", "reason"]
    assert "no column agent, task" in s.loc["e.xlsx!other!1", "reason"]
    assert s.loc["e.xlsx!scenarios!4", "status"] != "bad row"
    assert b.exit_code == 2


@pytest.mark.parametrize("name, data", [("s.toml", b"x = 1\n"), ("s.xlsx", b"not a zip")])
def test_a_file_that_is_no_workbook_is_one_message(tmp_path, name, data):
    (tmp_path / name).write_bytes(data)
    r = CliRunner().invoke(main, ["batch", str(tmp_path / name), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2
    assert f"{name}: not a scenario workbook" in r.output and "Traceback" not in r.output
    assert not (tmp_path / "o").exists()
