"""A plan for the user's own instruction on a scene whose goal is something else: `osdag
plan` writes it with a warning, `validate` and `simulate` judge it by the scene's goal
(exit 1 and 3) unless given --no-goal (exit 0, the unmet goal still said)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path


def osdag(cwd: Path, *args):
    return subprocess.run([sys.executable, "-m", "osdag", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=120)


def test_a_plan_for_another_instruction_is_judged_by_the_goal_unless_no_goal(workspace):
    made = osdag(workspace, "plan", "Put the banana in the box.", "--scene", "examples/scenes/task4.yaml",
                 "--backend", "none", "-o", "plans/mine.yaml")
    assert made.returncode == 0, made.stderr
    assert "--no-goal" in made.stderr  # the warning says how to check it by its own instruction
    strict = osdag(workspace, "validate", "plans/mine.yaml")
    assert strict.returncode == 1 and "goal unmet" in strict.stderr
    loose = osdag(workspace, "validate", "plans/mine.yaml", "--no-goal")
    assert loose.returncode == 0, loose.stderr
    assert "goal not judged (--no-goal)" in loose.stdout
    assert osdag(workspace, "simulate", "plans/mine.yaml").returncode == 3
    run = osdag(workspace, "simulate", "plans/mine.yaml", "--no-goal", "--json")
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert out["complete"] and out["unmet_goals"]  # the run finished; the goal is still said
    text_run = osdag(workspace, "simulate", "plans/mine.yaml", "--no-goal")
    assert text_run.returncode == 0 and "not judged: --no-goal" in text_run.stderr
    # a plan that is short for another reason still fails with --no-goal
    text = (workspace / "plans" / "mine.yaml").read_text()
    (workspace / "plans" / "broken.yaml").write_text(text.replace("robot: arm_b", "robot: arm_x", 1)
                                                     .replace("robot: arm_a", "robot: arm_x", 1))
    assert osdag(workspace, "validate", "plans/broken.yaml", "--no-goal").returncode == 1
