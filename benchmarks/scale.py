"""Scale: every stage of `osdag simulate` on big JSON plans of several shapes, against a floor.

For each plan shape and size it writes a JSON plan (and its scene and manifests), then
times, in this process, the stages `osdag simulate PLAN` runs:

  * load      `load_plan`: parse, schema, limits, the model (the scene and manifests too)
  * validate  `validate`: references, cycles, the symbolic roll-forward, handoffs (the
              roll-forward only where it can find something: a skill with preconditions or
              effects, a pooled task, a duplicated id or a cycle; so of these shapes only
              `handoff` has it: the `work` skill of the others has neither)
  * simulate  the online dispatcher on the SimPy clock
  * report    what the command prints: the lower bound and gap, the critical path, the
              terminal Gantt, the table per robot, the chains (and the `--json` object)

and the floor: `json.load` of the same file plus a bare SimPy loop of the same number of
timeouts (one process per robot, each yielding its share: the least any SimPy dry run of
the file must do). The issue's target: every shape at 100k tasks ≤ 2× its floor, and no
stage growing faster than n log n (the exponent column, of the total with the report:
log(t2/t1) / log(n2/n1) between this size and the one before; 1.0 is linear, n log n from
50k to 100k is about 1.06; the slowest stage's own exponent is shown beside it).

Shapes (each task's duration is given, except in `handoff`, where the skills' models
give them; 100 robots unless said):

  chains     100 independent chains, one per robot (task i waits on task i-100)
  chain      one chain through every task, on random robots (the critical path is n long)
  random     each task waits on 0–2 random earlier tasks, anywhere before it (long-range)
  fan        task 1 → every task → the last task (fan-out of n-2, then a fan-in of n-2)
  handoff    pairs of arms pass cubes back and forth: pick, handoff, pick, place, with the
             shipped skills' preconditions and effects (each task in a handoff chain)
  robots     5,000 robots, each task waiting on 0–2 of the 50 tasks before it

    python benchmarks/scale.py                       # every shape at 10k, 20k, 50k, 100k
    python benchmarks/scale.py --shapes random,fan 10000 20000
    python benchmarks/scale.py --cpu                 # CPU seconds instead of wall

The dry run runs on SimPy's Environment (`osdag.run.clock`), as the floor's loop does.
The stages run with Python's cyclic garbage collector paused, as the commands do
(`osdag.files.bulk`); the floor is the plain json.load + SimPy loop, collector on.
"""

from __future__ import annotations

import contextlib
import gc
import io
import json
import math
import random
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

CLOCK = time.perf_counter  # --cpu: time.process_time
SHAPES = ("chains", "chain", "random", "fan", "handoff", "robots")


# -- plans of each shape -----------------------------------------------------------------


def _work_scene(folder: Path, robots: int) -> None:
    """A scene of `robots` robots, each with a station, a `work` skill with no checks."""
    (folder / "skills").mkdir(parents=True, exist_ok=True)
    (folder / "robots").mkdir(exist_ok=True)
    (folder / "skills" / "work.json").write_text(json.dumps({
        "osdag": 1, "name": "work", "needs_destination": False, "duration": {"base": 1.0},
        "preconditions": [], "effects": []}))
    (folder / "robots" / "cell.json").write_text(json.dumps({
        "osdag": 1, "name": "cell", "kind": "manipulator", "reach": 10.0, "skills": ["work"]}))
    rs = [{"id": f"r{i}", "manifest": "robots/cell.json", "base": [float(i), 0.0, 0.0]} for i in range(robots)]
    objs = [{"id": f"s{i}", "kind": "station", "position": [float(i), 0.5, 0.0]} for i in range(robots)]
    (folder / "scene.json").write_text(json.dumps({"osdag": 1, "name": "scale", "robots": rs, "objects": objs}))


def _work_tasks(n: int, robots: int, deps, robot_of, rng: random.Random) -> list[dict]:
    out = []
    for i in range(1, n + 1):
        r = robot_of(i)
        out.append({"id": i, "robot": f"r{r}", "action": "work", "object": f"s{r}",
                    "dependencies": deps(i), "duration": round(rng.uniform(0.5, 3.0), 2)})
    return out


