"""``sgm compare``: plan several agents on one task in one batch and write the report (PDF),
the tidy CSV, its summary CSV and an xlsx workbook."""

from __future__ import annotations

import dataclasses
import re
import sys
from pathlib import Path

import click

from .params import (
    CliError,
    Number,
    data_option,
    database,
    parse_load,
    refuse_existing,
    split_agents,
    to_json,
)
from .params import write_text_atomic as _write
from .plan_cmds import EXIT_NOT_REACHED, UNIT, _with_options

AGE_RE = re.compile(r"18-25|55-65|>65")


def _loads(text: str | None) -> list[float] | None:
    """``10N,20N,30N`` or a range ``10N..40N:10N`` → newtons."""
    if text is None:
        return None
    m = re.fullmatch(r"\s*([^.,:]+)\.\.([^,:]+):(.+)", text)
    if m:
        lo, hi, step = (parse_load(x, "--loads") for x in m.groups())
        if step <= 0 or hi < lo or (hi - lo) / step > 50:
            raise click.BadParameter(
                f"{text!r}: expected LO..HI:STEP with LO <= HI and at most 50 steps",
                param_hint="--loads",
            )
        n = round((hi - lo) / step)
        return [lo + k * step for k in range(n + 1)]
    out = [parse_load(x, "--loads") for x in text.split(",") if x.strip()]
    if not out:
        raise click.BadParameter(f"{text!r}: expected loads such as 10N,20N", param_hint="--loads")
    return out


def _outputs(report, csv, xlsx, force, task_source) -> dict[str, Path]:
    """The output paths by kind, refused before any work where they would overwrite a file
    without ``--force``, coincide, or name an input."""
    from sgm.report.tables import summary_path

    outs = {"report": report, "csv": csv, "xlsx": xlsx}
    outs = {k: Path(v) for k, v in outs.items() if v is not None}
    if "csv" in outs:
        outs["summary"] = summary_path(outs["csv"])
    suffixes = {"report": ".pdf", "csv": ".csv", "xlsx": ".xlsx"}
    seen: dict[Path, str] = {}
    for kind, p in outs.items():
        want = suffixes.get(kind)
        if want and p.suffix.lower() != want:
            # a PDF under r.txt would open in no reader: the name says what the file is
            raise CliError(f"--{kind} {p}: expected a file name ending in {want}")
        if p.is_dir():
            raise CliError(f"--{kind} {p}: is a folder; expected a file name")
        key = p.resolve()
        if key in seen:
            raise CliError(f"--{kind} {p}: the same file as the {seen[key]} output")
        if task_source and key == Path(task_source).resolve():
            raise CliError(f"--{kind} {p}: is the task file; inputs are never written")
        seen[key] = kind
        refuse_existing(p, force, f"--{'csv' if kind == 'summary' else kind}")
    return outs


def _agents(spec, population, seed, sex, age, db):
    from sass.agent import agent_from_spec, sample_population

    if (spec is None) == (population is None):
        raise click.UsageError("give either --agents or --population")
    if population is None:
        specs = split_agents(spec)
        for s in specs:  # each spec checked here, before any output or plan
            agent_from_spec(s, db=db)
        return specs, False
    sexes = {"F": ("F",), "M": ("M",), "both": ("F", "M")}[sex]
    return sample_population(population, seed, sexes=sexes, ages=(age,), db=db), True


