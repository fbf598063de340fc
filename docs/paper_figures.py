"""Draw the overlays of docs/algorithm.md (the paper's Figures A5, A7, A8 and A9-A11).

Run ``python docs/paper_figures.py`` from the repository; it writes ``docs/img/*.png``.
"""

from __future__ import annotations

from pathlib import Path

from sass import agent_from_spec
from sgm.planner import load_task, plan
from sgm.report import path_figure, paths_overlay

OUT = Path(__file__).resolve().parent / "img"

OVERLAYS = {
    "bottom-shelf-10N-vs-20N": ("M50", "lift-bottom-shelf", [(10, 0.3), (20, 0.3)], "A5"),
    "middle-shelf-20N-vs-30N": ("M50", "lift-middle-shelf", [(20, 0.3), (30, 0.15)], "A7"),
    "middle-shelf-20N-vs-30N-F50": ("F50", "lift-middle-shelf", [(20, 0.3), (30, 0.15)], "A7"),
    "top-shelf-30N-vs-45N": ("M50", "lift-top-shelf", [(30, 0.15), (45, 0.15)], "A8"),
}


def main() -> None:
    OUT.mkdir(exist_ok=True)
    for name, (spec, task, runs, figure) in OVERLAYS.items():
        agent = agent_from_spec(spec)
        results = [
            (plan(load_task(task), agent, load_N=load, pe=pe), 0, f"{load} N, pe {pe}")
            for load, pe in runs
        ]
        title = f"{spec} · {task} (paper Figure {figure})"
        paths_overlay(results, title).savefig(OUT / f"{name}.png", dpi=110)
    chair = plan(load_task("rise-from-chair"), agent_from_spec("M50"))
    path_figure(chair).savefig(OUT / "rise-from-chair.png", dpi=110)
    print(f"wrote {len(OVERLAYS) + 1} images to {OUT}")


if __name__ == "__main__":
    main()
