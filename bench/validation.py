"""Validation against measured human motion (issue 14): planned squat rises beside measured ones.

The measured trial is ``squats1`` of the OpenCap example data (Uhlrich, Falisse, Kidziński et
al. 2023, "OpenCap: Human movement dynamics from smartphone videos", PLoS Comput Biol 19(10):
e1011462, doi:10.1371/journal.pcbi.1011462), as shipped in github.com/stanfordnmbl/
opencap-processing (Apache-2.0), ``Moco/exampleSquat/squats1_videoAndMocap.mot``: five
bodyweight squats of one male subject, 78.2 kg, 1.96 m (tests/data/validation/README.md says
where each number comes from). Each rise from the bottom of a squat to standing is one trial:
the body is the load, as in the chair rise (Lee et al. 1990, §9).

For each trial the same rise is planned (the measured start posture, the measured end hand
position, the subject's stature and mass, no load) with the current default planner (its posture
preference paced by the hand's progress), with the previous default's fixed pace
(``PlannerOptions(posture_pace="fixed")``: the legs straighten first), and with
the paper's rules (``PlannerOptions.paper_rules()``), and a minimum-jerk interpolation between
the measured start and end postures is put beside them. Printed per method and joint: the
joint-angle RMSE and correlation after time normalisation (101 points), the hand path's
largest deviation and the duration ratio (planned / measured).

Run ``python bench/validation.py [--mot FILE] [--comfort CL] [--standing knee,hip,lumbar]
[--csv FILE]
[--plot docs/img/validation-angles.png] [--plot-hand docs/img/validation-hand.png]``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.signal import find_peaks

import sgm
from sass import agent_from_spec
from sgm.io import read_motion
from sgm.kinematics import point_position
from sgm.report.paths import PathView

ROOT = Path(__file__).resolve().parents[1]
#: The column excerpt of squats1_videoAndMocap.mot (tests/data/validation/README.md).
DATA = ROOT / "tests" / "data" / "validation" / "opencap-squats1.mot"
#: OpenCap laboratory subject 2: male, 78.2 kg, 1.96 m (the README gives the sources).
SUBJECT = "male:50,stature=1.96,mass=78.2"
FIGURE = "sagittal"
#: Joints compared: the measured wrist is missing (LaiUhlrich2022 has no wrist_flex).
JOINTS = ("ankle", "knee", "hip", "lumbar", "shoulder", "elbow")
#: A rise ends when these joints are all back near standing (the knee, which finds the
#: squats, first); ``("knee",)`` is the first segmentation, which cut the rise while the hip
#: still extended at 76-111 °/s.
STANDING = ("knee", "hip", "lumbar")
#: Rising from the bottom of a squat needs the knees near 0.6-0.8 of τmax, so the rise is
#: planned at cl 0.8 (a choice; the shipped chair rise, with its feet drawn back, runs at 0.5).
COMFORT = 0.8
N_POINTS = 101
METHODS = ("planner", "fixed", "paper_rules", "min_jerk")
LABELS = {
    "measured": "measured (OpenCap)",
    "planner": "planner (default)",
    "fixed": "planner, fixed pace (legs first)",
    "paper_rules": "1990 rules",
    "min_jerk": "minimum jerk (knows the end)",
}
COLOURS = {
    "measured": "black",
    "planner": "tab:blue",
    "fixed": "tab:green",
    "paper_rules": "tab:red",
    "min_jerk": "0.55",
}


@dataclass(frozen=True)
class Trial:
    """One measured rise: times [s] from 0, angles [rad] (S, n) and the grip [m] (S, 3)."""

    name: str
    t: np.ndarray
    q: np.ndarray
    hand: np.ndarray


def subject_figure(spec: str = SUBJECT) -> sgm.Figure:
    """The subject's sized one-handed sagittal figure (both arms read as their mean)."""
    return sgm.build_figure(agent_from_spec(spec), FIGURE)