def _handoff_scene(folder: Path, pairs: int) -> None:
    """`pairs` pairs of arms (the shipped pick, place and handoff skills), each pair with
    a declared handoff point, two cubes and a bowl on each side."""
    (folder / "robots").mkdir(parents=True, exist_ok=True)
    (folder / "robots" / "arm.json").write_text(json.dumps({
        "osdag": 1, "name": "arm", "kind": "manipulator", "reach": 0.85, "skills": ["pick", "place", "handoff"]}))
    rs, objs, hs = [], [], []
    for k in range(pairs):
        x = 3.0 * k
        rs += [{"id": f"a{k}", "manifest": "robots/arm.json", "base": [x, -0.5, 0.0]},
               {"id": f"b{k}", "manifest": "robots/arm.json", "base": [x, 0.5, 0.0]}]
        objs += [{"id": f"c{k}_0", "kind": "cube", "position": [x + 0.2, -0.45, 0.02]},
                 {"id": f"c{k}_1", "kind": "cube", "position": [x - 0.2, -0.45, 0.02]},
                 {"id": f"bowl_a{k}", "kind": "bowl", "position": [x, -0.2, 0.03]},
                 {"id": f"bowl_b{k}", "kind": "bowl", "position": [x, 0.2, 0.03]}]
        hs += [{"from": f"a{k}", "to": f"b{k}", "position": [x + 0.1, 0.0, 0.25]},
               {"from": f"b{k}", "to": f"a{k}", "position": [x - 0.1, 0.0, 0.25]}]
    (folder / "scene.json").write_text(json.dumps({"osdag": 1, "name": "handoffs", "robots": rs,
                                                   "objects": objs, "handoffs": hs}))


def _handoff_tasks(n: int, pairs: int) -> list[dict]:
    """Each cube goes a → b → a → …: a picks it, hands it to b, b picks it and places it
    in its bowl, then back the other way; each task waits on the one before it."""
    chains = [(k, j) for k in range(pairs) for j in range(2)]
    steps = []
    for side in ("a", "b"):
        other = "b" if side == "a" else "a"
        steps += [(side, "pick", None), (side, "handoff", other), (other, "pick", None),
                  (other, "place", f"bowl_{other}")]
    tasks, last = [], {}
    step = {c: 0 for c in chains}
    for i in range(1, n + 1):
        c = chains[(i - 1) % len(chains)]
        k, j = c
        who, action, dest = steps[step[c] % len(steps)]
        step[c] += 1
        t = {"id": i, "robot": f"{who}{k}", "action": action, "object": f"c{k}_{j}",
             "dependencies": [last[c]] if c in last else []}
        if dest is not None:
            t["destination"] = f"{dest}{k}"
        tasks.append(t)
        last[c] = i
    return tasks


def write_instance(folder: Path, n: int, seed: int = 1) -> Path:
    """A plan of `n` tasks on 100 robots, each waiting on 0–2 of the 500 tasks before it
    (what `benchmarks/hostile.py` builds on)."""
    rng = random.Random(seed)
    _work_scene(folder, 100)
    tasks = _work_tasks(n, 100, lambda i: sorted({rng.randrange(max(1, i - 500), i)
                                                  for _ in range(rng.randint(0, 2))}) if i > 1 else [],
                        lambda i: rng.randrange(100), rng)
    path = folder / f"plan{n}.json"
    path.write_text(json.dumps({"osdag": 1, "name": f"scale-{n}", "scene": "scene.json", "tasks": tasks}))
    return path


def write_shape(folder: Path, shape: str, n: int, seed: int = 1, robots: int | None = None) -> tuple[Path, int]:
    """The plan file of `shape` with `n` tasks, and its number of robots (`robots` sets
    it for the shapes on `work` robots; default 100, 5,000 for `robots`)."""
    rng = random.Random(seed)
    many = robots or 5000
    robots = robots or 100
    if shape == "chains":
        tasks = _work_tasks(n, robots, lambda i: [i - robots] if i > robots else [], lambda i: i % robots, rng)
    elif shape == "chain":
        tasks = _work_tasks(n, robots, lambda i: [i - 1] if i > 1 else [], lambda i: rng.randrange(robots), rng)
    elif shape == "random":
        tasks = _work_tasks(n, robots, lambda i: sorted({rng.randrange(1, i) for _ in range(rng.randint(0, 2))})
                            if i > 1 else [], lambda i: rng.randrange(robots), rng)
    elif shape == "fan":
        tasks = _work_tasks(n, robots, lambda i: [] if i == 1 else [1] if i < n else list(range(2, n)),
                            lambda i: rng.randrange(robots), rng)
    elif shape == "robots":
        robots = many
        tasks = _work_tasks(n, robots, lambda i: sorted({rng.randrange(max(1, i - 50), i)
                                                         for _ in range(rng.randint(0, 2))}) if i > 1 else [],
                            lambda i: rng.randrange(robots), rng)
    elif shape == "handoff":
        pairs = 25
        robots = 2 * pairs
        _handoff_scene(folder, pairs)
        tasks = _handoff_tasks(n, pairs)
    else:
        raise SystemExit(f"unknown shape {shape!r}; choose from {', '.join(SHAPES)}")
    if shape != "handoff":
        _work_scene(folder, robots)
    path = folder / f"{shape}{n}.json"
    path.write_text(json.dumps({"osdag": 1, "name": f"{shape}-{n}", "scene": "scene.json", "tasks": tasks}))
    return path, robots


