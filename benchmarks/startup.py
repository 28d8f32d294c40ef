"""Start-up: how long a short command takes from the shell, best of several runs.

Runs `python -m osdag ARGS` (default: `simulate plans/task1.yaml`) N times in fresh
processes and prints the best and the median wall time, next to a bare `python -c pass`
and to importing the package's heavy pieces on their own, so a slow start can be traced
to what it imports (for the detail: `python -X importtime -m osdag simulate ...`).

    python benchmarks/startup.py                 # 15 runs of `simulate plans/task1.yaml`
    python benchmarks/startup.py 30 validate plans/task3.yaml
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def wall(argv: list[str], runs: int) -> list[float]:
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(argv, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        out.append(time.perf_counter() - t0)
    return out


def main(args: list[str]) -> None:
    runs = int(args[0]) if args and args[0].isdigit() else 15
    cmd = [a for a in args if not a.isdigit()] or ["simulate", "plans/task1.yaml"]
    rows = [
        ("python -c pass", [sys.executable, "-c", "pass"]),
        ("import osdag", [sys.executable, "-c", "import osdag"]),
        ("import typer", [sys.executable, "-c", "import typer"]),
        ("import simpy", [sys.executable, "-c", "import simpy"]),
        ("import yaml", [sys.executable, "-c", "import yaml"]),
        ("osdag " + " ".join(cmd), [sys.executable, "-m", "osdag", *cmd]),
    ]
    print(f"{'command':<40} {'best':>8} {'median':>8}   ({runs} runs each)")
    for name, argv in rows:
        ts = wall(argv, runs)
        print(f"{name:<40} {min(ts) * 1e3:>6.0f}ms {statistics.median(ts) * 1e3:>6.0f}ms")


if __name__ == "__main__":
    main(sys.argv[1:])