def rise_bounds(
    flexion_deg: np.ndarray, min_bottom_deg: float = 50.0, share: float = 0.02
) -> list[tuple[int, int]]:
    """(bottom, standing) frame pairs of every squat in flexion traces [deg] (S, k), the
    knee's first (S,) or (S, 1) alone.

    The bottom is a peak of knee flexion. Standing is the first frame by which every trace
    has come within ``share`` of its excursion of its lowest flexion before the next bottom
    (a threshold, not the minimum itself, which wanders when a stance is held still): with
    the knee, hip and lumbar spine, the whole body has stood up, not the knee alone, which
    straightens 0.1 s before the hip and the trunk (docs/validation.md).
    """
    x = np.asarray(flexion_deg, dtype=float).reshape(len(flexion_deg), -1)
    peaks, _ = find_peaks(x[:, 0], height=min_bottom_deg, distance=50)
    bounds = []
    for k, p in enumerate(peaks):
        seg = x[p : peaks[k + 1] if k + 1 < len(peaks) else len(x)]
        low = seg.min(axis=0)
        level = low + share * (seg[0] - low)
        bounds.append((int(p), int(p + np.argmax(seg <= level, axis=0).max())))
    return bounds


def measured_rises(
    fig: sgm.Figure, path: Path = DATA, standing: Sequence[str] = STANDING
) -> list[Trial]:
    """Every rise of a squat file, read onto ``fig`` through ``opensim-gait`` (filtered over
    the whole file first, so that a rise has no filter edge); a rise ends when each joint of
    ``standing`` (the knee first) is back near its standing angle (:func:`rise_bounds`)."""
    m = read_motion(path, fig)
    t, q = m.motion.t[0], m.motion.q[0]
    flexion = np.degrees(q[:, [fig.joint_names.index(j) for j in standing]])
    hand = point_position(fig.body, q, fig.end_effectors[0])
    return [
        Trial(f"rise {k + 1}", t[a : b + 1] - t[a], q[a : b + 1], hand[a : b + 1])
        for k, (a, b) in enumerate(rise_bounds(flexion))
    ]


def rise_task(trial: Trial, fig: sgm.Figure, comfort: float = COMFORT) -> sgm.Task:
    """The same rise as a task: the measured start posture, the measured end grip position
    (x, z in the figure's frame), no load. The wrist, which the source lacks (held at 0 in
    the reading), stays inactive so that both grips are computed alike."""
    start = {j: float(np.degrees(trial.q[0, i])) for i, j in enumerate(fig.joint_names)}
    start.pop("wrist", None)
    return sgm.Task(
        name=f"squat-{trial.name.replace(' ', '')}",
        figure=FIGURE,
        start_deg=start,
        goal=(float(trial.hand[-1, 0]), float(trial.hand[-1, 2])),
        load=sgm.LoadTrajectory.constant(0.0),
        comfort_level=comfort,
        joints=tuple(j for j in fig.joint_names if j != "wrist"),
        tolerance_m=0.02,
        mode="auto",
        source=f"bench/validation.py ({trial.name})",
    )


def normalised(t: np.ndarray, x: np.ndarray, n: int = N_POINTS) -> np.ndarray:
    """``x`` (S, k) resampled to ``n`` points evenly spaced over its own duration."""
    s = (t - t[0]) / max(t[-1] - t[0], 1e-12)
    u = np.linspace(0.0, 1.0, n)
    return np.column_stack([np.interp(u, s, x[:, j]) for j in range(x.shape[1])])


