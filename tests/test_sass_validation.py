"""Bad workbooks: every problem is reported with its file!sheet!cell, the value and what was
expected, all at once. Fixtures write the broken workbooks: from the tiny workbooks of
``tests/_tiny_data.py`` where only the format matters, from a copy of the shipped ones where a
test needs their rows. Cells are addressed by header and row match (``_workbooks.cell``)."""

from __future__ import annotations

import hashlib

import pytest
from openpyxl import load_workbook

from _workbooks import append_rows, cell, delete_rows, edit, find_row, header_cell, q_of
from sass import WorkbookError, load_database
from sass.agent import agent_from_spec
from sass.errors import AgentSpecError


def problems(folder) -> list[str]:
    with pytest.raises(WorkbookError) as info:
        load_database(folder)
    return [str(p) for p in info.value.problems]


def test_shipped_data_is_valid(db):
    assert db.counts["muscle groups"] == 14 and db.counts["DOFs"] == 7


def test_tiny_data_is_valid(tiny_data):
    tiny = load_database(tiny_data)
    assert tiny.dofs == ("knee",) and tiny.counts["muscle groups"] == 2
    assert tiny.counts["curves"] == 12 and list(tiny.figures) == ["leg"]


def test_missing_sheet(tiny_data):
    wb = load_workbook(tiny_data / "strength.xlsx")
    del wb["neighbours"]
    wb.save(tiny_data / "strength.xlsx")
    assert any(
        p.startswith("strength.xlsx!neighbours: missing sheet 'neighbours'")
        for p in problems(tiny_data)
    )


def test_missing_column(tiny_data):
    edit(
        tiny_data,
        "strength.xlsx",
        "curves",
        {cell(tiny_data, "strength.xlsx", "curves", "c3_rad", 1): None},
    )
    # a missing column is addressed at the sheet's first cell
    assert "strength.xlsx!curves!A1: missing column 'c3_<rad, deg>'" in problems(tiny_data)


def test_non_numeric_and_empty_cells(tiny_data):
    c1 = cell(tiny_data, "strength.xlsx", "curves", "c1_mgh", 2)
    c2 = cell(tiny_data, "strength.xlsx", "curves", "c2_per_rad", 3)
    edit(tiny_data, "strength.xlsx", "curves", {c1: "strong", c2: None})
    found = problems(tiny_data)
    assert any(
        p.startswith(
            f"strength.xlsx!curves!{c1}: 'strong' is not a number; expected a number (mgh"
        )
        for p in found
    )
    assert any(
        p.startswith(f"strength.xlsx!curves!{c2}: empty cell; expected a number") for p in found
    )


@pytest.mark.parametrize(
    ("sheet", "header", "row", "value"),
    [("curves", "c1_mgh", 5, -0.1), ("curves", "c1_mgh", 6, 0), ("grids", "tau_Nm", 2, 0.0)],
)
def test_negative_or_zero_strength(data_copy, sheet, header, row, value):
    at = cell(data_copy, "strength.xlsx", sheet, header, row)
    edit(data_copy, "strength.xlsx", sheet, {at: value})
    assert f"strength.xlsx!{sheet}!{at}: {value:g} must be greater than 0" in problems(data_copy)


def test_unsorted_grid_axis(data_copy):
    table = find_row(data_copy, "strength.xlsx", "grids")  # the first table's first two points
    first, second = (
        cell(data_copy, "strength.xlsx", "grids", "angle_deg", r) for r in (table, table + 1)
    )
    edit(data_copy, "strength.xlsx", "grids", {first: 45.0, second: 0.0})
    assert (
        f"strength.xlsx!grids!{second}: grid axis not sorted: 0 deg after 45 deg; expected "
        "increasing angles"
    ) in problems(data_copy)


