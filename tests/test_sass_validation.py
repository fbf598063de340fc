"""Bad workbooks: every problem is reported with its file!sheet!cell, the value and what was
expected, all at once. Fixtures write the broken workbooks from a copy of the shipped ones."""

from __future__ import annotations

import hashlib

import pytest
from openpyxl import load_workbook

from _workbooks import edit, find_row
from sass import WorkbookError, load_database
from sass.agent import agent_from_spec
from sass.errors import AgentSpecError


def problems(folder) -> list[str]:
    with pytest.raises(WorkbookError) as info:
        load_database(folder)
    return [str(p) for p in info.value.problems]


def test_shipped_data_is_valid(db):
    assert db.counts["muscle groups"] == 14 and db.counts["DOFs"] == 7


def test_missing_sheet(data_copy):
    wb = load_workbook(data_copy / "strength.xlsx")
    del wb["neighbours"]
    wb.save(data_copy / "strength.xlsx")
    assert any(
        p.startswith("strength.xlsx!neighbours: missing sheet 'neighbours'")
        for p in problems(data_copy)
    )


def test_missing_column(data_copy):
    edit(data_copy, "strength.xlsx", "curves", {"J1": None})
    assert "strength.xlsx!curves!A1: missing column 'c3_<rad, deg>'" in problems(data_copy)


def test_non_numeric_and_empty_cells(data_copy):
    edit(data_copy, "strength.xlsx", "curves", {"F2": "strong", "H3": None})
    found = problems(data_copy)
    assert any(
        p.startswith("strength.xlsx!curves!F2: 'strong' is not a number; expected a number (mgh")
        for p in found
    )
    assert any(
        p.startswith("strength.xlsx!curves!H3: empty cell; expected a number") for p in found
    )


@pytest.mark.parametrize(
    ("sheet", "cell", "value"), [("curves", "F5", -0.1), ("curves", "F6", 0), ("grids", "I2", 0.0)]
)
def test_negative_or_zero_strength(data_copy, sheet, cell, value):
    edit(data_copy, "strength.xlsx", sheet, {cell: value})
    assert f"strength.xlsx!{sheet}!{cell}: {value:g} must be greater than 0" in problems(data_copy)


def test_unsorted_grid_axis(data_copy):
    edit(data_copy, "strength.xlsx", "grids", {"F2": 45.0, "F3": 0.0})
    assert (
        "strength.xlsx!grids!F3: grid axis not sorted: 0 deg after 45 deg; expected "
        "increasing angles"
    ) in problems(data_copy)


def test_duplicate_grid_point(data_copy):
    """A second grid row at the same point is a duplicate key: both rows are named."""
    first = find_row(data_copy, "strength.xlsx", "grids", angle_deg=-70)
    edit(data_copy, "strength.xlsx", "grids", {"F5": -70.0})
    (found,) = [p for p in problems(data_copy) if "second row" in p]
    assert found.startswith("strength.xlsx!grids!F5: row 5 is a second row with ")
    assert "angle=-70" in found
    assert f"rows strength.xlsx!grids!{first} and strength.xlsx!grids!5" in found


def test_unknown_dof_group_and_source(data_copy):
    edit(
        data_copy, "strength.xlsx", "curves", {"A2": "neck", "B4": "abduction", "U6": "nobody2020"}
    )
    found = problems(data_copy)
    assert any(
        p.startswith(
            "strength.xlsx!curves!A2: unknown DOF 'neck'; expected one of ankle, knee, hip"
        )
        for p in found
    )
    assert any(
        p.startswith(
            "strength.xlsx!curves!B4: unknown muscle group 'abduction' of hip;"
            " expected one of flexion, extension"
        )
        for p in found
    )
    assert any(
        p.startswith("strength.xlsx!curves!U6: unknown source key 'nobody2020'") for p in found
    )


@pytest.mark.parametrize("value", [0, 1e-300, 100, 130])
def test_percentile_outside_open_interval(data_copy, value):
    """Percentiles lie strictly inside (0, 100), with |z| <= 3.09 (0.1 to 99.9)."""
    row = find_row(data_copy, "agents.xlsx", "agents", name="M95")
    edit(data_copy, "agents.xlsx", "agents", {f"C{row}": value})
    assert f"agents.xlsx!agents!C{row}: percentile {value:g} is outside [0.1, 99.9]" in problems(
        data_copy
    )


def test_percentile_spec_outside_open_interval(db):
    with pytest.raises(AgentSpecError, match=r"percentile .100. is out of range"):
        agent_from_spec("female:100", db=db)


def test_unit_that_does_not_match(data_copy):
    edit(data_copy, "strength.xlsx", "curves", {"J1": "c3_Nm"})
    assert (
        "strength.xlsx!curves!J1: header 'c3_Nm': unit 'Nm' does not fit angle; expected "
        "c3_<unit> with unit one of rad, deg"
    ) in problems(data_copy)


