"""Benchmark: one batched tau_max call over a population vs a Python loop over its members.

Run ``python bench/bench_strength.py``. Prints times measured side by side in one run and their
ratio; it is not a test.
"""

from __future__ import annotations

import time
import warnings

import numpy as np

from sass import RangeWarning, load_database, sample_population


def best(fn, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main(n: int = 1000) -> None:
    db = load_database()
    pop = sample_population(n, seed=0, sexes=("M", "F"), ages=("18-25", "55-65", ">65"), db=db)
    lo = np.array([db.rom[d][0] for d in db.dofs])
    hi = np.array([db.rom[d][1] for d in db.dofs])
    q = np.random.default_rng(1).uniform(lo, hi, (n, len(db.dofs)))
    members = [pop[i] for i in range(n)]
    warnings.simplefilter("ignore", RangeWarning)
    for dof, direction in (("knee", "flexion"), ("elbow", "flexion"), ("wrist", "extension")):
        batched = best(lambda dof=dof, d=direction: pop.tau_max(dof, d, q))
        looped = best(
            lambda dof=dof, d=direction: [m.tau_max(dof, d, q[i]) for i, m in enumerate(members)],
            repeat=1,
        )
        print(
            f"tau_max {dof:>6} {direction:<9} batched {n}: {1e3 * batched:7.2f} ms   "
            f"looped: {1e3 * looped:8.1f} ms   ratio {looped / batched:6.0f}x"
        )


if __name__ == "__main__":
    main()