def test_duplicate_grid_point(data_copy):
    """A second grid row at the same point is a duplicate key: both rows are named."""
    first = find_row(data_copy, "strength.xlsx", "grids", angle_deg=-70)
    row = first + 1  # the next point of the same table
    at = cell(data_copy, "strength.xlsx", "grids", "angle_deg", row)
    edit(data_copy, "strength.xlsx", "grids", {at: -70.0})
    (found,) = [p for p in problems(data_copy) if "second row" in p]
    assert found.startswith(f"strength.xlsx!grids!{at}: row {row} is a second row with ")
    assert "angle=-70" in found
    assert f"rows strength.xlsx!grids!{first} and strength.xlsx!grids!{row}" in found


def test_unknown_dof_group_and_source(data_copy):
    dof = cell(data_copy, "strength.xlsx", "curves", "dof", 2)
    direction = cell(data_copy, "strength.xlsx", "curves", "direction", dof="hip", sex="F")
    source = cell(data_copy, "strength.xlsx", "curves", "source", 6)
    edit(
        data_copy,
        "strength.xlsx",
        "curves",
        {dof: "neck", direction: "abduction", source: "nobody2020"},
    )
    found = problems(data_copy)
    assert any(
        p.startswith(
            f"strength.xlsx!curves!{dof}: unknown DOF 'neck'; expected one of ankle, knee, hip"
        )
        for p in found
    )
    assert any(
        p.startswith(
            f"strength.xlsx!curves!{direction}: unknown muscle group 'abduction' of hip;"
            " expected one of flexion, extension"
        )
        for p in found
    )
    assert any(
        p.startswith(f"strength.xlsx!curves!{source}: unknown source key 'nobody2020'")
        for p in found
    )


@pytest.mark.parametrize("value", [0, 1e-300, 100, 130])
def test_percentile_outside_open_interval(data_copy, value):
    """Percentiles lie strictly inside (0, 100), with |z| <= 3.09 (0.1 to 99.9)."""
    at = cell(data_copy, "agents.xlsx", "agents", "percentile_pct", name="M95")
    edit(data_copy, "agents.xlsx", "agents", {at: value})
    assert f"agents.xlsx!agents!{at}: percentile {value:g} is outside [0.1, 99.9]" in problems(
        data_copy
    )


def test_percentile_spec_outside_open_interval(db):
    with pytest.raises(AgentSpecError, match=r"percentile .100. is out of range"):
        agent_from_spec("female:100", db=db)


def test_unit_that_does_not_match(tiny_data):
    head = cell(tiny_data, "strength.xlsx", "curves", "c3_rad", 1)
    edit(tiny_data, "strength.xlsx", "curves", {head: "c3_Nm"})
    assert (
        f"strength.xlsx!curves!{head}: header 'c3_Nm': unit 'Nm' does not fit angle; expected "
        "c3_<unit> with unit one of rad, deg"
    ) in problems(tiny_data)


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
    c3 = header_cell(data_copy, "strength.xlsx", "curves", "c3_rad")
    wb = load_workbook(data_copy / "strength.xlsx")
    ws = wb["curves"]
    in_rad = ws[f"{c3}{row}"].value
    ws[f"{c3}1"] = "c3_deg"
    for r in range(2, ws.max_row + 1):
        if ws[f"{c3}{r}"].value is not None:
            ws[f"{c3}{r}"] = ws[f"{c3}{r}"].value * 180 / 3.141592653589793
    wb.save(data_copy / "strength.xlsx")
    edited = load_database(data_copy)
    key = ("knee_extension", "M", "18-25")
    assert edited.resolved[key].model.c3 == pytest.approx(db.resolved[key].model.c3)
    assert edited.resolved[key].model.c3 == pytest.approx(in_rad)  # the row's own c3 [rad]


