"""``sgm body`` (posture torques) and ``sgm export`` (URDF, MJCF)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import click
import numpy as np

from sass.agent import agent_from_spec
from sgm.export import to_mjcf, to_urdf
from sgm.figure import build_figure, seated_posture
from sgm.posture import assess_posture

from .params import CliError, data_option, database, finite, parse_load, to_json, write_text_atomic


def parse_figure_posture(text: str, fig, strict: bool) -> tuple[np.ndarray, set[int]]:
    """Degrees by joint or strength-DOF name → q [rad] and the indices of the joints named;
    angles beyond the range of motion warn (or, with ``strict``, fail)."""
    degrees: dict[str, float] = {}
    for part in filter(None, (p.strip() for p in text.split(","))):
        key, eq, value = part.partition("=")
        if key.strip() in degrees:
            raise click.BadParameter(f"{key.strip()} is given twice", param_hint="--posture")
        try:
            degrees[key.strip()] = float(value)
        except ValueError:
            raise click.BadParameter(
                f"{part!r} is not DOF=DEGREES", param_hint="--posture"
            ) from None
        if not eq or not math.isfinite(degrees[key.strip()]):
            raise click.BadParameter(f"{part!r} is not DOF=DEGREES", param_hint="--posture")
    try:
        q = fig.posture(degrees)
    except KeyError as exc:
        raise click.BadParameter(str(exc), param_hint="--posture") from None
    named = {i for i, j in enumerate(fig.joints) if j.name in degrees or j.strength_dof in degrees}
    lo, hi = fig.body.lower, fig.body.upper
    for i, name in enumerate(fig.dofs):
        if not lo[i] - 1e-12 <= q[i] <= hi[i] + 1e-12:
            msg = (
                f"{name}={math.degrees(q[i]):g} deg is outside the range of motion "
                f"[{math.degrees(lo[i]):g}, {math.degrees(hi[i]):g}] deg"
            )
            if strict:
                raise click.BadParameter(msg, param_hint="--posture")
            click.echo(f"warning: {msg}; strength is taken at the limit", err=True)
    return q, named


@click.group()
def body() -> None:
    """The body model: posture torques against strength."""


@body.command()
@click.option("--agent", "spec", required=True, help="Agent spec, e.g. M50 or female:5.")
@click.option(
    "--figure",
    "figure_name",
    default="sagittal",
    show_default=True,
    help="Figure of figures.xlsx: sagittal, sagittal-two-hands, seated.",
)
@click.option("--posture", default="", help='Angles [deg], e.g. "shoulder=60,elbow=30".')
@click.option(
    "--load",
    "load_text",
    default="0N",
    show_default=True,
    help="Weight hanging from the hand(s), e.g. 45N or 4.5kg.",
)
@click.option(
    "--seat-height",
    type=float,
    default=None,
    callback=finite,
    help="Seated figures: seat height [m]; sets knee and hip (feet flat, trunk "
    "upright) before --posture is applied.",
)
@click.option("--strict", is_flag=True, help="Refuse angles outside the range of motion.")
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
@data_option
def torques(spec, figure_name, posture, load_text, seat_height, strict, as_json, data_dir) -> None:
    """Required joint torques of a held posture against the agent's strength."""
    load = parse_load(load_text)
    db = database(data_dir)
    fig = build_figure(agent_from_spec(spec, db), figure_name)
    q, named = parse_figure_posture(posture, fig, strict)
    if seat_height is not None:
        if fig.seat is None:
            raise CliError(f"--seat-height: figure {fig.name!r} has no seat; use --figure seated")
        fig = fig.with_seat_height(seat_height)
        seated = seated_posture(fig, seat_height)
        q = np.where([i in named for i in range(len(q))], q, seated)
    if fig.seat is not None and float(fig.seat_gap(q)) < -0.01:
        click.echo(
            f"warning: the seat point is {-100 * float(fig.seat_gap(q)):.1f} cm below the "
            f"seat surface ({float(fig.seat_height_m):.3f} m); the seat is taken as "
            "touching",
            err=True,
        )
    r = assess_posture(fig, q, load)
    rows = [
        dict(
            dof=d,
            tau=float(r.tau[i]),
            group=str(r.group_names[i]),
            tau_max=float(r.tau_max[i]),
            ratio=float(r.ratio[i]),
            pc=float(r.percent_capable[i]),
        )
        for i, d in enumerate(r.dofs)
    ]
    out = {
        "figure": fig.name,
        "dofs": list(r.dofs),
        "tau_Nm": {x["dof"]: round(x["tau"], 4) for x in rows},
        "muscle_group": {x["dof"]: x["group"] for x in rows},
        "tau_max_Nm": {x["dof"]: round(x["tau_max"], 4) for x in rows},
        "ratio": {x["dof"]: round(x["ratio"], 5) for x in rows},
        "percent_capable": {x["dof"]: round(x["pc"], 3) for x in rows},
        "hand_position_m": [round(float(v), 5) for v in r.hand_position],
        "com_m": [round(float(v), 5) for v in r.com],
        "worst_ratio": {d: round(float(v), 5) for d, v in r.worst_ratio().items()},
        "clamped": {d: bool(r.clamped[i]) for i, d in enumerate(r.dofs)},
        "extrapolated": {d: bool(r.extrapolated[i]) for i, d in enumerate(r.dofs)},
        "balanced": bool(r.balanced),
        "agent": fig.agent.describe(),
    }
    if fig.seat is not None:
        out["seat_force_N"] = round(float(r.seat_force_N), 3)
        out["seat_height_m"] = round(float(fig.seat_height_m), 4)
    if as_json:
        click.echo(to_json(out))
        return
    a = out["agent"]
    click.echo(
        f"{a['name']} ({a['sex']}, {a['stature_m']:.3f} m, {a['mass_kg']:.1f} kg), "
        f"figure {fig.name}, load {load:g} N"
    )
    click.echo("")
    head = (
        f"{'DOF':<12}{'torque N·m':>11}  {'muscle group':<22}{'τmax N·m':>9}{'ratio':>8}"
        f"{'% capable':>11}"
    )
    click.echo(head)
    click.echo("-" * len(head))
    worst = max(range(len(rows)), key=lambda i: rows[i]["ratio"])
    for i, x in enumerate(rows):
        flag = "  <- highest" if i == worst and x["ratio"] > 0 else ""
        click.echo(
            f"{x['dof']:<12}{x['tau']:>11.1f}  {x['group']:<22}{x['tau_max']:>9.1f}"
            f"{x['ratio']:>8.2f}{x['pc']:>11.1f}{flag}"
        )
    if len(set(r.strength_dofs)) < len(r.dofs):
        worst = ", ".join(f"{d} {v:.2f}" for d, v in out["worst_ratio"].items())
        click.echo(f"worse of the two sides: {worst}")
    click.echo("")
    h, c = out["hand_position_m"], out["com_m"]
    click.echo(
        f"end effector ({' + '.join(fig.end_effectors)}): x {h[0]:.3f}  y {h[1]:.3f}  "
        f"z {h[2]:.3f} m"
    )
    click.echo(f"centre of mass: x {c[0]:.3f}  y {c[1]:.3f}  z {c[2]:.3f} m")
    lo, hi = (float(v) for v in fig.support_x)
    state = "balanced" if out["balanced"] else "NOT balanced"
    if fig.seat is not None and out["seat_force_N"] > 0:
        state = "supported by the seat"
    click.echo(
        f"balance: {state} (COM x {c[0]:.3f} m, feet from {lo:.3f} to {hi:.3f} m, "
        f"margin {float(r.margin_m):.3f} m)"
    )
    if fig.seat is not None:
        click.echo(
            f"seat at {out['seat_height_m']:.3f} m carries {out['seat_force_N']:.1f} N"
            + (" (lift-off)" if out["seat_force_N"] == 0 else "")
        )


