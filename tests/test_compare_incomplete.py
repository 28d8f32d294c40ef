"""`compare`, `bench` and `validate` on runs that do not finish, and gaps at the bound
(new-user review 31, A8 and D): no gap for an incomplete run, never `-0.0%`, compare's
`--no-goal`, and validate's warning naming the policies that cannot finish a plan."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from osdag.analysis.bench import bench, format_table
from osdag.analysis.compare import compare, percent
from osdag.cli.app import app
from osdag.files.load import load_plan

runner = CliRunner()

# task1's scene: arm_a picks red, then blue, places blue, then red. online goes round the
# full hand (1, 4, 2, 3); fixed and sequential keep to 1, 2, 3, 4 and wait forever at 2
DEADLOCK = """\
osdag: 1
name: dl
scene: ../examples/scenes/task1.yaml
tasks:
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: pick, object: blue_cube, dependencies: []}
  - {id: 3, robot: arm_a, action: place, object: blue_cube, destination: blue_bowl, dependencies: [2]}
  - {id: 4, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}
"""


def run(*args):
    r = runner.invoke(app, [str(a) for a in args], env={"COLUMNS": "200"})  # (rich wraps to the width)
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    return r


@pytest.fixture
def dl(workspace):
    path = workspace / "plans" / "dl.yaml"
    path.write_text(DEADLOCK)
    return path


def test_compare_gives_no_gap_for_a_run_that_did_not_finish(dl):
    comp = compare(load_plan(dl), ("online", "fixed", "sequential"))
    rows = {r.policy: r for r in comp.rows}
    assert rows["online"].complete and rows["online"].gap is not None
    for name in ("fixed", "sequential"):
        r = rows[name]
        assert not r.complete and r.gap is None  # was -75.4 %: 2.76 s of 11.23
        assert r.why.startswith("task 2: robot arm_a still holds red_cube")
    out = comp.to_json()["policies"]
    assert [p["gap"] for p in out][1:] == [None, None]
    assert out[1]["incomplete"].startswith("task 2: robot arm_a still holds red_cube")
    assert "incomplete" not in out[0]


def test_compare_cli_marks_incomplete_rows_and_judges_the_goal(dl):
    # the plan moves red and blue only: task1's goal (four cubes) is not reached
    r = run("compare", dl, "-p", "online", "-p", "fixed")
    assert r.exit_code == 3  # no policy both finished and reached the goal
    assert "INCOMPLETE: task 2: robot arm_a" in r.stdout and "-75" not in r.stdout
    assert "goal not reached: green_cube is not in green_bowl" in r.stdout
    assert "no policy reached the scene's goal" in r.stderr
    r = run("compare", dl, "-p", "online", "-p", "fixed", "--no-goal", "--json")
    assert r.exit_code == 0, r.output  # online finished every task; the goal is not judged
    rows = json.loads(r.stdout)["policies"]
    assert [(p["policy"], p["complete"], p["gap"] is None) for p in rows] == [
        ("online", True, False), ("fixed", False, True)]
    assert "unmet_goals" not in rows[0]
    r = run("compare", dl, "-p", "fixed", "-p", "sequential", "--no-goal")
    assert r.exit_code == 3 and "no policy finished every task" in r.stderr


def test_a_gap_at_the_bound_is_zero_never_minus_zero():
    assert percent(-1e-12) == "0.0%" and percent(-0.0004) == "0.0%" and percent(None) == "—"
    assert percent(0.2364) == "23.6%"
    from osdag.policies.bounds import gap

    # the same seconds summed in another order: 14.48 s at a bound 2e-15 s above it
    lb = 14.481485084186705
    assert gap(lb - 2e-15, None, lb) == (lb, 0.0)
    assert gap(lb * 1.5, None, lb)[1] == pytest.approx(0.5)


def test_compare_on_human_robot_prints_no_negative_zero():
    r = run("compare", "plans/human-robot.yaml", "-p", "online", "-p", "critical-path")
    assert r.exit_code == 0, r.output
    assert "-0.0%" not in r.stdout and "0.0%" in r.stdout
    js = json.loads(run("compare", "plans/human-robot.yaml", "-p", "online", "--json").stdout)
    assert js["policies"][0]["gap"] == 0.0 and "-0.0" not in json.dumps(js)


def test_bench_gives_no_reduction_for_a_run_that_did_not_finish(dl, workspace):
    (workspace / "bp").mkdir()
    target = workspace / "bp" / "task9.yaml"
    target.write_text(DEADLOCK)
    rows = bench([target])
    (row,) = rows
    assert set(row.incomplete) == {"fixed", "sequential"} and row.reduction is None
    text = format_table(rows)
    assert "stuck" in text and "dl: fixed did not finish (task 2: robot arm_a still holds red_cube" in text
    r = run("bench", "--plans", workspace / "bp", "--json")
    assert r.exit_code == 0, r.output
    (js,) = json.loads(r.stdout)
    assert js["reduction"] is None and set(js["incomplete"]) == {"fixed", "sequential"}
    # the shipped table is unchanged: task5 online 22.6 s, fixed 34.5 s, 35 %
    (t5,) = bench([workspace / "plans" / "task5.yaml"])
    assert not t5.incomplete and round(t5.reduction, 2) == 0.35


def test_validate_warns_which_policies_cannot_finish_and_how_to_fix_it(dl):
    q = run("validate", dl, "--no-goal", "--quiet")  # --quiet: "print nothing when valid"
    assert q.exit_code == 0 and q.stdout == "" and q.stderr == "", q.output
    r = run("validate", dl, "--no-goal")
    assert r.exit_code == 0, r.output  # valid: online finishes it
    assert ("task 2: warning: under --policy fixed and sequential the plan cannot finish: this task "
            "waits forever (robot arm_a still holds red_cube); online finishes it; give task 2 "
            "dependency 4") in r.stderr
    js = json.loads(run("validate", dl, "--no-goal", "--json").stdout)
    assert js["valid"] is True and js["problems"] == []
    (w,) = js["warnings"]
    assert (w["task"], w["code"], w["line"]) == (2, "stuck-policy", 6)
    # the hint is right: with 4 before 2, fixed and sequential finish (1, 4, 2, 3)
    fixed = dl.read_text().replace("object: blue_cube, dependencies: []", "object: blue_cube, dependencies: [4]")
    dl.write_text(fixed)
    for policy in ("fixed", "sequential"):
        assert run("simulate", dl, "--no-goal", "-p", policy).exit_code == 0
    js = json.loads(run("validate", dl, "--no-goal", "--json").stdout)
    assert js["warnings"] == []


@pytest.mark.parametrize("name", ["task1", "task2", "task3", "task4", "task5", "human-robot"])
def test_shipped_plans_finish_under_every_policy_that_keeps_one_order(name):
    from osdag.policies.stuck import stuck_policies

    assert stuck_policies(load_plan(f"plans/{name}.yaml")) == []
