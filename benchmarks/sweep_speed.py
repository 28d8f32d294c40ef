"""How fast `osdag sweep` runs a grid: one process vs a pool of local workers vs Ray.

1. A physics sweep (issue 28: shipped plans × seeds × pick faults, 24 runs by
   default): the same rows in this process (`Serial`), on a pool of `--workers` local
   processes, and on a local Ray (`ray.init()` with as many CPUs) — or the cluster at
   `--ray-address`. Target: the pool ≥ 1.7× faster than serial on 2 cores; Ray's and
   the pool's result rows byte-identical to serial's.
2. Per-run overhead of the pool for dry runs: a 2,000-run Monte Carlo of task5
   (noise 10 %, seeds 0..1999) as a sweep, serially and on the pool. Target: the pool
   takes ≤ 1.3 × (the serial in-process time) / workers. The serial time is given
   twice: the same sweep's rows run in this process (the same job: each row's dry run,
   its lower bound and critical path, as `simulate --json` prints them, and the same
   tables written), and `monte_carlo`'s own loop (the dry runs alone).

The machine may be shared: every phase prints the load average before it starts and
the CPU seconds its processes used (this process and its workers), so a wall time
stretched by other work shows as CPU time that did not grow. Linux's autogroup
scheduling shares a busy CPU between sessions: the pool is measured with its workers in
the sweep's session (the default) and in sessions of their own (as Ray's workers are). Each phase writes its
results into a temporary folder; the tables are compared byte for byte.

Run: nice python benchmarks/sweep_speed.py [--workers 2] [--plans task1,task2,task3,task4]
     [--seeds 3] [--faults 0,0.2] [--mc-runs 2000] [--repeats 3] [--backends pool,pool-sessions,ray] [--ray-address HOST:PORT]
     [--skip-physics] [--skip-dry]
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

from osdag.analysis.jobs import EXTRA, JOBS, SLOW, measures
from osdag.sweep import grid
from osdag.sweep.backends import Pool, Ray, Serial
from osdag.sweep.engine import run_sweep
from osdag.sweep.spec import Sweep

ROOT = Path(__file__).resolve().parents[1]


def cpu_seconds() -> float:
    """CPU seconds of this process and of its children that ended (the pool's workers)."""
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def load() -> str:
    return " ".join(f"{x:.1f}" for x in os.getloadavg())


def timed(sweep: Sweep, backend, folder: Path) -> tuple[float, float, object, str]:
    """(wall s, CPU s, result, load average before) of the sweep on `backend`."""
    rows = grid.rows(sweep)
    before = load()
    c0, t0 = cpu_seconds(), time.perf_counter()
    res = run_sweep(rows, JOBS[sweep.run], backend, folder, context={"root": str(ROOT)}, axes=sweep.crossed,
                    measures=measures, extra=EXTRA[sweep.run], slow=sweep.run in SLOW, quiet=True,
                    label=sweep.name)
    wall = time.perf_counter() - t0
    return wall, cpu_seconds() - c0, res, before


def same(a: Path, b: Path) -> str:
    ok = all((a / f).read_bytes() == (b / f).read_bytes() for f in ("results.csv", "runs.jsonl", "summary.csv"))
    return "identical" if ok else "DIFFER"


def physics(a, out: Path) -> None:
    plans = tuple(f"plans/{p}.yaml" for p in a.plans.split(","))
    faults = tuple(float(x) for x in a.faults.split(","))
    sw = Sweep("physics-speed", "execute", ROOT / "sweep.yaml", ROOT, plans=plans,
               axes={"faults": faults, "seed": tuple(range(a.seeds))}, given=("faults", "seed"))
    n = len(grid.rows(sw))
    print(f"\n1. physics sweep: {len(plans)} plans × {a.seeds} seeds × faults {list(faults)} = {n} runs "
          f"(osdag execute), {a.workers} workers, {os.cpu_count()} cores")
    print(f"{'backend':<30} {'wall s':>8} {'CPU s':>8} {'speed-up':>8}  {'load avg before':<16} rows vs serial")
    want = a.backends.split(",")
    w_s, c_s, r_s, l_s = timed(sw, Serial(), out / "phys-serial")
    print(f"{'serial (this process)':<30} {w_s:8.1f} {c_s:8.1f} {1.0:8.2f}  {l_s:<16} —  "
          f"({r_s.failed} failed, {sum(r['success'] is True for r in r_s.rows)} succeeded)", flush=True)
    speed = {}
    for name in want:
        if name in ("pool", "pool-sessions"):
            w_p, c_p, _, l_p = timed(sw, Pool(a.workers, own_sessions=name == "pool-sessions"), out / f"phys-{name}")
            label = f"pool, {a.workers} workers" + (", own sessions" if name == "pool-sessions" else "")
            speed[name] = w_s / w_p
            print(f"{label:<30} {w_p:8.1f} {c_p:8.1f} {w_s / w_p:8.2f}  {l_p:<16} "
                  f"{same(out / 'phys-serial', out / f'phys-{name}')}", flush=True)
        elif name == "ray":
            try:
                backend = Ray(a.ray_address, a.workers, root=str(ROOT), exclude=[str(out)])
            except Exception as e:  # noqa: BLE001 — the extra is not installed
                print(f"{'ray':<22} skipped: {e}")
                continue
            w_r, c_r, _, l_r = timed(sw, backend, out / "phys-ray")
            label = "ray, local" if a.ray_address is None else f"ray {a.ray_address}"
            print(f"{label:<30} {w_r:8.1f} {c_r:8.1f} {w_s / w_r:8.2f}  {l_r:<16} "
                  f"{same(out / 'phys-serial', out / 'phys-ray')}  (Ray workers' CPU is not counted)", flush=True)
    for name, x in speed.items():
        print(f"target: {name} ≥ 1.7× serial on 2 cores → {'met' if x >= 1.7 else 'NOT met'} ({x:.2f}×)")
    print(f"load average after: {load()}")


def dry_runs(a, out: Path) -> None:
    from osdag.files.load import load_plan
    from osdag.run.sim import monte_carlo

    n = a.mc_runs
    sw = Sweep("mc-speed", "simulate", ROOT / "sweep.yaml", ROOT, plans=("plans/task5.yaml",),
               axes={"noise": (10.0,), "seed": tuple(range(n))}, given=("noise", "seed"))
    print(f"\n2. dry runs: a {n:,}-run Monte Carlo of task5 (noise 10 %), {a.workers} workers")
    plan = load_plan(ROOT / "plans" / "task5.yaml")
    mc, ser, pool, pools = [], [], [], []
    for k in range(a.repeats):  # interleaved: a burst of other work on the machine hits each alike
        before, c0, t0 = load(), cpu_seconds(), time.perf_counter()
        monte_carlo(plan, noise_pct=10.0, runs=n, seed=0)
        mc.append((time.perf_counter() - t0, cpu_seconds() - c0, before))
        w, c, _, l_ = timed(sw, Serial(), out / f"mc-serial-{k}")
        ser.append((w, c, l_))
        w, c, _, l_ = timed(sw, Pool(a.workers), out / f"mc-pool-{k}")
        pool.append((w, c, l_))
        w, c, _, l_ = timed(sw, Pool(a.workers, own_sessions=True), out / f"mc-pools-{k}")
        pools.append((w, c, l_))
    best = lambda xs: min(xs, key=lambda x: x[0])  # noqa: E731 — the run least slowed by others
    (w_mc, c_mc, l_mc), (w_s, c_s, l_s), (w_p, c_p, l_p) = best(mc), best(ser), best(pool)
    w_q, c_q, l_q = best(pools)
    print(f"{'what (best of ' + str(a.repeats) + ')':<34} {'wall s':>8} {'CPU s':>7} {'ms/run':>7}  load avg before")
    print(f"{'monte_carlo loop (dry runs alone)':<34} {w_mc:8.2f} {c_mc:7.2f} {1000 * w_mc / n:7.2f}  {l_mc}")
    print(f"{'sweep, serial (this process)':<34} {w_s:8.2f} {c_s:7.2f} {1000 * w_s / n:7.2f}  {l_s}")
    print(f"{f'sweep, pool of {a.workers}':<34} {w_p:8.2f} {c_p:7.2f} {1000 * w_p / n:7.2f}  {l_p}  "
          f"rows {same(out / 'mc-serial-0', out / 'mc-pool-0')}")
    print(f"{f'sweep, pool of {a.workers}, own sessions':<34} {w_q:8.2f} {c_q:7.2f} {1000 * w_q / n:7.2f}  {l_q}  "
          f"rows {same(out / 'mc-serial-0', out / 'mc-pools-0')}")
    bound = 1.3 * w_s / a.workers
    for label, w in (("pool", w_p), ("pool, own sessions", w_q)):
        print(f"target: {label} ≤ 1.3 × serial / workers = {bound:.2f} s → {'met' if w <= bound else 'NOT met'} "
              f"({w / (w_s / a.workers):.2f}× serial/workers)")
    print(f"pool overhead per run, in CPU (pool CPU − serial CPU) / runs = {1000 * (c_p - c_s) / n:.2f} ms; "
          f"in wall time (pool × workers − serial) / runs = {1000 * (w_p * a.workers - w_s) / n:.2f} ms "
          f"(target ≤ 50 ms)")
    print(f"   against the monte_carlo loop: 1.3 × {w_mc:.2f} / {a.workers} = {1.3 * w_mc / a.workers:.2f} s → "
          f"{'met' if w_p <= 1.3 * w_mc / a.workers else 'NOT met'} (a sweep's row also works out the run's "
          f"critical path and writes its JSON; the plan's lower bound once per worker)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--plans", default="task1,task2,task3,task4")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--faults", default="0,0.2")
    ap.add_argument("--mc-runs", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=3, help="dry-run phases, interleaved (the best counts)")
    ap.add_argument("--backends", default="pool,pool-sessions,ray",
                    help="physics: what to run beside serial (pool, pool-sessions, ray)")
    ap.add_argument("--ray-address", default=None)
    ap.add_argument("--skip-physics", action="store_true")
    ap.add_argument("--skip-dry", action="store_true")
    a = ap.parse_args()
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    print(f"osdag sweep speed — {os.cpu_count()} cores, load average {load()}")
    with tempfile.TemporaryDirectory(prefix="osdag-sweep-speed-") as tmp:
        if not a.skip_dry:
            dry_runs(a, Path(tmp))
        if not a.skip_physics:
            physics(a, Path(tmp))


if __name__ == "__main__":
    main()
