"""Calibration judged out of sample: does the dry run predict physics on plans left out?

Runs every shipped scenario plan and `--layouts N` perturbed layouts of each (objects
moved by up to `--shift` m, `osdag.physics.layouts.perturbed`; three arms in task2,
handoffs in task5, a drawer in task3) in physics, fault-free — a layout the reach check
of `osdag validate` refuses (an object, a set-down spot or a handle no arm reaches, by
IK) is listed and not run —
and takes the samples of every run that succeeds (`osdag.physics.calibrate.samples_of`).
Then, for each run:

* plan out: the models are fitted (`fit_models`: non-negative, terms only where they
  pay — carry, turn, lift, heading, fold — and, for pick/place/handoff, the share of
  the task spent over a work zone, so the dry run waits there as physics does) to the
  samples of every *other* run, and the dry run predicts this one;
* family out: fitted to the runs of the other four scenarios only (the held-out
  scenario's skills and destinations may be new: open/close exist only in task3,
  handoffs only in task5; a skill with no samples keeps its shipped model);
* per_metre only: plan out, but `base + per_metre·metres` alone (the old form of the
  terms; the zone windows are fitted as for plan out): do the new terms pay?
* uncalibrated: the shipped skill manifests (the control).

Errors are (predicted − physics) / physics. Target (issue 15): every held-out plan
within 10 %, mean within 5 %. Then the models fitted to all runs, with their samples
and spread, and the noise check: per scenario, the physics makespans over its layouts
against `simulate --noise calibrated` (400 runs) on the shipped layout. Last, the fault
check: each shipped plan run in physics with `--faults P` (`--faults`, default 0.2:
each pick attempt's hand opens mid-lift with that probability) for `--fault-seeds N`
seeds, against `simulate --noise calibrated --faults P` (400 runs; the models fitted,
as for the noise check, to the fault-free runs but the plan's own): the makespan
distributions, the injected faults per run, the dry run replaying each physics run's
own failures (the same attempts failing), and what a failed attempt costs in physics
against the same task's clean one (the dry run charges `--fault-cost`, osdag's FAULT_COST).

Run: python benchmarks/physics_calibration.py [--layouts 4] [--shift 0.05] [--policy online] [--workers 2]
     [--first-seed 1] [--faults 0.2] [--fault-seeds 5] [--first-fault-seed 0] [--fault-cost C]
     [--save-runs FILE | --load-runs FILE]
"""

from __future__ import annotations

import argparse
import pickle
import statistics
import time
from pathlib import Path

from osdag.errors import OsdagError
from osdag.files.load import load_plan
from osdag.physics.calibrate import (
    FEATURES, fit_models, fits_table, measured_run, models_of, predict, samples_of, with_models,
)
from osdag.physics.layouts import perturbed
from osdag.physics.reach import reach_problems
from osdag.run.sim import CALIBRATED, FAULT_COST, FAULT_RETRIES, monte_carlo, simulate
from osdag.sweep.backends import run_all


def pct(pred: float, real: float) -> float:
    return 100.0 * (pred - real) / real