# -- the stages and the floor -----------------------------------------------------------


def floor(path: Path, n: int, robots: int) -> float:
    """json.load of the file plus a bare SimPy loop of n timeouts over the robots."""
    import simpy

    rng = random.Random(2)
    durs = [round(rng.uniform(0.5, 3.0), 2) for _ in range(n)]
    gc.collect()
    t0 = CLOCK()
    with open(path) as f:
        json.load(f)
    env = simpy.Environment()

    def robot(k):
        for d in durs[k::robots]:
            yield env.timeout(d)

    for k in range(min(robots, n)):
        env.process(robot(k))
    env.run()
    return CLOCK() - t0


def stages(path: Path) -> dict[str, float]:
    """Seconds of each stage of `osdag simulate PLAN` (and of `--json`), in this process."""
    from osdag.cli import simulate as cli
    from osdag.core.validate import validate
    from osdag.files.load import load_plan
    from osdag.run.sim import simulate

    out = {}

    def timed(name, f):
        gc.collect()
        t0 = CLOCK()
        r = f()
        out[name] = CLOCK() - t0
        return r

    plan = timed("load", lambda: load_plan(path))
    problems = timed("validate", lambda: validate(plan))
    assert not problems, problems[:3]
    sched = timed("simulate", lambda: simulate(plan, "online"))
    assert sched.complete and len(sched.tasks) == len(plan.tasks), (sched.complete, sched.blocked[:3])

    def report():
        sink = io.StringIO()
        with contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
            cli._report(plan, path, sched, None, as_json=False, gantt=None, histogram=None, trace=None,
                        csv_out=None, policy="online", noise=None, runs=None, seed=0)

    timed("report", report)
    return out


def main(args: list[str]) -> None:
    shapes = list(SHAPES)
    if "--shapes" in args:
        i = args.index("--shapes")
        shapes = args[i + 1].split(",")
        args = args[:i] + args[i + 2:]
    sizes = [int(a) for a in args if a.isdigit()] or [10_000, 20_000, 50_000, 100_000]
    print("total = load + validate + simulate (the issue's target: ≤ 2× floor); +report: with the printing")
    print(f"{'shape':<8} {'tasks':>7} {'load':>6} {'valid.':>6} {'sim':>6} {'report':>6} {'total':>7} "
          f"{'µs/task':>7} {'floor':>6} {'×floor':>6} {'+report':>7} {'exp':>5}  slowest stage (exp)")
    worst: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for shape in shapes:
            prev = None
            for n in sizes:
                path, robots = write_shape(Path(tmp) / f"{shape}{n}", shape, n)
                st = stages(path)
                fl = min(floor(path, n, robots) for _ in range(2))
                total = st["load"] + st["validate"] + st["simulate"]
                exp = slow = ""
                if prev is not None:
                    pn, pst, ptotal = prev
                    e = math.log((total + st["report"]) / (ptotal + pst["report"])) / math.log(n / pn)
                    exp = f"{e:5.2f}"
                    es = {k: math.log(max(st[k], 1e-4) / max(pst[k], 1e-4)) / math.log(n / pn) for k in st}
                    k = max(st, key=lambda k: st[k])
                    slow = f"{k} ({es[k]:.2f})"
                worst[shape] = total / fl
                print(f"{shape:<8} {n:>7} {st['load']:>5.2f}s {st['validate']:>5.2f}s {st['simulate']:>5.2f}s "
                      f"{st['report']:>5.2f}s {total:>6.2f}s {total / n * 1e6:>7.1f} {fl:>5.2f}s "
                      f"{total / fl:>5.1f}× {(total + st['report']) / fl:>6.1f}× {exp:>5}  {slow}", flush=True)
                prev = (n, st, total)
                Path(path).unlink()
    print("at the largest size, total / floor: " + ", ".join(f"{s} {r:.1f}×" for s, r in worst.items()))


if __name__ == "__main__":
    argv = sys.argv[1:]
    if "--cpu" in argv:
        CLOCK = time.process_time
        argv.remove("--cpu")
    main(argv)
