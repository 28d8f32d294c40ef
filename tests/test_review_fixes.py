"""Four faults a review of the merged round found, each checked where it bit:
a JSON text with escapes and a string left open is refused at once (the string scan was
exponential), a skill with both grasp and release moves its object, a place listed
before its pick still goes in before the container closes, and parsed plan data that is
not a plain dict loads."""

from __future__ import annotations

import time
from collections import OrderedDict

from osdag.files.prescan import long_json_string
from osdag.model import DurationModel, Plan, Robot, Scene, SceneObject, Skill, Task


def test_a_string_left_open_after_an_escape_is_scanned_in_linear_time():
    # one escape (so the strings are matched), then a gap longer than the limit between
    # quotes, then a string that never closes: no long string (JSON's reader says what
    # is wrong), told at once — in a child process, so the old exponential scan fails
    # the test by its timeout instead of hanging the suite
    import subprocess
    import sys

    code = ("from osdag.files.prescan import long_json_string as f; "
            "t = '{\"name\": \"x\\\\\\\\y\", \"tasks\": [' + '1,' * 400 + '1], \"k\": \"' + 'x' * 2000; "
            "print(f(t, 500))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=20)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "None"
    t0 = time.process_time()
    assert long_json_string('{"a": "\\\\", "k": "' + "y" * 5000, 1000) is None
    assert long_json_string('{"a": "\\\\", "k": "' + "y" * 5000 + '"}', 1000) == 17
    assert time.process_time() - t0 < 1.0


def _scene(skills, objects):
    return Scene("s", (Robot("a", "manipulator", (0.0, 0.0, 0.0), 2.0, tuple(skills)),), objects, skills)


def test_a_skill_that_grasps_and_releases_moves_its_object():
    from osdag.llm.meaning import Move, of_plan

    sk = {"transfer": Skill("transfer", True, DurationModel(1.0), ("hand_empty",), ("grasp", "release"))}
    sc = _scene(sk, (SceneObject("apple", "apple", (0.3, 0.0, 0.02)), SceneObject("box", "box", (0.3, 0.3, 0.02))))
    assert of_plan(Plan("p", sc, (Task(1, "a", "transfer", "apple", "box", ()),))).moves == (Move("apple", "box"),)


def test_a_place_listed_before_its_pick_still_goes_in_before_the_close():
    from osdag.llm.tasks import repair_tasks

    sk = {"pick": Skill("pick", False, DurationModel(1.0), ("hand_empty",), ("grasp",)),
          "place": Skill("place", True, DurationModel(1.0), ("holding_object",), ("release",)),
          "close": Skill("close", False, DurationModel(1.0), (), ("close",))}
    sc = _scene(sk, (SceneObject("apple", "apple", (0.3, 0.0, 0.02)),
                     SceneObject("drawer", "drawer", (0.3, 0.3, 0.02), state={"open": True})))
    tasks = [Task(1, "a", "place", "apple", "drawer", ()), Task(2, "a", "pick", "apple", None, ()),
             Task(3, "a", "close", "drawer", None, ())]
    out, _ = repair_tasks(tasks, sc)
    assert {t.id: t.dependencies for t in out} == {1: (2,), 2: (), 3: (1,)}  # pick → place → close


def test_plan_data_in_any_mapping_loads(tmp_path):
    from osdag.files.load import load_plan, plan_from_data

    import shutil
    from conftest import ROOT

    for p in ("plans", "examples", "robots", "skills"):
        shutil.copytree(ROOT / p, tmp_path / p)
    shutil.copy(ROOT / "osdag.toml", tmp_path / "osdag.toml")
    ref = load_plan(tmp_path / "plans" / "task1.yaml")
    import yaml

    data = yaml.safe_load((tmp_path / "plans" / "task1.yaml").read_text())
    data["tasks"] = [OrderedDict(t) for t in data["tasks"]]
    plan = plan_from_data(data, source=tmp_path / "plans" / "task1.yaml")
    assert [(t.id, t.robot, t.action, t.object) for t in plan.tasks] == \
        [(t.id, t.robot, t.action, t.object) for t in ref.tasks]
