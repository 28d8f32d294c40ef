"""`osdag validate` says every independent problem of a file in one pass (issue 25):
a misspelt top-level key and a YAML 1.1 value no longer hide the problems of the tasks.
Each test runs the CLI on a file with several problems at once and checks every line."""

from __future__ import annotations

from pathlib import Path

from conftest import ROOT
from test_first_hour import _cell, run  # the CLI without a traceback; a workspace with task1


TASKS = """\
tasks:
  - id: 1
    robot: arm_a
    action: pik
    object: red_cube
    dependencies: []
  - id: 1
    robot: arm_a
    action: pick
    object: red_cub
    dependencies: [9]
  - id: 3
    robot: arm_c
    action: pick
    object: green_cube
    dependencies: []
"""


def _validate(tmp: Path, name: str, text: str) -> tuple[list[str], str]:
    """(the stderr lines, the file's name) of `osdag validate` on a plan in a workspace; exit 1."""
    plan = _cell(tmp) / "plans" / name
    plan.write_text(text)
    r = run("validate", plan)
    assert r.exit_code == 1, r.output
    return r.stderr.splitlines(), str(plan)


def _has(lines: list[str], start: str, text: str) -> bool:
    return any(ln.startswith(start) and text in ln for ln in lines)


def test_a_misspelt_scene_key_hides_no_task_problem(tmp_path):
    err, f = _validate(tmp_path, "broken.yaml", "osdag: 1\nname: p\nscen: ../examples/scenes/task1.yaml\n" + TASKS)
    # the two lines of before, exactly as before
    assert f"{f}:1: missing required field 'scene'" in err, err
    assert f"{f}:3:1: unknown field 'scen'; did you mean scene?" in err, err
    # and the tasks' problems in the same pass, each at its token (task 1 from line 5, the
    # second task 1 from line 10, task 3 from 15; `    action: pik`: column 13)
    assert _has(err, f"{f}:7:13: ", "task 1: robot arm_a has no skill 'pik'"), err
    assert _has(err, f"{f}:10:9: ", "task 1: duplicate task id 1 (first on line 5)"), err
    assert _has(err, f"{f}:13:13: ", "task 1: unknown object 'red_cub'"), err
    assert _has(err, f"{f}:14:20: ", "task 1: depends on task 9, which the plan does not have"), err
    assert _has(err, f"{f}:16:12: ", "task 3: unknown robot 'arm_c'"), err
    # it says which scene it went on with, at the misspelt key's value
    assert (f"{f}:3:7: the scene that 'scen' names is read for the checks of the tasks "
            "(../examples/scenes/task1.yaml); rename 'scen' to scene") in err, err
    assert err[-1] == "8 problems", err


def test_with_no_scene_at_all_the_checks_that_need_none_still_run(tmp_path):
    err, f = _validate(tmp_path, "broken.yaml", "osdag: 1\nname: p\n" + TASKS)
    assert f"{f}:1: missing required field 'scene'" in err, err
    assert _has(err, f"{f}:9:9: ", "task 1: duplicate task id 1 (first on line 4)"), err
    assert _has(err, f"{f}:13:20: ", "task 1: depends on task 9, which the plan does not have"), err
    assert err[-1] == "3 problems", err
    # robots, skills and objects need the scene: not judged without one
    assert not any("arm_c" in ln or "red_cub" in ln or "'pik'" in ln for ln in err), err


def test_a_yaml_1_1_value_is_said_with_line_column_and_task_and_the_rest_is_checked(tmp_path):
    err, f = _validate(tmp_path, "broken2.yaml", """\
osdag: 1
name: p
scene: ../examples/scenes/task1.yaml
tasks:
  - id: 1
    robot: on
    action: pick
    object: red_cube
    dependencies: []
  - id: 010
    robot: arm_a
    action: pik
    object: red_cube
    dependencies: [7]
""")
    assert (f"{f}:6:12: task 1: 'on' is a YAML 1.1 boolean (yes/no/on/off): write true or false, "
            "or \"on\" in quotes for the text") in err, err
    # `id: 010` is said at its line and column; the task is the one it would be in YAML 1.2 (10)
    assert _has(err, f"{f}:10:9:", "'010' has a leading zero: YAML 1.1 reads it as an octal number"), err
    assert _has(err, f"{f}:12:13: ", "task 10: robot arm_a has no skill 'pik'"), err
    assert _has(err, f"{f}:14:20: ", "task 10: depends on task 7, which the plan does not have"), err
    # no follow-on of the value read on as the text "on" (an unknown robot 'on')
    assert not any(ln.startswith(f"{f}:6:") and "YAML 1.1" not in ln for ln in err), err
    assert err[-1] == "4 problems", err


def test_all_at_once_misspelt_scene_and_yaml_1_1(tmp_path):
    err, f = _validate(tmp_path, "broken3.yaml", "osdag: 1\nname: p\nscen: ../examples/scenes/task1.yaml\n" + TASKS
                    + "  - {id: 4, robot: off, action: pick, object: blue_cube, dependencies: []}\n")
    assert f"{f}:1: missing required field 'scene'" in err, err
    assert _has(err, f"{f}:20:20: task 4:", "'off' is a YAML 1.1 boolean"), err
    assert _has(err, f"{f}:10:9: ", "task 1: duplicate task id 1"), err
    assert _has(err, f"{f}:16:12: ", "task 3: unknown robot 'arm_c'"), err
    assert _has(err, f"{f}:7:13: ", "task 1: robot arm_a has no skill 'pik'"), err


def test_a_scene_with_a_yaml_1_1_value_is_said_once_and_read_on(tmp_path):
    scene = _cell(tmp_path) / "examples" / "scenes" / "q.yaml"
    scene.write_text("osdag: 1\nname: s\nrobots: on\n")
    r = run("validate", scene)
    assert r.exit_code == 1
    f = str(scene)
    assert r.stderr.splitlines() == [
        f"{f}:1: missing required field 'objects'",
        f"{f}:3:9: 'on' is a YAML 1.1 boolean (yes/no/on/off): write true or false, or \"on\" in quotes for the text",
        "2 problems"], r.stderr


def test_a_valid_plan_is_still_valid():
    r = run("validate", ROOT / "plans" / "task1.yaml")
    assert r.exit_code == 0, r.output
