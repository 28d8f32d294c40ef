"""The kinematic dry run against physics, per plan, with no calibration.

For every shipped plan (online, and fixed for the online/fixed ratio) and the perturbed
layout families of `benchmarks/physics_robust.py` (all of them, old and new: shift,
rotate, near-reach, shared bowls, cups+cutlery, crossing2/3, walls, crowded,
diag-drawer, near-base, idle-arm; `--layouts N` each, drawn from seed
`--first-layout`+1 on), the plan is run once in physics
(`osdag execute`, fault-free) and dry-run with kinematic durations
(`osdag simulate --durations kinematic`: each task timed by the motion the executor
would run, `osdag.physics.kinematic`) and with the shipped manifests (the control).
Errors are (dry − physics) / physics. Targets (issue 26): every plan within 5 %, mean
within 3 %; the online/fixed makespan ratio within 0.03 of physics' on task4 and task5;
a kinematic dry run of a shipped plan ≤ 2 s cold (a fresh `osdag simulate` process, no
cache) and ≤ 0.3 s warm (the cache filled; in-process, and the CLI process too).

Physics is the expensive part (minutes on 2 shared cores): `--save-runs FILE` keeps the
runs, `--load-runs FILE` compares against them again (a change to the dry run only;
a change to physics needs the runs made again).

The noise check: where each physics makespan falls in `--noise calibrated`'s Monte
Carlo (its PIT, uniform when the spread is right; inside p5..p95 90 % of the time), the
runs the σ were measured on (`--fitted-on`) and the others apart, against a flat 10 %.

Where the two part: `--per-task K` prints each task's physics and kinematic seconds
side by side for the K plans furthest apart. `--fit-noise` prints the per-skill
quantiles of physics ÷ kinematic task seconds that `osdag/physics/spread.py` holds.

Run: python benchmarks/kinematic_vs_physics.py [--layouts 1] [--first-layout 100]
     [--save-runs F [--reuse F0] | --load-runs F] [--families shipped,shift,...] [--no-timing]
     [--noise-runs 400] [--fitted-on F0] [--per-task 3] [--fit-noise]
(docs/physics.md's numbers: --save-runs A; --first-layout 200 --reuse A --save-runs B;
--load-runs A --fit-noise (spread.py); --load-runs A B --fitted-on A --noise-runs 200
--per-task 4. The timing alone, on the shipped plans:
--families shipped --noise-runs 0 --per-task 0)
"""

from __future__ import annotations

import argparse
import os
import pickle
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from osdag.files.load import load_plan  # noqa: E402

PLANS = sorted(ROOT.glob("plans/task*.yaml"))
#: the plans whose online/fixed ratio is judged, and the targets
RATIO_PLANS = ("task4", "task5")
PER_PLAN, MEAN, RATIO, COLD, WARM = 5.0, 3.0, 0.03, 2.0, 0.3


def plans_to_run(layouts: int, only: set[str] | None, first: int = 100):
    """(family, plan, policy) of every run: the shipped plans online and fixed, the
    families' layouts online."""
    out = []
    shipped = [load_plan(p) for p in PLANS]
    if only is None or "shipped" in only:
        for p in shipped:
            out.append(("shipped", p, "online"))
            out.append(("shipped", p, "fixed"))
    if layouts > 0 and (only is None or only - {"shipped"}):
        from physics_robust import families

        for fam, plans, _drawn in families(layouts, first=first)[1:]:
            if only is not None and fam not in only:
                continue
            out += [(fam, p, "online") for p in plans]
    return out