def min_jerk(trial: Trial, n: int = N_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-jerk interpolation between the measured start and end postures over the
    measured duration (Flash & Hogan 1985): q0 + (q1 − q0)(10s³ − 15s⁴ + 6s⁵)."""
    s = np.linspace(0.0, 1.0, n)[:, None]
    q0, q1 = trial.q[0], trial.q[-1]
    return s[:, 0] * trial.t[-1], q0 + (q1 - q0) * (10 * s**3 - 15 * s**4 + 6 * s**5)


def planned(
    trials: list[Trial], fig: sgm.Figure, options: sgm.PlannerOptions, comfort: float = COMFORT
) -> list[dict]:
    """Plan every trial's rise in one lockstep batch; per trial its times, angles, status."""
    tasks = [rise_task(tr, fig, comfort) for tr in trials]
    r = sgm.plan(tasks, fig.agent, options=options)
    out = []
    for m in range(len(trials)):
        k = int(r.steps[m]) + 1
        out.append({"t": r.t[m, :k], "q": r.q[m, :k], "status": str(r.status[m])})
    return out


def score(fig: sgm.Figure, trial: Trial, t: np.ndarray, q: np.ndarray) -> dict:
    """RMSE [deg] and correlation per joint after time normalisation, the end posture's
    error (planned − measured) [deg], the grip's largest distance from the measured grip at
    the same normalised time [m] and the duration ratio (planned / measured)."""
    a, b = normalised(t, q), normalised(trial.t, trial.q)
    row: dict = {}
    for j in JOINTS:
        i = fig.joint_names.index(j)
        err = np.degrees(a[:, i] - b[:, i])
        row[f"rmse_{j}_deg"] = float(np.sqrt(np.mean(err**2)))
        # a joint that does not move has no correlation (NaN), not 0
        flat = np.ptp(a[:, i]) < 1e-9 or np.ptp(b[:, i]) < 1e-9
        row[f"r_{j}"] = np.nan if flat else float(np.corrcoef(a[:, i], b[:, i])[0, 1])
        row[f"end_{j}_deg"] = float(err[-1])
    grip = fig.end_effectors[0]
    gap = point_position(fig.body, a, grip) - point_position(fig.body, b, grip)
    row["hand_max_dev_m"] = float(np.linalg.norm(gap, axis=1).max())
    row["duration_ratio"] = float((t[-1] - t[0]) / (trial.t[-1] - trial.t[0]))
    return row


def compare(
    path: Path = DATA,
    spec: str = SUBJECT,
    only: Sequence[int] | None = None,
    comfort: float = COMFORT,
    standing: Sequence[str] = STANDING,
) -> tuple[pd.DataFrame, dict]:
    """One row per trial and method (see :func:`score`), and every curve for the plots:
    ``curves[trial][method] = (t, q)``, measured included. ``only``: the trials to keep
    (0-based, in time order; all when None); ``comfort``: the tasks' cl; ``standing``: the
    joints that end a rise (:func:`measured_rises`)."""
    fig = subject_figure(spec)
    trials = measured_rises(fig, path, standing)
    if only is not None:
        trials = [trials[k] for k in only]
    plans = {
        "planner": planned(trials, fig, sgm.PlannerOptions(), comfort),
        "fixed": planned(trials, fig, sgm.PlannerOptions(posture_pace="fixed"), comfort),
        "paper_rules": planned(trials, fig, sgm.PlannerOptions.paper_rules(), comfort),
    }
    rows, curves = [], {}
    for k, tr in enumerate(trials):
        curves[tr.name] = {"measured": (tr.t, tr.q), "min_jerk": min_jerk(tr)}
        for method in METHODS:
            p = plans[method][k] if method in plans else None
            t, q = (p["t"], p["q"]) if p else curves[tr.name]["min_jerk"]
            curves[tr.name][method] = (t, q)
            status = p["status"] if p else "-"
            rows.append(
                {
                    "trial": tr.name,
                    "method": method,
                    "status": status,
                    "measured_s": float(tr.t[-1]),
                    **score(fig, tr, t, q),
                }
            )
    return pd.DataFrame(rows), {"figure": fig, "curves": curves}


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per method: the mean over trials of each joint's RMSE [deg] and correlation, the
    largest hand deviation [m] and the mean duration ratio."""
    cols = [c for c in table.columns if c.startswith(("rmse_", "r_", "end_"))]
    out = table.groupby("method", sort=False)[cols].mean()
    out["hand_max_dev_m"] = table.groupby("method", sort=False)["hand_max_dev_m"].max()
    out["duration_ratio"] = table.groupby("method", sort=False)["duration_ratio"].mean()
    return out


def plot_angles(curves: dict, fig: sgm.Figure, out: Path) -> None:
    """Measured against planned angles per joint [deg] over the rise (time normalised, %),
    every trial a thin line, the baselines beside the planner."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f, axes = plt.subplots(2, 3, figsize=(12, 6.8), sharex=True)
    pct = np.linspace(0.0, 100.0, N_POINTS)
    for ax, j in zip(axes.flat, JOINTS, strict=True):
        i = fig.joint_names.index(j)
        for per in curves.values():
            for method in ("min_jerk", "paper_rules", "fixed", "planner", "measured"):
                t, q = per[method]
                style = "--" if method == "min_jerk" else "-"
                width = 2.2 if method == "measured" else 1.4
                ax.plot(pct, np.degrees(normalised(t, q)[:, i]), style, color=COLOURS[method],
                        lw=width, alpha=0.75)  # fmt: skip
        ax.set_title(j)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("rise [% of its duration]")
    for ax in axes[:, 0]:
        ax.set_ylabel("angle [deg]")
    handles = [
        plt.Line2D([], [], color=COLOURS[m], ls="--" if m == "min_jerk" else "-", lw=2)
        for m in LABELS
    ]
    f.legend(handles, LABELS.values(), loc="lower center", ncol=5, frameon=False)
    f.suptitle(
        f"Squat rises of OpenCap subject 2 (n = {len(curves)}): measured and planned joint "
        "angles (0 = upright standing)"
    )
    f.tight_layout(rect=(0, 0.05, 1, 0.97))
    f.savefig(out, dpi=110)
    plt.close(f)


def _stick(ax, view: PathView, k: int, style: str) -> None:
    """The stick figure of posture ``k`` of ``view``: each joint to its parent, each body
    point (head, upper trunk, grip) to its link."""
    j, p = view.joint_xyz[k][:, [0, 2]], view.point_xyz[k][:, [0, 2]]
    lines = [(j[parent], j[c]) for c, parent in enumerate(view.parent) if parent >= 0]
    lines += [(j[link], xy) for (_, link), xy in zip(view.points, p, strict=True)]
    lines.append(((j[0, 0], 0.0), j[0]))  # the foot: ankle to floor
    for a, b in lines:
        ax.plot(*np.array([a, b]).T, style, color="0.45", lw=1.3)


def plot_hand(curves: dict, fig: sgm.Figure, out: Path) -> None:
    """The grip's path in the sagittal plane [m] for every trial and method, with the
    measured figure at the bottom and at standing of the first rise."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f, ax = plt.subplots(figsize=(6.5, 7))
    grip = fig.end_effectors[0]
    for per in curves.values():
        for method in ("min_jerk", "paper_rules", "fixed", "planner", "measured"):
            q = per[method][1]
            p = point_position(fig.body, q, grip)
            style = "--" if method == "min_jerk" else "-"
            ax.plot(p[:, 0], p[:, 2], style, color=COLOURS[method], lw=1.6, alpha=0.8)
    _, q = next(iter(curves.values()))["measured"]
    view = PathView.from_figure(fig, q[[0, -1]])
    for k, style in ((0, ":"), (1, "-")):
        _stick(ax, view, k, style)
    handles = [
        plt.Line2D([], [], color=COLOURS[m], ls="--" if m == "min_jerk" else "-", lw=2)
        for m in LABELS
    ]
    ax.legend(handles, LABELS.values(), loc="upper right", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("forward of the ankle [m]")
    ax.set_ylabel("height [m]")
    ax.set_title("Grip path of the squat rises\n(grey: measured rise 1, dotted at the bottom)")
    ax.grid(alpha=0.3)
    f.tight_layout()
    f.savefig(out, dpi=110)
    plt.close(f)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mot", type=Path, default=DATA, help="the squat file (OpenSim .mot)")
    ap.add_argument("--comfort", type=float, default=COMFORT, help="the tasks' cl")
    ap.add_argument(
        "--standing",
        default=",".join(STANDING),
        help="joints that end a rise, knee first (knee: the first segmentation)",
    )
    ap.add_argument("--csv", type=Path, default=None, help="write the per-trial table")
    ap.add_argument("--plot", type=Path, default=None, help="angles figure (PNG)")
    ap.add_argument("--plot-hand", type=Path, default=None, help="grip path figure (PNG)")
    args = ap.parse_args()
    standing = tuple(args.standing.split(","))
    table, extra = compare(args.mot, comfort=args.comfort, standing=standing)
    pd.set_option("display.width", 200)
    pd.set_option("display.max_columns", 40)
    print(table.round(3).to_string(index=False))
    print("\nmean over trials (hand deviation: largest):")
    print(summary(table).round(3).T.to_string())
    if args.csv:
        table.to_csv(args.csv, index=False)
    if args.plot:
        plot_angles(extra["curves"], extra["figure"], args.plot)
    if args.plot_hand:
        plot_hand(extra["curves"], extra["figure"], args.plot_hand)


if __name__ == "__main__":
    main()