def summary(label: str, errs: list[float]) -> str:
    a = [abs(e) for e in errs]
    return (f"{label:<16} mean |error| {statistics.fmean(a):5.1f}%   max |error| {max(a):5.1f}%   "
            f"within 10%: {sum(x <= 10.0 for x in a)}/{len(a)}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--layouts", type=int, default=4, help="perturbed layouts per scenario")
    ap.add_argument("--shift", type=float, default=0.05, help="largest object move (m)")
    ap.add_argument("--first-seed", type=int, default=1,
                    help="seed of the first perturbed layout (others follow): layouts nobody tuned on")
    ap.add_argument("--policy", default="online")
    ap.add_argument("--workers", type=int, default=1,
                    help="physics runs on this many local processes (the sweep engine's pool; the same runs)")
    ap.add_argument("--faults", type=float, default=0.2,
                    help="the fault check's probability that a pick attempt fails (0: no fault check)")
    ap.add_argument("--fault-seeds", type=int, default=5, help="the fault check's physics runs per plan")
    ap.add_argument("--first-fault-seed", type=int, default=0, help="the fault check's first seed")
    ap.add_argument("--fault-cost", type=float, default=FAULT_COST,
                    help="what the dry run charges a failed attempt, × its duration (to try another "
                         f"value than osdag's {FAULT_COST:g})")
    keep = ap.add_mutually_exclusive_group()
    keep.add_argument("--save-runs", type=Path, metavar="FILE",
                      help="also write the physics runs to FILE (a pickle) for --load-runs")
    keep.add_argument("--load-runs", type=Path, metavar="FILE",
                      help="take the physics runs from FILE (your own --save-runs, with the same "
                           "--layouts/--shift/--first-seed/--policy: a pickle runs code as it loads) "
                           "instead of running physics, to try a change to the fits; the samples' "
                           "features are those recorded then: a change to physics or to what the dry "
                           "run measures (`motion_of`) needs the runs made again")
    a = ap.parse_args()
    root = Path(__file__).resolve().parents[1] / "plans"
    t0 = time.perf_counter()
    key = (a.layouts, a.shift, a.first_seed, a.policy)
    fault_key = (a.faults, a.fault_seeds, a.policy) + ((a.first_fault_seed,) if a.first_fault_seed else ())
    if a.load_runs:
        try:
            with open(a.load_runs, "rb") as f:
                saved = pickle.load(f)
        except (OSError, pickle.UnpicklingError, EOFError) as e:
            raise SystemExit(f"{a.load_runs}: cannot read saved runs: {getattr(e, 'strerror', None) or e}")
        if not isinstance(saved, dict) or not {"key", "runs", "failed", "refused"} <= saved.keys():
            raise SystemExit(f"{a.load_runs}: not a file --save-runs wrote")
        if saved["key"] != key:
            raise SystemExit(f"{a.load_runs}: saved with --layouts/--shift/--first-seed/--policy "
                             f"{saved['key']}, not {key}")
        runs, failed, refused = saved["runs"], saved["failed"], saved["refused"]
        # runs saved before the fault check (or with other --faults/--fault-seeds) have none
        faulty = saved.get("fault_runs") if saved.get("fault_key") == fault_key else None
    else:
        runs, failed, refused = physics_runs(root, a)
        faulty = fault_runs(root, a) if a.faults > 0 else None
        if a.save_runs:
            with open(a.save_runs, "wb") as f:
                pickle.dump({"key": key, "runs": runs, "failed": failed, "refused": refused,
                             "fault_key": fault_key, "fault_runs": faulty}, f)
    report(runs, failed, refused, a, time.perf_counter() - t0)
    if a.faults > 0:
        print()
        fault_check(runs, faulty, a)


def physics_runs(root: Path, a):
    """Every shipped plan and its perturbed layouts in physics: (runs, failed, refused).
    The runs go through the sweep engine (`--workers`: on that many local processes)."""
    todo = []  # (family, plan)
    refused = []
    for path in sorted(root.glob("task*.yaml")):
        base = load_plan(path)
        for k in range(a.layouts + 1):
            p = base if k == 0 else perturbed(base, a.first_seed + k - 1, a.shift)
            if k and reach_problems(p):  # `osdag validate` would refuse it: no user runs it
                refused.append(p.name)
                continue
            todo.append((path.stem, p))
    got = run_all(measured_run, {"plans": [p for _f, p in todo], "policy": a.policy},
                  [{"row": i} for i in range(len(todo))], workers=a.workers)
    runs = []  # (family, plan, schedule)
    failed = []
    for i, (fam, p) in enumerate(todo):
        s = got[i]
        if s.extra.get("success"):
            runs.append((fam, p, s))
        else:
            failed.append(p.name)
    return runs, failed, refused


