"""The command line as a user meets it: each command, its output, its exit status."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from osdag.cli.app import app
from osdag.files.load import load_plan
from osdag.run.sim import simulate

from conftest import ROOT, vector_root

runner = CliRunner()
TASK1 = str(ROOT / "plans" / "task1.yaml")
TASK5 = str(ROOT / "plans" / "task5.yaml")


def run(*args, input=None):
    return runner.invoke(app, list(args), input=input)


def test_validate_says_valid():
    r = run("validate", TASK5)
    assert r.exit_code == 0
    assert "valid — 16 tasks" in r.output


def test_simulate_json_is_the_formats_object():
    vec = vector_root() / "handoff-two-arms"
    r = run("simulate", str(vec / "plans" / "plan.yaml"), "--json")
    assert r.exit_code == 0
    out = json.loads(r.output)
    expected = json.loads((vec / "expected" / "online.json").read_text())
    assert {k: out[k] for k in ("plan", "policy", "makespan")} == {
        k: expected[k] for k in ("plan", "policy", "makespan")}
    assert [{k: t[k] for k in ("id", "robot", "start", "end")} for t in out["tasks"]] == expected["tasks"]


def test_simulate_prints_gantt_idle_and_critical_path():
    r = run("simulate", TASK5)
    assert r.exit_code == 0
    assert "task5-cubes-handoff — policy online: makespan 22.57 s" in r.output
    assert "arm_a |1 pick red" in r.output and "arm_b #5 pick yel" in r.output  # # opens a critical bar
    assert "red…" in r.output  # a label cut to its bar says so
    assert "critical path" in r.output and "idle" in r.output


def test_simulate_fixed_writes_a_gantt_png(tmp_path: Path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "t5.png"
    r = run("simulate", TASK5, "--policy", "fixed", "--gantt", str(out))
    assert r.exit_code == 0, r.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "makespan 34.47 s" in r.output


def test_simulate_rejects_an_unknown_policy():
    r = run("simulate", TASK1, "--policy", "fastest")
    assert r.exit_code == 2
    assert "unknown policy 'fastest'" in r.output


def test_monte_carlo_is_reproducible_and_centred():
    a = json.loads(run("simulate", TASK1, "--json", "--noise", "10", "--runs", "40", "--seed", "3").output)
    b = json.loads(run("simulate", TASK1, "--json", "--noise", "10", "--runs", "40", "--seed", "3").output)
    assert a["monte_carlo"] == b["monte_carlo"]
    mc = a["monte_carlo"]
    assert mc["runs"] == 40 and mc["minimum"] <= mc["p50"] <= mc["p95"] <= mc["maximum"]
    # the makespan of two parallel lanes is a max of sums: noise pushes the mean up a little
    assert a["makespan"] * 0.95 < mc["mean"] < a["makespan"] * 1.15


def test_zero_noise_monte_carlo_equals_the_dry_run():
    r = json.loads(run("simulate", TASK1, "--json", "--noise", "0", "--runs", "3").output)
    assert r["monte_carlo"]["p50"] == r["makespan"] == r["monte_carlo"]["maximum"]


def test_graph_mermaid_marks_robots_and_the_critical_path():
    r = run("graph", TASK5, "--format", "mermaid")
    assert r.exit_code == 0
    assert r.output.startswith("flowchart LR")
    assert "t1 ==> t2" in r.output  # on the critical path 1 → 2 → 3 → 4
    assert "t5 --> t6" in r.output
    assert "class t1,t2,t3,t4 critical" in r.output


def test_graph_dot_has_one_lane_per_robot(tmp_path: Path):
    out = tmp_path / "g.dot"
    r = run("graph", TASK5, "-f", "dot", "-o", str(out))
    assert r.exit_code == 0
    text = out.read_text()
    assert text.count("subgraph") == 2 and 'label="arm_a"' in text and 't1 -> t2 [color="#d62728"' in text


def test_bench_prints_each_scenarios_makespans_as_a_second_method_gives_them():
    # the expected makespans come from test_scenarios' second method (the YAML read by
    # its own code, durations by its own arithmetic, the naive scheduler of reference.py)
    import reference
    from test_scenarios import second_method

    r = run("bench", "--plans", str(ROOT / "plans"))
    assert r.exit_code == 0 and r.exception is None
    rows = {line.split()[0]: line for line in r.output.splitlines()[2:]}
    js = {x["plan"]: x for x in json.loads(run("bench", "--plans", str(ROOT / "plans"), "--json").output)}
    assert len(rows) == len(js) == 5
    for path in sorted((ROOT / "plans").glob("task*.yaml")):
        name = load_plan(path).name
        tasks, robots = second_method(path)
        want = {p: max(e for _, e in reference.simulate(tasks, robots, p).values())
                for p in ("online", "fixed", "sequential")}
        for p, m in want.items():
            assert js[name][p] == pytest.approx(m, abs=1e-6), (name, p)
        cells = rows[name].split()
        assert cells[1:4] == [f"{want['online']:.1f}s", f"{want['fixed']:.1f}s", f"{want['sequential']:.1f}s"]
        assert cells[4] == f"{1 - want['online'] / want['fixed']:.0%}"
    # and the paper's own numbers stand beside ours where it reports them
    assert "26.0 / 41.6 s" in rows["task5-cubes-handoff"] and "15.2 / 22.7 s" in rows["task4-ordered-packing"]


def test_policies_lists_every_registered_policy_with_what_it_does():
    from osdag.policies.registry import POLICIES

    r = run("policies")
    assert r.exit_code == 0 and r.exception is None
    lines = r.output.splitlines()
    assert [line.split()[0] for line in lines] == sorted(POLICIES)
    for line, name in zip(lines, sorted(POLICIES)):
        assert POLICIES[name].description in line


def test_human_tasks_are_asked_on_the_terminal():
    plan = str(ROOT / "plans" / "human-robot.yaml")
    r = run("simulate", plan, "--ask-humans", input="done\nfailed\ndone\ndone\ndone\n")
    assert r.exit_code == 0, r.output
    assert "Human worker: task 3 — pick green_cube" in r.output
    assert r.output.count("is task 4 (place green_cube → green_bowl) done?") == 2  # failed once, retried


def test_human_who_stops_answering_fails_the_task_without_hanging():
    plan = str(ROOT / "plans" / "human-robot.yaml")
    r = subprocess.run([sys.executable, "-m", "osdag", "simulate", plan, "--ask-humans",
                        "--max-retries", "0"], input="done\n", capture_output=True, text=True, timeout=60)
    assert r.returncode == 3  # the run ended short (osdag.cli.exits)
    assert "task 4: failed: no answer from the person (input ended)" in r.stderr


def test_after_the_input_ends_no_task_of_a_person_is_asked_again():
    # with retries, an ended input used to be asked again on every attempt (a prompt
    # printed, nothing read, the same failure): now it is asked once, said once
    plan = str(ROOT / "plans" / "human-robot.yaml")
    r = subprocess.run([sys.executable, "-m", "osdag", "simulate", plan, "--ask-humans", "--max-retries", "3"],
                       input="done\n", capture_output=True, text=True, timeout=60)
    assert r.returncode == 3
    assert r.stdout.count("done? [done/failed]") == 2  # task 3 answered, task 4 asked once
    assert r.stdout.count("input ended: no further task of a person is asked") == 1
    assert "task 4: failed: no answer from the person (input ended)" in r.stderr
    assert "Traceback" not in r.stderr


def test_skills_override_changes_durations(tmp_path: Path):
    (tmp_path / "pick.yaml").write_text(
        "osdag: 1\nname: pick\nneeds_destination: false\nduration: {base: 10.0}\n"
        "preconditions: [hand_empty, object_reachable]\neffects: [grasp]\n")
    base = json.loads(run("simulate", TASK1, "--json").output)
    slow = json.loads(run("simulate", TASK1, "--json", "--skills", str(tmp_path)).output)
    first = {t["id"]: t for t in slow["tasks"]}[1]
    assert first["end"] - first["start"] == 10.0
    assert slow["makespan"] > base["makespan"]


def test_no_arguments_teaches():
    r = run()
    assert r.exit_code == 2 and isinstance(r.exception, SystemExit)
    assert "osdag simulate plans/task1.yaml" in r.output and "Exit status: 0 done" in r.output
    for name in ("validate", "simulate", "import", "compare", "plan", "eval", "execute", "calibrate"):
        assert f"  {name} " in r.output  # the lazily added commands are listed too


def test_simulate_imports_no_heavy_part_and_no_other_command():
    # `osdag simulate` end to end, in a fresh interpreter: nothing heavy, and none of the
    # modules of other commands (they are imported only when one of them runs)
    code = ("import sys\n"
            "from osdag.cli.app import app\n"
            f"app(['simulate', {TASK1!r}], standalone_mode=False)\n"
            "heavy = [m for m in sys.modules if m.split('.')[0] in ('matplotlib', 'sapien', 'ortools', "
            "'ollama', 'openai', 'llama_cpp', 'jsonschema', 'networkx', 'rich')]\n"
            "parts = [m for m in sys.modules if m.startswith(('osdag.llm', 'osdag.physics', 'osdag.cli.sched'))]\n"
            "print('LOADED', heavy, parts)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "LOADED [] []"


def test_a_fixed_order_that_cannot_go_on_is_reported_not_hung(workspace: Path):
    scene = workspace / "examples" / "scenes" / "task1.yaml"  # the goal names four cubes: drop it
    scene.write_text(scene.read_text().split("goal:")[0])
    plan = workspace / "plans" / "stuck.yaml"
    plan.write_text("""osdag: 1
