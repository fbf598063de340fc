"""Issue 18 items 22-24: workbook edits that pass the type checks but would plan nonsense are
refused by ``sgm sass validate``: exit 2 and one ``Error:`` line naming file!sheet!cell."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from _workbooks import append_rows, cell, edit, header_cell, q_of
from sass import WorkbookError, load_database


def validate(folder) -> tuple[int, str]:
    out = subprocess.run(
        [
            sys.executable,
            "-c",
            "from sgm.cli.main import main; main()",
            "sass",
            "validate",
            "--data",
            str(folder),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    return out.returncode, out.stdout + out.stderr


def refused(folder, address: str, fragment: str) -> None:
    with pytest.raises(WorkbookError) as e:
        load_database(folder)
    assert address in str(e.value) and fragment in str(e.value)


def test_a_range_of_motion_typed_in_radians_is_refused(data_copy):
    """Knee upper limit 2.27 (radians typed in a degree column): the AAOS norms (Norkin &
    White) give every sagittal joint 70° or more of motion."""
    at = cell(data_copy, "anthropometry.xlsx", "rom", "upper_deg", dof="knee")
    edit(data_copy, "anthropometry.xlsx", "rom", {at: 2.27})
    refused(data_copy, f"anthropometry.xlsx!rom!{at}", "a value typed in radians?")


def test_a_limit_beyond_any_joint_is_refused(data_copy):
    at = cell(data_copy, "anthropometry.xlsx", "rom", "lower_deg", dof="hip")
    edit(data_copy, "anthropometry.xlsx", "rom", {at: -200})
    refused(data_copy, f"anthropometry.xlsx!rom!{at}", "beyond any human joint")


def test_a_segment_mass_typed_as_a_fraction_is_refused(data_copy):
    """de Leva 1996 Table 4: the segment masses of each sex sum to 100 %."""
    at = cell(
        data_copy,
        "anthropometry.xlsx",
        "segment_inertia",
        "mass_pct",
        segment="upper_arm",
        sex="M",
    )
    edit(data_copy, "anthropometry.xlsx", "segment_inertia", {at: 0.0271})
    with pytest.raises(WorkbookError) as e:
        load_database(data_copy)
    assert "segment masses of sex M sum to 94.6" in str(e.value)
    assert "anthropometry.xlsx!segment_inertia!" in str(e.value)


def test_a_conflicting_duplicate_passive_row_is_refused(data_copy):
    append_rows(
        data_copy,
        "strength.xlsx",
        "passive",
        [
            {
                "dof": "hip",
                "term": "const",
                "sign": "+",
                "value_Nm": 3.0,
                "source": "riener_edrich1999",
            }
        ],
    )
    with pytest.raises(WorkbookError) as e:
        load_database(data_copy)
    assert "strength.xlsx!passive!" in str(e.value) and "a second const term of hip" in str(
        e.value
    )


def test_the_cli_names_the_cell_in_one_error_line(data_copy):
    at = cell(data_copy, "anthropometry.xlsx", "rom", "upper_deg", dof="knee")
    edit(data_copy, "anthropometry.xlsx", "rom", {at: 2.27})
    code, text = validate(data_copy)
    assert code == 2, text
    assert f"anthropometry.xlsx!rom!{at}" in text
    assert "Traceback" not in text


def test_the_shipped_data_passes(db):
    assert db.rom["knee"][1] > 1.0


# -- issue 18 items 21, 25, 26, 27 ------------------------------------------------------------


def knee_flexion_m(folder, header: str) -> str:
    return cell(
        folder,
        "strength.xlsx",
        "curves",
        header,
        dof="knee",
        direction="flexion",
        sex="M",
        age_group="18-25",
    )


def test_a_curve_that_reaches_zero_inside_the_range_is_refused(data_copy):
    """Knee flexion c2 = 5 /rad (men 18-25): the cosine is 0 beyond c3 ± 18°, inside the
    0–130° range of motion, against docs/sass.md's τmax > 0 over the whole range."""
    at = knee_flexion_m(data_copy, "c2_per_rad")
    edit(data_copy, "strength.xlsx", "curves", {at: 5})
    refused(data_copy, f"strength.xlsx!curves!{at}", "the cosine of c2 5 /rad")
    refused(data_copy, f"strength.xlsx!curves!{at}", "expected tau_max > 0 over the whole range")
    code, text = validate(data_copy)
    assert code == 2 and f"strength.xlsx!curves!{at}" in text and "Traceback" not in text


