"""Every class of bad input gets a clear message naming file, line and task — no traceback."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from osdag.cli.app import app

HEAD = """osdag: 1
name: bad
scene: ../examples/scenes/task1.yaml
tasks:
"""
PICK1 = "  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}\n"
PLACE2 = "  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}\n"

BOMB = "osdag: 1\na: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [{', '.join(['*' + p] * 10)}]\n" for p, c in zip("abcdefgh", "bcdefghi")
)

CASES = {
    "cycle": (HEAD + "  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: [2]}\n"
              "  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}\n",
              "bad.yaml:5: task 1: dependency cycle 1 → 2 → 1"),
    "self-dependency": (HEAD + "  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: [1]}\n",
                        "bad.yaml:5: task 1: depends on itself"),
    "unknown-dependency": (HEAD + PICK1 + PLACE2.replace("[1]", "[1, 99]"),
                           "bad.yaml:6:101: task 2: depends on task 99, which the plan does not have"),
    "duplicate-id": (HEAD + PICK1 + PICK1.replace("red_cube", "blue_cube"),
                     "bad.yaml:6:10: task 1: duplicate task id 1 (first on line 5)"),
    "unknown-robot": (HEAD + PICK1.replace("arm_a", "arm_z"), "task 1: unknown robot 'arm_z'"),
    "unknown-object": (HEAD + PICK1.replace("red_cube", "purple_cube"), "task 1: unknown object 'purple_cube'"),
    "unknown-destination": (HEAD + PICK1 + PLACE2.replace("red_bowl", "purple_bowl"),
                            "task 2: unknown destination 'purple_bowl'"),
    "unknown-skill": (HEAD + PICK1.replace("pick", "fly"), "task 1: robot arm_a has no skill 'fly'"),
    "unreachable-object": (HEAD + PICK1.replace("arm_a", "arm_b"),
                           "task 1: can never run: robot arm_b cannot reach red_cube (0.92 m > 0.85 m)"),
    "missing-field": (HEAD + "  - {id: 1, robot: arm_a, object: red_cube, dependencies: []}\n",
                      "bad.yaml:5: task 1: missing required field 'action'"),
    "wrong-type": (HEAD + "  - {id: one, robot: arm_a, action: pick, object: red_cube, dependencies: []}\n",
                   "bad.yaml:5:6: 'id' must be integer, not \"one\""),
    "negative-duration": (HEAD + PICK1.replace("[]}", "[], duration: -2}"),
                          "task 1: 'duration' must be ≥ 0, not -2"),
    "nan-duration": (HEAD + PICK1.replace("[]}", "[], duration: .nan}"),
                     "task 1: 'duration' must be a finite number, not nan"),
    "empty-task-list": (HEAD.replace("tasks:\n", "tasks: []\n"), "'tasks' must not be empty"),
    "missing-scene": (HEAD.replace("task1.yaml", "nope.yaml") + PICK1,
                      "bad.yaml:3:8: scene ../examples/scenes/nope.yaml not found"),
    "wrong-scene": (HEAD.replace("../examples/scenes/task1.yaml", "../robots/arm.yaml") + PICK1,
                    "arm.yaml:", ),
    "unsupported-version": (HEAD.replace("osdag: 1", "osdag: 2") + PICK1,
                            "unsupported format version osdag: 2 (this release reads osdag: 1)"),
    "yaml-syntax": (HEAD + "  - {id: 1, robot: arm_a, action: pick\n", "bad.yaml:6:1: YAML syntax error"),
    "empty-file": ("\n\n", "bad.yaml: the plan is empty"),
    "two-documents": ("osdag: 1\n---\n- just\n- a list\n", "YAML syntax error"),
    "not-osdag": ("- just\n- a list\n", "bad.yaml: not an OSDAG plan: it has no `osdag:` key"),
    "list-with-osdag": ("- osdag: 1\n- a list\n", "a plan must be a mapping (key: value), not a list"),
    "alias-bomb": (BOMB, "alias-expansion bomb"),
    "python-tag": (HEAD.replace("name: bad", "name: !!python/object/apply:os.system [echo hi]") + PICK1,
                   "python tags are refused"),
    "duplicate-key": (HEAD.replace("name: bad", "name: bad\nname: worse") + PICK1,
                      "bad.yaml:3: duplicate key 'name'"),
    "place-without-pick": (HEAD + PLACE2.replace("[1]", "[]"),
                           "task 2: can never run: robot arm_a does not hold red_cube"),
    "hand-stays-full": (HEAD + PICK1 + PICK1.replace("id: 1", "id: 2").replace("red_cube", "blue_cube"),
                        "task 2: can never run: robot arm_a still holds red_cube"),
    "place-needs-destination": (HEAD + PICK1 + PLACE2.replace(", destination: red_bowl", ""),
                                "task 2: place needs a destination"),
    "unknown-field": (HEAD + PICK1.replace("robot:", "robto: arm_a, robot:"), "unknown field 'robto'"),
    "yaml-boolean": (HEAD + PICK1.replace("object: red_cube", "object: on"),
                     "bad.yaml:5:49: task 1: 'on' is a YAML 1.1 boolean (yes/no/on/off): write true or false, "
                     "or \"on\" in quotes"),
    "destination-on-pick": (HEAD + PICK1.replace("dependencies: []", "destination: red_bowl, dependencies: []"),
                            "task 1: pick takes no destination (got 'red_bowl')"),
}


def json_plan(workspace: Path, second_task: str) -> Path:
    """A JSON plan whose second task (on line 4) is `second_task`."""
    path = workspace / "plans" / "bad.json"
    path.write_text('{"osdag": 1, "name": "bad", "scene": "../examples/scenes/task1.yaml",\n'
                    ' "tasks": [\n  {"id": 1, "robot": "arm_a", "action": "pick", "object": "red_cube", '
                    '"dependencies": []},\n  ' + second_task + ']}\n')
    return path


def run_validate(path: Path):
    return CliRunner().invoke(app, ["validate", str(path)])


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_plan_is_rejected_with_a_clear_message(workspace: Path, name: str):
    text, expected = CASES[name]
    path = workspace / "plans" / "bad.yaml"
    path.write_text(text)
    result = run_validate(path)
    assert result.exit_code == 1, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert expected in result.output, result.output
    assert "Traceback" not in result.output


def test_every_problem_is_reported_not_just_the_first(workspace: Path):
    path = workspace / "plans" / "bad.yaml"
    path.write_text(HEAD + PICK1.replace("arm_a", "arm_z") + PLACE2.replace("red_bowl", "nowhere").replace("[1]", "[1, 7]"))
    out = run_validate(path).output
    assert "task 1: unknown robot 'arm_z'" in out
    assert "task 2: unknown destination 'nowhere'" in out
    assert "task 2: depends on task 7" in out


def test_json_plan_errors_name_the_line(workspace: Path):
    path = json_plan(workspace, '{"id": 2, "robot": "arm_a", "action": "place", "object": "red_cube", '
                                '"dependencies": [1], "duration": -1}')
    out = run_validate(path).output
    assert "bad.json:4:94: task 2: 'duration' must be ≥ 0, not -1" in out


def test_json_syntax_error_names_the_line(workspace: Path):
    path = workspace / "plans" / "bad.json"
    path.write_text('{"osdag": 1,\n "name": "bad",,\n}')
    assert "bad.json:2: JSON syntax error" in run_validate(path).output


def test_missing_plan_file(tmp_path: Path):
    out = run_validate(tmp_path / "nope.yaml").output
    assert "nope.yaml: no such plan" in out


def test_wrong_extension(tmp_path: Path):
    p = tmp_path / "plan.txt"
    p.write_text("osdag: 1")
    assert "must be a .yaml, .yml or .json file" in run_validate(p).output


def test_bad_robot_manifest_names_its_file(workspace: Path):
    (workspace / "robots" / "arm.yaml").write_text("osdag: 1\nname: arm\nkind: manipulator\nreach: -1\nskills: [pick, warp]\n")
    out = run_validate(workspace / "plans" / "task1.yaml").output
    assert "arm.yaml" in out and "'reach' must be > 0, not -1" in out


def test_unknown_skill_file_is_named(workspace: Path):
    (workspace / "robots" / "arm.yaml").write_text("osdag: 1\nname: arm\nkind: manipulator\nreach: 0.85\nskills: [pick, place, warp]\n")
    out = run_validate(workspace / "plans" / "task1.yaml").output
    assert "skill 'warp': no file skills/warp.yaml" in out
    # both arms of task1 use robots/arm.yaml: its problem is said once, not once per arm
    assert out.count("skill 'warp': no file skills/warp.yaml") == 1, out


def test_real_entry_point_prints_no_traceback(workspace: Path):
    path = workspace / "plans" / "bad.yaml"
    path.write_text(CASES["cycle"][0])
    r = subprocess.run([sys.executable, "-m", "osdag", "validate", str(path)], capture_output=True, text=True)
    assert r.returncode == 1
    assert "dependency cycle 1 → 2 → 1" in r.stderr
    assert "Traceback" not in r.stderr + r.stdout


def test_skill_whose_name_differs_from_its_file(workspace: Path):
    text = (workspace / "skills" / "pick.yaml").read_text().replace("name: pick", "name: grab")
    (workspace / "skills" / "pick.yaml").write_text(text)
    out = run_validate(workspace / "plans" / "task1.yaml").output
    assert "pick.yaml: the file for skill 'pick' says name: 'grab'" in out


def test_json_plan_semantic_problems_name_the_line(workspace: Path):
    path = json_plan(workspace, '{"id": 2, "robot": "zed", "action": "place", "object": "red_cube", '
                                '"destination": "red_bowl", "dependencies": [1]}')
    assert "bad.json:4:23: task 2: unknown robot 'zed'" in run_validate(path).output


def test_json_duplicate_keys_are_refused(workspace: Path):
    path = workspace / "plans" / "bad.json"
    path.write_text('{"osdag": 1, "name": "bad",\n "name": "worse", "scene": "x.yaml", "tasks": []}\n')
    assert "bad.json:2: duplicate key 'name'" in run_validate(path).output


def test_robot_model_file_must_exist(workspace: Path):
    arm = workspace / "robots" / "arm.yaml"
    arm.write_text(arm.read_text() + "model: ../models/nope.urdf\n")
    out = run_validate(workspace / "plans" / "task1.yaml").output
    assert "arm.yaml: robot arm_a: model" in out and "nope.urdf not found" in out


def test_a_job_shop_with_too_many_operations_is_refused(tmp_path: Path):
    bad = tmp_path / "bad.jss"
    bad.write_text("2 2\n0 3 1 2 0 4\n1 2 0 5\n")
    r = CliRunner().invoke(app, ["import", "jssp", str(bad), "-o", str(tmp_path / "out")])
    assert r.exit_code == 1
    assert "bad.jss:2: a job of 3 operations on 2 machines" in r.output
    assert not (tmp_path / "out").exists()


def test_a_typo_in_a_skills_vocabulary_is_a_validation_error_not_a_crash(workspace: Path):
    # the roll-forward cannot judge a check nobody knows: validate stops at the problem
    place = workspace / "skills" / "place.yaml"
    place.write_text(place.read_text().replace("holding_object", "holding_objct"))
    for cmd in ("validate", "simulate"):
        r = CliRunner().invoke(app, [cmd, str(workspace / "plans" / "task4.yaml")])
        assert r.exit_code == 1, r.output
        assert "skill place: unknown precondition 'holding_objct'" in r.output
        assert "did you mean holding_object?" in r.output and "internal error" not in r.output


def test_a_skills_folder_is_checked_as_the_workspace_skills_are(workspace: Path):
    cal = workspace / "cal"
    cal.mkdir()
    text = (workspace / "skills" / "place.yaml").read_text()
    plan = str(workspace / "plans" / "task4.yaml")
    (cal / "place.yaml").write_text(text.replace("name: place", "name: put"))
    r = CliRunner().invoke(app, ["simulate", plan, "--skills", str(cal)])
    assert r.exit_code == 1 and "the file for skill 'place' says name: 'put'" in r.output
    # the plan is validated again with the skills it will run with
    (cal / "place.yaml").write_text(text.replace("release", "relase"))
    r = CliRunner().invoke(app, ["simulate", plan, "--skills", str(cal)])
    assert r.exit_code == 1 and "skill place: unknown effect 'relase'" in r.output
    assert "internal error" not in r.output


@pytest.mark.parametrize("value, says", [
    ("-3", "'per_depth_metre' must be ≥ 0, not -3"),
    ("1e308", "'duration.per_depth_metre' must be between 0 and 1e+09"),
    ("fast", "'per_depth_metre'"),
])
def test_a_bad_duration_term_is_named_at_its_own_line(tmp_path: Path, value: str, says: str):
    from osdag.errors import OsdagError
    from osdag.files.load import load_skill

    f = tmp_path / "place.yaml"
    f.write_text("osdag: 1\nname: place\nneeds_destination: true\nduration:\n  base: 1\n  per_metre: 2\n"
                 f"  per_carry_metre: 0\n  per_depth_metre: {value}\npreconditions: []\neffects: []\n")
    with pytest.raises(OsdagError) as e:
        load_skill(f)
    assert f"{f}:8: " in str(e.value) and says in str(e.value)


def test_an_unknown_manifest_key_is_named_at_its_line_with_the_near_one(tmp_path: Path):
    from osdag.errors import OsdagError
    from osdag.files.load import load_skill

    f = tmp_path / "place.yaml"
    f.write_text("osdag: 1\nname: place\nneeds_destination: true\nduration:\n  base: 1\n  per_metre: 2\n"
                 "  per_depht_metre: 3\npreconditions: []\neffects: []\n")
    with pytest.raises(OsdagError) as e:
        load_skill(f)
    assert str(e.value) == f"{f}:7: unknown field 'per_depht_metre'; did you mean per_depth_metre?"


def test_a_typo_in_a_skill_no_task_uses_hides_nothing_and_a_cycle_is_still_named(workspace: Path):
    # a typo in open.yaml (task4 opens nothing): the plan's own problems are all reported
    opener = workspace / "skills" / "open.yaml"
    opener.write_text(opener.read_text().replace("hand_empty", "hand_emty"))
    plan = workspace / "plans" / "cyc.yaml"
    plan.write_text(HEAD + "  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: [2]}\n"
                    "  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, "
                    "dependencies: [1]}\n")
    r = CliRunner().invoke(app, ["validate", str(plan)])
    assert r.exit_code == 1 and "skill open: unknown precondition 'hand_emty'" in r.output
    assert "dependency cycle 1 → 2 → 1" in r.output
    # a typo in a skill the plan does use: the cycle is still named beside it
    place = workspace / "skills" / "place.yaml"
    place.write_text(place.read_text().replace("holding_object", "holding_objct"))
    r = CliRunner().invoke(app, ["validate", str(plan)])
    assert "unknown precondition 'holding_objct'" in r.output and "dependency cycle 1 → 2 → 1" in r.output


def test_a_key_written_after_a_merge_overrides_it_but_one_written_twice_is_refused(tmp_path: Path):
    from osdag.errors import OsdagError
    from osdag.files.load import load_skill

    f = tmp_path / "place.yaml"
    body = ("osdag: 1\nname: place\nneeds_destination: true\nx-defaults: &d {base: 1, per_metre: 2}\n"
            "duration:\n  <<: *d\n  base: 2.5\npreconditions: []\neffects: []\n")
    f.write_text(body)
    d = load_skill(f).duration
    assert (d.base, d.per_metre) == (2.5, 2.0)  # YAML's merge: the key written here wins
    f.write_text(body.replace("  base: 2.5\n", "  base: 2.5\n  base: 3\n"))
    with pytest.raises(OsdagError, match="place.yaml:8: duplicate key 'base'"):
        load_skill(f)
