"""Real-time factor of physics execution: simulated seconds per wall second, per scenario.

Each plan runs `--repeats` times (the machine is shared: report the best and the
median); the world is built outside the timed part (its build time is shown apart).
Target (issue 5): >= 20x real time with three arms (task2).

Run: python benchmarks/physics_rtf.py [--repeats 3] [--workers 1] [plans/task*.yaml]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from osdag.files.load import load_plan
from osdag.physics.execute import execute
from osdag.physics.build import build
from osdag.physics.world import CONTROL_EVERY, TIMESTEP
from osdag.sweep.backends import local


def timed_run(context: dict, row: dict) -> dict:
    """One timed run (a sweep job): the world's build, then the run, each timed apart."""
    plan = context["plans"][row["plan"]]
    t0 = time.perf_counter()
    world = build(plan.scene)
    t1 = time.perf_counter()
    s = execute(plan, world=world)
    t2 = time.perf_counter()
    return {"build": t1 - t0, "wall": t2 - t1, "makespan": s.makespan, "success": s.success}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("plans", nargs="*")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--workers", type=int, default=1, help="runs on this many local processes (the sweep "
                    "engine's pool): each run is timed in its own process, so use no more than idle cores")
    a = ap.parse_args()
    paths = a.plans or sorted(str(p) for p in (Path(__file__).resolve().parents[1] / "plans").glob("task*.yaml"))
    print(f"physics step {TIMESTEP * 1000:.1f} ms, control tick {TIMESTEP * CONTROL_EVERY * 1000:.1f} ms, "
          f"{a.repeats} repeats")
    print(f"{'plan':<28} {'robots':>6} {'tasks':>5} {'sim s':>7} {'build s':>7} {'wall s':>6} "
          f"{'RTF best':>8} {'RTF med':>7}  success")
    plans = [load_plan(path) for path in paths]
    rows = [{"row": i * a.repeats + k, "plan": i} for i in range(len(plans)) for k in range(a.repeats)]
    got: dict[int, dict] = {}
    shown = 0
    backend = local(a.workers)
    try:
        for i, o in backend.map(timed_run, {"plans": plans}, rows, slow=True):
            if "error" in o:
                raise SystemExit(f"{paths[rows[i]['plan']]}: {o['error']}")
            got[i] = o["result"]
            while shown < len(plans) and all(shown * a.repeats + k in got for k in range(a.repeats)):
                plan, res = plans[shown], [got[shown * a.repeats + k] for k in range(a.repeats)]
                rtfs = [r["makespan"] / r["wall"] for r in res]
                print(f"{plan.name:<28} {len(plan.scene.robots):>6} {len(plan.tasks):>5} {res[-1]['makespan']:7.2f} "
                      f"{min(r['build'] for r in res):7.2f} {min(r['wall'] for r in res):6.2f} {max(rtfs):8.1f} "
                      f"{statistics.median(rtfs):7.1f}  {res[-1]['success']}", flush=True)
                shown += 1
    finally:
        backend.close()


if __name__ == "__main__":
    main()