@click.group()
def export() -> None:
    """Export a sized figure for other tools."""


def _export(kind, spec, figure_name, output, data_dir):
    db = database(data_dir)
    fig = build_figure(agent_from_spec(spec, db), figure_name)
    name = f"{figure_name}_{re.sub(r'[^A-Za-z0-9]+', '_', spec).strip('_')}"
    text = (to_urdf if kind == "urdf" else to_mjcf)(fig.body, name=name)
    write_text_atomic(output, text)
    click.echo(f"wrote {output} ({fig.body.n_dof} joints: {', '.join(fig.dofs)})")


for _kind, _doc in (("urdf", "URDF (robotics, pinocchio, ROS)"), ("mjcf", "MuJoCo MJCF XML")):

    def _make(kind=_kind, doc=_doc):
        @export.command(
            name=kind,
            help=f"Write the sized figure as {doc}.\n\nJoint names are "
            "the DOF names; joint positions in radians equal the DOF angles.",
        )
        @click.option("--agent", "spec", required=True, help="Agent spec, e.g. M50.")
        @click.option("--figure", "figure_name", default="sagittal", show_default=True)
        @click.option("-o", "--output", type=click.Path(path_type=Path), required=True)
        @data_option
        def cmd(spec, figure_name, output, data_dir):
            _export(kind, spec, figure_name, output, data_dir)

        return cmd

    _make()

COMMANDS = (body, export)
