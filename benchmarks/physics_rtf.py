"""Real-time factor of physics execution: simulated seconds per wall second, per scenario.

Each plan runs `--repeats` times (the machine is shared: report the best and the
median); the world is built outside the timed part (its build time is shown apart).
Target (issue 5): >= 20x real time with three arms (task2).

Run: python benchmarks/physics_rtf.py [--repeats 3] [plans/task*.yaml]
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


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("plans", nargs="*")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    paths = a.plans or sorted(str(p) for p in (Path(__file__).resolve().parents[1] / "plans").glob("task*.yaml"))
    print(f"physics step {TIMESTEP * 1000:.1f} ms, control tick {TIMESTEP * CONTROL_EVERY * 1000:.1f} ms, "
          f"{a.repeats} repeats")
    print(f"{'plan':<28} {'robots':>6} {'tasks':>5} {'sim s':>7} {'build s':>7} {'wall s':>6} "
          f"{'RTF best':>8} {'RTF med':>7}  success")
    for path in paths:
        plan = load_plan(path)
        rtfs, walls, builds = [], [], []
        for _ in range(a.repeats):
            t0 = time.perf_counter()
            world = build(plan.scene)
            t1 = time.perf_counter()
            s = execute(plan, world=world)
            t2 = time.perf_counter()
            builds.append(t1 - t0)
            walls.append(t2 - t1)
            rtfs.append(s.makespan / (t2 - t1))
        print(f"{plan.name:<28} {len(plan.scene.robots):>6} {len(plan.tasks):>5} {s.makespan:7.2f} "
              f"{min(builds):7.2f} {min(walls):6.2f} {max(rtfs):8.1f} {statistics.median(rtfs):7.1f}  "
              f"{s.success}", flush=True)


if __name__ == "__main__":
    main()
