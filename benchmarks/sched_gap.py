"""Gap of every scheduling policy to the known optimum, and time per instance.

    python benchmarks/sched_gap.py                 # everything (a few minutes on 2 cores)
    python benchmarks/sched_gap.py --only jssp stg --time-limit 10
    python benchmarks/sched_gap.py --only random --seeds 2
    python benchmarks/sched_gap.py --only scale --tasks 100000

Sections:
* `jssp`   — ft06, la01–la05 (../shared/benchmarks/jssp, optimum.csv);
* `stg`    — the 20 STG graphs on 2, 4 and 8 identical robots (a pool, `robot: any`);
             where optimum.csv gives only [lower, upper], the gap is to the lower end;
* `random` — random job shops of the la06–la40 / ft10 / ft20 sizes (durations 1..99
             uniform, machines in random order), against CP-SAT's best schedule within the
             time limit (an upper bound on the optimum, so the gap is an under-estimate)
             and its proven lower bound;
* `scale`  — one long random plan: online vs critical-path, cost of the run.
"""

from __future__ import annotations

import argparse
import csv
import random
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from osdag.files.importers import jssp_plan, stg_plan  # noqa: E402
from osdag.model import Task, toy_plan  # noqa: E402
from osdag.policies import make_policy  # noqa: E402
from osdag.policies.bounds import best_bound, random_job_shop  # noqa: E402
from osdag.run.sim import simulate  # noqa: E402

SHARED = ROOT.parent / "shared" / "benchmarks"
POLICIES = ("online", "fixed", "critical-path", "rollout", "optimal")


def run(plan, name, time_limit):
    pol = make_policy(name, time_limit=time_limit)
    t0 = time.perf_counter()
    s = simulate(plan, pol)  # optimal adds its proven bound to s.extra
    secs = time.perf_counter() - t0
    assert s.complete, (plan.name, name, s.blocked[:3])
    return s, secs, getattr(pol, "decisions", 0)


def table(title, results, policies):
    """results: list of (instance, reference, {policy: (makespan, secs)})."""
    print(f"\n## {title}\n")
    print(f"| policy | mean gap | worst gap | optimum reached | mean time/instance (s) | max time (s) |")
    print("|---|---:|---:|---:|---:|---:|")
    for p in policies:
        gaps = [(r[p][0] - ref) / ref for _, ref, r in results]
        secs = [r[p][1] for _, _, r in results]
        hit = sum(1 for _, ref, r in results if r[p][0] <= ref + 1e-9)
        print(f"| {p} | {100 * statistics.fmean(gaps):.1f}% | {100 * max(gaps):.1f}% | "
              f"{hit}/{len(results)} | {statistics.fmean(secs):.3f} | {max(secs):.3f} |")


def jssp(args):
    opt = {r["problem"]: float(r["optimum"]) for r in csv.DictReader(open(SHARED / "jssp" / "optimum.csv"))}
    results = []
    print("\n| instance | optimum | " + " | ".join(POLICIES) + " | optimal proven | CP-SAT s |")
    print("|---|---:|" + "---:|" * len(POLICIES) + "---|---:|")
    for f in sorted(opt):
        plan = jssp_plan(SHARED / "jssp" / f)
        r, proven = {}, None
        for p in POLICIES:
            s, secs, _ = run(plan, p, args.time_limit)
            r[p] = (s.makespan, secs)
            if p == "optimal":
                proven = s.extra.get("optimal")
        results.append((f, opt[f], r))
        print(f"| {f} | {opt[f]:g} | " + " | ".join(f"{r[p][0]:g}" for p in POLICIES)
              + f" | {proven} | {r['optimal'][1]:.2f} |", flush=True)
    table("job shop: ft06, la01–la05 (gap to the known optimum)", results, POLICIES)


def stg(args):
    rows = list(csv.reader(open(SHARED / "stg" / "optimum.csv")))[1:]
    by_m: dict[int, list] = {}
    for row in rows:
        f, m = row[0], int(row[1])
        ref = float(row[2])  # optimum, or the lower end of [lower, upper]
        plan = stg_plan(SHARED / "stg" / f, m)
        r = {}
        for p in POLICIES:
            s, secs, _ = run(plan, p, args.time_limit)
            r[p] = (s.makespan, secs)
        by_m.setdefault(m, []).append((f, ref, r))
        print(f"  {f} m={m}: ref {ref:g}, " + ", ".join(f"{p} {r[p][0]:g}" for p in POLICIES), flush=True)
    for m, res in sorted(by_m.items()):
        table(f"STG 50-task graphs, {m} identical robots (gap to the known optimum)", res, POLICIES)


SIZES = [(10, 5, "la01-05"), (15, 5, "la06-10"), (20, 5, "la11-15, ft20"), (10, 10, "la16-20, ft10"),
         (15, 10, "la21-25"), (20, 10, "la26-30"), (30, 10, "la31-35"), (15, 15, "la36-40")]


def random_section(args):
    pols = ("online", "critical-path", "rollout")
    print(f"\n## random job shops of the Lawrence / Fisher-Thompson sizes "
          f"(reference: CP-SAT best in {args.time_limit:g} s; LB: its proven bound)\n")
    print("| size (as) | seed | CP-SAT best | LB | " + " | ".join(pols)
          + " | rollout ms/decision |")
    print("|---|---:|---:|---:|" + "---:|" * len(pols) + "---:|")
    results = []
    for n, m, like in SIZES:
        for seed in range(args.seeds):
            plan = random_job_shop(n, m, seed)
            s, secs, _ = run(plan, "optimal", args.time_limit)
            ub, lb = s.makespan, s.extra["lower_bound"]
            r = {"optimal": (ub, secs)}
            ms_dec = 0.0
            for p in pols:
                ss, sec, dec = run(plan, p, None)
                r[p] = (ss.makespan, sec)
                if p == "rollout":
                    ms_dec = 1000 * sec / max(dec, 1)
            results.append((plan.name, ub, r))
            print(f"| {n}x{m} ({like}) | {seed} | {ub:g} | {lb:g} | "
                  + " | ".join(f"{r[p][0]:g} ({100 * (r[p][0] - ub) / ub:+.1f}%)" for p in pols)
                  + f" | {ms_dec:.2f} |", flush=True)
    table("random job shops (gap to CP-SAT's best schedule)", results, pols + ("optimal",))


def scale(args):
    n = args.tasks
    rng = random.Random(0)
    robots = 20
    tasks = []
    for i in range(1, n + 1):
        deps = tuple(sorted({rng.randint(max(1, i - 200), i - 1) for _ in range(2)})) if i > 1 else ()
        tasks.append(Task(i, f"r{rng.randint(1, robots)}", "work", f"o{i}", None, deps,
                          float(rng.randint(1, 9))))
    plan = toy_plan(tasks, robots, "scale")
    print(f"\n## scale: {n} tasks, {robots} robots, ~2 dependencies each\n")
    print("| policy | makespan | seconds | × online |\n|---|---:|---:|---:|")
    base = None
    for p in ("online", "critical-path"):
        t0 = time.perf_counter()
        s = simulate(plan, p)
        secs = time.perf_counter() - t0
        base = base or secs
        print(f"| {p} | {s.makespan:g} | {secs:.2f} | {secs / base:.2f} |", flush=True)
    print(f"\n(best lower bound {best_bound(plan):g})")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", nargs="*", default=["jssp", "stg", "random", "scale"])
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--tasks", type=int, default=100_000)
    args = ap.parse_args()
    for sec in args.only:
        {"jssp": jssp, "stg": stg, "random": random_section, "scale": scale}[sec](args)


if __name__ == "__main__":
    main()
