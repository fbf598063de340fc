"""``sgm plan``: run the Strength Guided Motion planner for one agent and write its results."""

from __future__ import annotations

import io
import pickle
from pathlib import Path

import click

from sass.numbers import Bounds

from .params import (
    CliError,
    Number,
    check_out_folder,
    data_option,
    database,
    parse_load,
    refuse_existing,
    to_json,
    write_folder_atomic,
)

EXIT_NOT_REACHED = 3
UNIT = Bounds(0.0, 1.0)
OUTPUTS = ("trajectory.csv", "summary.json", "path.png", "result.pkl")
#: The option that sets each task field, to name it when the task refuses the value.
OPTION_OF = {
    "load": "--load",
    "perceived_exertion": "--pe",
    "comfort_level": "--comfort",
    "figure": "--hands",
    "mode": "--static/--dynamic",
}


@click.command(name="plan")
@click.argument("task_name", metavar="TASK")
@click.option("--agent", "spec", required=True, help="Agent spec, e.g. M50, female:5, paper1990.")
@click.option(
    "--load", "load_text", default=None, help="Override the task's load, e.g. 20N or 2kg."
)
@click.option("--pe", type=Number(UNIT), default=None, help="Perceived exertion in [0, 1].")
@click.option(
    "--comfort",
    type=Number(UNIT, min_open=True),
    default=None,
    help="Comfort level cl in (0, 1]: every held posture keeps τ ≤ cl·τmax (eq. 3); the "
    "motion's brief inertial peaks may reach max(cl, 0.8)·τmax unless --static.",
)
@click.option(
    "--hands", type=click.Choice(["one", "two"]), default=None, help="One- or two-handed figure."
)
@click.option(
    "--static/--dynamic",
    "static",
    default=None,
    help="Rate control: static (heavy, slow) or dynamic (time-optimal, eq. 9-15); default: "
    "the task's (auto: the smoothed time-optimal speed within the strength, or under "
    "--paper-rules and --paper-model static or dynamic by the load).",
)
@click.option(
    "--out",
    "out_text",
    required=True,
    help="Folder for trajectory.csv, summary.json, path.png and result.pkl (the whole plan, "
    "for sgm export and sgm animate), written as one set: it "
    "replaces the folder only when all four are written, so a failed or interrupted run "
    "leaves the old folder whole. It must be new, empty, or (with --force) hold only these "
    "files.",
)
@click.option(
    "--force", is_flag=True, help="Replace a previous plan in --out (and an existing --bvh)."
)
@click.option(
    "--paper-model",
    is_flag=True,
    help="The paper's torque model: the segments' weight does not load the joints, only the "
    "load and inertia (eq. 4, 17); no balance.",
)
@click.option(
    "--paper-rules",
    is_flag=True,
    help="The paper's strategy rules on the full torque model: no postural preference, no "
    "anticipation or smoothing, Pull Back first in discomfort, the paper's rate control.",
)
@click.option(
    "--bvh",
    "bvh_path",
    type=click.Path(path_type=Path),
    default=None,
    help="Also write the plan as a BVH file (30 fps); an existing file needs --force.",
)
@click.option(
    "--compare-to",
    "compare_path",
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    default=None,
    help="A measured motion (.mot, .sto or .bvh) drawn beside the plan in path.png; the "
    "joint-angle RMSE after time normalisation goes into the summary.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
@data_option
def plan_cmd(
    task_name,
    spec,
    load_text,
    pe,
    comfort,
    hands,
    static,
    out_text,
    force,
    paper_model,
    paper_rules,
    bvh_path,
    compare_path,
    as_json,
    data_dir,
):
    """Plan how an agent moves a load to the goal of TASK (a shipped task or a TOML file).

    \b
    Example:
      sgm plan lift-middle-shelf --agent M50 --load 20N --out out

    Shipped tasks: lift-bottom-shelf, lift-middle-shelf, lift-top-shelf (and their
    -two-hands variants), rise-from-chair; a shipped name means the shipped task even when a
    file or folder of that name is here (write ./NAME for a local file). Exit code 0 when the
    goal is reached, 3 when the plan is aborted or hits the step cap, 2 for bad input.
    """
    from sass.agent import agent_from_spec
    from sgm.planner import PlannerOptions, Reason, load_task, plan
    from sgm.report import path_figure

    load_N = None if load_text is None else parse_load(load_text)
    task = _with_options(load_task(task_name), load_N, pe, comfort, hands, static)
    db = database(data_dir)
    agent = agent_from_spec(spec, db=db)
    # the inputs first: an earlier plan in --out is not the first thing to hear of when an
    # option is wrong too
    out_dir = check_out_folder(out_text, OUTPUTS, "--out", force=force)
    if bvh_path is not None:
        refuse_existing(bvh_path, force, "--bvh")
    if paper_model:
        options = PlannerOptions.lee1990()
    else:
        options = PlannerOptions.paper_rules() if paper_rules else PlannerOptions()
    result = plan(task, agent, options)
    row = result.summary().iloc[0].to_dict()
    if result.reasons()[0] is Reason.UNREACHABLE:
        raise CliError(
            f"{task.source}: [goal] position is out of reach of {spec}: {row['reason']}"
        )
    compare = ()
    if compare_path is not None:
        from sgm.io.measured import compare_to_plan

        _, view, rmse = compare_to_plan(result, 0, compare_path)
        row |= rmse
        compare = [(view, f"measured: {compare_path.name}")]
    png = io.BytesIO()
    path_figure(result, 0, compare=compare).savefig(png, format="png", dpi=130)
    files = {
        "trajectory.csv": result.trajectory(0).to_csv(index=False).encode(),
        "summary.json": (to_json(row) + "\n").encode(),
        "path.png": png.getvalue(),
        "result.pkl": pickle.dumps(result.member(0)),
    }
    write_folder_atomic(out_dir, files, "--out")
    if bvh_path is not None:
        _write_bvh(result, bvh_path)
    if as_json:
        click.echo(to_json(row))
    else:
        click.echo(_summary_text(row, out_dir) + ("" if bvh_path is None else f", {bvh_path}"))
    if row["status"] != "reached":
        raise SystemExit(EXIT_NOT_REACHED)


def _write_bvh(result, path: Path) -> None:
    """The plan as BVH, written atomically (through a temporary file beside ``path``)."""
    from sass.write import write_atomic
    from sgm.io.results import PlanRecord, export_bvh

    record = PlanRecord.from_result(result)
    try:
        write_atomic(path, lambda tmp: export_bvh(record, tmp), suffix=".bvh")
    except OSError as exc:
        raise CliError(f"--bvh {path}: cannot write the file ({exc.strerror or exc})") from None


def _summary_text(row: dict, out_dir: Path) -> str:
    """The summary lines printed after a plan (the --json summary in words)."""
    from sgm.planner import STRATEGIES

    counts = ", ".join(f"{s} {row[s + '_steps']}" for s in STRATEGIES if row[s + "_steps"])
    pc = row["min_percent_capable"]
    capable = "% capable n/a" if pc is None else f"min {pc:.1f} % capable"
    return (
        f"{row['agent']} · {row['task']} · {row['nominal_load_N']:g} N · pe {row['pe']:g} · "
        f"cl {row['comfort_level']:g} · {row['mode']} · torques: {row['torque_model']}\n"
        f"{row['status']}: {row['reason']}\n"
        f"{row['steps']} steps, {row['duration_s']:.2f} s of motion, hand path "
        f"{row['path_length_m']:.2f} m (straight line {row['straight_line_m']:.2f} m)\n"
        f"strategies: {counts or 'none (no step taken)'}; "
        f"{_count(row['strategy_switches'], 'switch', 'switches')}\n"
        f"max comfort {row['max_comfort']:.2f} (held {row['max_held_comfort']:.2f}), "
        f"limiting {row['limiting_joint']}, {capable}; "
        f"planned in {row['compute_time_s']:.2f} s\n"
        f"wrote {out_dir}/trajectory.csv, summary.json, path.png, result.pkl"
    )


def _with_options(task, load_N, pe, comfort, hands, static):
    """The task with the options' values; a value the task refuses names its option."""
    from sgm.planner import TaskError

    overrides = {
        "load_N": load_N,
        "perceived_exertion": pe,
        "comfort_level": comfort,
        "hands": None if hands is None else (1 if hands == "one" else 2),
        "mode": None if static is None else ("static" if static else "dynamic"),
    }
    try:
        return task.with_(**{k: v for k, v in overrides.items() if v is not None})
    except TaskError as exc:
        if exc.field not in OPTION_OF:
            raise
        raise click.BadParameter(str(exc), param_hint=OPTION_OF[exc.field]) from None


COMMANDS = (plan_cmd,)


def _count(n: int, one: str, many: str) -> str:
    """``"1 switch"``, ``"3 switches"``."""
    return f"{n} {one if n == 1 else many}"