def fault_runs(root: Path, a) -> dict[str, list]:
    """Each shipped plan in physics with pick faults: {plan name: [schedule per seed]}."""
    seeds = list(range(a.first_fault_seed, a.first_fault_seed + a.fault_seeds))
    plans = [load_plan(path) for path in sorted(root.glob("task*.yaml"))]
    rows = [{"row": j * len(seeds) + n, "plan": j, "seed": k, "faults": a.faults}
            for j in range(len(plans)) for n, k in enumerate(seeds)]
    got = run_all(measured_run, {"plans": plans, "policy": a.policy}, rows, workers=a.workers)
    return {p.name: [got[j * len(seeds) + n] for n in range(len(seeds))] for j, p in enumerate(plans)}


def attempt_costs(schedules) -> list[float]:
    """Per pick that failed by an injected fault and then was done: its failed attempts'
    mean seconds over its clean attempt's (a retry starts as the failed attempt ends)."""
    out = []
    for s in schedules:
        rows = s.by_id()
        for o in s.extra["outcomes"]:
            fs = o.get("failures") or []
            if o.get("status") != "done" or not fs or not all(f["fault"] for f in fs) or o.get("recoveries"):
                continue
            ends = [rows[o["id"]].start] + [f["at"] for f in fs]
            failed = [b - a for a, b in zip(ends, ends[1:])]
            clean = rows[o["id"]].end - ends[-1]
            if clean > 0:
                out.append(statistics.fmean(failed) / clean)
    return out


def replayed(plan, sched, policy: str, cost: float = FAULT_COST) -> float:
    """The dry run's makespan of `plan` with the very attempts failing that failed in the
    physics run `sched` (each task's first k attempts, k its failures there), a failed
    attempt charged `cost` × its duration."""
    fails = {o["id"]: len(o.get("failures") or []) for o in sched.extra["outcomes"]}
    seen: dict[int, int] = {}

    def start(s):
        k = seen[s.task.id] = seen.get(s.task.id, 0) + 1
        return s.duration * (cost if k <= fails.get(s.task.id, 0) else 1.0)

    def outcome(s, _now):
        return "failed in physics" if seen[s.task.id] <= fails.get(s.task.id, 0) else None

    return simulate(plan, policy, perturb=start, outcome=outcome, max_retries=FAULT_RETRIES).makespan