@pytest.mark.parametrize("count", [1, 3])
def test_dof_without_exactly_two_groups(data_copy, count):
    if count == 3:
        append_rows(
            data_copy,
            "strength.xlsx",
            "muscle_groups",
            [
                {
                    "dof": "knee",
                    "direction": "hyperextension",
                    "torque_sign": "-",
                    "fatigue_region": "knee",
                    "model": "curve",
                    "lateral": "no",
                    "source": "anderson2007",
                    "note": "",
                }
            ],
        )
    else:  # knee flexion becomes an ankle group: the knee keeps one
        at = cell(
            data_copy, "strength.xlsx", "muscle_groups", "dof", dof="knee", direction="flexion"
        )
        edit(data_copy, "strength.xlsx", "muscle_groups", {at: "ankle"})
    found = problems(data_copy)
    assert any("DOF 'knee' has" in p and "expected exactly two" in p for p in found)


def test_every_problem_reported_at_once(tiny_data):
    """Cell problems and cross-reference problems come in one pass."""
    curves = {
        cell(tiny_data, "strength.xlsx", "curves", "c1_mgh", 2): "x",
        cell(tiny_data, "strength.xlsx", "curves", "c1_sd_mgh", 3): -1,
        cell(tiny_data, "strength.xlsx", "curves", "measured_lo_deg", 4): "nope",
        cell(tiny_data, "strength.xlsx", "curves", "dof", 5): "neck",
    }
    rate = cell(tiny_data, "fatigue.xlsx", "three_compartment", "F_per_s", 2)
    pct = cell(tiny_data, "agents.xlsx", "agents", "percentile_pct", 3)
    edit(tiny_data, "strength.xlsx", "curves", curves)
    edit(tiny_data, "fatigue.xlsx", "three_compartment", {rate: "fast"})
    edit(tiny_data, "agents.xlsx", "agents", {pct: 0})
    found = problems(tiny_data)
    assert {p.split(":")[0] for p in found} >= {
        *(f"strength.xlsx!curves!{at}" for at in curves),
        f"fatigue.xlsx!three_compartment!{rate}",
        f"agents.xlsx!agents!{pct}",
    }


def test_one_sided_bound_message(data_copy):
    at = cell(
        data_copy, "anthropometry.xlsx", "segment_inertia", "com_pct", segment="thigh", sex="F"
    )
    edit(data_copy, "anthropometry.xlsx", "segment_inertia", {at: 150})
    assert f"anthropometry.xlsx!segment_inertia!{at}: com 150 is outside [0, 100]" in problems(
        data_copy
    )


def test_not_an_xlsx_file(tiny_data):
    (tiny_data / "fatigue.xlsx").write_text("not a workbook")
    assert any(
        p.startswith("fatigue.xlsx: cannot be read as an xlsx workbook")
        for p in problems(tiny_data)
    )


def test_loading_never_writes(tiny_data):
    digest = {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in tiny_data.iterdir()}
    mtimes = {p.name: p.stat().st_mtime_ns for p in tiny_data.iterdir()}
    db = load_database(tiny_data)
    agent_from_spec("M50", db=db).tau_max("knee", "flexion", [0.1] * len(db.dofs))
    assert {
        p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in tiny_data.iterdir()
    } == digest
    assert {p.name: p.stat().st_mtime_ns for p in tiny_data.iterdir()} == mtimes


def test_cache_follows_modification(data_copy):
    first = load_database(data_copy)
    assert load_database(data_copy) is first
    at = cell(data_copy, "agents.xlsx", "agents", "percentile_pct", name="M95")
    edit(data_copy, "agents.xlsx", "agents", {at: 90})
    again = load_database(data_copy)
    assert again is not first and again.agents["M95"].percentile == 90


