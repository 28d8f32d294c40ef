"""Importers: public scheduling benchmarks as OSDAG plans.

* **Job shop** (`import_jssp`): the standard format — `#` comment lines, then
  `jobs machines`, then one line per job of `machine duration` pairs in processing order,
  machines numbered from 0. Machine k becomes robot `m{k}`, job j a workpiece object
  `job{j}`; operation k of job j is task `j * machines + k + 1`, on its machine, depending
  on the job's previous operation, with the instance's duration.
* **Standard Task Graph Set** (`import_stg`): first line n, then `id proc_time n_pred
  pred…` per task, with dummy zero-cost entry 0 and exit n+1, then `#` comments. Real
  task i becomes task i with `robot: any` on M identical robots `p1..pM`; the dummies
  are dropped (an edge to the entry or from the exit says nothing).

Both write, under the output folder, `plans/NAME.yaml`, `scenes/NAME.yaml`,
`robots/worker.yaml` and `skills/work.yaml` (a `work` skill with no preconditions and no
effects; every task carries its own `duration`) and an `osdag.toml` marking the folder
as a workspace, in the FORMATS.md contract, and return the plan file's path. The files
are written together and atomically (`osdag.files.atomic`). `jssp_plan` / `stg_plan`
give the same plan in memory.

Malformed input raises `OsdagError` naming the file and the line: a header beyond the
limits (`osdag.files.limits`: tasks, machines) before anything is allocated, and a
task graph with a cycle, which no schedule could finish.
"""

from __future__ import annotations

import re
from pathlib import Path

from osdag.errors import FileError as OsdagError, Problem  # every error raised here is a FileError
from osdag.files.limits import MAX_FILE_BYTES, MAX_ROBOTS, MAX_SECONDS, MAX_TASKS
from osdag.files.paths import read_text
from osdag.model import ANY, Task, toy_plan


def _name(path: Path, suffix: str = "") -> str:
    base = re.sub(r"[^a-z0-9-]+", "-", path.stem.lower()).strip("-") or "instance"
    return base + suffix


def _data_lines(path: Path) -> list[tuple[int, list[str]]]:
    try:
        text = read_text(path, "benchmark file", MAX_FILE_BYTES)
    except OsdagError as e:
        why = e.problems[0].message
        raise OsdagError(f"cannot read: {'no such file' if why.startswith('no such') else why}", path) from None
    out = []
    for no, line in enumerate(text.splitlines(), 1):
        s = line.split("#", 1)[0].strip()
        if s:
            out.append((no, s.split()))
    return out


def _ints(path: Path, no: int, fields: list[str], what: str) -> list[int]:
    long = next((x for x in fields if len(x.lstrip("+-")) > 15), None)
    if long is not None:
        raise OsdagError(Problem(str(path), f"number {long[:20]!r}… is out of range", no))
    try:
        return [int(x) for x in fields]
    except ValueError:
        shown = " ".join(fields)
        raise OsdagError(Problem(str(path), f"expected integers ({what}), got "
                                 f"{shown[:60] + ('…' if len(shown) > 60 else '')!r}", no)) from None


def _header(path: Path, lines, count: int, what: str, empty: str) -> list[int]:
    """The first data line as `count` positive integers, or a problem naming the line."""
    if not lines:
        raise OsdagError(f"{empty} (expected {what})", path)
    no, head = lines[0]
    hv = _ints(path, no, head, what)
    if len(hv) != count or any(v <= 0 for v in hv):
        raise OsdagError(Problem(str(path), f"first line must be {what}", no))
    return hv