def fault_check(runs, faulty, a) -> None:
    """Physics with pick faults against the dry run's calibrated Monte Carlo with the
    same faults (`simulate --noise calibrated --faults P`)."""
    print(f"fault check: each shipped plan in physics with --faults {a.faults:g}, seeds {a.first_fault_seed}.."
          f"{a.first_fault_seed + a.fault_seeds - 1}, a failed attempt charged {a.fault_cost:g}× in the dry run, "
          f"against simulate --noise calibrated --faults {a.faults:g} (400 runs, models fitted to the "
          "fault-free runs but the plan's own)")
    if faulty is None:
        print("  (the saved runs have no fault runs with these --faults/--fault-seeds: run physics again "
              "with --save-runs)")
        return
    samples = {p.name: samples_of(p, s) for _f, p, s in runs}
    print(f"  {'plan':<26} {'physics mean':>12} {'sd':>5} {'done':>5} {'faults/run':>10}   {'dry run mean':>12} "
          f"{'sd':>5} {'faults/run':>10} {'p5..p95':>15}  physics inside  replayed error")
    costs, inside_all, n_all, replay_errs = [], 0, 0, []
    for _f, plan, _s in runs:
        if "~" in plan.name or plan.name not in faulty:
            continue
        scheds = faulty[plan.name]
        costs += attempt_costs(scheds)
        others = [x for n, v in samples.items() if n != plan.name for x in v]
        model_plan = with_models(plan, models_of(fit_models(others)))
        try:
            d = _spans(model_plan, a.policy, faults=a.faults, fault_cost=a.fault_cost)
        except OsdagError as e:
            print(f"  {plan.name:<26} {e}")
            continue
        done = [s for s in scheds if s.extra.get("success")]
        phys = [s.makespan for s in done]
        errs = [pct(replayed(model_plan, s, a.policy, a.fault_cost), s.makespan) for s in done]
        replay_errs += errs
        # the injected faults only (a grasp can also miss by itself), as the dry run counts
        fails = statistics.fmean(sum(f["fault"] for o in s.extra["outcomes"] for f in o.get("failures") or [])
                                 for s in scheds)
        inside = sum(d["p5"] <= x <= d["p95"] for x in phys)
        inside_all, n_all = inside_all + inside, n_all + len(phys)
        sd = statistics.pstdev(phys) if len(phys) > 1 else 0.0
        mean = f"{statistics.fmean(phys):12.2f}" if phys else f"{'-':>12}"
        rep = " ".join(f"{e:+.1f}%" for e in errs)
        print(f"  {plan.name:<26} {mean} {sd:5.2f} {len(done):>2}/{len(scheds):<2} {fails:10.2f}   "
              f"{d['mean']:12.2f} {d['sd']:5.2f} {d['fails']:10.2f} {d['p5']:7.2f}..{d['p95']:<7.2f}  "
              f"{inside}/{len(phys):<13} {rep}")
    print(f"  physics inside the dry run's p5..p95: {inside_all}/{n_all}")
    if replay_errs:
        print(f"  replayed (the dry run with the attempts failing that failed in physics): mean error "
              f"{statistics.fmean(replay_errs):+.1f}%, mean |error| {statistics.fmean(map(abs, replay_errs)):.1f}%")
    if costs:
        print(f"  a failed pick attempt in physics costs {statistics.fmean(costs):.2f}× the same task's clean "
              f"attempt (median {statistics.median(costs):.2f}, {len(costs)} picks); the dry run charges "
              f"{a.fault_cost:.2f}×")


def report(runs, failed, refused, a, wall: float) -> None:
    took = f"read from {a.load_runs}" if a.load_runs else f"{wall:.0f} s wall"
    samples = {p.name: samples_of(p, s) for _f, p, s in runs}
    print(f"{len(runs)} physics runs ({a.layouts} perturbed layouts per scenario, objects moved "
          f"<= {a.shift * 100:.0f} cm), {sum(map(len, samples.values()))} samples, "
          f"{took}; refused by the reach check (IK) of `osdag validate`: "
          f"{refused or 'none'}; failed in physics (left out): {failed or 'none'}")
    print()
    depends(runs)
    print()
    print(f"{'plan':<30} {'physics s':>9} {'plan out':>15} {'family out':>15} {'per_metre only':>15} "
          f"{'uncalibrated':>15}")
    cols: dict[str, list[float]] = {"plan out": [], "family out": [], "per_metre only": [], "uncalibrated": []}
    for fam, p, s in runs:
        others = [x for n, v in samples.items() if n != p.name for x in v]
        other_fams = [x for f2, p2, _s in runs if f2 != fam for x in samples[p2.name]]
        preds = {
            "plan out": predict(p, models_of(fit_models(others)), a.policy),
            "family out": predict(p, models_of(fit_models(other_fams)), a.policy),
            "per_metre only": predict(p, models_of(fit_models(others, ("per_metre",))), a.policy),
            "uncalibrated": predict(p, {}, a.policy),
        }
        cells = []
        for k, v in preds.items():
            e = pct(v, s.makespan)
            cols[k].append(e)
            cells.append(f"{v:7.2f} {e:+6.1f}%")
        print(f"{p.name:<30} {s.makespan:9.2f} " + " ".join(f"{c:>15}" for c in cells), flush=True)
    print()
    for k, v in cols.items():
        print(summary(k, v))
    print()
    print("models fitted to all runs (what `osdag calibrate` over these plans would write):")
    fits = fit_models([x for v in samples.values() for x in v])
    for line in fits_table(fits):
        print("  " + line)
    print()
    print("noise check: physics makespans over each scenario's layouts against the dry run with "
          "--noise calibrated (400 runs, shipped layout, models fitted to the other runs)")
    print(f"  {'scenario':<26} {'physics mean':>12} {'sd':>5} {'n':>3}   {'dry run mean':>12} {'sd':>5} "
          f"{'p5..p95':>15}  physics inside")
    for fam in dict.fromkeys(f for f, _p, _s in runs):
        mine = [(p, s) for f, p, s in runs if f == fam]
        shipped = next((p for p, _s in mine if "~" not in p.name), mine[0][0])
        others = [x for n, v in samples.items() if n != shipped.name for x in v]
        plan = with_models(shipped, models_of(fit_models(others)))
        try:
            mc_spans = _spans(plan, a.policy)
        except OsdagError as e:  # a skill with no calibrated noise (too few samples)
            print(f"  {shipped.name:<26} {e}")
            continue
        phys = [s.makespan for _p, s in mine]
        lo, hi = mc_spans["p5"], mc_spans["p95"]
        inside = sum(lo <= x <= hi for x in phys)
        sd = statistics.pstdev(phys) if len(phys) > 1 else 0.0
        print(f"  {shipped.name:<26} {statistics.fmean(phys):12.2f} {sd:5.2f} {len(phys):>3}   "
              f"{mc_spans['mean']:12.2f} {mc_spans['sd']:5.2f} {lo:7.2f}..{hi:<7.2f}  {inside}/{len(phys)}")


