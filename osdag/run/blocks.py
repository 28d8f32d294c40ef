"""A Monte Carlo in blocks of runs on the sweep engine's pool, with `monte_carlo`'s draws.

`monte_carlo` draws every run from one stream (`osdag.run.sim.streams`): run i starts
where run i-1's draws ended. To run blocks of runs side by side, each block is given
the stream as it is *predicted* to be at its first run — a noisy run starts each task
once and draws one normal per start, so run i starts after i × (tasks) draws, found
by drawing them here, which takes microseconds a run — and it reports the stream as
its runs left it. Blocks are taken in order: a block whose predicted start is not the
stream as the block before it really left it (a run whose task failed for good, so
drew less; a retried fault, which draws more) is run again, here, from the real state.
So the result is `monte_carlo`'s, number for number, whatever the workers did; a
prediction that fails costs time, never a different answer. Runs with faults draw
both streams by their retries, which no prediction knows: they run here, in one block.

The blocks go out through `osdag.sweep.backends.Pool` (contiguous chunks, workers that
ignore Ctrl-C and end with the pool) — the engine `osdag sweep` uses.
"""

from __future__ import annotations

import math
from typing import Any, Callable

from osdag.model import Plan

#: runs per block at least (a block is one task for a worker: fewer, larger ones keep
#: the per-run overhead down)
MIN_BLOCK = 25


def block_job(context: dict, row: dict) -> dict:
    """One block (a worker's task): `row["count"]` runs from the streams' states
    `row["state"]`; the runs' makespans, finishes, failed attempts and the streams'
    states after them."""
    from osdag.run.sim import noisy_hooks, noisy_runs, streams

    c = context
    rngs = streams(c["seed"])
    for r, st in zip(rngs, row["state"]):
        r.setstate(st)
    hooks = noisy_hooks(c["plan"], c["noise_pct"], c["seed"], faults=c["faults"], max_retries=c["max_retries"],
                        fault_cost=c["fault_cost"], durations=c["durations"], rngs=rngs)
    spans, finished, faulted = noisy_runs(c["plan"], c["policy"], hooks, row["count"], durations=c["durations"])
    return {"spans": spans, "finished": finished, "faulted": faulted, "end": tuple(r.getstate() for r in rngs)}


def predicted(seed: int, starts_per_run: int, counts: list[int]) -> list[tuple]:
    """The streams' states at each block's first run, if every run draws one normal per
    task start (`starts_per_run`) and no fault.

    >>> import random
    >>> from osdag.run.sim import streams
    >>> s = predicted(7, 3, [2, 2])
    >>> r = streams(7)[0]
    >>> for _ in range(6): _ = r.gauss(0.0, 0.5)   # 2 runs × 3 starts, any σ
    >>> s[1][0] == r.getstate() and s[0][0] == streams(7)[0].getstate()
    True
    """
    from osdag.run.sim import streams

    noise, faults = streams(seed)
    out = []
    for n in counts:
        out.append((noise.getstate(), faults.getstate()))
        for _ in range(n * starts_per_run):
            noise.gauss(0.0, 1.0)  # the state after a gauss draw does not depend on μ, σ
    return out


def block_runs(plan: Plan, policy: Any, *, noise_pct: float | str, runs: int, seed: int,
               progress: Callable[[int], None] | None, faults: float, max_retries: int, fault_cost: float,
               durations: Any, workers: int) -> tuple[list, list, int, int]:
    """`monte_carlo`'s runs (makespans, finished, failed attempts) on `workers`
    processes, and how many blocks had to run again here (a wrong prediction)."""
    from osdag.run.sim import noisy_hooks, noisy_runs
    from osdag.sweep.backends import Pool

    context = {"plan": plan, "policy": policy, "noise_pct": noise_pct, "seed": seed, "faults": faults,
               "max_retries": max_retries, "fault_cost": fault_cost, "durations": durations}
    nblocks = 1 if faults else max(1, min(workers * 8, runs // MIN_BLOCK))
    if nblocks == 1:  # nothing to share out
        hooks = noisy_hooks(plan, noise_pct, seed, faults=faults, max_retries=max_retries, fault_cost=fault_cost,
                            durations=durations)
        return (*noisy_runs(plan, policy, hooks, runs, durations=durations, progress=progress), 0)
    size = math.ceil(runs / nblocks)
    counts = [min(size, runs - i) for i in range(0, runs, size)]
    states = predicted(seed, len(plan.tasks), counts)
    rows = [{"row": k, "count": n, "state": st} for k, (n, st) in enumerate(zip(counts, states))]
    got: dict[int, dict] = {}
    pool = Pool(workers)
    done = 0
    try:
        for k, outcome in pool.map(block_job, context, rows):
            got[k] = outcome
            done += counts[k]
            if progress:
                progress(done)
    finally:
        pool.close()
    spans: list = []
    finished: list = []
    faulted = again = 0
    real = states[0]
    for k, row in enumerate(rows):
        res = got[k].get("result")
        if res is None or row["state"] != real:  # a wrong prediction (or a failed block): run it here
            res = block_job(context, dict(row, state=real))
            again += 1
        spans += res["spans"]
        finished += res["finished"]
        faulted += res["faulted"]
        real = res["end"]
    return spans, finished, faulted, again
