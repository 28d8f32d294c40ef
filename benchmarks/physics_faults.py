"""Fault recovery in physics: how often a run finishes when grasps fail.

For each scenario and seed, `execute(plan, seed=S, faults=P)` (each pick attempt's hand
opens mid-lift with probability P; `--drops Q` also lets each place/handoff attempt drop
its object as the carry begins). A run *finishes* when every task is done and the
scene's goal holds in the final physics poses. A *false done* is a task reported done
that physics contradicts at the end: the last task that moved an object was a place
reported done but the object is not in its destination, or the run reports success
while a goal is unmet. Target (issue 5): finished >= 95% at P = 0.2, false done = 0.

The runs go through the sweep engine (`osdag.sweep.backends`): in this process, or with
`--workers N` on N local processes (each run a function of its plan and seed; `wall s`
is then the sum of the runs' own wall times).

Run: python benchmarks/physics_faults.py [--seeds 20] [--faults 0.2] [--drops 0] [--workers 1] [plans...]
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


def fault_run(context: dict, row: dict) -> dict:
    """One run of the table (a sweep job): did it finish, its retries, recoveries, false dones."""
    plan = load_plan(row["plan"])
    t0 = time.perf_counter()
    res = execute(plan, seed=row["seed"], faults=context["faults"], drops=context["drops"])
    outs = res.outcomes
    return {"success": res.success, "retries": sum(max(0, o["attempts"] - 1) for o in outs),
            "recoveries": sum(len(o.get("recoveries", [])) for o in outs), "false": false_dones(plan, res),
            "wall": time.perf_counter() - t0}


def main() -> None:
    from osdag.sweep.backends import local

    ap = argparse.ArgumentParser()
    ap.add_argument("plans", nargs="*")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--faults", type=float, default=0.2)
    ap.add_argument("--drops", type=float, default=0.0)
    ap.add_argument("--workers", type=int, default=1)
    a = ap.parse_args()
    paths = a.plans or sorted(str(p) for p in (Path(__file__).resolve().parents[1] / "plans").glob("task*.yaml"))
    print(f"faults P = {a.faults}, drops Q = {a.drops}, seeds 0..{a.seeds - 1}")
    print(f"{'plan':<28} {'runs':>4} {'finished':>8} {'retries':>7} {'recov.':>6} {'false done':>10} {'wall s':>6}  failed seeds")
    rows = [{"row": i * a.seeds + seed, "plan": path, "seed": seed} for i, path in enumerate(paths)
            for seed in range(a.seeds)]
    backend = local(a.workers)
    got: dict[int, dict] = {}
    want = 0  # print each plan's line as soon as its runs are in
    t0 = time.perf_counter()
    for i, o in backend.map(fault_run, {"faults": a.faults, "drops": a.drops}, rows, slow=True):
        if "error" in o:
            raise SystemExit(f"{rows[i]['plan']} seed {rows[i]['seed']}: {o['error']}")
        got[i] = o["result"]
        while want < len(paths) and all(want * a.seeds + s in got for s in range(a.seeds)):
            res = [got[want * a.seeds + s] for s in range(a.seeds)]
            name = load_plan(paths[want]).name
            fin = sum(r["success"] for r in res)
            print(f"{name:<28} {a.seeds:>4} {100.0 * fin / a.seeds:7.0f}% "
                  f"{statistics.mean(r['retries'] for r in res):7.2f} {sum(r['recoveries'] for r in res):>6} "
                  f"{sum(r['false'] for r in res):>10} {sum(r['wall'] for r in res):6.1f}  "
                  f"{[s for s, r in enumerate(res) if not r['success']]}", flush=True)
            want += 1
    backend.close()
    if a.workers > 1:
        print(f"{len(rows)} runs on {a.workers} workers in {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