def parse_jssp(path: Path | str) -> tuple[int, int, list[list[tuple[int, int]]]]:
    """(jobs, machines, per job the list of (machine, duration))."""
    path = Path(path)
    lines = _data_lines(path)
    n, m = _header(path, lines, 2, "`jobs machines` (two positive integers)", "empty job-shop file")
    no = lines[0][0]
    if m > MAX_ROBOTS:
        raise OsdagError(Problem(str(path), f"{m:,} machines, over the limit of {MAX_ROBOTS:,} robots", no))
    if n * m > MAX_TASKS:
        raise OsdagError(Problem(str(path), f"{n:,} jobs × {m:,} machines is {n * m:,} tasks, over the "
                                 f"limit of {MAX_TASKS:,}", no))
    if len(lines) - 1 < n:
        raise OsdagError(Problem(str(path), f"{n} jobs declared, {len(lines) - 1} job lines found"))
    jobs = []
    for no, fields in lines[1 : n + 1]:
        v = _ints(path, no, fields, "machine duration pairs")
        if len(v) % 2:
            raise OsdagError(Problem(str(path), "odd number of fields (expected machine duration pairs)", no))
        ops = list(zip(v[::2], v[1::2]))
        if len(ops) > m:
            raise OsdagError(Problem(str(path), f"a job of {len(ops)} operations on {m} machines: "
                                     "the standard format gives each job one operation per machine", no))
        for mach, dur in ops:
            if not 0 <= mach < m:
                raise OsdagError(Problem(str(path), f"machine {mach} out of range 0..{m - 1}", no))
            if dur < 0:
                raise OsdagError(Problem(str(path), f"negative duration {dur}", no))
            if dur > MAX_SECONDS:
                raise OsdagError(Problem(str(path), f"duration {dur} over the limit of {MAX_SECONDS:g} s", no))
        jobs.append(ops)
    return n, m, jobs


def parse_stg(path: Path | str) -> dict[int, tuple[int, tuple[int, ...]]]:
    """Real task id → (processing time, predecessor ids), dummies removed."""
    path = Path(path)
    lines = _data_lines(path)
    (n,) = _header(path, lines, 1, "the task count", "empty STG file")
    if n > MAX_TASKS:
        raise OsdagError(Problem(str(path), f"{n:,} tasks, over the limit of {MAX_TASKS:,}", lines[0][0]))
    raw: dict[int, tuple[int, tuple[int, ...]]] = {}
    for no, fields in lines[1:]:
        v = _ints(path, no, fields, "id proc_time n_pred pred...")
        if len(v) < 3 or len(v) != 3 + v[2]:
            raise OsdagError(Problem(str(path), "expected `id proc_time n_pred` and n_pred predecessor ids", no))
        tid, proc, _, *preds = v
        if tid in raw:
            raise OsdagError(Problem(str(path), f"task {tid} defined twice", no))
        if proc < 0:
            raise OsdagError(Problem(str(path), f"negative processing time {proc}", no))
        if proc > MAX_SECONDS:
            raise OsdagError(Problem(str(path), f"processing time {proc} over the limit of {MAX_SECONDS:g}", no))
        if len(raw) > n + 1:
            raise OsdagError(Problem(str(path), f"more task lines than the {n} tasks (+ 2 dummies) declared", no))
        raw[tid] = (proc, tuple(preds))
    if set(raw) != set(range(n + 2)):
        missing = sorted(set(range(n + 2)) - set(raw))[:5]
        raise OsdagError(Problem(str(path), f"expected tasks 0..{n + 1} (dummies included); missing {missing}"))
    out = {}
    for tid in range(1, n + 1):
        proc, preds = raw[tid]
        bad = [p for p in preds if not 0 <= p <= n]
        if bad:
            raise OsdagError(Problem(str(path), f"task {tid}: unknown predecessor {bad[0]}"))
        out[tid] = (proc, tuple(p for p in preds if p != 0))
    cycle = _cycle(out)
    if cycle:
        raise OsdagError(Problem(str(path), "the task graph has a cycle: "
                                 + " → ".join(map(str, cycle)) + "; no schedule can finish it"))
    return out


