"""Scale: load + validate + online dry run of big JSON plans, against bare SimPy.

For N tasks on 100 robots (random DAG, each task depending on up to 2 earlier ones,
a `work` skill with no preconditions) it writes a plan as JSON, then times
  * load  (parse + schema + model),
  * validate (references, cycles, symbolic roll-forward),
  * simulate (the online dispatcher on the SimPy clock),
and, in the same process, a bare SimPy loop of N timeouts (one process per robot,
each yielding its share of timeouts: the least any SimPy dry run must do).
and the textbook SimPy model of the same DAG (a process per task, a Resource per robot).
Prints a table; the issue's target is total ≤ 2× bare at 100k tasks, growing linearly.

    python benchmarks/scale.py            # 10k and 100k
    python benchmarks/scale.py 1000 20000 # other sizes
    python benchmarks/scale.py --cpu      # CPU seconds instead of wall (steadier on a shared machine)
"""

from __future__ import annotations

import gc
import json
import random
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from osdag.files.load import load_plan  # noqa: E402
from osdag.run.sim import simulate  # noqa: E402
from osdag.core.validate import validate  # noqa: E402

ROBOTS = 100
CLOCK = time.perf_counter  # --cpu: time.process_time


def write_instance(folder: Path, n: int, seed: int = 1) -> Path:
    rng = random.Random(seed)
    (folder / "skills").mkdir(parents=True, exist_ok=True)
    (folder / "robots").mkdir(exist_ok=True)
    (folder / "skills" / "work.json").write_text(json.dumps({
        "osdag": 1, "name": "work", "needs_destination": False, "duration": {"base": 1.0},
        "preconditions": [], "effects": []}))
    (folder / "robots" / "cell.json").write_text(json.dumps({
        "osdag": 1, "name": "cell", "kind": "manipulator", "reach": 10.0, "skills": ["work"]}))
    robots = [{"id": f"r{i}", "manifest": "robots/cell.json", "base": [float(i), 0.0, 0.0]}
              for i in range(ROBOTS)]
    objects = [{"id": f"s{i}", "kind": "station", "position": [float(i), 0.5, 0.0]}
               for i in range(ROBOTS)]
    (folder / "scene.json").write_text(json.dumps({"osdag": 1, "name": "scale", "robots": robots,
                                                   "objects": objects}))
    tasks = []
    for i in range(1, n + 1):
        r = rng.randrange(ROBOTS)
        deps = sorted({rng.randrange(max(1, i - 500), i) for _ in range(rng.randint(0, 2))} - {i}) if i > 1 else []
        tasks.append({"id": i, "robot": f"r{r}", "action": "work", "object": f"s{r}",
                      "dependencies": deps, "duration": round(rng.uniform(0.5, 3.0), 2)})
    path = folder / f"plan{n}.json"
    path.write_text(json.dumps({"osdag": 1, "name": f"scale-{n}", "scene": "scene.json",
                                "tasks": tasks}))
    return path


def bare_simpy(n: int) -> float:
    import simpy

    rng = random.Random(2)
    durs = [round(rng.uniform(0.5, 3.0), 2) for _ in range(n)]
    env = simpy.Environment()

    def robot(k):
        for d in durs[k::ROBOTS]:
            yield env.timeout(d)

    t0 = CLOCK()
    for k in range(ROBOTS):
        env.process(robot(k))
    env.run()
    return CLOCK() - t0


def simpy_dag_model(plan) -> float:
    """The textbook SimPy model of the same plan: a process per task that waits for its
    dependencies' events, then for its robot (a Resource), then its duration. It has no
    policy (the Resource serves FIFO) and no world model: a cost reference only."""
    import simpy

    env = simpy.Environment()
    res = {r.id: simpy.Resource(env, 1) for r in plan.scene.robots}
    done = {t.id: env.event() for t in plan.tasks}

    def proc(t):
        if t.dependencies:
            yield env.all_of([done[d] for d in t.dependencies])
        with res[t.robot].request() as req:
            yield req
            yield env.timeout(t.duration)
        done[t.id].succeed()

    t0 = CLOCK()
    for t in plan.tasks:
        env.process(proc(t))
    env.run()
    return CLOCK() - t0


def timed(f):
    gc.collect()
    t0 = CLOCK()
    out = f()
    return out, CLOCK() - t0


def main(sizes: list[int]) -> None:
    print(f"{'tasks':>8} {'load':>7} {'validate':>8} {'simulate':>8} {'total':>7} {'µs/task':>8} "
          f"{'bare SimPy':>10} {'total/bare':>10} {'sim/bare':>8} {'SimPy DAG model':>15}")
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            path = write_instance(Path(tmp) / str(n), n)
            plan, t_load = timed(lambda: load_plan(path))
            problems, t_val = timed(lambda: validate(plan))
            assert not problems, problems[:3]
            sched, t_sim = timed(lambda: simulate(plan, "online"))
            assert sched.complete and len(sched.tasks) == n
            t_bare = min(bare_simpy(n) for _ in range(3))
            t_model = simpy_dag_model(plan)
            total = t_load + t_val + t_sim
            print(f"{n:>8} {t_load:>6.2f}s {t_val:>7.2f}s {t_sim:>7.2f}s {total:>6.2f}s {total / n * 1e6:>8.1f} "
                  f"{t_bare:>9.2f}s {total / t_bare:>9.1f}× {t_sim / t_bare:>7.1f}× {t_model:>14.2f}s")


if __name__ == "__main__":
    if "--cpu" in sys.argv:
        CLOCK = time.process_time
    main([int(a) for a in sys.argv[1:] if a != "--cpu"] or [10_000, 100_000])
