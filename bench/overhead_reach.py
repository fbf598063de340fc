"""What shoulder flexion at the overhead goal costs: the feasibility of issue 14's 120°.

The shelf lifts end at the box corner 0.25 of stature in front of the ankle and 0.06 above
the vertex (data/tasks/lift-*-shelf*.toml). With the trunk and legs upright (knee, hip and
lumbar spine at 0), the hand on that goal and the wrist straight, each shoulder flexion fixes
the rest: the elbow angle and the whole-body lean at the ankle that put the hand there. For
each agent, load and shoulder angle this prints those two angles, the shoulder's ratio
|τ|/τmax, the comfort (the highest ratio, and its joint) and how far the centre of pressure
(the centre of mass moved by the load) lies inside the feet, from the condition monitor
(static, the segments' weight and the load in one hand).

Leaning the whole body back is one way to a higher shoulder angle; leaning the trunk
forward is the other: the shoulder comes forward under the goal, so the elbow bends and the
arm rises relative to the trunk. The second table searches the whole posture (SLSQP) for
the least strained one, the highest ratio over the joints, with the hand on the goal, the
centre of pressure inside the functional base of support (``PlannerOptions.balance_reserve``)
and the body in a natural envelope (trunk within 10° behind and 15° in front of vertical,
knee ≤ 10°, hip −15 to 30°, lumbar spine within ±20°, wrist within ±30°), once with the
shoulder free and once with it at 120° or more.

Run ``python bench/overhead_reach.py``.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import fsolve, minimize

from sass import agent_from_spec
from sgm.figure import build_figure
from sgm.kinematics import forward_kinematics, point_position
from sgm.planner import PlannerOptions
from sgm.planner.monitor import condition

GOAL = np.array([0.25, 1.06])  # fractions of stature (lift-top-shelf.toml)
CASES = (("M50", 10.0), ("M50", 30.0), ("F50", 10.0), ("F50", 30.0))
SHOULDER_DEG = (105, 110, 115, 120, 125)
#: The natural envelope of the search [deg]: (low, high) per joint, and the trunk's lean.
ENVELOPE = {"knee": (0, 10), "hip": (-15, 30), "lumbar": (-20, 20), "wrist": (-30, 30)}
LEAN_DEG = (-10.0, 15.0)
#: The shipped shelf lifts' loads [N]: bottom, middle and top shelf.
LOADS = (10.0, 20.0, 30.0)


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


def least_strained(fig, goal: np.ndarray, load: float, shoulder_min_deg: float = 0.0):
    """The least strained posture [rad] (n,) with the grip (both grips' mean) on ``goal``
    (x, z) [m] under ``load`` [N], balance kept with the planner's reserve, within
    :data:`ENVELOPE`, the trunk lean within :data:`LEAN_DEG` and the shoulder at
    ``shoulder_min_deg`` or more; paired joints of two hands move together. Returns the
    posture and its condition, or None when the search fails."""
    names, body = fig.joint_names, fig.body
    sides = [n.removesuffix("_r").removesuffix("_l") for n in names]
    free = list(dict.fromkeys(sides))  # one variable per joint of a side
    pick = np.array([free.index(n) for n in sides])
    first = [sides.index(n) for n in free]
    lo, hi = body.lower[first].copy(), body.upper[first].copy()
    for j, (a, b) in ENVELOPE.items():
        k = free.index(j)
        lo[k], hi[k] = max(lo[k], np.radians(a)), min(hi[k], np.radians(b))
    heel, toe = np.asarray(fig.support_x, dtype=float)[:2]
    reserve = PlannerOptions().balance_reserve * 0.5 * (toe - heel)
    hip, shoulder = names.index("hip"), free.index("shoulder")

    def cond(v):
        return condition(fig, v[pick], load, comfort_level=0.5, stress_lock=0.9,
                         effectors=fig.end_effectors, with_jacobian=False)  # fmt: skip

    def lean(v):
        top = point_position(body, v[pick], "upper_trunk")
        d = top - forward_kinematics(body, v[pick]).p[hip]
        return np.degrees(np.arctan2(d[0], d[2]))

    def grip(v):
        return np.mean([point_position(body, v[pick], e) for e in fig.end_effectors], axis=0)

    cons = [
        {"type": "eq", "fun": lambda x: grip(x[:-1])[[0, 2]] - goal},
        {"type": "ineq", "fun": lambda x: x[shoulder] - np.radians(shoulder_min_deg)},
        {"type": "ineq", "fun": lambda x: lean(x[:-1]) - LEAN_DEG[0]},
        {"type": "ineq", "fun": lambda x: LEAN_DEG[1] - lean(x[:-1])},
        {"type": "ineq", "fun": lambda x: cond(x[:-1]).margin_m - reserve},
        {"type": "ineq", "fun": lambda x: x[-1] - cond(x[:-1]).ratio},  # x[-1] ≥ every ratio
    ]
    best = None
    for start in ([0, 0, 0, 0, 110, 70, 0], [3, 5, 10, 5, 122, 15, 0], [8, 0, 15, 0, 130, 20, 0]):
        v0 = np.clip(np.radians(start), lo, hi)
        res = minimize(lambda x: x[-1], np.r_[v0, cond(v0).comfort], method="SLSQP",
                       bounds=[*zip(lo, hi, strict=True), (0.0, 5.0)], constraints=cons,
                       options={"maxiter": 300})  # fmt: skip
        if res.success and (best is None or res.x[-1] < best.x[-1]):
            best = res
    if best is None:
        return None
    v = best.x[:-1]
    return v[pick], cond(v), lean(v)


def search_table() -> None:
    """The least strained posture on the goal, shoulder free and at ≥ 120°, per agent, hands
    and shelf load."""
    print("\nleast strained posture on the goal (natural envelope, balance reserve kept):")
    print("agent  hands  load   shoulder free: comfort  shoulder      >= 120: comfort (joint)"
          "  lean  shoulder  elbow")  # fmt: skip
    for spec in ("M50", "F50"):
        for figure, hands in (("sagittal", 1), ("sagittal-two-hands", 2)):
            fig = build_figure(agent_from_spec(spec), figure)
            stature = float(np.asarray(fig.landmarks["vertex"])[..., 2])
            names = fig.joint_names
            i_sh, i_el = names.index(names[4]), names.index(names[5])
            for load in LOADS:
                found = [least_strained(fig, GOAL * stature, load, s) for s in (0.0, 120.0)]
                if any(f is None for f in found):
                    print(f"{spec:5s}  {hands}      {load:4.0f} N  (the search failed)")
                    continue
                (q0, c0, _), (q1, c1, lean1) = found
                worst = names[int(np.argmax(c1.ratio))]
                print(
                    f"{spec:5s}  {hands}      {load:4.0f} N  {c0.comfort:20.2f}  "
                    f"{np.degrees(q0[i_sh]):6.0f}°  {c1.comfort:18.2f} ({worst:10s})"
                    f"  {lean1:4.0f}°  {np.degrees(q1[i_sh]):6.0f}°  {np.degrees(q1[i_el]):5.0f}°"
                )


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
    search_table()


if __name__ == "__main__":
    main()