@click.command(name="compare")
@click.argument("task_arg", metavar="TASK")
@click.option(
    "--agents",
    "spec",
    default=None,
    help="Agent specs, comma-separated: F05,M95 or F05,male:50,age=55-65 (a key=value part "
    "belongs to the spec before it).",
)
@click.option(
    "--population", type=click.IntRange(1, 2000), default=None, help="Sample N agents instead."
)
@click.option("--seed", type=int, default=None, help="Seed of --population.")
@click.option("--sex", type=click.Choice(["F", "M", "both"]), default="both", show_default=True)
@click.option(
    "--age", type=click.Choice(["18-25", "55-65", ">65"]), default="18-25", show_default=True
)
@click.option("--load", "load_text", default=None, help="The task's load, e.g. 20N or 2kg.")
@click.option(
    "--loads", "loads_text", default=None, help="Sweep loads: 10N,20N,30N or 10N..40N:10N."
)
@click.option(
    "--max-load",
    is_flag=True,
    help="Find each agent's heaviest load reached at the task's cl: a scan of 0-100 N every "
    "10 N in one batch (extended while an agent reaches its top), then bisection to 1 N below "
    "the first load not reached; a load reached above that failure is reported (not monotone).",
)
@click.option("--pe", type=Number(UNIT), default=None, help="Perceived exertion in [0, 1].")
@click.option(
    "--comfort", type=Number(UNIT, min_open=True), default=None, help="Comfort level cl in (0, 1]."
)
@click.option("--hands", type=click.Choice(["one", "two"]), default=None)
@click.option("--static/--dynamic", "static", default=None, help="Rate control (default: task's).")
@click.option("--paper-model", is_flag=True, help="The paper's torque model (eq. 4, 17).")
@click.option("--report", type=click.Path(dir_okay=False), default=None, help="PDF report file.")
@click.option(
    "--csv", type=click.Path(dir_okay=False), default=None, help="Tidy CSV (+ NAME-summary.csv)."
)
@click.option("--xlsx", type=click.Path(dir_okay=False), default=None, help="xlsx workbook.")
@click.option("--json", "as_json", is_flag=True, help="Print the summary rows as JSON.")
@click.option("--force", is_flag=True, help="Replace existing output files.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@click.option(
    "--header",
    "header_file",
    type=click.Path(dir_okay=False, exists=True),
    help="TOML of report header fields.",
)
@click.option("--analyst", default=None, help="Report header: analyst.")
@click.option("--company", default=None, help="Report header: company.")
@click.option("--date", default=None, help="Report header: date (default today).")
@click.option("--task-name", default=None, help="Report header: task name (default the task's).")
@click.option("--comment", default=None, help="Report header: comment.")
@data_option
def compare_cmd(
    task_arg,
    spec,
    population,
    seed,
    sex,
    age,
    load_text,
    loads_text,
    max_load,
    pe,
    comfort,
    hands,
    static,
    paper_model,
    report,
    csv,
    xlsx,
    as_json,
    force,
    quiet,
    header_file,
    analyst,
    company,
    date,
    task_name,
    comment,
    data_dir,
):
    """Plan several agents on TASK in one lockstep batch and write a report.

    \b
    Example:
      sgm compare lift-middle-shelf --agents F05,F50,M50,M95 --load 20N \\
          --report report.pdf --csv results.csv --xlsx results.xlsx

    Each agent's result equals planning it alone with 'sgm plan'. --csv writes one row per
    agent x step x joint and NAME-summary.csv one row per agent. Exit code 0 when every
    agent reaches the goal, 3 when any does not, 2 for bad input.
    """
    from sgm.planner import PlannerOptions, load_task
    from sgm.report import compare as cmp_
    from sgm.report.pdf import HeaderError, read_header

    if not (report or csv or xlsx or as_json):
        raise click.UsageError("nothing to write: give --report, --csv, --xlsx or --json")
    task = load_task(task_arg)
    try:
        header = read_header(
            header_file,
            analyst=analyst,
            company=company,
            date=date,
            task_name=task_name,
            comment=comment,
        )
    except HeaderError as exc:
        raise CliError(str(exc)) from None
    task = _with_options(
        task, None if load_text is None else parse_load(load_text), pe, comfort, hands, static
    )
    db = database(data_dir)
    agents, sampled = _agents(spec, population, seed, sex, age, db)
    if loads_text is not None and load_text is not None:
        raise click.UsageError("give --load (one load) or --loads (a sweep), not both")
    loads_N = _loads(loads_text)
    # every input is checked before the outputs are: an existing output is not the first
    # thing to hear of when an option is wrong too
    outs = _outputs(report, csv, xlsx, force, task.source)
    options = PlannerOptions.lee1990() if paper_model else PlannerOptions()
    result = cmp_.compare_agents(task, agents, options, loads_N=loads_N, db=db, population=sampled)
    if max_load:
        with _bar(quiet, cmp_.max_load_rounds(), "scanning and bisecting loads") as bar:
            ml = cmp_.max_acceptable_load(result.task, result.agents, options, progress=bar.update)
        result = dataclasses.replace(result, max_load=ml)
    files = _render(result, outs, header.as_dict(), quiet)
    for kind, path in outs.items():
        _write(path, files[kind], f"--{'csv' if kind == 'summary' else kind}")
    _echo(result, outs, as_json)
    if (result.result.status != "reached").any():
        raise SystemExit(EXIT_NOT_REACHED)


def _bar(quiet, length, label):
    """A progress bar on stderr (shown on a terminal only), hidden by ``--quiet``."""
    return click.progressbar(length=length, label=label, file=sys.stderr, hidden=quiet)


def _render(result, outs, header, quiet) -> dict[str, bytes]:
    """Every output as bytes before any is written (never a half set)."""
    from sgm.report import compare as c
    from sgm.report import tables
    from sgm.report.pdf import ReportHeader, page_titles, report_pdf

    files = {}
    if "csv" in outs:
        files["csv"] = tables.csv_bytes(c.steps_frame(result))
        files["summary"] = tables.csv_bytes(c.summary_frame(result))
    if "xlsx" in outs:
        files["xlsx"] = tables.xlsx_bytes(tables.xlsx_sheets(result, header))
    if "report" in outs:
        with _bar(quiet, len(page_titles(result)), "writing the report") as bar:
            files["report"] = report_pdf(result, ReportHeader(**header), progress=bar.update)
    return files


def _echo(result, outs, as_json) -> None:
    from sgm.report.compare import summary_frame

    s = summary_frame(result)
    if as_json:
        rows = [{k: (None if v != v else v) for k, v in r.items()} for r in s.to_dict("records")]
        click.echo(to_json(rows))
        return
    for m, row in s.iterrows():
        click.echo(
            f"{result.label(m)}: {row.status} in {row.steps} steps, {row.duration_s:.2f} s, "
            f"path {row.path_length_m:.2f} m, max comfort {row.max_comfort:.2f}, limiting "
            f"{row.limiting_joint}, {row.pull_back_steps} Pull Back"
        )
    if result.max_load is not None:
        for _, row in result.max_load.iterrows():
            note = f" ({row.note})" if row.note else ""
            click.echo(f"{row.agent}: heaviest load reached {row.max_load_N:.1f} N{note}")
    if outs:
        click.echo("wrote " + ", ".join(str(p) for p in outs.values()))


COMMANDS = (compare_cmd,)
