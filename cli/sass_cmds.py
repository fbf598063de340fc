"""``sgm sass``: validate, query, show and plot the strength database; copy a template."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import click

from sass.errors import RangeWarning

from .params import (
    VELOCITY_DEG_S,
    CliError,
    Number,
    data_option,
    database,
    force_option,
    parse_posture,
    posture_vector,
    refuse_existing,
    split_agents,
    to_json,
    write_text_atomic,
)


def load_database(*args, **kwargs):
    """:func:`sass.database.load_database`, imported on the first call (``--help`` does not
    load the database's modules)."""
    from sass.database import load_database as load

    return load(*args, **kwargs)


@click.group()
def sass() -> None:
    """The strength and anthropometry database (SASS).

    \b
    Examples:
      sgm sass show --agents F05,M95
      sgm sass template mydata && sgm sass validate --data mydata
    """


@sass.command()
@click.argument("workbooks", nargs=-1, type=click.Path(dir_okay=False, path_type=Path))
@data_option
def validate(workbooks: tuple[Path, ...], data_dir: Path | None) -> None:
    """Check WORKBOOKS (default: every workbook of --data) and print OK or each problem.

    \b
    Example:
      sgm sass validate --data mydata

    A named workbook replaces the file of the same name in the data folder; the five are
    always checked together, since they refer to each other. The low-back model's
    lowback.xlsx is checked too (a folder without one uses the shipped model).
    """
    from sass.errors import WorkbookError
    from sgm.lowback import WORKBOOK as LOWBACK

    # lowback.xlsx is read by sgm.lowback, not by the database: check it on its own, and
    # report both workbooks' problems in one pass (a data author fixes everything at once)
    problems = []
    try:
        db = load_database(data_dir, files=tuple(p for p in workbooks if p.name != LOWBACK))
    except WorkbookError as exc:
        problems += exc.problems
    named = [p for p in workbooks if p.name == LOWBACK]
    note = _check_lowback(named[-1] if named else None, data_dir, problems)
    if problems:
        raise WorkbookError(problems)
    counts = ", ".join(f"{v} {k}" for k, v in db.counts.items())
    click.echo(f"OK: {counts} ({db.folder}); {LOWBACK}: {note}")
    if db.stale:
        # an edited curve: every agent but paper1990 stands; that one is refused until rebuilt
        click.echo(
            f"warning: the paper1990 agent no longer gives Figure 2 and is refused until its "
            f"multipliers are rebuilt ({len(db.stale)} value(s)):",
            err=True,
        )
        for p in db.stale:
            click.echo(f"  {p}", err=True)


def _check_lowback(named: Path | None, data_dir: Path | None, problems: list) -> str:
    """Check the low-back workbook (``named``, else the data folder's, else the shipped one,
    as :func:`sgm.lowback.load_lowback` chooses), appending its problems to ``problems``;
    return a few words for the OK line."""
    from sass.errors import Problem, WorkbookError
    from sass.paths import default_data_dir
    from sgm.lowback import WORKBOOK as LOWBACK
    from sgm.lowback import read_lowback

    path = named or (data_dir or default_data_dir()) / LOWBACK
    note = "low-back model"
    if named is None and data_dir is not None and not path.is_file():
        path = default_data_dir() / LOWBACK
        note = f"none in {data_dir}, so the shipped low-back model"
    if not path.is_file():  # worded as the database's own missing workbook
        problems.append(Problem(LOWBACK, "", "", f"file not found: {path}"))
        return note
    try:
        model = read_lowback(path)
    except WorkbookError as exc:
        problems += exc.problems
        return note
    return f"{note}, {len(model.sources)} parameters"


@sass.command()
@click.option("--agent", "spec", required=True, help="Agent spec, e.g. female:5 or M50.")
@click.option("--dof", required=True, help="DOF, e.g. elbow.")
@click.option("--direction", required=True, help="Muscle group direction, e.g. flexion.")
@click.option("--posture", default="", help='Angles in degrees, e.g. "knee=60,hip=30".')
@click.option(
    "--velocity",
    type=Number(VELOCITY_DEG_S),
    default=None,
    help="Joint velocity of --dof [deg/s], + = the DOF's positive direction.",
)
@click.option("--side", type=click.Choice(["right", "left"]), default="right", show_default=True)
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
@data_option
def query(spec, dof, direction, posture, velocity, side, as_json, data_dir) -> None:
    """Maximum torque of one muscle group of an agent at a posture.

    \b
    Example:
      sgm sass query --agent F50 --dof knee --direction flexion --posture "knee=60,hip=30"
    """
    import numpy as np

    from sass.agent import agent_from_spec

    db = database(data_dir)
    agent = agent_from_spec(spec, db=db)
    db.group(dof, direction)
    pose = parse_posture(posture, db)
    q = posture_vector(pose, db.dofs)
    qdot = None
    if velocity is not None:
        qdot = np.zeros_like(q)
        qdot[db.dof_index(dof)] = math.radians(velocity)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RangeWarning)
        s = agent.strength(dof, direction, q, qdot, side=side)
    out = {
        "tau_max_Nm": round(float(s.tau_max), 4),
        "mean_Nm": round(float(s.mean), 4),
        "sd_Nm": round(float(s.sd), 4),
        "extrapolated": bool(s.extrapolated),
        "dof": dof,
        "direction": direction,
        "posture_deg": {d: pose.get(d, 0.0) for d in db.dofs},
        "agent": agent.describe(),
    }
    if as_json:
        click.echo(to_json(out))
    else:
        click.echo(
            f"{agent.describe()['name']}: {dof} {direction} tau_max = "
            f"{out['tau_max_Nm']:.2f} N·m (population mean {out['mean_Nm']:.2f}, "
            f"SD {out['sd_Nm']:.2f})"
            + (" — extrapolated beyond the measured angles" if out["extrapolated"] else "")
        )
    for w in caught:
        click.echo(f"warning: {w.message}", err=True)


