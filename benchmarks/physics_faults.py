"""Fault recovery in physics: how often a run finishes when grasps fail.

For each scenario and seed, `execute(plan, seed=S, faults=P)` (each pick attempt's hand
opens mid-lift with probability P; `--drops Q` also lets each place/handoff attempt drop
its object as the carry begins). A run *finishes* when every task is done and the
scene's goal holds in the final physics poses. A *false done* is a task reported done
that physics contradicts at the end: the last task that moved an object was a place
reported done but the object is not in its destination, or the run reports success
while a goal is unmet. Target (issue 5): finished >= 95% at P = 0.2, false done = 0.

Run: python benchmarks/physics_faults.py [--seeds 20] [--faults 0.2] [--drops 0] [plans...]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from osdag.files.load import load_plan
from osdag.physics.execute import execute


def false_dones(plan, res) -> int:
    """Tasks reported done that the final physics state contradicts."""
    w, s = res.world, res.schedule
    outs = {o["id"]: o for o in s.extra["outcomes"]}
    last: dict[str, object] = {}
    rows = s.by_id()
    for t in sorted((t for t in plan.tasks if t.id in rows), key=lambda t: (rows[t.id].end, t.id)):
        if outs.get(t.id, {}).get("status") == "done":
            last[t.object] = t
    bad = 0
    for obj, t in last.items():
        if t.action == "place" and t.destination in w.bodies and not w.rests_in(obj, t.destination):
            bad += 1
    if s.extra["success"] and (s.unmet_goals or not s.complete):
        bad += 1
    return bad


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("plans", nargs="*")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--faults", type=float, default=0.2)
    ap.add_argument("--drops", type=float, default=0.0)
    a = ap.parse_args()
    paths = a.plans or sorted(str(p) for p in (Path(__file__).resolve().parents[1] / "plans").glob("task*.yaml"))
    print(f"faults P = {a.faults}, drops Q = {a.drops}, seeds 0..{a.seeds - 1}")
    print(f"{'plan':<28} {'runs':>4} {'finished':>8} {'retries':>7} {'recov.':>6} {'false done':>10} {'wall s':>6}  failed seeds")
    for path in paths:
        plan = load_plan(path)
        fin, retries, recs, false, bad_seeds = 0, [], 0, 0, []
        t0 = time.perf_counter()
        for seed in range(a.seeds):
            res = execute(plan, seed=seed, faults=a.faults, drops=a.drops)
            outs = res.outcomes
            fin += res.success
            if not res.success:
                bad_seeds.append(seed)
            retries.append(sum(max(0, o["attempts"] - 1) for o in outs))
            recs += sum(len(o.get("recoveries", [])) for o in outs)
            false += false_dones(plan, res)
        wall = time.perf_counter() - t0
        print(f"{plan.name:<28} {a.seeds:>4} {100.0 * fin / a.seeds:7.0f}% {statistics.mean(retries):7.2f} "
              f"{recs:>6} {false:>10} {wall:6.1f}  {bad_seeds}", flush=True)


if __name__ == "__main__":
    main()
