"""``sgm assess`` (a measured motion, assessed like a plan), ``sgm export bvh|mot`` (a plan's
motion for other tools) and ``sgm animate``."""

from __future__ import annotations

import io
from pathlib import Path

import click

from .body_cmds import export
from .params import (
    CliError,
    check_out_folder,
    data_option,
    database,
    force_option,
    parse_load,
    refuse_existing,
    to_json,
    write_folder_atomic,
    write_text_atomic,
)

ASSESS_FILES = ("trajectory.csv", "summary.json", "path.png")


@click.command(name="assess")
@click.argument("motion_file", metavar="MOTION", type=click.Path(path_type=Path))
@click.option("--agent", "spec", required=True, help="Agent spec, e.g. M50, female:5.")
@click.option("--figure", "figure_name", default="sagittal", show_default=True)
@click.option(
    "--load",
    "load_text",
    default="0N",
    show_default=True,
    help="Load in the hands, e.g. 20N or 2kg.",
)
@click.option(
    "--mapping",
    "mapping",
    default=None,
    help="Mapping table: a shipped name (opensim-gait, bvh-standard, sgm-bvh) or a "
    "TOML file; default by the file type.",
)
@click.option(
    "--static/--dynamic",
    "static",
    default=True,
    show_default=True,
    help="Torques to hold each frame, or with the inertial terms.",
)
@click.option(
    "--cutoff",
    "cutoff_hz",
    type=click.FloatRange(0.0),
    default=6.0,
    show_default=True,
    help="Low-pass cutoff [Hz] before differentiating; 0: none.",
)
@click.option(
    "--out", "out_dir", required=True, help="Folder for trajectory.csv, summary.json and path.png."
)
@click.option(
    "--report",
    "report",
    type=click.Path(path_type=Path),
    default=None,
    help="Also write the PDF report (the pages of sgm compare) to this file.",
)
@force_option
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
@data_option
def assess_cmd(
    motion_file,
    spec,
    figure_name,
    load_text,
    mapping,
    static,
    cutoff_hz,
    out_dir,
    report,
    force,
    as_json,
    data_dir,
):
    """Assess a measured MOTION (OpenSim .mot/.sto or BVH) as a plan is assessed: the torque
    at every joint and frame, τmax, ratio, percent capable, balance and the limiting joint.

    Frames whose feet leave the floor, and joints the source lacks, are flagged in
    trajectory.csv (feet_off_floor, missing) and counted in summary.json. An existing
    output needs --force.

    \b
    Example (a plan exported as a .mot file stands in for a measured one):
      sgm plan lift-middle-shelf --agent M50 --out out && sgm export mot out -o lift.mot
      sgm assess lift.mot --agent M50 --load 20N --out assessed --report assessed.pdf
    """
    from sass.agent import agent_from_spec
    from sgm.figure import build_figure
    from sgm.io.measured import (
        assess_measured,
        measured_summary,
        read_motion,
        trajectory_table,
    )
    from sgm.report.paths import PathView, path_figure

    folder, inside = _assess_outputs(out_dir, report, force)
    load = parse_load(load_text)
    agent = agent_from_spec(spec, db=database(data_dir))
    fig = build_figure(agent, figure_name)
    try:
        measured = read_motion(motion_file, fig, mapping, cutoff_hz or None)
    except KeyError as exc:
        raise CliError(f"--mapping: {exc.args[0]}") from None
    table = assess_measured(measured, load, dynamic=not static)
    traj = trajectory_table(measured, table, load)
    row = measured_summary(measured, traj, spec, load, not static)
    view = PathView.from_figure(fig, measured.motion.q[0])
    title = (
        f"{spec} · {motion_file.name} · {load:g} N · {row['mode']}\nmax comfort "
        f"{row['max_comfort']:.2f} at {row['max_comfort_t_s']:.2f} s, limiting "
        f"{row['limiting_joint']}"
    )
    png = io.BytesIO()
    path_figure(view, title=title).savefig(png, format="png", dpi=130)
    files = {
        "trajectory.csv": traj.to_csv(index=False).encode(),
        "summary.json": (to_json(row) + "\n").encode(),
        "path.png": png.getvalue(),
    }
    pdf = None
    if report is not None:
        from sgm.report.assess import assess_report_pdf

        pdf = assess_report_pdf(measured, table, traj, row, agent)
        if inside:  # the report inside --out: written with the folder's set
            files[report.name] = pdf
    write_folder_atomic(folder, files, "--out")
    if pdf is not None and not inside:
        write_text_atomic(report, pdf, "--report")
    if as_json:
        click.echo(to_json(row))
        return
    click.echo(
        f"{spec} · {motion_file.name} ({row['frames']} frames, {row['duration_s']:.2f} s) · "
        f"{load:g} N · {row['mode']}\n"
        f"max comfort {row['max_comfort']:.2f} at {row['max_comfort_t_s']:.2f} s, limiting "
        f"{row['limiting_joint']}; min balance margin {row['min_balance_margin_m']:.3f} m\n"
        f"flagged frames: {row['frames_feet_off_floor']} feet off the floor"
        + (f"; missing joints: {row['missing_joints']}" if row["missing_joints"] else "")
        + f"\nwrote {folder}/trajectory.csv, summary.json, path.png"
        + (f"; {report}" if report is not None else "")
    )


