"""A corruption suite (issue 9): random mutations of a template copy, as a careless but
realistic spreadsheet user makes them (absurd values, the wrong type, formulas, a copied row,
a stray far cell). The property: ``sgm sass validate`` exits 2 with messages addressed as
``file!sheet!cell``, or every command then exits 0 with finite numbers. The workbooks are
never written (their hashes do not change)."""

from __future__ import annotations

import datetime
import hashlib
import json
import math
import os
import re
import shutil
import tempfile
from pathlib import Path

import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from openpyxl import load_workbook

from sass import load_database
from sass.schema import WORKBOOKS
from sgm.cli.main import main

VALUES = [
    1e300,
    -1e300,
    1e-300,
    1e308,
    0,
    -1,
    0.5,
    2,
    100,
    -360,
    True,
    datetime.datetime(2024, 1, 1),
    "abc",
    "٥٠",
    "5_0",
    "nan",
    "=2",
    "F,50",
    None,
    " ",
]


@pytest.fixture(scope="module")
def template(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("template") / "data"
    result = CliRunner().invoke(main, ["sass", "template", str(out)])
    assert result.exit_code == 0, result.output
    return out


@pytest.fixture(scope="module")
def shape(template) -> dict[tuple[str, str], tuple[int, int]]:
    """(file, sheet) -> (rows, columns) of each data sheet of the template."""
    out = {}
    for file, sheets in WORKBOOKS.items():
        wb = load_workbook(template / file, read_only=True)
        for s in sheets:
            rows = list(wb[s.name].iter_rows(values_only=True))
            out[(file, s.name)] = (len(rows), len(rows[0]))
        wb.close()
    return out


def mutate(folder: Path, mutation) -> None:
    kind, file, sheet, a, b, value = mutation
    wb = load_workbook(folder / file)
    ws = wb[sheet]
    if kind == "set":
        ws.cell(row=a, column=b, value=value)
    elif kind == "copy":
        ws.append([c.value for c in ws[a]])
    else:  # a stray cell far away
        ws.cell(row=a, column=b, value="stray")
    wb.save(folder / file)


def digests(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in folder.glob("*.xlsx")}


def numbers(obj):
    if isinstance(obj, dict):
        for v in obj.values():
            yield from numbers(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from numbers(v)
    elif isinstance(obj, int | float) and not isinstance(obj, bool):
        yield float(obj)


CELL = re.compile(r"^[\w.-]+\.xlsx(!\w+(!\$?[A-Z]+\$?[0-9]+|![0-9]+)?)?: \S")


def run(args) -> tuple[int, str]:
    result = CliRunner().invoke(main, args)
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception  # a traceback: a bug, never a user's error
    return result.exit_code, result.output


def check_every_command(folder: Path) -> None:
    """The data passed validate: every command gives exit 0 and finite numbers."""
    db = load_database(folder)
    data = ["--data", str(folder)]
    g = db.groups[0]
    agents = ["female:5", "male:95", *list(db.agents)[:2]]
    for spec in agents:
        code, out = run(["sass", "show", "--agent", spec, "--csv", *data])
        assert code == 0, out
        for cell in re.split(r"[,\n]", out):
            try:
                assert math.isfinite(float(cell)), out
            except ValueError:
                pass
        code, out = run(
            ["sass", "query", "--agent", spec, "--dof", g.dof, "--direction", g.direction,
             "--posture", f"{g.dof}=10", "--velocity", "30", "--json", *data]
        )  # fmt: skip
        assert code == 0, out
        assert all(math.isfinite(x) for x in numbers(json.loads(out)))
    for name in db.figures:
        code, out = run(
            ["body", "torques", "--agent", agents[0], "--figure", name, "--load", "20N",
             "--json", *data]
        )  # fmt: skip
        assert code == 0, out
        body = json.loads(out[out.index("{") :])
        assert all(math.isfinite(x) for x in numbers(body)), out
        assert None not in body["tau_max_Nm"].values() and None not in body["ratio"].values()
        with tempfile.TemporaryDirectory() as tmp:
            code, out = run(
                ["export", "urdf", "--agent", agents[1], "--figure", name, "-o",
                 f"{tmp}/f.urdf", *data]
            )  # fmt: skip
            assert code == 0, out
            # every number finite; a name may be any text, "nan" included
            urdf = re.sub(r'\b(name|link)="[^"]*"', "", Path(f"{tmp}/f.urdf").read_text())
            assert "nan" not in urdf.lower()
    if "sagittal" in db.figures:  # the planner too: reached or not, every number finite
        with tempfile.TemporaryDirectory() as tmp:
            code, out = run(
                ["plan", "lift-top-shelf", "--agent", agents[1], "--json", "--out", tmp, *data]
            )
            # a body (a shorter arm or trunk, still plausible) that cannot reach the goal at
            # all is refused as a task it cannot do: one line naming the task file's goal
            text = out.strip()
            if code == 2 and "\n" not in text and "[goal] position is out of reach" in text:
                assert text.startswith("Error: ") and "lift-top-shelf.toml" in text, out
                return
            assert code in (0, 3), out
            summary = json.loads(out[out.index("{") :])
            assert all(math.isfinite(x) for x in numbers(summary)), out


@st.composite
def mutations(draw, shape):
    (file, sheet), (rows, cols) = draw(st.sampled_from(sorted(shape.items())))
    kind = draw(st.sampled_from(["set", "set", "set", "copy", "stray"]))
    if kind == "set":
        return (
            kind,
            file,
            sheet,
            draw(st.integers(2, max(rows, 2))),
            draw(st.integers(1, cols)),
            draw(st.sampled_from(VALUES)),
        )
    if kind == "copy":
        return kind, file, sheet, draw(st.integers(2, max(rows, 2))), 0, None
    return (
        kind,
        file,
        sheet,
        draw(st.sampled_from([rows + 5, 20000])),
        draw(st.sampled_from([cols + 3, 700])),
        None,
    )


@settings(
    max_examples=int(os.environ.get("SGM_CORRUPTION_EXAMPLES", "20")),  # more to hunt
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(data=st.data())
def test_validate_refuses_at_a_cell_or_every_command_is_finite(template, shape, data):
    mutation = data.draw(mutations(shape), label="mutation")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "data"
        shutil.copytree(template, folder)
        mutate(folder, mutation)
        before = digests(folder)
        code, out = run(["sass", "validate", "--data", str(folder)])
        if code == 2:
            lines = out.strip().splitlines()
            assert lines and all(CELL.match(line) for line in lines), out
            assert any("!" in line for line in lines), out
        else:
            assert code == 0, out
            check_every_command(folder)
        assert digests(folder) == before


def test_the_unmodified_template_passes_every_command(template):
    before = digests(template)
    check_every_command(template)
    assert digests(template) == before


# Issue 18: task TOML mutations, as a careless but realistic user makes them. The property:
# `sgm plan` exits 2 with one `Error:` line naming the file, or plans (0 or 3) with finite
# numbers; never a traceback, and a failed run writes nothing.
TASK_KEYS = [
    ("", "name"),
    ("", "figure"),
    ("start", "posture_deg"),
    ("goal", "position"),
    ("goal", "tolerance_m"),
    ("load", "weight_N"),
    ("load", "kind"),
    ("load", "slope"),
    ("limits", "comfort_level"),
    ("limits", "perceived_exertion"),
    ("limits", "joints"),
    ("limits", "step_m"),
    ("limits", "max_steps"),
]
TASK_VALUES = [
    "1e308",
    "-1e308",
    "9" * 400,
    "-360",
    "400",
    "0",
    "-0.012",
    "nan",
    "true",
    '"knee=10"',
    '"knee"',
    "{ a = 1 }",
    "[10, 40]",
    "[0.25, -0.012]",
    "{ knee = 200 }",
    "{ hip = -360 }",
    '"linear"',
    '"sagital"',
    "[]",
]


def _mutate(text: str, section: str, key: str, value: str) -> str:
    lines, out, current, done = text.splitlines(), [], "", False
    for line in lines:
        s = line.strip()
        if s.startswith("[") and not s.startswith("[["):
            if current == section and not done:
                out.append(f"{key} = {value}")
                done = True
            current = s.strip("[]")
        if current == section and s.split("=")[0].strip() == key:
            if not done:
                out.append(f"{key} = {value}")
                done = True
            continue
        out.append(line)
    if not done:
        out.append(f"{key} = {value}" if current == section else f"[{section}]\n{key} = {value}")
    return "\n".join(out) + "\n"


@settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(where=st.sampled_from(TASK_KEYS), value=st.sampled_from(TASK_VALUES))
def test_a_mutated_task_is_refused_or_planned(tmp_path, where, value):
    src = Path(__file__).parents[1] / "data" / "tasks" / "lift-middle-shelf.toml"
    section, key = where
    text = src.read_text()
    if section == "":  # top-level keys come before the first table
        head, _, rest = text.partition("[start]")
        text = _mutate(head, "", key, value) + "[start]" + rest
    else:
        text = _mutate(text, section, key, value)
    folder = Path(tempfile.mkdtemp(dir=tmp_path))
    task = folder / "task.toml"
    task.write_text(text)
    out = folder / "out"
    r = CliRunner().invoke(
        main, ["plan", str(task), "--agent", "M50", "--json", "--out", str(out)]
    )
    assert r.exception is None or isinstance(r.exception, SystemExit), r.output
    assert "Traceback" not in r.output
    if r.exit_code == 2:
        assert r.output.count("Error:") == 1 and str(task) in r.output, (text, r.output)
        assert not out.exists()
    else:
        assert r.exit_code in (0, 3), r.output
        summary = json.loads(r.output)
        assert all(not (isinstance(v, float) and not math.isfinite(v)) for v in summary.values())
        if summary["status"] == "reached":
            assert summary["max_comfort"] < 1.0
