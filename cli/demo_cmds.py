"""``sgm demo`` (the paper's examples as one PDF) and ``sgm batch`` (scenarios from a
spreadsheet)."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from .params import (
    CliError,
    check_out_folder,
    data_option,
    database,
    force_option,
    refuse_existing,
    write_folder_atomic,
)
from .params import write_text_atomic as _write

DEMO_PDF = "demo.pdf"


def _bar(quiet: bool, length: int, label: str):
    """A progress bar on stderr (shown on a terminal only), hidden by ``--quiet``."""
    return click.progressbar(length=length, label=label, file=sys.stderr, hidden=quiet)


def _out_file(folder: str, name: str, force: bool) -> Path:
    """``folder/name``, refused before any work where it would overwrite without --force."""
    out = Path(folder)
    if out.exists() and not out.is_dir():
        raise CliError(f"--out {out}: exists and is not a folder; expected a folder name")
    path = out / name
    if path.is_dir():
        raise CliError(f"--out {out}: {name} is a folder; expected a file name")
    return refuse_existing(path, force)


@click.command(name="demo")
@click.option(
    "--out",
    "out_dir",
    required=True,
    type=click.Path(file_okay=False),
    help="Folder for demo.pdf (made if missing).",
)
@click.option("--force", is_flag=True, help="Replace an existing demo.pdf.")
@click.option("--quiet", is_flag=True, help="No progress bar, no summary lines.")
def demo_cmd(out_dir, force, quiet):
    """Run the paper's examples and write DIR/demo.pdf.

    \b
    Example:
      sgm demo --out demo

    Reproduces Figures A1-A11 of Lee, Wei, Zhao & Badler (1990): the 10/20 N bottom shelf,
    20/30 N middle shelf and 30/45 N top shelf lifts and the chair rise, each page quoting
    the paper's caption beside what the run measured (steps, Pull Back steps, strategy
    switches, path ratio), under the paper's torque model with the agent paper1990 and under
    the full model with M50 (the paper's rules, and the human-like default beside them); the
    Figure-2 strength page; and F05, F50, M50, M95 compared on the middle shelf.
    """
    from sgm.report import demo as demo_

    path = _out_file(out_dir, DEMO_PDF, force)
    with _bar(quiet, demo_.N_BATCHES, "planning the paper's examples") as bar:
        result = demo_.run_demo(progress=bar.update)
    with _bar(quiet, len(demo_.page_titles(result)), "writing demo.pdf") as bar:
        data = demo_.demo_pdf(result, progress=bar.update)
    path.parent.mkdir(parents=True, exist_ok=True)
    _write(path, data, "--out")
    if not quiet:
        for line in demo_.summary_text(result):
            click.echo(line)
    click.echo(f"wrote {path}")


BATCH_FILES = ("summary.csv", "steps.csv", "batch.pdf")


@click.command(name="batch")
@click.argument(
    "scenarios", required=False, type=click.Path(dir_okay=False, exists=True, path_type=Path)
)
@click.option(
    "--out", "out_dir", default=None, help="Folder for summary.csv, steps.csv and batch.pdf."
)
@click.option(
    "--template",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Write an empty scenario workbook (with drop-down lists) instead.",
)
@force_option
@click.option("--quiet", is_flag=True, help="No progress bar.")
@data_option
def batch_cmd(scenarios, out_dir, template, force, quiet, data_dir):
    """Plan the scenarios of a spreadsheet, one row each, and write a report.

    \b
    Example:
      sgm batch --template scenarios.xlsx     # fill in one row per scenario, then
      sgm batch scenarios.xlsx --out batch

    Columns: agent, task, load_N, pe, cl, hands, notes (an empty cell keeps the task's
    value). Rows that share a task and its options run as one lockstep batch. A bad row is
    reported as file!sheet!row: reason in its own summary row and the others go on. Writes
    summary.csv (one row per scenario), steps.csv (per step and joint) and batch.pdf (a
    section per group). Exit code 2 if any row was bad, 3 if any plan did not reach the goal,
    else 0.
    """
    if template is not None:
        if scenarios is not None or out_dir is not None:
            raise click.UsageError("--template writes a template; give no SCENARIOS or --out")
        return _template(template, force)
    if scenarios is None or out_dir is None:
        raise click.UsageError("give SCENARIOS.xlsx and --out DIR (or --template FILE.xlsx)")
    from sgm.report import batch as batch_
    from sgm.report.tables import csv_bytes

    folder = check_out_folder(out_dir, BATCH_FILES, "--out", force=force)
    db = database(data_dir)
    n = len(batch_.read_scenarios(scenarios, db))
    with _bar(quiet, n, "planning the scenarios") as bar:
        result = batch_.run_batch(scenarios, db, progress=bar.update)
    summary = batch_.summary_frame(result)
    pages = len(batch_.batch_pages(result))
    with _bar(quiet, pages, "writing batch.pdf") as bar:
        pdf = batch_.batch_pdf(result, progress=bar.update)
    files = {
        "summary.csv": csv_bytes(summary),
        "steps.csv": csv_bytes(batch_.steps_frame(result)),
        "batch.pdf": pdf,
    }
    write_folder_atomic(folder, files, "--out")
    for bad in result.bad:
        click.echo(f"{bad.where}: {bad.reason}", err=True)
    for _, row in summary.iterrows():
        if row.status != "bad row":
            click.echo(
                f"{row.scenario}: {row.agent} {row.task}: {row.status} in {row.steps:.0f} steps, "
                f"max comfort {row.max_comfort:.2f}"
            )
    click.echo(f"wrote {', '.join(str(folder / n) for n in BATCH_FILES)}")
    if result.exit_code:
        raise SystemExit(result.exit_code)


def _template(path: Path, force: bool) -> None:
    from sgm.report.batch import template_bytes

    refuse_existing(path, force, "--template")
    _write(path, template_bytes(), "--template")
    click.echo(f"wrote {path}")


COMMANDS = (demo_cmd, batch_cmd)
