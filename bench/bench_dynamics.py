"""Batched vs looped dynamics timings, measured side by side in one run.

Run from the repository root::

    python bench/bench_dynamics.py [--n 1000] [--repeat 5]

For each function: one batched call over N configurations, a Python loop over the same N
single calls, and (if importable) a loop over pinocchio's C++ implementation. Times are the
best of ``--repeat`` runs.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from sgm.dynamics import gravity_torques, inverse_dynamics, mass_matrix
from sgm.export import to_urdf

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))  # the body builders
from _chains import random_q, random_tree


def best_time(run: Callable[[], object], repeat: int) -> float:
    """Fastest of ``repeat`` wall-clock runs [s]."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def pinocchio_loops(body, q, qdot, qddot) -> dict[str, Callable[[], object]] | None:
    """Loops over pinocchio calls on the same configurations, or None without pinocchio."""
    try:
        import pinocchio as pin
    except ImportError:
        return None
    model = pin.buildModelFromXML(to_urdf(body))
    data = model.createData()
    order = np.array([model.joints[model.getJointId(name)].idx_q for name in body.names])
    pq, pv, pa = (np.zeros((len(q), model.nq)) for _ in range(3))
    pq[:, order], pv[:, order], pa[:, order] = q, qdot, qddot
    zero = np.zeros(model.nv)
    return {
        "inverse_dynamics": lambda: [
            pin.rnea(model, data, *x) for x in zip(pq, pv, pa, strict=True)
        ],
        "gravity_torques": lambda: [pin.rnea(model, data, x, zero, zero) for x in pq],
        "mass_matrix": lambda: [pin.crba(model, data, x) for x in pq],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1000, help="number of configurations")
    parser.add_argument("--repeat", type=int, default=5, help="runs per timing (best kept)")
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    body = random_tree(rng)
    q = random_q(rng, body, (args.n,))
    qdot, qddot = rng.normal(size=(2, args.n, body.n_dof))
    ours = {
        "inverse_dynamics": (
            lambda: inverse_dynamics(body, q, qdot, qddot),
            lambda: [inverse_dynamics(body, *x) for x in zip(q, qdot, qddot, strict=True)],
        ),
        "gravity_torques": (
            lambda: gravity_torques(body, q),
            lambda: [gravity_torques(body, x) for x in q],
        ),
        "mass_matrix": (
            lambda: mass_matrix(body, q),
            lambda: [mass_matrix(body, x) for x in q],
        ),
    }
    theirs = pinocchio_loops(body, q, qdot, qddot)
    print(f"body: {body.n_dof}-DOF tree, N = {args.n}, best of {args.repeat}")
    for name, (batched, looped) in ours.items():
        t_batch, t_loop = best_time(batched, args.repeat), best_time(looped, args.repeat)
        line = (
            f"{name:<17} batched {args.n}: {1e3 * t_batch:.1f} ms   "
            f"looped: {1e3 * t_loop:.0f} ms   ratio {t_loop / t_batch:.0f}x"
        )
        if theirs is not None:
            t_pin = best_time(theirs[name], args.repeat)
            line += f"   pinocchio loop: {1e3 * t_pin:.1f} ms"
            line += f"   batched/pinocchio {t_batch / t_pin:.1f}x"
        print(line)


if __name__ == "__main__":
    main()