def test_two_dimensional_grid_from_a_workbook(data_copy):
    """A user's own-angle × neighbour-angle grid is exact at its points through tau_max, and a
    neighbour factor on the same neighbour would count it twice, which validation refuses."""
    points = {}
    rows = []
    for nb in (0.0, 45.0, 90.0):
        for own in (0.0, 60.0, 120.0):
            tau = 50.0 + own / 2 - nb / 3
            points[(own, nb)] = tau
            rows.append(
                {
                    "table": "elbow_by_shoulder",
                    "dof": "elbow",
                    "direction": "flexion",
                    "sex": "any",
                    "age_group": "any",
                    "angle_deg": own,
                    "neighbour": "shoulder",
                    "neighbour_angle_deg": nb,
                    "tau_Nm": tau,
                    "sd_Nm": 0.2 * tau,
                    "source": "modelling_choice",
                    "note": "test grid",
                }
            )
    append_rows(data_copy, "strength.xlsx", "grids", rows)
    model = cell(
        data_copy, "strength.xlsx", "muscle_groups", "model", dof="elbow", direction="flexion"
    )
    edit(data_copy, "strength.xlsx", "muscle_groups", {model: "elbow_by_shoulder"})
    assert any("counts the shoulder dependence twice" in p for p in problems(data_copy))

    assert delete_rows(data_copy, "strength.xlsx", "neighbours", dof="elbow") > 0
    # the new elbow model no longer gives Figure 2 through paper1990's stored multipliers:
    # that agent alone is stale (refused when asked for), the rest of the database stands
    db = load_database(data_copy)
    assert any("paper1990 agent's elbow_flexion" in str(p) for p in db.stale)
    a = agent_from_spec("F50", db=db)
    for (own, nb), tau in points.items():
        s = a.strength("elbow", "flexion", q_of(db, shoulder=nb, elbow=own))
        assert (float(s.tau_max), float(s.sd)) == (pytest.approx(tau), pytest.approx(0.2 * tau))
    between = a.tau_max("elbow", "flexion", q_of(db, shoulder=20, elbow=30))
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
    assert (
        delete_rows(
            data_copy, "strength.xlsx", "curves", dof="elbow", direction="flexion", sex="F"
        )
        > 0
    )
    db = load_database(data_copy)
    q = q_of(db, elbow=60)
    f = agent_from_spec("F50", db=db).strength("elbow", "flexion", q)
    m = agent_from_spec("M50", db=db).strength("elbow", "flexion", q)
    assert float(f.mean / m.mean) == pytest.approx(round(35.4 / 69.5, 4), rel=1e-9)


def test_a_broken_key_row_does_not_cascade(tiny_data):
    """A bad cosmetic cell in a sources or dofs row is one problem, not one per reference."""
    authors = cell(tiny_data, "strength.xlsx", "sources", "authors", 2)
    motion = cell(tiny_data, "strength.xlsx", "dofs", "positive_motion", 2)
    edit(tiny_data, "strength.xlsx", "sources", {authors: None})
    edit(tiny_data, "strength.xlsx", "dofs", {motion: None})
    assert problems(tiny_data) == [
        f"strength.xlsx!dofs!{motion}: empty cell; expected text",
        f"strength.xlsx!sources!{authors}: empty cell; expected text",
    ]


def test_infinite_multiplier_refused(data_copy):
    at = cell(data_copy, "agents.xlsx", "agents", "ankle_dorsiflexion_ratio", 2)
    edit(data_copy, "agents.xlsx", "agents", {at: "inf"})
    assert (
        f"agents.xlsx!agents!{at}: ankle_dorsiflexion_ratio 'inf' is not a number; expected digits"
    ) in " ".join(problems(data_copy))


def test_figure_names_checked(data_copy):
    """A landmark defined twice, or a figure without heel and toe, is refused."""
    row = find_row(data_copy, "figures.xlsx", "landmarks", figure="sagittal", landmark="xyph")
    at = cell(data_copy, "figures.xlsx", "landmarks", "landmark", row)
    edit(data_copy, "figures.xlsx", "landmarks", {at: "knee"})
    found = problems(data_copy)
    knee = find_row(data_copy, "figures.xlsx", "landmarks", figure="sagittal", landmark="knee")
    assert (
        f"figures.xlsx!landmarks!{at}: row {row} is a second row with figure='sagittal', "
        f"landmark='knee', like row {knee}: rows figures.xlsx!landmarks!{knee} and "
        f"figures.xlsx!landmarks!{row}; expected one row per figure, landmark: delete or "
        "change one of them" in found
    )