def test_degrees_header_is_converted(data_copy, db):
    """A header's unit is honoured: the same c3 written in degrees gives the same curve."""
    row = find_row(
        data_copy,
        "strength.xlsx",
        "curves",
        dof="knee",
        direction="extension",
        sex="M",
        age_group="18-25",
    )
    wb = load_workbook(data_copy / "strength.xlsx")
    ws = wb["curves"]
    ws["J1"] = "c3_deg"
    for r in range(2, ws.max_row + 1):
        if ws[f"J{r}"].value is not None:
            ws[f"J{r}"] = ws[f"J{r}"].value * 180 / 3.141592653589793
    wb.save(data_copy / "strength.xlsx")
    edited = load_database(data_copy)
    key = ("knee_extension", "M", "18-25")
    assert edited.resolved[key].model.c3 == pytest.approx(db.resolved[key].model.c3)
    assert row > 1


@pytest.mark.parametrize("count", [1, 3])
def test_dof_without_exactly_two_groups(data_copy, count):
    ws_file = data_copy / "strength.xlsx"
    wb = load_workbook(ws_file)
    ws = wb["muscle_groups"]
    if count == 3:
        ws.append(["knee", "hyperextension", "-", "knee", "curve", "no", "anderson2007", ""])
    else:
        ws["A4"] = "ankle"  # knee flexion becomes an ankle group: the knee keeps one
    wb.save(ws_file)
    found = problems(data_copy)
    assert any("DOF 'knee' has" in p and "expected exactly two" in p for p in found)


def test_every_problem_reported_at_once(data_copy):
    """Cell problems and cross-reference problems come in one pass."""
    edit(data_copy, "strength.xlsx", "curves", {"F2": "x", "G3": -1, "R4": "nope", "A5": "neck"})
    edit(data_copy, "fatigue.xlsx", "three_compartment", {"C2": "fast"})
    edit(data_copy, "agents.xlsx", "agents", {"C3": 0})
    found = problems(data_copy)
    assert {p.split(":")[0] for p in found} >= {
        "strength.xlsx!curves!F2",
        "strength.xlsx!curves!G3",
        "strength.xlsx!curves!R4",
        "strength.xlsx!curves!A5",
        "fatigue.xlsx!three_compartment!C2",
        "agents.xlsx!agents!C3",
    }


def test_one_sided_bound_message(data_copy):
    row = find_row(data_copy, "anthropometry.xlsx", "segment_inertia", segment="thigh", sex="F")
    edit(data_copy, "anthropometry.xlsx", "segment_inertia", {f"F{row}": 150})
    assert f"anthropometry.xlsx!segment_inertia!F{row}: com 150 is outside [0, 100]" in problems(
        data_copy
    )


def test_not_an_xlsx_file(data_copy):
    (data_copy / "fatigue.xlsx").write_text("not a workbook")
    assert any(
        p.startswith("fatigue.xlsx: cannot be read as an xlsx workbook")
        for p in problems(data_copy)
    )


def test_loading_never_writes(data_copy):
    digest = {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in data_copy.iterdir()}
    mtimes = {p.name: p.stat().st_mtime_ns for p in data_copy.iterdir()}
    db = load_database(data_copy)
    agent_from_spec("M50", db=db).tau_max("knee", "flexion", [0.1] * 7)
    assert {
        p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in data_copy.iterdir()
    } == digest
    assert {p.name: p.stat().st_mtime_ns for p in data_copy.iterdir()} == mtimes


def test_cache_follows_modification(data_copy):
    first = load_database(data_copy)
    assert load_database(data_copy) is first
    row = find_row(data_copy, "agents.xlsx", "agents", name="M95")
    edit(data_copy, "agents.xlsx", "agents", {f"C{row}": 90})
    again = load_database(data_copy)
    assert again is not first and again.agents["M95"]["percentile"] == 90