@sass.command()
@click.option("--agent", "spec", default=None, help="Agent spec, e.g. F50 or male:95.")
@click.option(
    "--agents",
    "specs",
    default=None,
    help="Several agents side by side, one τmax column each, e.g. F05,M95 (a spec's own "
    "key=value parts may follow it: F05,male:95,age=55-65).",
)
@click.option(
    "--dataset",
    type=click.Choice(["paper1990"]),
    default=None,
    help="Show a published dataset instead (paper1990: Figure 2 of Lee et al. 1990).",
)
@click.option("--posture", default="", help='Angles in degrees, e.g. "shoulder=45,elbow=90".')
@click.option("--csv", "as_csv", is_flag=True, help="Print CSV instead of a table.")
@data_option
def show(spec, specs, dataset, posture, as_csv, data_dir) -> None:
    """A Figure-2-like page: every muscle group's strength at a posture.

    \b
    Examples:
      sgm sass show --agent F50 --posture "shoulder=45,elbow=90"
      sgm sass show --agents F05,M95 --csv
      sgm sass show --dataset paper1990
    """
    from sass.report import figure2_rows, paper1990_rows, render_table, side_by_side_rows

    if sum(x is not None for x in (spec, specs, dataset)) != 1:
        raise click.UsageError("give exactly one of --agent, --agents or --dataset")
    db = database(data_dir)
    if dataset:
        title, rows = (
            "Lee et al. 1990, Figure 2 (right upper limb, 50th percentile)",
            paper1990_rows(db),
        )
    else:
        agents = _agents(spec, specs, db)
        q = posture_vector(parse_posture(posture, db), db.dofs)
        title, rows = figure2_rows(agents[0], q) if spec else side_by_side_rows(agents, q)
    if as_csv:
        import pandas as pd  # the CSV of every table is pandas', as the reports' are

        click.echo(pd.DataFrame(rows).to_csv(index=False, lineterminator="\n"), nl=False)
    else:
        click.echo(render_table(title, rows))


def _agents(spec: str | None, specs: str | None, db) -> list:
    """The agents of ``--agent SPEC`` (one) or ``--agents A,B,...`` (each named once)."""
    from sass.agent import agent_from_spec

    if spec is not None:
        return [agent_from_spec(spec, db=db)]
    agents = [agent_from_spec(s, db=db) for s in split_agents(specs)]
    names = [str(a.describe()["name"]) for a in agents]
    twice = next((n for i, n in enumerate(names) if n in names[:i]), None)
    if twice is not None:
        raise click.BadParameter(f"two agents are named {twice}", param_hint="--agents")
    return agents