def _cycle(graph: dict[int, tuple[int, tuple[int, ...]]]) -> list[int] | None:
    """One cycle [a, b, …, a] of `task → predecessors`, in linear time, or None."""
    missing = {t: len(set(p)) for t, (_, p) in graph.items()}
    succ: dict[int, list[int]] = {t: [] for t in graph}
    for t, (_, preds) in graph.items():
        for p in set(preds):
            succ[p].append(t)
    ready = [t for t, k in missing.items() if k == 0]
    while ready:
        t = ready.pop()
        for s in succ[t]:
            missing[s] -= 1
            if missing[s] == 0:
                ready.append(s)
    left = {t for t, k in missing.items() if k > 0}
    if not left:
        return None
    # every task left waits on another task left: walk back until one repeats
    node, seen = min(left), {}
    while node not in seen:
        seen[node] = len(seen)
        node = next(p for p in graph[node][1] if p in left)
    walk = list(seen)[seen[node]:][::-1]  # in the order the tasks would have to run
    i = walk.index(min(walk))
    walk = walk[i:] + walk[:i]
    return walk + [walk[0]]


def jssp_tasks(path: Path | str) -> tuple[list[Task], list[str]]:
    n, m, jobs = parse_jssp(path)
    tasks = []
    for j, ops in enumerate(jobs):
        for k, (mach, dur) in enumerate(ops):
            tid = j * m + k + 1
            deps = (tid - 1,) if k else ()
            tasks.append(Task(tid, f"m{mach}", "work", f"job{j}", None, deps, float(dur)))
    return tasks, [f"m{k}" for k in range(m)]


def stg_tasks(path: Path | str, robots: int) -> tuple[list[Task], list[str]]:
    if not 1 <= robots <= MAX_ROBOTS:
        raise OsdagError(f"--robots must be between 1 and {MAX_ROBOTS:,}, not {robots}", path)
    g = parse_stg(path)
    # one object per task: the dispatcher never runs two tasks on one object at once
    tasks = [Task(tid, ANY, "work", f"w{tid}", None, preds, float(p)) for tid, (p, preds) in g.items()]
    return tasks, [f"p{i}" for i in range(1, robots + 1)]


def jssp_plan(path: Path | str):
    tasks, robots = jssp_tasks(path)
    return toy_plan(tasks, tuple(robots), _name(Path(path)))


def stg_plan(path: Path | str, robots: int):
    tasks, rs = stg_tasks(path, robots)
    return toy_plan(tasks, tuple(rs), _name(Path(path), f"-m{robots}"))


# -- writing the manifests ------------------------------------------------------------


def _yaml(data: dict) -> str:
    import yaml

    return yaml.safe_dump(data, sort_keys=False, default_flow_style=None)


WORKSPACE_NOTE = ("# An OSDAG workspace (written by `osdag import`): the paths in its plans and\n"
                  "# scenes stay inside this folder.\n")


def yaml_nodes(data) -> int:
    """The YAML nodes `data` takes (a mapping: itself, each key and each value), counted
    without recursion: what the reader counts against MAX_YAML_NODES."""
    n, stack = 0, [data]
    while stack:
        v = stack.pop()
        n += 1
        if isinstance(v, dict):
            n += len(v)  # the keys
            stack.extend(v.values())
        elif isinstance(v, list):
            stack.extend(v)
    return n


def _changed(files: list[tuple[Path, str]]) -> list[Path]:
    """The targets that exist with other contents than `files` would give them (a user's
    edits, another instance): an import does not replace them without force."""
    import os

    out = []
    for path, text in files:
        if not os.path.lexists(path):
            continue
        try:
            same = path.is_file() and not path.is_symlink() and path.stat().st_size == len(text.encode()) \
                and path.read_text(encoding="utf-8") == text
        except (OSError, UnicodeDecodeError):
            same = False
        if not same:
            out.append(path)
    return out