def physics_runs(todo, verbose: bool = True, reuse=()):
    """Each (family, plan, policy) of `todo` run in physics (fault-free, seed 0), or taken
    from `reuse` (saved runs of the same plan and policy)."""
    from osdag.physics.execute import execute

    have = {(r[1].name, r[2]): r for r in reuse}
    runs = []
    for k, (fam, p, pol) in enumerate(todo, 1):
        if (p.name, pol) in have:
            runs.append(have[(p.name, pol)])
            continue
        t0, c0 = time.perf_counter(), time.process_time()
        s = execute(p, pol).schedule
        if verbose:
            print(f"[{k}/{len(todo)}] {fam} {p.name} {pol}: {s.makespan:.2f} s "
                  f"{'ok' if s.extra.get('success') else 'FAILED'} ({time.perf_counter() - t0:.0f} s wall, "
                  f"{time.process_time() - c0:.0f} s CPU)", file=sys.stderr, flush=True)
        runs.append((fam, p, pol, s))
    return runs


def pct(dry: float, real: float) -> float:
    return 100.0 * (dry - real) / real


def timing(plan_path: Path) -> dict[str, tuple[float, float]]:
    """(wall, CPU) seconds of a kinematic dry run of `plan_path`: cold and warm, each in a
    fresh `osdag simulate` process (an empty cache, then the cache it left), and warm
    in-process (the dry run alone, its durations cached)."""
    import resource

    from osdag.physics.kinematic import kinematic_durations, kinematic_simulate

    def cpu() -> float:
        r = resource.getrusage(resource.RUSAGE_CHILDREN)
        return r.ru_utime + r.ru_stime
    env = {k: v for k, v in os.environ.items() if k != "OSDAG_DURATIONS"}
    env["PYTHONPATH"] = str(ROOT)
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env["OSDAG_CACHE"] = cache
        for label in ("cold", "warm"):
            t0, c0 = time.perf_counter(), cpu()
            r = subprocess.run([sys.executable, "-m", "osdag", "simulate", str(plan_path), "--durations", "kinematic",
                                "--json"],
                               env=env, capture_output=True, text=True)
            out[f"cli {label}"] = (time.perf_counter() - t0, cpu() - c0)
            if r.returncode != 0 or '"durations": "kinematic"' not in r.stdout:
                raise SystemExit(f"simulate {plan_path} failed or was not kinematic: {r.stderr[-400:]}")
    plan = load_plan(plan_path)
    kinematic_durations(plan, "online", use_disk=False)  # fill the in-process cache
    t0, c0 = time.perf_counter(), time.process_time()
    kinematic_simulate(plan, "online")
    out["in-process warm"] = (time.perf_counter() - t0, time.process_time() - c0)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--layouts", type=int, default=1,
                    help="layouts per shipped plan in each family (x3 for the generated families)")
    ap.add_argument("--families", default=None,
                    help="comma-separated families to run (shipped, shift, rotate, near-reach, shared, "
                         "cups+cutlery); default all")
    keep = ap.add_mutually_exclusive_group()
    keep.add_argument("--save-runs", type=Path, metavar="FILE", help="also write the physics runs to FILE")
    keep.add_argument("--load-runs", type=Path, metavar="FILE", nargs="+",
                      help="take the physics runs from FILE... (your own --save-runs: a pickle runs code as "
                           "it loads; a plan and policy in several files is taken once) instead of running physics")
    ap.add_argument("--reuse", type=Path, metavar="FILE",
                    help="with --save-runs: take the runs FILE (an earlier --save-runs) has, run only the rest")
    ap.add_argument("--first-layout", type=int, default=100,
                    help="draw the generated layouts from seed FIRST+1 on (physics_robust's --first-layout)")
    ap.add_argument("--per-task", type=int, default=3, metavar="K",
                    help="print physics and kinematic seconds task by task for the K plans furthest apart")
    ap.add_argument("--fit-noise", action="store_true",
                    help="print the per-skill quantiles of physics ÷ kinematic task seconds (kinematic.SPREAD)")
    ap.add_argument("--no-timing", action="store_true", help="skip the cold/warm timing")
    ap.add_argument("--noise-runs", type=int, default=400,
                    help="the noise check's Monte Carlo runs per plan (0: no noise check)")
    ap.add_argument("--fitted-on", type=Path, metavar="FILE",
                    help="saved runs the noise σ (osdag.physics.kinematic.NOISE_PCT) were measured on: "
                         "the noise check reports those and the others (held out) apart")
    a = ap.parse_args()
    only = None if a.families is None else set(a.families.split(","))
    if a.load_runs:
        runs, seen = [], set()
        for f in a.load_runs:
            for r in _load(f):
                if (r[1].name, r[2]) not in seen and (only is None or r[0] in only):
                    seen.add((r[1].name, r[2]))
                    runs.append(r)
    else:
        t0 = time.perf_counter()
        reuse = _load(a.reuse) if a.reuse else ()
        runs = physics_runs(plans_to_run(a.layouts, only, a.first_layout), reuse=reuse)
        print(f"physics: {len(runs)} runs in {time.perf_counter() - t0:.0f} s wall", file=sys.stderr)
        if a.save_runs:
            with open(a.save_runs, "wb") as f:
                pickle.dump({"kinematic_runs": runs, "layouts": a.layouts}, f)
    worst = report(runs)
    rows = task_ratios(runs)
    if a.per_task:
        per_task(runs, rows, worst[:a.per_task])
    if a.fit_noise:
        print()
        fit_noise(rows)
    if a.noise_runs:
        print()
        fitted = {(r[1].name, r[2]) for r in _load(a.fitted_on)} if a.fitted_on else set()
        task_noise_check(rows, fitted)
        print()
        noise_check(runs, a.noise_runs, fitted)
    if not a.no_timing:
        print()
        print(f"| kinematic dry run, wall / CPU s | cold: fresh `osdag simulate`, empty cache (≤ {COLD:g}) | "
              f"warm: fresh process, cache filled | warm: in-process (≤ {WARM:g}) |")
        print("| --- | --- | --- | --- |")
        for path in PLANS:
            t = timing(path)
            cells = " | ".join(f"{t[k][0]:.2f} / {t[k][1]:.2f}" for k in ("cli cold", "cli warm", "in-process warm"))
            print(f"| {path.stem} | {cells} |", flush=True)


