"""Is the planned motion one a person makes? The issue's measures over the shipped tasks.

For the six shelf lifts × F05, F50, M50, M95 (one batch per task) and the chair rise, prints
the measures of :func:`sgm.measures.motion_measures` (trunk lean, lumbar extension, end
postures, reversals per metre, timing), then their summary against the targets of
docs/algorithm.md, for the default options and, with ``--preset``, another preset.

Run ``python bench/motion_quality.py [--preset default|paper_rules|lee1990] [--csv FILE]``.
"""

from __future__ import annotations

import argparse

import pandas as pd

from sass import agent_from_spec, stack
from sgm.measures import motion_measures
from sgm.planner import PlannerOptions, plan

SHELVES = [
    f"lift-{shelf}-shelf{hands}"
    for shelf in ("bottom", "middle", "top")
    for hands in ("", "-two-hands")
]
AGENTS = ("F05", "F50", "M50", "M95")


def options(preset: str) -> PlannerOptions:
    return PlannerOptions() if preset == "default" else getattr(PlannerOptions, preset)()


def measure(preset: str = "default") -> pd.DataFrame:
    opt = options(preset)
    agents = stack([agent_from_spec(a) for a in AGENTS])
    frames = [motion_measures(plan(task, agents, opt)) for task in SHELVES]
    if opt.segment_weight:
        frames.append(motion_measures(plan("rise-from-chair", agents, opt)))
    return pd.concat(frames, ignore_index=True)


def report(m: pd.DataFrame) -> None:
    shelf = m[m["task"] != "rise-from-chair"]
    reached = shelf[shelf["status"] == "reached"]
    overhead = reached[reached["agent"].isin(["M50", "F50"])]
    print(f"shelf lifts reached: {len(reached)} of {len(shelf)}")
    print(f"  largest back lean: {shelf['max_back_lean_deg'].max():.1f} deg (target <= 10)")
    print(
        f"  lumbar extended > 20 deg: {100 * shelf['lumbar_extended_share'].mean():.1f} % of "
        "points (target <= 5 %)"
    )
    print(
        f"  reversals per metre: median {reached['reversals_per_m'].median():.1f}, "
        f"max {reached['reversals_per_m'].max():.1f} (targets <= 3, <= 8)"
    )
    print(
        f"  M50/F50 end shoulder flexion: min {overhead['end_shoulder_deg'].min():.0f} deg "
        f"(target >= 120), end trunk lean within "
        f"{overhead['end_trunk_lean_deg'].abs().max():.0f} deg (target <= 15)"
    )
    print(f"  longest step: {shelf['longest_step_s'].max():.2f} s")
    print(f"  head behind heel: max {shelf['head_behind_heel_m'].max():.2f} m")
    chair = m[m["task"] == "rise-from-chair"]
    if len(chair):
        cols = [
            "agent", "status", "end_knee_deg", "end_hip_deg", "end_trunk_lean_deg",
            "seat_off_margin_m", "duration_s", "max_comfort",
        ]  # fmt: skip
        print("chair rise:\n" + chair[cols].round(2).to_string(index=False))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="default")
    ap.add_argument("--csv", default=None)
    args = ap.parse_args()
    m = measure(args.preset)
    pd.set_option("display.width", 200)
    cols = [
        "task", "agent", "status", "duration_s", "peak_hand_speed_m_s", "longest_step_s",
        "reversals_per_m", "max_back_lean_deg", "lumbar_extended_share", "end_shoulder_deg",
        "end_trunk_lean_deg", "end_knee_deg", "mean_reach_m", "start_comfort",
    ]  # fmt: skip
    print(m[cols].round(2).to_string(index=False))
    report(m)
    if args.csv:
        m.to_csv(args.csv, index=False)


if __name__ == "__main__":
    main()