def write_instance(tasks: list[Task], robots: list[str], name: str, out_dir: Path | str,
                   instruction: str, inputs: tuple[Path | str, ...] = (), *, force: bool = False) -> Path:
    """Plan, scene, robot and skill manifests for a pure scheduling instance. The plan is
    YAML, or JSON when YAML would hold more than MAX_YAML_NODES nodes (which the YAML
    reader refuses). Unless `force`, files that exist with other contents are refused."""
    from osdag.files.atomic import write_files
    from osdag.files.limits import MAX_YAML_NODES

    out = Path(out_dir)
    objects = list(dict.fromkeys(t.object for t in tasks))
    files: list[tuple[Path, str]] = []

    def _write(path: Path, data: dict) -> None:
        files.append((path, _yaml(data)))

    _write(out / "skills" / "work.yaml", {
        "osdag": 1, "name": "work", "needs_destination": False,
        "duration": {"base": 1.0}, "preconditions": [], "effects": [],
    })
    _write(out / "robots" / "worker.yaml", {
        "osdag": 1, "name": "worker", "kind": "manipulator", "reach": 1000.0, "skills": ["work"],
    })
    _write(out / "scenes" / f"{name}.yaml", {
        "osdag": 1, "name": name,
        "robots": [{"id": r, "manifest": "../robots/worker.yaml", "base": [float(i), 0.0, 0.0]}
                   for i, r in enumerate(robots)],
        # one spot each, 20 cm apart (a scene's objects may not overlap); the tasks carry
        # their durations, so where a workpiece lies changes no schedule
        "objects": [{"id": o, "kind": "workpiece", "position": [0.2 * (k % 50), 1.0 + 0.2 * (k // 50), 0.0]}
                    for k, o in enumerate(objects)],
    })
    plan = {
        "osdag": 1, "name": name, "instruction": instruction,
        "scene": f"../scenes/{name}.yaml",
        "tasks": [{
            "id": t.id,
            "robot": t.robot if isinstance(t.robot, str) else list(t.robot),
            "action": t.action, "object": t.object,
            "dependencies": list(t.dependencies),
            "duration": int(t.duration) if t.duration is not None and float(t.duration).is_integer() else t.duration,
        } for t in tasks],
    }
    if yaml_nodes(plan) > MAX_YAML_NODES:  # past what the YAML reader takes: JSON, read ten times faster
        import json

        p = out / "plans" / f"{name}.json"
        files.append((p, json.dumps(plan, separators=(",", ":")).replace(',{"id"', ',\n{"id"') + "\n"))
    else:
        p = out / "plans" / f"{name}.yaml"
        _write(p, plan)
    if not (out / "osdag.toml").exists():
        files.append((out / "osdag.toml", WORKSPACE_NOTE))
    if not force and (there := _changed(files)):
        more = f" (and {len(there) - 1} more)" if len(there) > 1 else ""
        raise OsdagError(f"already exists with other contents{more}: an import does not replace "
                         f"an instance's files (your edits?); nothing was written (--force replaces them)",
                         there[0])
    write_files(files, inputs=inputs, what="imported instance", base=out)
    return p


def import_jssp(file: Path | str, out_dir: Path | str, *, force: bool = False) -> Path:
    """Write the job-shop instance `file` as OSDAG manifests under `out_dir`."""
    file = Path(file)
    tasks, robots = jssp_tasks(file)
    return write_instance(tasks, robots, _name(file), out_dir,
                          f"Job-shop instance {file.name}: {len(robots)} machines as robots.", (file,),
                          force=force)


def import_stg(file: Path | str, robots: int, out_dir: Path | str, *, force: bool = False) -> Path:
    """Write the STG graph `file` on `robots` identical robots (a pool) under `out_dir`."""
    file = Path(file)
    tasks, rs = stg_tasks(file, robots)
    return write_instance(tasks, rs, _name(file, f"-m{robots}"), out_dir,
                          f"Standard Task Graph {file.name} on {robots} identical robots.", (file,),
                          force=force)
