"""How fast `osdag sweep` runs a grid: one process vs a pool of local workers vs Ray.

The one command to measure issue 28's targets (on a quiet 2-core machine):

    python benchmarks/sweep_speed.py

1. Dry runs, the pool's per-run overhead: a 2,000-run Monte Carlo of task5 (noise
   10 %), as `osdag simulate --runs` does it (`monte_carlo`, one process) against
   `simulate --runs --workers 2` (the same numbers, in blocks on the engine's pool),
   and as a sweep over 2,000 seeds, serial against the pool. Target: pooled ≤ 1.3 ×
   serial / workers, i.e. ≤ 50 ms of overhead a run (it is a fraction of a ms).
2. A physics sweep (shipped plans task1–task4 × seeds 0–2 × pick faults 0 and 0.2,
   24 runs, `osdag execute`): serial (this process), the pool of 2 workers (the
   default: each worker in a session of its own), the pool with its workers in this
   process's session (`pool-shared`, to show what Linux's autogroup scheduling does on
   a busy machine), and a local Ray (or the cluster at `--ray-address`). Target: the
   pool ≥ 1.7× faster than serial; every backend's rows byte-identical to serial's.

Every phase prints the load average before it and the CPU seconds its processes used
(this process and the pool's workers; Ray's are not its children), total and per run:
on a shared machine the wall times stretch with the others' work, the CPU seconds do
not. For the physics pool it also prints what the speed-up would be with a core per
worker: the serial run's CPU seconds over the busiest worker's (each worker notes its
own CPU seconds after every run). SAPIEN is loaded and a first world built before the
phase, untimed, so the serial run and the pools' workers (forked from this process)
start equally warm (`osdag sweep` loads it in each worker: about 1.3 s, side by side). Each phase writes its results into a temporary folder; the tables are compared
byte for byte.

Options: [--workers 2] [--plans task1,task2,task3,task4] [--seeds 3] [--faults 0,0.2]
[--mc-runs 2000] [--repeats 3] [--backends pool,pool-shared,ray] [--ray-address HOST:PORT]
[--skip-physics] [--skip-dry]
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

from osdag.analysis.jobs import EXTRA, JOBS, SLOW, cost, measures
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


def metered(context: dict, row: dict) -> dict:
    """The row's job, then this process's CPU seconds so far noted in `context["meter"]`
    (a file per process): what each worker has cost when the sweep ends. Not in the row's
    result, so the tables stay comparable byte for byte."""
    out = JOBS[row["run"]](context, row)
    m = resource.getrusage(resource.RUSAGE_SELF)
    Path(context["meter"], str(os.getpid())).write_text(repr(m.ru_utime + m.ru_stime))
    return out


def busiest(meter: Path) -> float:
    """The CPU seconds of the process that worked longest (`metered`'s notes)."""
    return max((float(f.read_text()) for f in meter.iterdir()), default=0.0)


def timed(sweep: Sweep, backend, folder: Path, meter: Path | None = None) -> tuple[float, float, object, str]:
    """(wall s, CPU s, result, load average before) of the sweep on `backend`; with
    `meter` (a folder), each process notes its CPU seconds there (`metered`)."""
    rows = grid.rows(sweep)
    before = load()
    c0, t0 = cpu_seconds(), time.perf_counter()
    ctx = {"root": str(ROOT)}
    if meter is not None:
        meter.mkdir(parents=True)
        ctx["meter"] = str(meter)
    res = run_sweep(rows, JOBS[sweep.run] if meter is None else metered, backend, folder, context=ctx,
                    axes=sweep.crossed,
                    measures=measures, extra=EXTRA[sweep.run], slow=sweep.run in SLOW, quiet=True,
                    label=sweep.name, cost=cost(ctx) if sweep.run == "execute" else None)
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
    print(f"\n2. physics sweep: {len(plans)} plans × {a.seeds} seeds × faults {list(faults)} = {n} runs "
          f"(osdag execute), {a.workers} workers, {os.cpu_count()} cores")
    from osdag.files.load import load_plan
    from osdag.physics.build import build

    t0 = time.perf_counter()  # SAPIEN loaded and a first world built, untimed: every backend starts warm
    build(load_plan(ROOT / plans[0]).scene)
    print(f"(warm-up: SAPIEN loaded and a first world built in {time.perf_counter() - t0:.1f} s, not counted; "
          "the pools fork from this process)")
    print(f"{'backend':<34} {'wall s':>8} {'CPU s':>8} {'CPU s/run':>9} {'speed-up':>8}  {'load avg before':<16} "
          "rows vs serial")
    w_s, c_s, r_s, l_s = timed(sw, Serial(), out / "phys-serial")
    idle = {}  # backend → serial CPU s / the busiest worker's CPU s: the speed-up when each has a core
    print(f"{'serial (this process)':<34} {w_s:8.1f} {c_s:8.1f} {c_s / n:9.2f} {1.0:8.2f}  {l_s:<16} —  "
          f"({r_s.failed} failed, {sum(r['success'] is True for r in r_s.rows)} succeeded)", flush=True)
    speed = {}
    for name in a.backends.split(","):
        if name in ("pool", "pool-shared"):
            label = f"pool, {a.workers} workers" + (" (one session)" if name == "pool-shared" else "")
            w_p, c_p, _, l_p = timed(sw, Pool(a.workers, own_sessions=name == "pool"), out / f"phys-{name}",
                                     meter=out / f"meter-{name}")
            speed[label] = w_s / w_p
            idle[label] = c_s / busiest(out / f"meter-{name}")
            print(f"{label:<34} {w_p:8.1f} {c_p:8.1f} {c_p / n:9.2f} {w_s / w_p:8.2f}  {l_p:<16} "
                  f"{same(out / 'phys-serial', out / f'phys-{name}')}", flush=True)
        elif name == "ray":
            try:
                backend = Ray(a.ray_address, a.workers, root=str(ROOT), exclude=[str(out)])
            except Exception as e:  # noqa: BLE001 — the extra is not installed
                print(f"{'ray':<34} skipped: {e}")
                continue
            w_r, c_r, _, l_r = timed(sw, backend, out / "phys-ray")
            label = "ray, local" if a.ray_address is None else f"ray {a.ray_address}"
            print(f"{label:<34} {w_r:8.1f} {'—':>8} {'—':>9} {w_s / w_r:8.2f}  {l_r:<16} "
                  f"{same(out / 'phys-serial', out / 'phys-ray')}  (Ray's workers are not this "
                  "process's children: their CPU is not counted)", flush=True)
    for label, x in speed.items():
        print(f"target: {label} ≥ 1.7× serial on 2 cores → {'met' if x >= 1.7 else 'NOT met'} ({x:.2f}×); "
              f"with a core per worker it would be serial CPU s / the busiest worker's CPU s = "
              f"{idle[label]:.2f}× (each worker's CPU seconds from its fork)")
    print(f"load average after: {load()}")


def dry_runs(a, out: Path) -> None:
    from osdag.files.load import load_plan
    from osdag.run.sim import monte_carlo

    n = a.mc_runs
    sw = Sweep("mc-speed", "simulate", ROOT / "sweep.yaml", ROOT, plans=("plans/task5.yaml",),
               axes={"noise": (10.0,), "seed": tuple(range(n))}, given=("noise", "seed"))
    print(f"\n1. dry runs: a {n:,}-run Monte Carlo of task5 (noise 10 %), {a.workers} workers")
    plan = load_plan(ROOT / "plans" / "task5.yaml")
    kinds = ("mc", "mc-pool", "sweep", "sweep-pool")
    got: dict[str, list] = {k: [] for k in kinds}
    dists = {}
    for k in range(a.repeats):  # interleaved: a burst of other work on the machine hits each alike
        for kind, workers in (("mc", 1), ("mc-pool", a.workers)):
            before, c0, t0 = load(), cpu_seconds(), time.perf_counter()
            dists[kind] = monte_carlo(plan, noise_pct=10.0, runs=n, seed=0, workers=workers)
            got[kind].append((time.perf_counter() - t0, cpu_seconds() - c0, before))
        w, c, _, l_ = timed(sw, Serial(), out / f"mc-serial-{k}")
        got["sweep"].append((w, c, l_))
        w, c, _, l_ = timed(sw, Pool(a.workers), out / f"mc-pool-{k}")
        got["sweep-pool"].append((w, c, l_))
    best = {k: min(v, key=lambda x: x[0]) for k, v in got.items()}  # the run least slowed by others
    print(f"{'what (best of ' + str(a.repeats) + ')':<44} {'wall s':>8} {'CPU s':>7} {'CPU ms/run':>10}  "
          "load avg before")
    labels = {"mc": "simulate --runs: monte_carlo, one process",
              "mc-pool": f"simulate --runs --workers {a.workers}",
              "sweep": "osdag sweep, serial (this process)",
              "sweep-pool": f"osdag sweep, pool of {a.workers}"}
    for kind in kinds:
        w, c, l_ = best[kind]
        extra = ""
        if kind == "mc-pool":
            extra = "  numbers " + ("identical" if dists["mc"] == dists["mc-pool"] else "DIFFER")
        if kind == "sweep-pool":
            extra = f"  rows {same(out / 'mc-serial-0', out / 'mc-pool-0')}"
        print(f"{labels[kind]:<44} {w:8.2f} {c:7.2f} {1000 * c / n:10.3f}  {l_}{extra}")
    for serial, pooled in (("mc", "mc-pool"), ("sweep", "sweep-pool")):
        (w_s, c_s, _), (w_p, c_p, _) = best[serial], best[pooled]
        bound = 1.3 * w_s / a.workers
        print(f"target: {labels[pooled]} ≤ 1.3 × serial / workers = {bound:.2f} s → "
              f"{'met' if w_p <= bound else 'NOT met'} ({w_p / (w_s / a.workers):.2f}× serial/workers); "
              f"overhead per run: CPU (pooled − serial) / runs = {1000 * (c_p - c_s) / n:.3f} ms, "
              f"wall (pooled × workers − serial) / runs = {1000 * (w_p * a.workers - w_s) / n:.3f} ms "
              "(target ≤ 50 ms)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--plans", default="task1,task2,task3,task4")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--faults", default="0,0.2")
    ap.add_argument("--mc-runs", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=3, help="dry-run phases, interleaved (the best counts)")
    ap.add_argument("--backends", default="pool,pool-shared,ray",
                    help="physics: what to run beside serial (pool: the default pool, each worker in a session "
                    "of its own; pool-shared: the workers in this process's session; ray)")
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
