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

Then the second pass (issue 24): each refusal in a fresh process of its own, with the
time to refuse and the growth of that process's peak memory while it did (so no case
hides behind an earlier one's peak) — slow YAML and long tokens, the did-you-mean hint
over 200,000 ids, the live server's hostile requests, hostile model servers on
loopback. The target: every refusal within 1 s and 200 MB (the drip is cut at its
`--timeout`, which is the bound there).

    python benchmarks/hostile.py                 # 20k and 100k tasks (JSON), 20k (YAML)
    python benchmarks/hostile.py 5000 --yaml-max 5000
    python benchmarks/hostile.py --only-second-pass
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


def _hwm_mb() -> float | None:
    """This process's own peak memory (Linux VmHWM; ru_maxrss is inherited across exec)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return None


def _reset_hwm() -> float:
    """Start counting the peak from now (Linux: clear_refs 5); the memory in use now."""
    try:
        Path("/proc/self/clear_refs").write_text("5")
    except OSError:
        pass
    got = _hwm_mb()
    return got if got is not None else peak_mb()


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


# -- the second pass (issue 24): one fresh process per refusal ----------------------------

HEAD = "osdag: 1\nname: big\nscene: ../examples/scenes/task1.yaml\n"


def second_pass_files(folder: Path) -> list[tuple[str, str, str]]:
    """(name, kind, argument) of each case; the files are written here, once."""
    plans = folder / "plans"
    plans.mkdir(parents=True, exist_ok=True)
    (folder / "osdag.toml").write_text("")
    import shutil

    for part in ("examples", "robots", "skills"):
        shutil.copytree(ROOT / part, folder / part)
    out = []

    def put(name: str, file: str, text: str, kind: str = "load") -> None:
        (plans / file).write_text(text)
        out.append((name, kind, str(plans / file)))

    put("YAML flow list, 3.2M scalars", "flow.yaml", HEAD + "x: [" + ",".join(["1"] * 3_200_000) + "]\n")
    put("YAML flow list, one per line", "flowlines.yaml", HEAD + "x: [\n" + ",\n".join(["1"] * 3_200_000) + "]\n")
    put("YAML block list, 3.2M items", "block.yaml", HEAD + "x:\n" + "  - 1\n" * 3_200_000)
    put("YAML mapping, 1.6M keys", "keys.yaml", HEAD + "x:\n" + "".join(f"  k{i}: 1\n" for i in range(1_600_000)))
    put("YAML key of 60 MB", "key.yaml", HEAD + "k" * 60_000_000 + ": 1\n")
    put("YAML robot id of 5 MB", "rid.yaml", HEAD + "tasks:\n  - {id: 1, robot: " + "r" * 5_000_000
        + ", action: pick, object: red_cube, dependencies: []}\n")
    put("JSON robot id of 5 MB", "rid.json", '{"osdag": 1, "name": "big", "scene": "../examples/scenes/task1.yaml",'
        ' "tasks": [{"id": 1, "robot": "' + "r" * 5_000_000 + '", "action": "pick", "object": "red_cube", '
        '"dependencies": []}]}')
    rid = "r" * 200_000
    put("10 tasks, 1 MB robot ids", "rids1m.yaml", HEAD + "tasks:\n" + "".join(
        f"  - {{id: {i}, robot: {'r' * 1_000_000}, action: pick, object: red_cube, dependencies: []}}\n"
        for i in range(1, 11)))
    put("10 tasks, 200 KB robot ids", "rids.yaml", HEAD + "tasks:\n" + "".join(
        f"  - {{id: {i}, robot: {rid}, action: pick, object: red_cube, dependencies: []}}\n" for i in range(1, 11)))
    put("JSON text with raw C1 (CSI)", "c1.json", '{"osdag": 1, "name": "big", "scene": "../examples/scenes/task1.yaml",'
        ' "tasks": [{"id": 1, "robot": "arm_a\u009b2J", "action": "pick", "object": "red_cube", "dependencies": []}]}')
    scene = {"osdag": 1, "name": "many", "robots": [{"id": "arm_a", "manifest": "../../robots/arm.yaml",
                                                      "base": [0.0, 0.0, 0.0]}],
             "objects": [{"id": f"part_{k:06d}", "kind": "cube", "position": [0.2 * (k % 500), 0.5 + 0.2 * (k // 500),
                                                                             0.0]} for k in range(200_000)]}
    (folder / "examples" / "scenes" / "many.json").write_text(json.dumps(scene))
    put("200,000-object scene, valid (baseline)", "many-ok.json", json.dumps({
        "osdag": 1, "name": "many", "scene": "../examples/scenes/many.json", "tasks": [
            {"id": 1, "robot": "arm_a", "action": "pick", "object": "part_001234", "dependencies": []}]}))
    put("200,000-object scene, one typo", "many.json", json.dumps({
        "osdag": 1, "name": "many", "scene": "../examples/scenes/many.json", "tasks": [
            {"id": 1, "robot": "arm_a", "action": "pick", "object": "part_01234x", "dependencies": []}]}))
    out.append(("did-you-mean alone, 200,000 ids", "hint", ""))
    for req in ("Host: 127.0.0.1.evil.example", "Content-Length: 300 MB", "chunked body, 32 MB",
                "JSON nested 30,000 deep", '"task": Infinity'):
        out.append((f"live: {req}", "live", req))
    for ans in ("a good answer (the baseline)", "drip a byte a second (--timeout 3)", "gzip inflating to 1 GB",
                "truncated JSON, HTTP 200", "10,000 chained tasks"):
        out.append((f"model: {ans}", "model", ans))
    return out


def _live_case(req: str) -> tuple[float, str, float]:
    import socket

    from osdag.core.dispatch import Start
    from osdag.live.session import LiveServer
    from osdag.run.events import Feed

    plan = load_plan(ROOT / "plans" / "human-robot.yaml")
    feed = Feed(plan)
    feed.ask(Start(plan.by_id[3], "worker", 0.0, 3.65))
    server = LiveServer(feed, "127.0.0.1", 0).start()
    host = f"127.0.0.1:{server.port}"
    try:
        before = _reset_hwm()  # the server is up: count what the request costs
        t0 = time.perf_counter()
        with socket.create_connection(("127.0.0.1", server.port), timeout=30) as sock:
            ctype = "Content-Type: application/json\r\n"
            if req.startswith("Host"):
                sock.sendall(f"GET /api/state HTTP/1.1\r\nHost: 127.0.0.1.evil.example:{server.port}\r\n\r\n".encode())
            elif req.startswith("Content-Length"):
                sock.sendall(f"POST /api/answer HTTP/1.1\r\nHost: {host}\r\n{ctype}Content-Length: 314572800\r\n\r\n{{".encode())
            elif req.startswith("chunked"):
                sock.sendall(f"POST /api/answer HTTP/1.1\r\nHost: {host}\r\n{ctype}Transfer-Encoding: chunked\r\n\r\n".encode())
                chunk = b"%x\r\n%s\r\n" % (16384, b" " * 16384)
                try:
                    for _ in range(2000):
                        sock.sendall(chunk)
                except OSError:
                    pass
            else:
                body = b"[" * 30_000 + b"]" * 30_000 if "nested" in req else \
                    b'{"robot": "worker", "task": Infinity, "attempt": 1, "verdict": "done"}'
                sock.sendall(f"POST /api/answer HTTP/1.1\r\nHost: {host}\r\n{ctype}Content-Length: {len(body)}"
                             "\r\nConnection: close\r\n\r\n".encode() + body)
            reply = sock.recv(4096).decode("latin-1")
        secs = time.perf_counter() - t0
    finally:
        server.stop()
    status = reply.split("\r\n", 1)[0]
    text = reply.split("\r\n\r\n", 1)[-1]
    return secs, f"{status}: {text[:80]}", before


def _model_case(ans: str) -> tuple[float, str, float]:
    from typer.testing import CliRunner

    sys.path.insert(0, str(ROOT / "tests"))
    from test_hostile_llm import CHAT, INSTR, SCENE1, Hostile, drip_body, gzip_bomb  # noqa: E402

    from osdag.cli.app import app
    import openai  # noqa: F401  (imported before the clock starts: the row is the answer, not start-up)
    import osdag.cli.llm  # noqa: F401
    import osdag.llm.openai_backend  # noqa: F401
    import osdag.llm.planner  # noqa: F401

    if ans.startswith("drip"):
        behave = drip_body
    else:
        if ans.startswith("gzip"):
            body, enc = gzip_bomb(1 << 30), "gzip"
        elif ans.startswith("a good"):
            moves = [{"object": c, "destination": c.replace("cube", "bowl"), "after": []}
                     for c in ("red_cube", "blue_cube", "green_cube", "yellow_cube")]
            body, enc = json.dumps(dict(CHAT, choices=[{"index": 0, "finish_reason": "stop", "message": {
                "role": "assistant", "content": json.dumps({"moves": moves})}}])).encode(), None
        elif ans.startswith("truncated"):
            body, enc = json.dumps(CHAT).encode()[:37], None
        else:
            tasks = [{"id": i, "robot": "arm_a", "action": "pick" if i % 2 else "place", "object": "red_cube",
                      "destination": None if i % 2 else "red_bowl", "dependencies": [i - 1] if i > 1 else []}
                     for i in range(1, 10_001)]
            body, enc = json.dumps(dict(CHAT, choices=[{"index": 0, "finish_reason": "stop", "message": {
                "role": "assistant", "content": json.dumps({"tasks": tasks})}}])).encode(), None

        def behave(h):
            h.send_response(200)
            h.send_header("Content-Type", "application/json")
            if enc:
                h.send_header("Content-Encoding", enc)
            h.send_header("Content-Length", str(len(body)))
            h.end_headers()
            h.wfile.write(body)
    with Hostile(behave) as srv, tempfile.TemporaryDirectory() as home:
        env = {"OSDAG_LLM_CONFIG": "", "OPENAI_BASE_URL": srv.url, "OPENAI_API_KEY": "x", "HOME": home}
        args = ["plan", INSTR, "--scene", str(SCENE1), "-b", "openai", "-m", "m", "--attempts", "1",
                "--timeout", "3"] + (["--mode", "tasks"] if ans.startswith("10,000") else [])
        before = _reset_hwm()  # the stand-in and its body are ready: count what the answer costs
        t0 = time.perf_counter()
        r = CliRunner().invoke(app, args, env=env)
        secs = time.perf_counter() - t0
    lines = [x for x in r.output.splitlines() if x.startswith("osdag:")] or r.output.splitlines()[-1:]
    return secs, f"exit {r.exit_code}: {lines[-1] if lines else ''}", before


def _hint_case() -> tuple[float, str]:
    from osdag.core.validate import did_you_mean

    ids = [f"part_{i:06d}" for i in range(200_000)]
    t0 = time.perf_counter()
    h = did_you_mean("part_01234x", ids)
    return time.perf_counter() - t0, h


def child(kind: str, arg: str) -> None:
    """One case in this fresh process: print {seconds, grow_mb, message} as JSON."""
    gc.collect()
    before = _reset_hwm()
    if kind == "load":
        path = Path(arg)
        t0 = time.perf_counter()
        try:
            problems = validate(load_plan(path, allow_outside=True))
            msg = str(problems[0]) if problems else "valid"
        except OsdagError as e:
            msg = str(e.problems[0])
        secs = time.perf_counter() - t0
        msg = msg.replace(str(path.parent) + os.sep, "")
    elif kind == "live":
        secs, msg, before = _live_case(arg)
    elif kind == "model":
        secs, msg, before = _model_case(arg)
    else:
        secs, msg = _hint_case()
    after = _hwm_mb()
    print(json.dumps({"seconds": secs, "grow_mb": (after if after is not None else peak_mb()) - before,
                      "message": msg}))


def second_pass_table(folder: Path) -> None:
    import subprocess

    print()
    print(f"{'refused input (issue 24)':<40} {'seconds':>8} {'peak +MB':>9}  message")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for name, kind, arg in second_pass_files(folder):
        try:
            r = subprocess.run([sys.executable, __file__, "--child", kind, arg], capture_output=True, text=True,
                               timeout=300, env=env)
            row = json.loads(r.stdout.strip().splitlines()[-1])
        except (subprocess.TimeoutExpired, ValueError, IndexError):
            print(f"{name:<40} {'FAILED':>8}  {(r.stderr or '')[-200:]!r}")
            continue
        print(f"{name:<40} {row['seconds']:>7.2f}s {row['grow_mb']:>8.0f}  {row['message'][:110]}")
        sys.stdout.flush()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sizes", nargs="*", type=int, default=[20_000, 100_000])
    ap.add_argument("--yaml-max", type=int, default=20_000, help="largest size also tried as YAML")
    ap.add_argument("--no-attacks", action="store_true", help="only the plans table")
    ap.add_argument("--only-second-pass", action="store_true", help="only the issue-24 table")
    ap.add_argument("--child", nargs=2, metavar=("KIND", "ARG"), help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        return child(*a.child)
    with tempfile.TemporaryDirectory() as tmp:
        if not a.only_second_pass:
            plans_table(Path(tmp), a.sizes, a.yaml_max)
            if not a.no_attacks:
                attacks_table(Path(tmp) / "attacks")
        second_pass_table(Path(tmp) / "second")


if __name__ == "__main__":
    main()