@sass.command()
@click.option("--agent", "spec", default=None, help="Agent spec, e.g. M50.")
@click.option(
    "--agents",
    "specs",
    default=None,
    help="Several agents overlaid, each sex's 5th-95th percentile band shaded, e.g. "
    "F05,F50,M50,M95.",
)
@click.option("--dof", required=True, help="DOF to plot, e.g. knee.")
@click.option("--posture", default="", help="Angles of the other DOFs [deg].")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="PNG (or PDF/SVG) file to write.",
)
@force_option
@data_option
def curves(spec, specs, dof, posture, output, force, data_dir) -> None:
    """A Figure-1-like plot of both directions of DOF over its range of motion.

    \b
    Examples:
      sgm sass curves --agent M50 --dof knee -o knee.png
      sgm sass curves --agents F05,F50,M50,M95 --dof elbow -o elbow.png

    With --agent, where a direction's strength depends on a neighbouring DOF, one line is
    drawn per neighbour angle. With --agents, one panel per direction and one line per agent
    (the other DOFs at --posture), over each sex's population band from its 5th to its 95th
    strength percentile.
    """
    from sass.plots import agents_strength_curves, strength_curves

    if (spec is None) == (specs is None):
        raise click.UsageError("give exactly one of --agent or --agents")
    db = database(data_dir)
    agents = _agents(spec, specs, db)
    db.dof_index(dof)
    q = posture_vector(parse_posture(posture, db), db.dofs)
    if output.is_dir():
        raise CliError(f"-o {output}: is a folder; expected a file name")
    refuse_existing(output, force, "-o")
    formats = _image_formats()
    if output.suffix.lower().lstrip(".") not in formats:
        raise CliError(
            f"-o {output}: the name does not say a picture format; expected a name ending in "
            f".png, .pdf or .svg (or {', '.join('.' + f for f in formats if f not in COMMON)})"
        )
    try:
        if spec is not None:
            path = strength_curves(agents[0], dof, q, output)
        else:
            path = agents_strength_curves(agents, dof, q, output)
    except OSError as exc:
        raise CliError(f"-o {output}: cannot write the file ({exc.strerror or exc})") from None
    click.echo(f"wrote {path}")


COMMON = ("png", "pdf", "svg")


def _image_formats() -> list[str]:
    """The picture formats matplotlib can save (by file name suffix)."""
    from matplotlib.backend_bases import FigureCanvasBase

    return sorted(FigureCanvasBase.get_supported_filetypes())


@sass.command()
@click.argument("directory", type=click.Path(file_okay=False, path_type=Path))
@click.option("--force", is_flag=True, help="Overwrite workbooks already in DIRECTORY.")
@data_option
def template(directory: Path, force: bool, data_dir: Path | None) -> None:
    """Write an editable copy of the workbooks (of --data, or the shipped ones) to DIRECTORY.

    \b
    Example:
      sgm sass template mydata    # edit mydata/strength.xlsx, then pass --data mydata
    """
    from sass.database import workbook_paths
    from sgm.lowback import WORKBOOK as LOWBACK
    from sgm.lowback import load_lowback

    sources = dict(workbook_paths(data_dir))
    # the low-back model's parameters are data too (the folder's, else the shipped ones)
    sources[LOWBACK] = Path(load_lowback(data_dir).path)
    clash = [n for n in sources if (directory / n).exists()]
    if clash and not force:
        raise CliError(
            f"DIRECTORY {directory} already has {', '.join(clash)}; pass --force to replace them"
        )
    for name, src in sources.items():
        try:
            data = src.read_bytes()  # read first: --data DIRECTORY copies onto itself safely
        except OSError as exc:
            raise CliError(f"--data: cannot read {src} ({exc.strerror or exc})") from None
        write_text_atomic(directory / name, data, option="DIRECTORY")
    db = load_database(directory)
    click.echo(
        f"wrote {len(sources)} workbooks to {directory} (valid: {db.counts['curves']} "
        "curves); edit them and pass --data to any command"
    )