def test_a_spread_that_puts_the_first_percentile_at_zero_is_refused(data_copy):
    """c1_sd 0.9 against c1 0.087: the 1st percentile would be negative (floored at 0.1 %)."""
    at = knee_flexion_m(data_copy, "c1_sd_mgh")
    edit(data_copy, "strength.xlsx", "curves", {at: 0.9})
    refused(data_copy, f"strength.xlsx!curves!{at}", "puts a low percentile at or below 0")


def test_a_measured_range_that_holds_the_curve_flat_passes(data_copy):
    """The same narrow cosine passes when its measured range stops short of the zero: beyond
    it the shape is held flat (docs/sass.md), so τmax stays > 0."""
    at = knee_flexion_m(data_copy, "c2_per_rad")
    edit(data_copy, "strength.xlsx", "curves", {at: 5})
    lo, hi = (
        knee_flexion_m(data_copy, "measured_lo_deg"),
        knee_flexion_m(data_copy, "measured_hi_deg"),
    )
    edit(data_copy, "strength.xlsx", "curves", {lo: 20, hi: 40})
    db = load_database(data_copy)
    assert db.resolved[("knee_flexion", "M", "18-25")].model.c2 == 5


def test_every_shipped_curve_is_positive_over_its_range(db):
    """The check itself on the shipped data: τmax > 0 at P1 of every group, sex and age."""
    from sass.checks import positive_strength_problems

    assert positive_strength_problems(db, {}) == []


def stale_paper1990(folder) -> str:
    """The database loads; the paper1990 agent alone is refused, and the message is returned."""
    from sass import agent_from_spec
    from sass.errors import AgentSpecError

    db = load_database(folder)
    agent_from_spec("M50", db=db)  # every other agent stands
    with pytest.raises(AgentSpecError) as e:
        agent_from_spec("paper1990", db=db)
    assert [str(p) for p in db.stale] and all(str(p) in str(e.value) for p in db.stale)
    return str(e.value)


def test_paper1990_stale_against_figure2_is_refused_naming_both_cells(data_copy):
    """Lee et al. 1990 Figure 2: elbow flexion 14.57 ft·lb; edited to 20 without rebuilding
    the agent's stored multiplier, both cells are named with the multiplier that agrees."""
    fig = cell(
        data_copy, "strength.xlsx", "paper1990", "strength_ftlb", joint="elbow", motion="flexion"
    )
    mult = cell(data_copy, "agents.xlsx", "agents", "elbow_flexion_ratio", name="paper1990")
    edit(data_copy, "strength.xlsx", "paper1990", {fig: 20.0})
    text = stale_paper1990(data_copy)
    assert f"strength.xlsx!paper1990!{fig}" in text and f"agents.xlsx!agents!{mult}" in text
    assert "14.57 ft-lb" in text and "20.00 ft-lb" in text


def test_paper1990_multiplier_edited_alone_is_refused(data_copy):
    mult = cell(data_copy, "agents.xlsx", "agents", "wrist_extension_ratio", name="paper1990")
    edit(data_copy, "agents.xlsx", "agents", {mult: 1.0})
    text = stale_paper1990(data_copy)
    assert f"agents.xlsx!agents!{mult}" in text and "wrist_extension" in text


