"""`osdag sweep`: the grid file, its rows, and the same table whichever way it runs.

Every expected number is worked out a second way: a dry-run row is the run of its seed
in `monte_carlo` and the object `osdag simulate --json` prints; an eval row is the
trial `osdag.llm.evaluate.evaluate` scores; serial, a local pool and a real Ray head
started here on loopback give byte-identical tables.
"""

from __future__ import annotations

import json
import os
import secrets
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import ROOT

PY = sys.executable


def osdag(*args, cwd=ROOT, env=None, timeout=300):
    e = dict(os.environ, PYTHONPATH=str(ROOT), RAY_USAGE_STATS_ENABLED="0", **(env or {}))
    return subprocess.run([PY, "-m", "osdag", *map(str, args)], cwd=cwd, env=e, capture_output=True, text=True,
                          timeout=timeout)


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def csv_rows(folder: Path) -> list[list[str]]:
    import csv

    return list(csv.reader((folder / "results.csv").read_text().splitlines()))


GRID = """osdag: 1
name: three-ways
run: simulate
plans: [../plans/task1.yaml, ../plans/task4.yaml]
axes:
  policy: [online, fixed]
  noise: [0, 10]
  faults: [0, 0.2]
  seed: {from: 3, count: 3}
"""


# -- the file: problems named by file, line and key ------------------------------------


@pytest.mark.parametrize("body, expected", [
    ("run: simulate\nplans: [../plans/task1.yaml]\naxis:\n  seed: [1]\n",
     "s.yaml:5: unknown field 'axis'; did you mean axes?"),
    ("run: simulate\nplans: [../plans/task1.yaml]\naxes:\n  drops: [0.1]\n",
     "s.yaml:6: axis 'drops' does not apply to run: simulate (it is an axis of execute"),
    ("run: simulate\nplans: [../plans/nope*.yaml]\n", "s.yaml:4: plans: '../plans/nope*.yaml' matches no file"),
    ("run: simulate\nplans: [../plans/task1.yaml]\naxes:\n  policy: [onlin]\n",
     "s.yaml:6: unknown policy 'onlin' (osdag policies lists them"),
    ("run: simulate\nplans: [../plans/task1.yaml]\naxes:\n  faults: [1.5]\n", "s.yaml:6: 'faults' must be ≤ 1, not 1.5"),
    ("run: execute\n", "s.yaml:1: run: execute needs `plans`"),
    ("run: simulate\nplans: [../plans/task1.yaml]\ncases: [paper]\n", "s.yaml:5: 'cases' belongs to run: eval"),
    ("run: simulate\nplans: [../plans/task1.yaml]\noutput: ../../../../../../../tmp/osdag-escape\n",
     "s.yaml:5: output folder ../../../../../../../tmp/osdag-escape is outside the workspace"),
])
def test_a_bad_sweep_file_is_refused_with_file_line_and_key(workspace, body, expected):
    f = write(workspace / "sweeps" / "s.yaml", "osdag: 1\nname: bad\n" + body)
    r = osdag("sweep", f, "-o", workspace / "out")
    assert r.returncode == 1, r.stderr
    assert expected in r.stderr.replace(str(f), "s.yaml")
    assert "Traceback" not in r.stderr and not (workspace / "out").exists()
    if "onlin" in body:
        assert "did you mean online?" in r.stderr


def test_osdag_schema_sweep_prints_the_shipped_schema():
    r = osdag("schema", "sweep")
    assert r.returncode == 0
    assert json.loads(r.stdout) == json.loads((ROOT / "schemas" / "sweep.schema.json").read_text())


# -- a row is a pure function of itself --------------------------------------------------


