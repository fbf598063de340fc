"""Draw the overlays of docs/algorithm.md (the paper's Figures A5, A7, A8 and A9-A11).

Run ``python docs/paper_figures.py`` from the repository; it writes ``docs/img/*.png``.
"""

from __future__ import annotations

from pathlib import Path

from sass import agent_from_spec
from sgm.planner import PlannerOptions, load_task, plan
from sgm.report import path_figure, paths_overlay

OUT = Path(__file__).resolve().parent / "img"

FULL, PAPER = PlannerOptions(), PlannerOptions.lee1990()
BOTTOM, MIDDLE, TOP = [(10, 0.3), (20, 0.3)], [(20, 0.3), (30, 0.15)], [(30, 0.15), (45, 0.15)]
OVERLAYS = {
    "bottom-shelf-10N-vs-20N": ("M50", "lift-bottom-shelf", BOTTOM, "A5", FULL),
    "middle-shelf-20N-vs-30N": ("M50", "lift-middle-shelf", MIDDLE, "A7", FULL),
    "middle-shelf-20N-vs-30N-F50": ("F50", "lift-middle-shelf", MIDDLE, "A7", FULL),
    "top-shelf-30N-vs-45N": ("M50", "lift-top-shelf", TOP, "A8", FULL),
    # the paper's own agent under the paper's torque model (only the load loads the joints)
    "paper1990-bottom-shelf": ("paper1990", "lift-bottom-shelf-two-hands", BOTTOM, "A5", PAPER),
    "paper1990-middle-shelf": ("paper1990", "lift-middle-shelf-two-hands", MIDDLE, "A7", PAPER),
    "paper1990-top-shelf": ("paper1990", "lift-top-shelf-two-hands", TOP, "A8", PAPER),
}


def main() -> None:
    OUT.mkdir(exist_ok=True)
    for name, (spec, task, runs, figure, options) in OVERLAYS.items():
        agent = agent_from_spec(spec)
        results = [
            (plan(load_task(task), agent, options, load_N=load, pe=pe), 0, f"{load} N, pe {pe}")
            for load, pe in runs
        ]
        model = "" if options.segment_weight else ", no segment weight"
        title = f"{spec} · {task} (paper Figure {figure}{model})"
        paths_overlay(results, title).savefig(OUT / f"{name}.png", dpi=110)
    chair = plan(load_task("rise-from-chair"), agent_from_spec("M50"))
    path_figure(chair).savefig(OUT / "rise-from-chair.png", dpi=110)
    print(f"wrote {len(OVERLAYS) + 1} images to {OUT}")


if __name__ == "__main__":
    main()