def _assess_outputs(out_dir: str, report: Path | None, force: bool) -> tuple[Path, bool]:
    """The --out folder and whether --report lies inside it (then it is written with the
    folder's set), refused before any work where an output exists without ``--force``
    (issue 15: an existing output file needs --force), in the shared helpers' words."""
    names = ASSESS_FILES
    inside = report is not None and report.parent.resolve() == Path(out_dir).resolve()
    if inside:
        names = (*ASSESS_FILES, report.name)
    folder = check_out_folder(out_dir, names, "--out", force=force)
    if report is not None and not inside:
        refuse_existing(report, force, "--report")
    return folder, inside


_result_dir = click.argument(
    "result_dir", metavar="RESULT_DIR", type=click.Path(path_type=Path, file_okay=False)
)
_agent_override = click.option(
    "--agent",
    "spec",
    default=None,
    help="Rebuild the body for this agent (default: result.pkl, else summary.json's agent).",
)


_force = click.option("--force", is_flag=True, help="Replace an existing output file.")


def _record(result_dir, spec, data_dir):
    from sgm.io.results import load_record

    return load_record(result_dir, spec, db=database(data_dir) if spec or data_dir else None)


@export.command(name="bvh")
@_result_dir
@click.option("-o", "--output", type=click.Path(path_type=Path), required=True)
@click.option("--fps", type=click.FloatRange(1.0, 1000.0), default=30.0, show_default=True)
@_agent_override
@_force
@data_option
def export_bvh_cmd(result_dir, output, fps, spec, force, data_dir):
    """Write the plan in RESULT_DIR (what sgm plan --out wrote) as BVH: the figure's joints,
    offsets from the sized body in cm, Y up, facing +Z, resampled to FPS. An existing
    output needs --force.

    \b
    Example:
      sgm plan lift-middle-shelf --agent M50 --out out && sgm export bvh out -o lift.bvh
    """
    from sgm.io.results import even_times, export_bvh

    refuse_existing(output, force, "-o")
    rec = _record(result_dir, spec, data_dir)
    export_bvh(rec, output, fps)
    n = len(even_times(rec.t, fps))
    click.echo(f"wrote {output} ({n} frames at {fps:g} fps, {len(rec.figure.joints)} joints)")


@export.command(name="mot")
@_result_dir
@click.option("-o", "--output", type=click.Path(path_type=Path), required=True)
@click.option(
    "--rate",
    "rate_hz",
    type=click.FloatRange(10.0, 2000.0),
    default=100.0,
    show_default=True,
    help="Sample rate [Hz]: the plan resampled at even times, smooth in its rates.",
)
@_agent_override
@_force
@data_option
def export_mot_cmd(result_dir, output, rate_hz, spec, force, data_dir):
    """Write the plan in RESULT_DIR as an OpenSim coordinates file (.mot, degrees), named as
    OpenSim's gait models name the coordinates, at even times RATE apart (a plan's own
    steps are uneven). An existing output needs --force.

    \b
    Example:
      sgm plan lift-middle-shelf --agent M50 --out out && sgm export mot out -o lift.mot
    """
    from sgm.io.results import even_times, export_mot, mot_columns

    refuse_existing(output, force, "-o")
    rec = _record(result_dir, spec, data_dir)
    export_mot(rec, output, rate_hz)
    rows = len(even_times(rec.t, rate_hz))
    click.echo(
        f"wrote {output} ({rows} rows at {rate_hz:g} Hz: time, {', '.join(mot_columns(rec))})"
    )


@click.command(name="animate")
@_result_dir
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path),
    required=True,
    help="motion.gif (Pillow) or motion.mp4 (needs ffmpeg).",
)
@click.option("--fps", type=click.FloatRange(1.0, 60.0), default=15.0, show_default=True)
@_agent_override
@_force
@data_option
def animate_cmd(result_dir, output, fps, spec, force, data_dir):
    """Animate the plan in RESULT_DIR: the stick figure coloured by strategy, the load, the
    goal, the hand path so far and the time. An existing output needs --force.

    \b
    Example:
      sgm plan lift-middle-shelf --agent M50 --out out && sgm animate out -o lift.gif
    """
    from sgm.report.paths import PathView, animate_path

    if output.suffix.lower() not in (".gif", ".mp4"):
        raise click.BadParameter("expected a .gif or .mp4 file", param_hint="-o")
    refuse_existing(output, force, "-o")
    rec = _record(result_dir, spec, data_dir)
    view = PathView.from_figure(rec.figure, rec.q, rec.strategy, rec.goal)
    s = rec.summary
    title = f"{s.get('agent', '')} · {s.get('task', '')} · {s.get('nominal_load_N', 0):g} N"
    try:
        animate_path(view, rec.t, output, load_N=rec.load_N, fps=fps, title=title)
    except RuntimeError as exc:
        raise CliError(str(exc)) from None
    click.echo(f"wrote {output}")


COMMANDS = (assess_cmd, animate_cmd)