def task_ratios(runs):
    """(family, plan, task id, skill, physics s, kinematic s) for every task of every
    online run physics finished: each side's seconds of work, zone waits left out."""
    from osdag.physics.kinematic import kinematic_durations, share_waits, timed_of

    out = []
    for fam, p, pol, s in runs:
        if pol != "online" or not s.extra.get("success"):
            continue
        phys = timed_of(p, s, all_waits=True).seconds
        kept = share_waits(p, pol)  # the kinematic seconds keep waits for other arms: leave them out
        kin = {k: x - kept.get(k, 0.0) for k, x in kinematic_durations(p, pol).seconds.items()}
        act = {t.id: t.action for t in p.tasks}
        out += [(fam, p.name, k, act[k], x, kin[k]) for k, x in sorted(phys.items()) if kin.get(k, 0) > 0]
    return out


def fit_noise(rows, points: int = 101) -> None:
    """Print, per skill, physics ÷ kinematic task seconds as `points` quantiles and
    their RMS relative residual: what `kinematic.SPREAD` / `NOISE_PCT` hold."""
    from osdag.run.sim import percentile

    by: dict[str, list[float]] = {}
    for r in rows:
        by.setdefault(r[3], []).append(r[4] / r[5])
    print(f"# fitted on {len(rows)} tasks: " + ", ".join(f"{k} {len(v)}" for k, v in sorted(by.items())))
    print("SPREAD = {")
    for k, v in sorted(by.items()):
        q = [f"{percentile(v, 100.0 * i / (points - 1)):.3f}" for i in range(points)]
        rows_of = [", ".join(q[i:i + 10]) for i in range(0, len(q), 10)]
        print(f'    "{k}": (' + ",\n        ".join(rows_of) + "),")
    print("}")
    print("NOISE_PCT = {" + ", ".join(f'"{k}": {100 * statistics.fmean((x - 1) ** 2 for x in v) ** 0.5:.1f}'
                                      for k, v in sorted(by.items())) + "}")


