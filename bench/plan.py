"""How fast is the planner? One ``lift-middle-shelf`` plan for M50 at 20 N.

Prints the median planning time over repeated runs, the simulated duration of the motion,
and their ratio (the real-time factor: > 1 means the plan is computed faster than the
motion lasts), then the same for a batch of 100 sampled agents planned in lockstep against
100 single plans' estimated cost. The paper's planner took under 10 s per path in 1990.

Run ``python bench/plan.py``.
"""

from __future__ import annotations

import statistics
import time

from sass import agent_from_spec, sample_population
from sgm.planner import load_task, plan


def timed(fn, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    task = load_task("lift-middle-shelf")
    m50 = agent_from_spec("M50")
    plan(task, m50, load_N=20.0)  # warm the caches (workbooks, imports)
    t_one, r = timed(lambda: plan(task, m50, load_N=20.0), 5)
    s = r.summary().iloc[0]
    print(
        f"one plan, M50, lift-middle-shelf, 20 N: {s['status']} in {s['steps']} steps "
        f"({s['mode']})"
    )
    print(f"  planning time (median of 5): {1e3 * t_one:8.1f} ms")
    print(f"  simulated duration:          {1e3 * s['duration_s']:8.1f} ms")
    pop = sample_population(100, seed=1, sexes=("M",))
    t_batch, rb = timed(lambda: plan(task, pop, load_N=20.0), 1)
    per_member = t_batch / len(pop)
    print(
        f"batch of {len(pop)} sampled men in lockstep: {t_batch:6.2f} s "
        f"({1e3 * per_member:.1f} ms per member, {int((rb.status == 'reached').sum())} reached)"
    )
    print(f"batched vs single plan, per member: {t_one / per_member:5.2f}x")
    print(f"real-time factor (duration / planning time): {s['duration_s'] / t_one:6.2f}x")


if __name__ == "__main__":
    main()