name: stuck
scene: ../examples/scenes/task1.yaml
tasks:
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: pick, object: blue_cube, dependencies: []}
  - {id: 3, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}
  - {id: 4, robot: arm_a, action: place, object: blue_cube, destination: blue_bowl, dependencies: [2]}
""")
    assert run("validate", str(plan)).exit_code == 0  # online can finish it: 1, 3, 2, 4
    r = run("simulate", str(plan), "--json")
    assert r.exit_code == 0 and json.loads(r.stdout)["complete"] is True
    r = run("simulate", str(plan), "--policy", "fixed")
    assert r.exit_code == 3 and isinstance(r.exception, SystemExit)  # a run that ended short
    assert "task 2: blocked: robot arm_a still holds red_cube" in r.output
    out = json.loads(run("simulate", str(plan), "--policy", "fixed", "--json").output)
    assert out["complete"] is False and {b["id"] for b in out["blocked"]} == {2, 3, 4}


def test_validate_reach_prints_the_matrix():
    r = run("validate", TASK5, "--reach")
    assert r.exit_code == 0
    row = next(line for line in r.output.splitlines() if line.startswith("red_cube "))
    # arm_a's base (0, -0.5, 0); red_cube (0.3, -0.25, 0.02): 0.39 m by hand
    assert "0.40 m✓" in row and "m✗" in row


# -- exit statuses (osdag.cli.exits): one path, one meaning each ---------------------------


def test_a_run_that_misses_the_goal_exits_3_and_still_prints_the_json(workspace: Path):
    import yaml

    data = yaml.safe_load((workspace / "plans" / "task3.yaml").read_text())
    data["tasks"] = [t for t in data["tasks"] if t["action"] != "close"]  # the drawer stays open
    plan = workspace / "plans" / "open-drawer.yaml"
    plan.write_text(yaml.safe_dump(data))
    r = run("simulate", str(plan))
    assert r.exit_code == 3 and isinstance(r.exception, SystemExit)
    assert f"{plan}: goal not reached: drawer: open is True, goal False" in r.output
    r = run("simulate", str(plan), "--json")
    assert r.exit_code == 3
    out = json.loads(r.stdout)
    assert out["complete"] is True and out["unmet_goals"] == ["drawer: open is True, goal False"]


@pytest.mark.parametrize("args,code,says", [
    (["simulate", "missing.yaml"], 1, "missing.yaml: no such plan"),
    (["validate", "missing.yaml"], 1, "missing.yaml: no such plan"),
    (["simulate", TASK1, "--noise", "-1", "--runs", "3"], 2, "--noise must be a percentage from 0 to 1000"),
    (["simulate", TASK1, "--bogus"], 2, "No such option: --bogus"),
    (["frobnicate"], 2, "No such command 'frobnicate'"),
])
def test_exit_statuses(args, code, says):
    r = run(*args)
    assert r.exit_code == code and says in r.output, r.output
    assert isinstance(r.exception, SystemExit) and "Traceback" not in r.output


def test_an_error_in_a_command_is_its_problems_and_status_1(monkeypatch):
    # an OsdagError a command does not catch goes through the app's group: no traceback
    from osdag.errors import PlanError, Problem
    import osdag.run.sim as sim

    def boom(*a, **k):
        raise PlanError(Problem("p.yaml", "something the validator missed", line=3, task=2))

    monkeypatch.setattr(sim, "simulate", boom)
    r = run("simulate", TASK1)
    assert r.exit_code == 1 and isinstance(r.exception, SystemExit)
    assert "p.yaml:3: task 2: something the validator missed" in r.output


def test_an_internal_error_is_one_line_and_status_4(monkeypatch, capsys):
    import osdag.cli.app as cli

    def app(*args, **kwargs):
        raise RuntimeError("a bug")

    monkeypatch.setattr(cli, "app", app)
    monkeypatch.delenv("OSDAG_DEBUG", raising=False)
    with pytest.raises(SystemExit) as e:
        cli.main()
    assert e.value.code == 4
    assert capsys.readouterr().err.startswith("osdag: internal error: RuntimeError: a bug")