def ks_two(a, b) -> float:
    """The two-sample Kolmogorov–Smirnov statistic: the largest gap between the two
    samples' empirical CDFs (ties counted together)."""
    import numpy as np

    a, b = np.sort(np.asarray(a, dtype=float)), np.sort(np.asarray(b, dtype=float))
    xs = np.union1d(a, b)
    return float(np.max(np.abs(np.searchsorted(a, xs, side="right") / len(a)
                               - np.searchsorted(b, xs, side="right") / len(b))))


def task_noise_check(rows, fitted: set) -> None:
    """Per skill: physics' task ratios (physics ÷ kinematic seconds) against what each
    noise model draws (20,000 draws), by KS statistic and quantiles; the runs the table
    was fitted on and the others apart. Controls: no noise (every ratio 1) and a flat
    10 % σ."""
    import random

    from osdag.physics.spread import NOISE_PCT, SPREAD
    from osdag.run.sim import percentile

    rng = random.Random(7)
    draws = {"quantiles (calibrated)": lambda k: [percentile(list(SPREAD[k]), 100 * rng.random())
                                                  for _ in range(20000)] if k in SPREAD else [1.0],
             "normal σ (same fit)": lambda k: [max(0.1, 1 + rng.gauss(0, NOISE_PCT.get(k, 0) / 100))
                                              for _ in range(20000)],
             "flat 10 %": lambda k: [max(0.1, 1 + rng.gauss(0, 0.1)) for _ in range(20000)],
             "none (ratio 1)": lambda k: [1.0]}
    groups: dict[tuple[str, str], list[float]] = {}
    for fam, name, _k, skill, x, kin in rows:
        part = "fitted on" if (name, "online") in fitted else ("held out" if fitted else "all")
        groups.setdefault((part, skill), []).append(x / kin)
    print("| tasks | skill | n | physics p50 / p90 / p99 / max | model | model p50 / p90 / p99 | KS D |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for (part, skill), xs in sorted(groups.items()):
        pq = " / ".join(f"{percentile(xs, q):.3f}" for q in (50, 90, 99, 100))
        for label, draw in draws.items():
            d = draw(skill)
            mq = " / ".join(f"{percentile(d, q):.3f}" for q in (50, 90, 99))
            print(f"| {part} | {skill} | {len(xs)} | {pq} | {label} | {mq} | {ks_two(xs, d):.2f} |")


def noise_check(runs, n: int, fitted: set) -> None:
    """Does `--noise calibrated` spread like physics? Per online run, where physics'
    makespan falls in the kinematic Monte Carlo's distribution (its PIT: uniform on
    0..1 when the spread is right), and inside p5..p95 (90 % when right); the
    controls: a normal draw of each skill's fitted σ (`spread.NOISE_PCT`), and a flat 10 % σ."""
    import dataclasses

    from osdag.physics.kinematic import kinematic_durations
    from osdag.run.sim import CALIBRATED, monte_carlo

    rows: dict[str, list[tuple[float, bool, float]]] = {}
    for _fam, p, pol, s in runs:
        if pol != "online" or not s.extra.get("success"):
            continue
        t = kinematic_durations(p, pol)
        for label, noise, tt in (("calibrated", CALIBRATED, t),
                                 ("normal σ (same fit)", CALIBRATED, dataclasses.replace(t, spread={})),
                                 ("flat 10 %", 10.0, t)):
            d = monte_carlo(p, pol, noise_pct=noise, runs=n, seed=1, durations=tt)
            xs = sorted(d.makespans)
            pit = sum(x <= s.makespan for x in xs) / len(xs)
            lo, hi = xs[int(0.05 * (len(xs) - 1))], xs[int(0.95 * (len(xs) - 1))]
            part = "fitted on" if (p.name, pol) in fitted else ("held out" if fitted else "all")
            rows.setdefault(f"{label}|{part}", []).append((pit, lo <= s.makespan <= hi, (hi - lo) / s.makespan))
    print("| noise | runs | physics inside p5..p95 | PIT mean (0.5) | PIT in each third | KS D vs uniform | "
          "band width / physics |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for key, r in sorted(rows.items()):
        label, part = key.split("|")
        pits = sorted(x[0] for x in r)
        m = len(pits)
        ks = max(max(abs((i + 1) / m - v), abs(i / m - v)) for i, v in enumerate(pits))
        thirds = [sum(lo <= v < hi for v in pits) for lo, hi in ((0, 1 / 3), (1 / 3, 2 / 3), (2 / 3, 1.01))]
        print(f"| {label} ({part}) | {m} | {sum(x[1] for x in r)}/{m} | {statistics.fmean(pits):.2f} | "
              f"{'/'.join(map(str, thirds))} | {ks:.2f} | {statistics.fmean(x[2] for x in r) * 100:.1f} % |")


def _load(path: Path):
    """The runs a `--save-runs` FILE holds."""
    try:
        with open(path, "rb") as f:
            saved = pickle.load(f)
    except (OSError, pickle.UnpicklingError, EOFError) as e:
        raise SystemExit(f"{path}: cannot read saved runs: {getattr(e, 'strerror', None) or e}")
    if not isinstance(saved, dict) or "kinematic_runs" not in saved:
        raise SystemExit(f"{path}: not a file this benchmark's --save-runs wrote")
    return saved["kinematic_runs"]


def report(runs) -> None:
    from osdag.physics.kinematic import kinematic_simulate
    from osdag.run.sim import simulate

    print("| family | plan | policy | physics s | kinematic dry s | error | manifest dry s | error |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    errs: list[float] = []
    ctrl: list[float] = []
    worst: list[tuple[float, str]] = []
    fams: dict[str, list[tuple[float, float]]] = {}
    spans: dict[tuple[str, str, str], tuple[float, float]] = {}
    shapes: dict[str, list[float]] = {}
    failed = []
    for fam, p, pol, s in runs:
        if not s.extra.get("success"):
            failed.append(f"{p.name} ({pol})")
            continue
        ks = kinematic_simulate(p, pol)
        kin = ks.makespan
        man = simulate(p, pol).makespan
        if pol == "online":
            shapes.setdefault(fam, []).extend(_shifts(s, ks))
        e, c = pct(kin, s.makespan), pct(man, s.makespan)
        if pol == "online":
            errs.append(e)
            ctrl.append(c)
            fams.setdefault(fam, []).append((e, c))
        spans[(fam, p.name.split("-")[0], pol)] = (s.makespan, kin)
        if pol == "online":
            worst.append((abs(e), p.name))
        print(f"| {fam} | {p.name} | {pol} | {s.makespan:.2f} | {kin:.2f} | {e:+.1f} % | {man:.2f} | {c:+.1f} % |")
    if failed:
        print(f"\nnot compared (physics did not succeed): {', '.join(failed)}")
    a = [abs(x) for x in errs]
    print()
    print("| online runs | mean abs. error | max abs. error | within 5 % |")
    print("| --- | --- | --- | --- |")
    if a:
        print(f"| kinematic dry run ({len(a)}) | {statistics.fmean(a):.1f} % (≤ {MEAN:g}) | {max(a):.1f} % "
              f"(≤ {PER_PLAN:g}) | {sum(x <= PER_PLAN for x in a)}/{len(a)} |")
        c = [abs(x) for x in ctrl]
        print(f"| manifest dry run, the control ({len(c)}) | {statistics.fmean(c):.1f} % | {max(c):.1f} % | "
              f"{sum(x <= PER_PLAN for x in c)}/{len(c)} |")
    print()
    print("| family | online runs | kinematic: mean abs. error | max | within 5 % | manifest: mean abs. error |")
    print("| --- | --- | --- | --- | --- | --- |")
    for fam, xs in fams.items():
        k = [abs(x[0]) for x in xs]
        print(f"| {fam} | {len(xs)} | {statistics.fmean(k):.1f} % | {max(k):.1f} % | "
              f"{sum(x <= PER_PLAN for x in k)}/{len(k)} | {statistics.fmean(abs(x[1]) for x in xs):.1f} % |")
    print()
    print(f"| family | tasks | start and end within {SAME_TIME:g} s of physics' | largest shift (s) |")
    print("| --- | --- | --- | --- |")
    every = [x for xs in shapes.values() for x in xs]
    for fam, xs in list(shapes.items()) + ([("**all**", every)] if every else []):
        print(f"| {fam} | {len(xs)} | {sum(x <= SAME_TIME for x in xs)}/{len(xs)} | {max(xs):.2f} |")
    print()
    print("| plan | physics online/fixed | kinematic dry online/fixed | difference |")
    print("| --- | --- | --- | --- |")
    for name in RATIO_PLANS:
        on, fx = spans.get(("shipped", name, "online")), spans.get(("shipped", name, "fixed"))
        if on is None or fx is None:
            print(f"| {name} | – | – | not run |")
            continue
        rp, rd = on[0] / fx[0], on[1] / fx[1]
        print(f"| {name} | {rp:.3f} | {rd:.3f} | {rd - rp:+.3f} (≤ {RATIO:g}) |")
    return [name for _e, name in sorted(worst, reverse=True)]


#: a dry-run task "at the same time" as physics' starts and ends within this (s)
SAME_TIME = 0.05


def _shifts(phys, dry) -> list[float]:
    """Per task both schedules ran: the larger of |start − start'| and |end − end'|
    (s) between the physics schedule `phys` and the dry run's `dry` — the schedule's
    shape (who waits, when), not only its length."""
    d = {t.id: t for t in dry.tasks}
    return [max(abs(t.start - d[t.id].start), abs(t.end - d[t.id].end)) for t in phys.tasks if t.id in d]


def per_task(runs, rows, names) -> None:
    """Where the two part: for each plan of `names`, every task's physics and kinematic
    seconds of work (waits left out) and its start and end in physics and in the
    kinematic dry run."""
    from osdag.physics.kinematic import kinematic_simulate

    by_plan = {}
    for fam, name, k, skill, x, kin in rows:
        by_plan.setdefault(name, {})[k] = (skill, x, kin)
    for fam, p, pol, s in runs:
        if pol != "online" or p.name not in names:
            continue
        dry = {t.id: t for t in kinematic_simulate(p, pol).tasks}
        phys = {t.id: t for t in s.tasks}
        what = {t.id: t for t in p.tasks}
        print(f"\n{p.name} (online): physics {s.makespan:.2f} s, kinematic dry {max(t.end for t in dry.values()):.2f} s")
        print("| task | robot | skill | object | physics s | kinematic s | diff s | physics start–end | dry start–end |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for k in sorted(phys, key=lambda k: phys[k].start):
            skill, x, kin = by_plan.get(p.name, {}).get(k, ("?", float("nan"), float("nan")))
            pt, dt = phys[k], dry.get(k)
            obj = what[k].object + (f" → {what[k].destination}" if what[k].destination else "")
            print(f"| {k} | {pt.robot} | {skill} | {obj} | {x:.2f} | {kin:.2f} | {x - kin:+.2f} | "
                  f"{pt.start:.2f}–{pt.end:.2f} | " + (f"{dt.start:.2f}–{dt.end:.2f} |" if dt else "– |"))


if __name__ == "__main__":
    main()
