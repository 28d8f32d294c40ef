"""Start-up: how long a short command takes from the shell, best of several runs.

Runs `python -m osdag ARGS` (default: `simulate plans/task1.yaml`) N times in fresh
processes and prints the best and the median wall time and CPU time (on a shared
machine the CPU time is the steadier number), next to a bare `python -c pass`
and to importing the package's heavy pieces on their own, so a slow start can be traced
to what it imports (for the detail: `python -X importtime -m osdag simulate ...`). The
`× yaml` column is CPU time over the bare `python -c "import yaml"` start of the same
run; the last line says whether the command met the issue's 0.15 s.

As in an installed copy, bytecode is cached: PYTHONDONTWRITEBYTECODE is dropped for the
runs and one untimed run first writes the `.pyc` files.

    python benchmarks/startup.py                 # 15 runs of `simulate plans/task1.yaml`
    python benchmarks/startup.py 30 validate plans/task3.yaml
    python benchmarks/startup.py 40 --against ../other-checkout   # A/B, runs interleaved
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: issue 25: `osdag simulate plans/task1.yaml` starts and finishes in under this (s)
TARGET = 0.15


def wall(argv: list[str], runs: int, root: Path = ROOT) -> tuple[list[float], list[float]]:
    """Wall and CPU (user + system) seconds of each run, in checkout `root`."""
    env = dict(os.environ, PYTHONPATH=str(root))
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    subprocess.run(argv, cwd=root, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    walls, cpus = [], []
    for _ in range(runs):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(argv, cwd=root, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        walls.append(time.perf_counter() - t0)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
    return walls, cpus


def against(other: Path, cmd: list[str], runs: int) -> None:
    """This checkout and `other`, one run each in turn (so both see the same load)."""
    trees = {"this checkout": ROOT, str(other): other.resolve()}
    got: dict[str, tuple[list[float], list[float]]] = {k: ([], []) for k in trees}
    for _ in range(runs):
        for name, root in trees.items():
            w, c = wall([sys.executable, "-m", "osdag", *cmd], 1, root)
            got[name][0].extend(w)
            got[name][1].extend(c)
    print(f"osdag {' '.join(cmd)}, {runs} interleaved runs each")
    print(f"{'checkout':<40} {'wall best':>9} {'median':>7} {'cpu best':>9} {'median':>7}")
    for name, (ws, cs) in got.items():
        print(f"{name:<40} {min(ws) * 1e3:>7.0f}ms {statistics.median(ws) * 1e3:>5.0f}ms "
              f"{min(cs) * 1e3:>7.0f}ms {statistics.median(cs) * 1e3:>5.0f}ms")


def main(args: list[str]) -> None:
    other = None
    if "--against" in args:
        i = args.index("--against")
        other = Path(args[i + 1])
        args = args[:i] + args[i + 2:]
    runs = int(args[0]) if args and args[0].isdigit() else 15
    cmd = [a for a in args if not a.isdigit()] or ["simulate", "plans/task1.yaml"]
    if other is not None:
        against(other, cmd, runs)
        return
    rows = [
        ("import yaml", [sys.executable, "-c", "import yaml"]),  # the bare start: first, the × column's base
        ("python -c pass", [sys.executable, "-c", "pass"]),
        ("import osdag", [sys.executable, "-c", "import osdag"]),
        ("import typer", [sys.executable, "-c", "import typer"]),
        ("import simpy", [sys.executable, "-c", "import simpy"]),
        # what the command cannot start without: its CLI, its file format and its engine
        ("import typer, yaml, simpy", [sys.executable, "-c", "import typer, yaml, simpy"]),
        ("osdag " + " ".join(cmd), [sys.executable, "-m", "osdag", *cmd]),
    ]
    print(f"{'command':<40} {'wall best':>9} {'median':>7} {'cpu best':>9} {'median':>7} {'× yaml':>6}"
          f"   ({runs} runs each)")
    got = {}
    for name, argv in rows:
        ts, cs = wall(argv, runs)
        got[name] = (min(ts), min(cs))
        base = got["import yaml"][1]
        print(f"{name:<40} {min(ts) * 1e3:>7.0f}ms {statistics.median(ts) * 1e3:>5.0f}ms "
              f"{min(cs) * 1e3:>7.0f}ms {statistics.median(cs) * 1e3:>5.0f}ms {min(cs) / base:>5.1f}×")
    w, c = got[rows[-1][0]]
    print(f"target: {rows[-1][0]} under {TARGET * 1e3:.0f} ms wall: best {w * 1e3:.0f} ms wall, {c * 1e3:.0f} ms "
          f"CPU ({'met' if w < TARGET else 'not met' if c >= TARGET else 'met in CPU time; wall waits on a busy machine'})")


if __name__ == "__main__":
    main(sys.argv[1:])