def test_a_dry_run_row_is_the_monte_carlo_run_of_its_seed_and_what_simulate_prints(workspace):
    from osdag.files.load import load_plan
    from osdag.run.sim import monte_carlo

    f = write(workspace / "sweeps" / "s.yaml", "osdag: 1\nname: seeds\nrun: simulate\nplans: [../plans/task5.yaml]\n"
              "axes:\n  noise: [0, 10]\n  faults: [0.2]\n  seed: [0, 1, 2, 3]\n")
    out = workspace / "out"
    r = osdag("sweep", f, "-o", out, "--workers", "2")
    assert r.returncode == 0, r.stderr
    rows = csv_rows(out)
    head, body = rows[0], rows[1:]
    assert len(body) == 8 and head[:7] == ["row", "key", "run", "plan", "noise", "faults", "seed"]
    plan = load_plan(workspace / "plans" / "task5.yaml")
    for line in body:
        rec = dict(zip(head, line))
        noise, seed = float(rec["noise"]), int(rec["seed"])
        mc = monte_carlo(plan, noise_pct=noise, runs=1, seed=seed, faults=0.2)
        assert float(rec["makespan"]) == pytest.approx(mc.makespans[0], abs=1e-9)
    # noise 0 and faults 0: the object `osdag simulate --json` prints, key for key
    f2 = write(workspace / "sweeps" / "one.yaml", "osdag: 1\nname: one\nrun: simulate\n"
               "plans: [../plans/task5.yaml]\naxes:\n  policy: [fixed]\n")
    r = osdag("sweep", f2, "-o", workspace / "one", "--workers", "1")
    assert r.returncode == 0, r.stderr
    rec = json.loads((workspace / "one" / "runs.jsonl").read_text())
    direct = json.loads(osdag("simulate", workspace / "plans" / "task5.yaml", "--policy", "fixed", "--json").stdout)
    assert rec["json"] == direct
    assert rec["params"] == {"run": "simulate", "plan": "plans/task5.yaml", "policy": "fixed", "durations": None,
                             "layout": 0.0, "noise": 0.0, "faults": 0.0, "seed": 0}


def test_an_eval_row_is_the_trial_evaluate_scores(workspace):
    from osdag.llm.bench import default_folder, load_cases
    from osdag.llm.evaluate import evaluate

    f = write(workspace / "sweeps" / "e.yaml", "osdag: 1\nname: ev\nrun: eval\ncases: [paper, cross-t1]\n"
              "axes:\n  arm: [reader, random]\n  seed: [0, 1]\n")
    r = osdag("sweep", f, "-o", workspace / "ev", "--workers", "2")
    assert r.returncode == 0, r.stderr
    head, *body = csv_rows(workspace / "ev")
    got = {(x["case"], x["arm"], x["seed"]): x["success"] for x in (dict(zip(head, b)) for b in body)}
    assert len(got) == 6 * 2 * 2
    cases = [c for c in load_cases(default_folder(), split="test") if c.category == "paper" or c.id == "cross-t1"]
    trials = evaluate(cases, ["reader", "random"], lambda t: None, trials=2, model_trials=2)
    want = {(t.case, t.arm, str(t.trial)): "true" if t.success else "false" for t in trials}
    for (case, arm, seed), ok in got.items():  # reader is deterministic: evaluate runs it once
        assert ok == want[(case, arm, seed if arm == "random" else "0")], (case, arm, seed)


