"""What shoulder flexion at the overhead goal costs: the feasibility of issue 14's 120°.

The shelf lifts end at the box corner 0.25 of stature in front of the ankle and 0.06 above
the vertex (data/tasks/lift-*-shelf*.toml). With the trunk and legs upright (knee, hip and
lumbar spine at 0), the hand on that goal and the wrist straight, each shoulder flexion fixes
the rest: the elbow angle and the whole-body lean at the ankle that put the hand there. For
each agent, load and shoulder angle this prints those two angles, the shoulder's ratio
|τ|/τmax, the comfort (the highest ratio, and its joint) and how far the centre of pressure
(the centre of mass moved by the load) lies inside the feet, from the condition monitor
(static, the segments' weight and the load in one hand).

A higher shoulder angle needs the shoulder further back, so the load's moment arm at the
shoulder grows with it: whether the angle fits within cl = 0.5 is a question of strength,
not of the planner.

Run ``python bench/overhead_reach.py``.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import fsolve

from sass import agent_from_spec
from sgm.figure import build_figure
from sgm.kinematics import point_position
from sgm.planner.monitor import condition

GOAL = np.array([0.25, 1.06])  # fractions of stature (lift-top-shelf.toml)
CASES = (("M50", 10.0), ("M50", 30.0), ("F50", 10.0), ("F50", 30.0))
SHOULDER_DEG = (105, 110, 115, 120, 125)


def reach_posture(fig, goal: np.ndarray, shoulder_deg: float) -> np.ndarray | None:
    """The upright posture [rad] (n,) with the grip on ``goal`` (x, z) [m] at this shoulder
    flexion: the ankle lean and the elbow angle solved for, every other joint at 0 (None
    when no such posture puts the grip there)."""
    names = fig.joint_names

    def posture(v):
        deg = dict.fromkeys(names, 0.0) | {"ankle": v[0], "shoulder": shoulder_deg, "elbow": v[1]}
        return np.radians([deg[n] for n in names])

    def miss(v):
        p = point_position(fig.body, posture(v), "grip")
        return [p[0] - goal[0], p[2] - goal[1]]

    best = min(
        (fsolve(miss, [a0, e0], full_output=True)[0] for a0 in (0.0, 5.0) for e0 in (20.0, 60.0)),
        key=lambda v: np.abs(miss(v)).max(),
    )
    return posture(best) if np.abs(miss(best)).max() <= 1e-6 else None


def main() -> None:
    print("agent  load  shoulder  ankle  elbow  shoulder r  comfort (joint)  COP inside")
    for spec, load in CASES:
        fig = build_figure(agent_from_spec(spec), "sagittal")
        stature = float(np.asarray(fig.landmarks["vertex"])[..., 2])
        names = fig.joint_names
        for sh in SHOULDER_DEG:
            q = reach_posture(fig, GOAL * stature, sh)
            if q is None:
                print(f"{spec:5s} {load:4.0f} N  {sh:5d}°  (the grip does not reach the goal)")
                continue
            c = condition(fig, q, load, comfort_level=0.5, stress_lock=0.9, effectors=("grip",))
            worst = names[int(np.argmax(c.ratio))]
            ankle, elbow = np.degrees(q[[0, names.index("elbow")]])
            print(
                f"{spec:5s} {load:4.0f} N  {sh:5d}°  {ankle:5.1f}°  {elbow:5.1f}°"
                f"  {c.ratio[names.index('shoulder')]:10.2f}  {c.comfort:5.2f} ({worst:8s})"
                f"  {100 * c.margin_m:6.1f} cm"
            )


if __name__ == "__main__":
    main()
