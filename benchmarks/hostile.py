"""Hostile inputs: how long OSDAG takes to say no, next to how long it takes to say yes.

For N tasks (random DAG on 100 robots, as benchmarks/scale.py builds it) it writes a
valid plan and the same plan broken one way, then times load + validate in this
process (what `osdag validate` does after start-up):

* valid       — the baseline;
* typo-robot  — one task names a robot the scene does not have;
* typo-field  — one task has a misspelt key (`robto:`), a schema error;
* missing-dep — one task depends on a task that does not exist;
* cycle       — every task depends on the next, the last on the first (a cycle of N).

Before the fix, a JSON plan of 20,000 tasks took 0.47 s valid and 8.25 s with one typo
(line numbers were counted from the file's start for every task), and 100,000 tasks
more than 60 s. The target: each broken plan reports in about the time of the valid one.

Then single files that attack the reader, each with the time to refuse it and the
growth of the process's peak memory (a FIFO and /dev/zero would otherwise hang or grow
without bound; the flow list and the bomb would otherwise build gigabytes).

    python benchmarks/hostile.py                 # 20k and 100k tasks (JSON), 20k (YAML)
    python benchmarks/hostile.py 5000 --yaml-max 5000
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import resource
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from osdag.core.validate import validate  # noqa: E402
from osdag.errors import OsdagError  # noqa: E402
from osdag.files.load import load_plan  # noqa: E402
from scale import write_instance  # noqa: E402

CASES = ("valid", "typo-robot", "typo-field", "missing-dep", "cycle")


def broken(doc: dict, case: str) -> dict:
    doc = json.loads(json.dumps(doc))
    tasks = doc["tasks"]
    mid = tasks[len(tasks) // 2]
    if case == "typo-robot":
        mid["robot"] = "r_typo"
    elif case == "typo-field":
        mid["robto"] = mid["robot"]
    elif case == "missing-dep":
        mid["dependencies"] = mid["dependencies"] + [len(tasks) + 7]
    elif case == "cycle":
        n = len(tasks)
        for i, t in enumerate(tasks):
            t["dependencies"] = [i + 2 if i + 2 <= n else 1]
    return doc


def as_yaml(doc: dict) -> str:
    lines = [f"osdag: {doc['osdag']}", f"name: {doc['name']}", f"scene: {doc['scene']}", "tasks:"]
    for t in doc["tasks"]:
        lines.append("  - {" + ", ".join(f"{k}: {json.dumps(v)}" for k, v in t.items()) + "}")
    return "\n".join(lines) + "\n"


def check(path: Path) -> tuple[float, str]:
    gc.collect()
    t0 = time.perf_counter()
    try:
        problems = validate(load_plan(path))
        msg = str(problems[0]) if problems else "valid"
    except OsdagError as e:
        msg = str(e.problems[0])
    return time.perf_counter() - t0, msg.replace(str(path.parent) + os.sep, "")


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def plans_table(folder: Path, sizes: list[int], yaml_max: int) -> None:
    print(f"{'tasks':>8} {'format':<6} {'case':<12} {'seconds':>8} {'× valid':>8}  first message")
    for n in sizes:
        base = write_instance(folder / f"n{n}", n)
        doc = json.loads(base.read_text())
        for fmt in ("json", "yaml"):
            if fmt == "yaml" and n > yaml_max:
                continue
            t_valid = None
            for case in CASES:
                d = broken(doc, case) if case != "valid" else doc
                p = base.parent / f"{case}.{fmt}"
                p.write_text(json.dumps(d) if fmt == "json" else as_yaml(d))
                secs, msg = check(p)
                t_valid = secs if case == "valid" else t_valid
                print(f"{n:>8} {fmt:<6} {case:<12} {secs:>7.2f}s {secs / t_valid:>7.2f}×  {msg[:90]}")


def attack_files(folder: Path) -> list[tuple[str, Path]]:
    """Files that attack the reader; each is refused with a message. All but the first
    are read with allow_outside=True: what stops them is the reader, not the workspace."""
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    passwd = folder / "passwd.yaml"
    passwd.symlink_to("/etc/passwd")
    out.append(("a link to /etc/passwd", passwd))
    fifo = folder / "fifo.yaml"
    os.mkfifo(fifo)
    out.append(("a FIFO as the plan", fifo))
    zero = folder / "zero.yaml"
    zero.symlink_to("/dev/zero")
    out.append(("a link to /dev/zero", zero))
    out.append(("/etc/passwd, --allow-outside", passwd))
    flow = folder / "flow.yaml"
    flow.write_text("osdag: 1\nx: [" + "a," * 15_000_000 + "a]\n")  # 30 MB, 15M nodes
    out.append(("a 30 MB YAML flow list", flow))
    bomb = folder / "bomb.yaml"
    bomb.write_text("osdag: 1\na: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{c}: &{c} [{', '.join(['*' + p] * 10)}]\n" for p, c in zip("abcdefgh", "bcdefghi")))
    out.append(("an alias bomb (10^9 nodes)", bomb))
    deep = folder / "deep.json"
    deep.write_text('{"osdag": 1, "x": ' + "[" * 100_000 + "]" * 100_000 + "}")
    out.append(("JSON nested 100,000 deep", deep))
    deepy = folder / "deep.yaml"
    deepy.write_text("osdag: 1\nx: " + "[" * 100_000 + "]" * 100_000 + "\n")
    out.append(("YAML nested 100,000 deep", deepy))
    wide = folder / "wide.json"
    wide.write_text('{"osdag": 1, "x": [' + "{}," * 20_000_000 + "{}]}")  # 60 MB of empty objects
    out.append(("60 MB of JSON empty objects", wide))
    return out


def attacks_table(folder: Path) -> None:
    print()
    print(f"{'attack':<30} {'seconds':>8} {'peak +MB':>9}  message")
    for k, (name, path) in enumerate(attack_files(folder)):
        before = peak_mb()
        box: list = []

        def run():
            try:
                load_plan(path, allow_outside=k > 0)
                box.append("accepted (!)")
            except OsdagError as e:
                box.append(str(e.problems[0]).replace(str(folder) + os.sep, ""))

        t0 = time.perf_counter()
        th = threading.Thread(target=run, daemon=True)
        th.start()
        th.join(30)
        secs = time.perf_counter() - t0
        msg = box[0] if box else "STILL RUNNING after 30 s (!)"
        print(f"{name:<30} {secs:>7.2f}s {peak_mb() - before:>8.0f}  {msg[:100]}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sizes", nargs="*", type=int, default=[20_000, 100_000])
    ap.add_argument("--yaml-max", type=int, default=20_000, help="largest size also tried as YAML")
    ap.add_argument("--no-attacks", action="store_true", help="only the plans table")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        plans_table(Path(tmp), a.sizes, a.yaml_max)
        if not a.no_attacks:
            attacks_table(Path(tmp) / "attacks")


if __name__ == "__main__":
    main()