def test_two_dimensional_grid_from_a_workbook(data_copy):
    """A user's own-angle × neighbour-angle grid is exact at its points through tau_max, and a
    neighbour factor on the same neighbour would count it twice, which validation refuses."""
    import numpy as np
    from openpyxl import load_workbook as open_wb

    path = data_copy / "strength.xlsx"
    wb = open_wb(path)
    ws = wb["grids"]
    points = {}
    for nb in (0.0, 45.0, 90.0):
        for own in (0.0, 60.0, 120.0):
            tau = 50.0 + own / 2 - nb / 3
            points[(own, nb)] = tau
            ws.append(
                [
                    "elbow_by_shoulder",
                    "elbow",
                    "flexion",
                    "any",
                    "any",
                    own,
                    "shoulder",
                    nb,
                    tau,
                    0.2 * tau,
                    None,
                    "modelling_choice",
                    "test grid",
                ]
            )
    mg = wb["muscle_groups"]
    row = next(
        r
        for r in range(2, mg.max_row + 1)
        if mg[f"A{r}"].value == "elbow" and mg[f"B{r}"].value == "flexion"
    )
    mg[f"E{row}"] = "elbow_by_shoulder"
    wb.save(path)
    assert any("counts the shoulder dependence twice" in p for p in problems(data_copy))

    wb = open_wb(path)
    nbs = wb["neighbours"]
    for r in range(nbs.max_row, 1, -1):
        if nbs[f"A{r}"].value == "elbow":
            nbs.delete_rows(r)
    wb.save(path)
    a = agent_from_spec("F50", db=load_database(data_copy))
    for (own, nb), tau in points.items():
        s = a.strength("elbow", "flexion", np.radians([0, 0, 0, 0, nb, own, 0]))
        assert (float(s.tau_max), float(s.sd)) == (pytest.approx(tau), pytest.approx(0.2 * tau))
    between = a.tau_max("elbow", "flexion", np.radians([0, 0, 0, 0, 20, 30, 0]))
    assert 50.0 - 45 / 3 < between < 50.0 + 60 / 2


def test_libreoffice_round_trip(data_copy, tmp_path):
    """A workbook opened and saved by LibreOffice still validates (skipped without soffice)."""
    import shutil
    import subprocess

    soffice = shutil.which("soffice")
    if soffice is None:
        pytest.skip("LibreOffice (soffice) is not installed")
    out = tmp_path / "saved"
    out.mkdir()
    for p in data_copy.iterdir():
        subprocess.run(
            [
                soffice,
                "--headless",
                "--calc",
                "--convert-to",
                "xlsx:Calc MS Excel 2007 XML",
                "--outdir",
                str(out),
                str(p),
            ],
            check=True,
            capture_output=True,
            timeout=180,
        )
    db = load_database(out)
    assert db.counts == load_database(data_copy).counts


def test_sex_factor_on_a_curve_keeps_the_absolute_ratio(data_copy):
    """Without female elbow-flexion rows, women come from the men's curve × sex_factors: the
    population means keep Tsunoda's absolute ratio 35.4/69.5 = 0.509 (not shrunk twice by the
    per-m·g·h normalisation)."""
    import numpy as np
    from openpyxl import load_workbook as open_wb

    path = data_copy / "strength.xlsx"
    wb = open_wb(path)
    ws = wb["curves"]
    for r in range(ws.max_row, 1, -1):
        if (ws[f"A{r}"].value, ws[f"B{r}"].value, ws[f"C{r}"].value) == ("elbow", "flexion", "F"):
            ws.delete_rows(r)
    wb.save(path)
    db = load_database(data_copy)
    q = np.radians([0, 0, 0, 0, 0, 60, 0])
    f = agent_from_spec("F50", db=db).strength("elbow", "flexion", q)
    m = agent_from_spec("M50", db=db).strength("elbow", "flexion", q)
    assert float(f.mean / m.mean) == pytest.approx(round(35.4 / 69.5, 4), rel=1e-9)


def test_a_broken_key_row_does_not_cascade(data_copy):
    """A bad cosmetic cell in a sources or dofs row is one problem, not one per reference."""
    edit(data_copy, "strength.xlsx", "sources", {"B2": None})
    edit(data_copy, "strength.xlsx", "dofs", {"B2": None})
    assert problems(data_copy) == [
        "strength.xlsx!dofs!B2: empty cell; expected text",
        "strength.xlsx!sources!B2: empty cell; expected text",
    ]


def test_infinite_multiplier_refused(data_copy):
    edit(data_copy, "agents.xlsx", "agents", {"I2": "inf"})
    assert (
        "agents.xlsx!agents!I2: ankle_dorsiflexion_ratio 'inf' is not a number; expected digits"
    ) in " ".join(problems(data_copy))


def test_figure_names_checked(data_copy):
    """A landmark defined twice, or a figure without heel and toe, is refused."""
    row = find_row(data_copy, "figures.xlsx", "landmarks", figure="sagittal", landmark="xyph")
    edit(data_copy, "figures.xlsx", "landmarks", {f"B{row}": "knee"})
    found = problems(data_copy)
    knee = find_row(data_copy, "figures.xlsx", "landmarks", figure="sagittal", landmark="knee")
    assert (
        f"figures.xlsx!landmarks!B{row}: row {row} is a second row with figure='sagittal', "
        f"landmark='knee', like row {knee}: rows figures.xlsx!landmarks!{knee} and "
        f"figures.xlsx!landmarks!{row}; expected one row per figure, landmark: delete or "
        "change one of them" in found
    )