def test_an_edited_curve_leaves_only_paper1990_stale(data_copy):
    """A user's edit of a grid (shoulder flexion of men 18-25, halved) changes M50's strength
    and leaves the database usable; only paper1990, calibrated on the old grid, is refused."""
    from openpyxl import load_workbook

    from sass import agent_from_spec

    q = q_of(load_database(), shoulder=30, elbow=30)
    before = agent_from_spec("M50").tau_max("shoulder", "flexion", q)
    col = header_cell(data_copy, "strength.xlsx", "grids", "tau_Nm")
    wb = load_workbook(data_copy / "strength.xlsx", read_only=True)
    rows = wb["grids"].iter_rows(values_only=True)
    heads = list(next(rows))
    pick = ("dof", "direction", "sex", "age_group")
    halved = {
        f"{col}{n}": row[heads.index("tau_Nm")] / 2
        for n, row in enumerate(rows, start=2)
        if tuple(row[heads.index(k)] for k in pick) == ("shoulder", "flexion", "M", "18-25")
    }
    wb.close()
    assert halved
    edit(data_copy, "strength.xlsx", "grids", halved)
    after = agent_from_spec("M50", db=load_database(data_copy)).tau_max("shoulder", "flexion", q)
    assert after == pytest.approx(before / 2, rel=1e-9)
    assert "shoulder_flexion" in stale_paper1990(data_copy)
    code, out = validate(data_copy)  # the data author hears of it, and may go on
    assert code == 0 and "OK:" in out and "warning: the paper1990 agent" in out


def test_the_shipped_paper1990_agent_agrees_with_figure2(db):
    from sass.checks import paper1990_problems
    from sass.database import workbook_paths
    from sass.schema import WORKBOOKS
    from sass.workbook import read_workbook

    problems = []
    tables = {n: read_workbook(p, WORKBOOKS[n], problems) for n, p in workbook_paths().items()}
    assert not problems and paper1990_problems(db, tables) == []


def test_a_deleted_handedness_row_means_factor_one(data_copy):
    """docs/sass.md: a lateral group with no row for a handedness has factor 1 on both sides
    for agents of that handedness; the other handedness keeps its factors."""
    from _workbooks import delete_rows
    from sass import agent_from_spec

    q = np.zeros(7)
    before = load_database(data_copy)
    right = agent_from_spec("M50", db=before)
    r_before = right.strength("wrist", "flexion", q, side="left").tau_max
    assert (
        delete_rows(
            data_copy,
            "strength.xlsx",
            "handedness",
            dof="wrist",
            direction="flexion",
            handedness="left",
        )
        == 1
    )
    db = load_database(data_copy)
    left = agent_from_spec("M50,hand=left", db=db)
    sides = [
        float(left.strength("wrist", "flexion", q, side=s).tau_max) for s in ("right", "left")
    ]
    assert sides[0] == pytest.approx(sides[1])
    right = agent_from_spec("M50", db=db)
    assert float(right.strength("wrist", "flexion", q, side="left").tau_max) == pytest.approx(
        float(r_before)
    )
    assert db.handedness.get(("wrist_flexion", "left")) is None


@pytest.mark.parametrize("kind", ["missing", "empty", "file", "broken"])
def test_a_bad_sgm_data_names_the_variable(tmp_path, data_copy, kind):
    """Issue 18 item 27: exit 2, SGM_DATA named, no traceback."""
    import os

    target = {"missing": tmp_path / "nowhere", "empty": tmp_path / "empty", "file": tmp_path / "f"}
    if kind == "empty":
        target["empty"].mkdir()
    if kind == "file":
        target["file"].write_text("x")
    if kind == "broken":
        at = knee_flexion_m(data_copy, "c2_per_rad")
        edit(data_copy, "strength.xlsx", "curves", {at: 5})
        target["broken"] = data_copy
    env = {**os.environ, "SGM_DATA": str(target[kind])}
    for args in (
        ["sass", "validate"],
        ["sass", "query", "--agent", "M50", "--dof", "knee", "--direction", "flexion"],
    ):
        out = subprocess.run(
            [sys.executable, "-c", "from sgm.cli.main import main; main()", *args],
            capture_output=True,
            text=True,
            env=env,
            check=False,
        )
        text = out.stdout + out.stderr
        assert out.returncode == 2, text
        assert "SGM_DATA" in text and "Traceback" not in text