# -- the same table three ways -------------------------------------------------------------


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def ray_head(tmp_path):
    """A real Ray head on loopback, started here (token authentication on, with a
    token of its own), stopped at the end."""
    pytest.importorskip("ray", reason="the ray extra is not installed")
    port = _free_port()
    env = dict(os.environ, RAY_USAGE_STATS_ENABLED="0", RAY_AUTH_TOKEN=secrets.token_hex(32))
    ray = str(Path(PY).with_name("ray"))
    temp = Path("/tmp") / f"osdag-ray-{os.getpid()}-{port}"  # ray's socket paths must stay short
    head = subprocess.Popen([ray, "start", "--head", "--node-ip-address", "127.0.0.1", "--port", str(port),
                             "--num-cpus", "2", "--include-dashboard=false", "--disable-usage-stats",
                             "--temp-dir", str(temp), "--block"],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 90
        while True:
            try:
                with socket.create_connection(("127.0.0.1", port), timeout=1):
                    break
            except OSError:
                if head.poll() is not None or time.monotonic() > deadline:
                    pytest.fail("the Ray head did not start")
                time.sleep(0.5)
        yield f"127.0.0.1:{port}", {"RAY_AUTH_TOKEN": env["RAY_AUTH_TOKEN"]}
    finally:
        os.killpg(head.pid, signal.SIGTERM)
        try:
            head.wait(timeout=5)
        except subprocess.TimeoutExpired:
            os.killpg(head.pid, signal.SIGKILL)
            head.wait(timeout=10)
        subprocess.run(["rm", "-rf", str(temp)], check=False)


def test_serial_a_local_pool_and_a_ray_head_give_identical_tables(workspace, ray_head):
    address, env = ray_head
    f = write(workspace / "sweeps" / "g.yaml", GRID)
    runs = {"serial": ["--workers", "1"], "pool": ["--workers", "2"], "ray": ["--ray", address]}
    for name, how in runs.items():
        r = osdag("sweep", f, "-o", workspace / name, *how, "--json", env=env, timeout=240)
        assert r.returncode == 0, (name, r.stderr[-2000:])
        out = json.loads(r.stdout)
        assert (out["backend"], out["runs"], out["ran"], out["failed"]) == (
            {"serial": "serial", "pool": "pool", "ray": "ray"}[name], 48, 48, 0)
    for file in ("results.csv", "runs.jsonl", "summary.csv"):
        serial = (workspace / "serial" / file).read_bytes()
        assert serial == (workspace / "pool" / file).read_bytes() == (workspace / "ray" / file).read_bytes(), file
    rows = csv_rows(workspace / "serial")
    assert len(rows) == 49 and [r[0] for r in rows[1:]] == [str(i) for i in range(48)]
    # faults 0.2 over picks: some runs retried a pick; faults 0 never did
    head = rows[0]
    retried = {(r[head.index("faults")], r[head.index("retried")] != "0") for r in rows[1:]}
    assert ("0", True) not in retried and ("0.2", True) in retried


def test_ray_needs_its_extra_or_says_so(workspace, monkeypatch):
    from osdag.sweep import backends

    monkeypatch.setitem(sys.modules, "ray", None)  # as if not installed
    with pytest.raises(Exception) as e:
        backends.Ray()
    assert "pip install 'osdag[ray]'" in str(e.value.problems[0])


# -- long work done right -----------------------------------------------------------------


def test_a_failing_run_is_recorded_with_its_message_and_the_sweep_goes_on(workspace):
    broken = (workspace / "plans" / "task1.yaml").read_text().replace("robot: arm_b", "robot: arm_z", 1)
    write(workspace / "plans" / "broken.yaml", broken)
    f = write(workspace / "sweeps" / "s.yaml", "osdag: 1\nname: half\nrun: simulate\n"
              "plans: [../plans/broken.yaml, ../plans/task1.yaml]\naxes:\n  seed: [0, 1]\n  noise: [5]\n")
    r = osdag("sweep", f, "-o", workspace / "out", "--workers", "2")
    assert r.returncode == 3, r.stderr
    head, *body = csv_rows(workspace / "out")
    rows = [dict(zip(head, b)) for b in body]
    assert [(x["plan"], x["status"]) for x in rows] == [("plans/broken.yaml", "error")] * 2 + [
        ("plans/task1.yaml", "ok")] * 2
    assert "arm_z" in rows[0]["error"] and "broken.yaml" in rows[0]["error"]
    assert "row 0 (plans/broken.yaml)" in r.stderr
    summary = (workspace / "out" / "summary.csv").read_text().splitlines()
    assert summary[1].startswith("all,,4,2,1.0,")  # 4 runs, 2 errors, every run that ran succeeded


def test_resume_runs_only_the_rows_the_table_lacks(workspace):
    f = write(workspace / "sweeps" / "g.yaml", GRID)
    full = workspace / "full"
    assert osdag("sweep", f, "-o", full, "--workers", "2").returncode == 0
    part = workspace / "part"
    part.mkdir()
    lines = (full / "runs.jsonl").read_text().splitlines(keepends=True)
    (part / "runs.jsonl").write_text("".join(lines[:20]) + lines[20][:37])  # as a killed sweep leaves it
    r = osdag("sweep", f, "-o", part, "--workers", "2")
    assert r.returncode == 1 and "already holds a sweep's results" in r.stderr and "--resume" in r.stderr
    r = osdag("sweep", f, "-o", part, "--workers", "2", "--resume", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert (out["ran"], out["skipped"]) == (28, 20)
    for file in ("results.csv", "runs.jsonl", "summary.csv"):
        assert (part / file).read_bytes() == (full / file).read_bytes(), file
    # one more seed: only its rows run, the others are kept
    more = write(workspace / "sweeps" / "g.yaml", GRID.replace("count: 3", "count: 4"))
    out = json.loads(osdag("sweep", more, "-o", part, "--resume", "--json").stdout)
    assert (out["runs"], out["ran"], out["skipped"]) == (64, 16, 48)


def test_resume_runs_again_the_rows_whose_files_changed(workspace):
    # a row's key covers its plan, scene and manifests: after an edit --resume reruns
    # exactly the rows that read the edited file, and their results follow the edit
    f = write(workspace / "sweeps" / "g.yaml", GRID)
    out = workspace / "out"
    assert osdag("sweep", f, "-o", out, "--workers", "2").returncode == 0
    before = {r[0]: r for r in csv_rows(out)[1:]}
    plan4 = workspace / "plans" / "task4.yaml"
    plan4.write_text(plan4.read_text() + "# edited: the same tasks\n")
    res = json.loads(osdag("sweep", f, "-o", out, "--resume", "--json").stdout)
    assert (res["ran"], res["skipped"]) == (24, 24)  # task4's 24 rows; task1's kept
    head, *after = csv_rows(out)
    key, span = head.index("key"), head.index("makespan")
    for r in after:  # a comment: same makespans, new keys for task4's rows only
        assert r[span] == before[r[0]][span]
        assert (r[key] == before[r[0]][key]) == (r[head.index("plan")] == "plans/task1.yaml")
    pick = workspace / "skills" / "pick.yaml"
    pick.write_text(pick.read_text().replace("base: 2.0", "base: 3.0"))
    res = json.loads(osdag("sweep", f, "-o", out, "--resume", "--json").stdout)
    assert (res["ran"], res["skipped"]) == (48, 0)  # every plan picks
    noiseless = [r for r in csv_rows(out)[1:] if r[head.index("noise")] == "0" and r[head.index("faults")] == "0"]
    assert noiseless and all(float(r[span]) > float(before[r[0]][span]) for r in noiseless)


def test_ctrl_c_stops_at_once_keeps_what_finished_and_resume_finishes(workspace):
    n = 3000
    f = write(workspace / "sweeps" / "big.yaml", "osdag: 1\nname: big\nrun: simulate\nplans: [../plans/task5.yaml]\n"
              f"axes:\n  noise: [10]\n  seed: {{from: 0, count: {n}}}\n")
    out = workspace / "out"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.Popen([PY, "-m", "osdag", "sweep", str(f), "-o", str(out), "--workers", "2"], cwd=ROOT, env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    journal = out / "runs.jsonl"
    deadline = time.monotonic() + 120
    while not (journal.exists() and journal.stat().st_size > 0):
        assert p.poll() is None and time.monotonic() < deadline, p.communicate()
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    t0 = time.monotonic()
    _, err = p.communicate(timeout=30)
    assert p.returncode == 130, err
    assert time.monotonic() - t0 < 15
    assert "--resume goes on" in err and "Traceback" not in err
    kept = csv_rows(out)[1:]
    assert 0 < len(kept) < n
    assert all(r[csv_rows(out)[0].index("status")] == "ok" for r in kept)
    r = osdag("sweep", f, "-o", out, "--workers", "2", "--resume", "--json")
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)
    assert (res["skipped"], res["ran"]) == (len(kept), n - len(kept))
    final = csv_rows(out)[1:]
    assert [r[0] for r in final] == [str(i) for i in range(n)]
    assert all(row in final for row in kept)


def test_progress_goes_to_stderr_with_runs_failures_and_time_left(workspace):
    f = write(workspace / "sweeps" / "g.yaml", GRID)
    r = osdag("sweep", f, "-o", workspace / "out", "--workers", "2")
    assert r.returncode == 0
    lines = [x for x in r.stderr.splitlines() if x.startswith("three-ways: ")]
    assert lines[-1] == "three-ways: 48/48 runs, 0 failed"
    assert any("left" in x for x in lines[:-1])
    assert "48 runs in" in r.stdout and "policy" in r.stdout  # the summary table
    import importlib.util

    if importlib.util.find_spec("matplotlib"):  # the plot extra
        assert (workspace / "out" / "summary.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_sweep_core_does_not_import_ray():
    code = ("import sys\nimport osdag.sweep.engine, osdag.sweep.backends, osdag.sweep.spec, osdag.cli.sweep, "
            "osdag.analysis.jobs\nprint(sorted(m for m in sys.modules if m.split('.')[0] == 'ray'))")
    r = subprocess.run([PY, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60,
                       env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert r.returncode == 0 and r.stdout.strip() == "[]", r.stderr


@pytest.mark.physics
@pytest.mark.slow
def test_a_physics_sweep_is_the_same_in_this_process_and_on_a_pool(workspace):
    pytest.importorskip("sapien")
    f = write(workspace / "sweeps" / "p.yaml", "osdag: 1\nname: phys\nrun: execute\nplans: [../plans/task1.yaml]\n"
              "axes:\n  faults: [0.3]\n  seed: [0, 1]\n")
    for name, w in (("serial", "1"), ("pool", "2")):
        r = osdag("sweep", f, "-o", workspace / name, "--workers", w, timeout=400)
        assert r.returncode == 0, r.stderr
    assert (workspace / "serial" / "runs.jsonl").read_bytes() == (workspace / "pool" / "runs.jsonl").read_bytes()
    head, *rows = csv_rows(workspace / "serial")
    assert [dict(zip(head, r))["success"] for r in rows] == ["true", "true"]


def test_the_shipped_example_runs_in_an_osdag_examples_copy(tmp_path):
    r = osdag("examples", tmp_path / "cell")
    assert r.returncode == 0 and (tmp_path / "cell" / "osdag.toml").is_file()  # one workspace
    t0 = time.monotonic()
    r = osdag("sweep", "examples/sweeps/policies.yaml", "-o", tmp_path / "out", "--workers", "2", "--json",
              cwd=tmp_path / "cell")
    assert r.returncode == 0, r.stderr
    assert time.monotonic() - t0 < 60  # seconds on a free machine
    out = json.loads(r.stdout)
    assert (out["runs"], out["failed"]) == (60, 0)  # 2 plans × 3 policies × 2 noise levels × 5 seeds
    mean = {s["value"]: s["mean"] for s in out["summary"] if s["axis"] == "policy"}
    assert mean["online"] < mean["fixed"] < mean["sequential"]  # the paper's order, under noise too


def test_a_worker_that_dies_fails_only_the_row_it_ran():
    from worker_targets import sweep_job

    from osdag.sweep.backends import Pool, Serial

    rows = [{"row": i} for i in range(12)]
    got = dict(Pool(2).map(sweep_job, {"crash": 5, "sleep": 0.05}, rows, slow=True))
    assert sorted(got) == list(range(12))
    assert got[5] == {"error": "the worker process died during this run"}
    assert all(got[i] == {"result": {"square": i * i}} for i in range(12) if i != 5)
    assert dict(Serial().map(sweep_job, {}, rows)) == {i: {"result": {"square": i * i}} for i in range(12)}


def test_a_torn_journal_line_does_not_swallow_the_next_record(tmp_path):
    # a sweep killed mid-write leaves a last line without its end; the next record is
    # written on a line of its own, so --resume finds it
    from osdag.sweep.table import JOURNAL, Journal, read_journal

    (tmp_path / JOURNAL).write_text('{"key": "aaa", "status": "ok"}\n{"key": "bb')
    j = Journal(tmp_path)
    j.add('{"key": "ccc", "status": "ok"}\n')
    j.close()
    assert set(read_journal(tmp_path)) == {"aaa", "ccc"}


def test_ctrl_c_after_a_crash_ends_the_fresh_pools_workers_too():
    # a worker died, its rows go on on a fresh pool; Ctrl-C (the engine closes the
    # backend) must end that pool's workers as well, not leave them running the rest
    from worker_targets import sweep_job

    from osdag.sweep.backends import Pool

    pool = Pool(2)
    it = pool.map(sweep_job, {"crash": 1, "sleep": 0.3}, [{"row": i} for i in range(40)], slow=True)
    got = [next(it) for _ in range(4)]  # the crash is seen by then: the rest run on the fresh pool
    assert (1, {"error": "the worker process died during this run"}) in got
    assert pool._inner is not None
    procs = list(pool._inner._ex._processes.values())
    assert procs and all(p.is_alive() for p in procs)
    pool.close()
    for p in procs:  # ended (terminated by close); a loaded machine may take a moment to reap them
        p.join(timeout=10)

    def running(pid: int) -> bool:  # by the kernel's word: is_alive() cannot tell a child that
        try:  # another waiter of this test process has already reaped
            with open(f"/proc/{pid}/stat") as f:
                return f.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
        except FileNotFoundError:
            return False

    assert not any(running(p.pid) for p in procs)
    assert pool._inner is None and pool._ex is None


def test_optimal_rows_are_the_same_run_after_run():
    # CP-SAT's search threads race (and its wall-clock limit depends on the load): task5
    # has several optimal schedules, and the default solve returned two of them in six
    # runs (not every time: it is a race). A sweep row solves by work done, with one
    # search worker: one answer.
    pytest.importorskip("ortools", reason="the opt extra is not installed")
    from osdag.analysis.jobs import simulate_row
    from osdag.files.load import load_plan
    from osdag.run.sim import simulate

    row = {"run": "simulate", "plan": "plans/task5.yaml", "policy": "optimal", "seed": 0, "noise": 0.0,
           "faults": 0.0, "layout": 0.0, "durations": None}
    outs = {json.dumps(simulate_row({"root": str(ROOT)}, row), sort_keys=True) for _ in range(6)}
    assert len(outs) == 1
    out = json.loads(outs.pop())
    assert out["solver_status"] == "OPTIMAL" and out["gap"] == 0.0
    # the optimum itself is the one the default (parallel, wall-clock) solve proves
    free = simulate(load_plan(ROOT / "plans" / "task5.yaml"), "optimal")
    assert free.extra["solver_status"] == "OPTIMAL" and abs(out["makespan"] - free.makespan) < 1e-6


# -- the loops that run through the engine -------------------------------------------------


def test_simulate_runs_on_workers_prints_the_same_numbers():
    # `simulate --runs` on 2 workers: the blocks start from the stream as monte_carlo's
    # one loop leaves it, so every number is the one-process run's
    args = ("simulate", "plans/task5.yaml", "--noise", "10", "--runs", "600", "--seed", "4", "--json")
    one, two = osdag(*args), osdag(*args, "--workers", "2")
    assert one.returncode == two.returncode == 0, two.stderr
    a, b = json.loads(one.stdout)["monte_carlo"], json.loads(two.stdout)["monte_carlo"]
    assert a == b and a["runs"] == 600
    r = osdag("simulate", "plans/task5.yaml", "--workers", "2")
    assert r.returncode == 2 and "--workers belongs to a Monte Carlo run" in r.stderr


def test_monte_carlo_blocks_with_a_wrong_prediction_run_again_and_agree(monkeypatch):
    # a block given a wrong start (as after a run that drew less) is run again from the
    # real state: the same makespans, in the same order, as one loop
    from osdag.files.load import load_plan
    from osdag.run import blocks
    from osdag.run.sim import monte_carlo, streams

    plan = load_plan(ROOT / "plans" / "task1.yaml")
    want = monte_carlo(plan, noise_pct=20.0, runs=300, seed=9)
    kw = dict(noise_pct=20.0, runs=300, seed=9, progress=None, faults=0.0, max_retries=3, fault_cost=1.17,
              durations=None, workers=2)
    spans, finished, faulted, again = blocks.block_runs(plan, "online", **kw)
    assert (tuple(spans), tuple(finished), again) == (want.makespans, want.finished, 0)  # every guess right
    real = blocks.predicted
    wrong = tuple(s.getstate() for s in streams(1234))
    monkeypatch.setattr(blocks, "predicted", lambda *a: [st if k % 2 == 0 else wrong for k, st in enumerate(real(*a))])
    spans, finished, faulted, again = blocks.block_runs(plan, "online", **kw)
    assert (tuple(spans), tuple(finished)) == (want.makespans, want.finished)
    assert again == 6  # 12 blocks of 25 runs, every second one guessed wrong


def test_the_pools_workers_end_when_the_sweep_is_killed():
    # the workers sit in sessions of their own (a fair share of a busy CPU): a signal
    # to the sweep's process group misses them, so they end with their parent itself
    code = ("import sys, time\nsys.path.insert(0, 'tests')\nfrom worker_targets import sweep_job\n"
            "from osdag.sweep.backends import Pool\np = Pool(2)\n"
            "it = p.map(sweep_job, {'sleep': 30}, [{'row': i} for i in range(4)], slow=True)\n"
            "import threading\nthreading.Thread(target=lambda: next(it), daemon=True).start()\n"
            "while not getattr(p, '_ex', None) or len(p._ex._processes) < 2: time.sleep(0.05)\n"
            "print(' '.join(map(str, p._ex._processes)), flush=True)\ntime.sleep(60)\n")
    proc = subprocess.Popen([PY, "-c", code], cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)),
                            stdout=subprocess.PIPE, text=True)
    pids = [int(x) for x in proc.stdout.readline().split()]
    assert len(pids) == 2
    assert all(os.getsid(p) == p for p in pids)  # each its own session
    proc.kill()
    proc.wait(timeout=10)
    deadline = time.monotonic() + 10
    alive = pids
    while alive and time.monotonic() < deadline:
        time.sleep(0.1)
        alive = [p for p in alive if _alive(p)]
    assert not alive, f"workers {alive} outlived the sweep"


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(") ")[1][0] != "Z"
    except (FileNotFoundError, IndexError):
        return False


def test_eval_trials_on_workers_are_the_trials_of_one_process():
    # `osdag eval --workers 2`: the arms without a model run on the engine's pool; every
    # trial (but its reasoning time, a wall time) is the one-process trial, in its order
    import dataclasses

    from osdag.llm.bench import default_folder, load_cases
    from osdag.llm.evaluate import evaluate

    cases = load_cases(default_folder(), split="test")
    arms = ["reader", "random", "first", "overlap"]
    plain = lambda trs: [dict(dataclasses.asdict(t), rt=None) for t in trs]  # noqa: E731
    one = evaluate(cases, arms, lambda t: None, trials=2)
    two = evaluate(cases, arms, lambda t: None, trials=2, workers=2)
    assert len(one) == len(cases) * (1 + 2 + 1 + 1)
    assert plain(one) == plain(two)
    assert 0 < sum(t.success for t in one) < len(one)  # the controls fail some, the reader passes some


def test_monte_carlo_blocks_predict_quantile_draws_too():
    # kinematic-style durations whose skills draw from measured quantiles beside skills
    # drawn from a normal, an odd count of each (a uniform drawn as such, between the
    # normals, left the stream's cached second normal where no prediction could tell):
    # every block's start is predicted right
    from osdag.files.load import load_plan
    from osdag.run import blocks
    from osdag.run.sim import CALIBRATED, Timed, monte_carlo

    plan = load_plan(ROOT / "plans" / "task4.yaml")  # 3 picks, 3 places: an odd count of each
    actions = sorted({t.action for t in plan.tasks})
    timed = Timed("kinematic", {t.id: 1.0 + 0.1 * t.id for t in plan.tasks},
                  noise_pct={a: 5.0 for a in actions}, spread={actions[0]: (0.9, 1.0, 1.0, 1.4)})
    assert 0 < sum(t.action == actions[0] for t in plan.tasks) < len(plan.tasks)  # a real mix
    want = monte_carlo(plan, noise_pct=CALIBRATED, runs=200, seed=3, durations=timed)
    spans, finished, _, again = blocks.block_runs(
        plan, "online", noise_pct=CALIBRATED, runs=200, seed=3, progress=None, faults=0.0, max_retries=3,
        fault_cost=1.17, durations=timed, workers=2)
    assert (tuple(spans), tuple(finished)) == (want.makespans, want.finished)
    assert again == 0