def depends(runs) -> None:
    """What a skill's physics time depends on: per skill, the correlation of its seconds
    (wait included) with each feature the dry run sees, and with the zone waits (which
    the dry run adds where a skill's model has `zone`)."""
    keys = FEATURES + ("waited",)
    by: dict[str, list[dict]] = {}
    for _f, p, s in runs:
        for o in s.extra["outcomes"]:
            if o.get("status") == "done" and o.get("attempts") == 1 and "metres" in o:
                by.setdefault(p.task(o["id"]).action, []).append(o)
    print("what a skill's time depends on (correlation of its seconds with each feature):")
    print(f"  {'skill':<8} {'n':>4} {'mean s':>6} {'sd':>5} " + " ".join(f"{k:>7}" for k in keys)
          + "   mean wait s")
    for k, os_ in sorted(by.items()):
        y = [o["seconds"] for o in os_]
        cells = []
        for f in keys:
            x = [o.get(f, 0.0) for o in os_]
            sx, sy = statistics.pstdev(x), statistics.pstdev(y)
            cells.append(f"{statistics.correlation(x, y):+7.2f}" if sx > 1e-9 and sy > 1e-9 else f"{'-':>7}")
        print(f"  {k:<8} {len(y):>4} {statistics.fmean(y):6.2f} {statistics.pstdev(y):5.2f} "
              + " ".join(cells) + f"   {statistics.fmean(o.get('waited', 0.0) for o in os_):.2f}")


def _spans(plan, policy, runs: int = 400, faults: float = 0.0, fault_cost: float = FAULT_COST) -> dict[str, float]:
    """What `osdag simulate --noise calibrated --runs 400 [--faults P]` draws (seed 0):
    over the runs that finished, the mean, sd, p5 and p95; and failed attempts per run."""
    d = monte_carlo(plan, policy, noise_pct=CALIBRATED, runs=runs, faults=faults, fault_cost=fault_cost)
    xs = sorted(d.finished_makespans())
    n = len(xs)
    return {"mean": statistics.fmean(xs), "sd": statistics.pstdev(xs), "p5": xs[n // 20],
            "p95": xs[n - 1 - n // 20], "fails": d.faulted / runs}


if __name__ == "__main__":
    main()
