"""A new user's first hour (issue 25): validation says everything at once, at the right
line, with a reach matrix for an invalid plan, and `--for` says which target a problem
concerns. Each test runs the CLI and checks what a person reads."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from typer.testing import CliRunner

from osdag.cli.app import app

from conftest import ROOT
from physics_support import write_clash

runner = CliRunner()


def run(*args):
    r = runner.invoke(app, [str(a) for a in args])
    assert "Traceback" not in r.output and (r.exception is None or isinstance(r.exception, SystemExit)), r.output
    return r


def _cell(tmp: Path) -> Path:
    """A workspace with the shipped task1 scene, robots and skills."""
    for d in ("examples", "robots", "skills"):
        shutil.copytree(ROOT / d, tmp / d)
    (tmp / "osdag.toml").write_text("")
    (tmp / "plans").mkdir()
    return tmp


HEAD = "osdag: 1\nname: p\nscene: ../examples/scenes/task1.yaml\ntasks:\n"


def test_a_typo_and_a_cycle_hide_no_unreachable_task_and_its_hint_names_who_reaches(tmp_path):
    cell = _cell(tmp_path)
    plan = cell / "plans" / "p.yaml"
    plan.write_text(HEAD + """\
  - {id: 1, robot: arm_c, action: pick, object: red_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}
  - {id: 3, robot: arm_b, action: pick, object: green_cube, dependencies: [4]}
  - {id: 4, robot: arm_b, action: place, object: green_cube, destination: green_bowl, dependencies: [3]}
  - {id: 5, robot: arm_b, action: pick, object: blue_cube, dependencies: []}
""")
    r = run("validate", plan)
    assert r.exit_code == 1
    err = r.stderr.splitlines()
    assert any(":5:20: task 1: unknown robot 'arm_c'" in ln for ln in err)
    assert any(":7: task 3: dependency cycle 3 → 4 → 3" in ln for ln in err)
    # blue_cube at (-0.35, -0.3, 0.02): arm_b at (0, 0.5) is √(0.35² + 0.8² + 0.02²) = 0.87 m off,
    # arm_a at (0, -0.5) √(0.35² + 0.2² + 0.02²) = 0.40 m
    assert any(ln.endswith(":9: task 5: can never run: robot arm_b cannot reach blue_cube (0.87 m > 0.85 m); "
                           "arm_a (0.40 m) reaches blue_cube: write robot: arm_a") for ln in err), err


def test_a_misspelled_key_and_its_missing_field_are_said_at_the_misspelled_line(tmp_path):
    cell = _cell(tmp_path)
    plan = cell / "plans" / "p.yaml"
    plan.write_text(HEAD + """\
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}
  - id: 2
    dependecies: [1]
    robot: arm_a
    action: place
    object: red_cube
    destination: red_bowl
  - {id: 3, robot: arm_b, action: pick, object: green_cube, dependencies: []}
""")
    r = run("validate", plan)
    assert r.exit_code == 1
    err = [ln for ln in r.stderr.splitlines() if "task 2" in ln]
    assert err == [f"{plan}:7: task 2: missing required field 'dependencies'; 'dependecies' on this line is "
                   "not a field: did you mean dependencies?",
                   f"{plan}:7:5: task 2: unknown field 'dependecies'; did you mean dependencies?"]


def test_reach_prints_the_matrix_for_an_invalid_plan(tmp_path):
    cell = _cell(tmp_path)
    plan = cell / "plans" / "p.yaml"
    plan.write_text(HEAD + "  - {id: 1, robot: arm_b, action: pick, object: red_cube, dependencies: []}\n")
    r = run("validate", plan, "--reach")
    assert r.exit_code == 1 and "cannot reach red_cube" in r.stderr
    rows = {ln.split()[0]: ln.split()[1:] for ln in r.stdout.splitlines() if ln.strip()}
    # red_cube (0.35, -0.35, 0.02): arm_a √(0.35² + 0.15² + 0.02²) = 0.38, arm_b √(0.35² + 0.85² + 0.02²) = 0.92
    assert rows["red_cube"] == ["0.38", "m✓", "0.92", "m✗"]


def test_a_physics_only_problem_says_its_target_and_for_dry_run_passes(tmp_path):
    plan = write_clash(tmp_path)
    strict = run("validate", plan, "--allow-outside")
    assert strict.exit_code == 1
    assert "for physics: scene clash: box at [0.300, 0.000, 0.050] overlaps cup" in strict.stderr
    assert f"{plan}: the dry run is fine (osdag simulate runs it); for physics: 1 problem above; " \
           "--for physics fails: validate --for dry-run passes it" in strict.stderr
    loose = run("validate", plan, "--allow-outside", "--for", "dry-run")
    assert loose.exit_code == 0 and "for physics: scene clash" in loose.stderr
    js = json.loads(run("validate", plan, "--allow-outside", "--for", "dry-run", "--json").stdout)
    assert js["valid"] is True and js["for"] == "dry-run"
    assert [(p["target"], p["fails"]) for p in js["problems"]] == [("physics", False)]
    assert run("simulate", plan, "--allow-outside").exit_code == 0  # what --for dry-run promised
    gh = run("validate", plan, "--allow-outside", "--for", "dry-run", "--format", "github").stdout
    assert gh.startswith("::warning ")
    assert run("validate", plan, "--allow-outside", "--for", "both").exit_code == 2


def test_examples_make_one_workspace_so_a_scene_there_validates(tmp_path, monkeypatch):
    r = run("examples", tmp_path / "cell")
    assert r.exit_code == 0 and "osdag.toml" in r.output
    monkeypatch.chdir(tmp_path / "cell")
    r = run("validate", "examples/scenes/task1.yaml")  # its robots lie in ../../robots
    assert r.exit_code == 0 and "valid scene — 2 robots" in r.output, r.output


def test_plan_says_up_front_when_its_output_would_need_allow_outside(tmp_path, monkeypatch):
    run("examples", tmp_path / "cell")
    monkeypatch.chdir(tmp_path / "cell")
    words = ["plan", "Put each cube in the bowl of its colour", "--scene", "examples/scenes/task1.yaml",
             "--mode", "goals", "--method", "read"]  # the instruction reader: no model is asked
    out = tmp_path / "away" / "sub" / "p.yaml"  # its workspace would be away/, without the scene
    r = run(*words, "-o", out)
    assert r.exit_code == 0 and out.exists()
    assert r.stderr.startswith(f"note: {out}: this plan names its scene examples/scenes/task1.yaml outside its "
                               f"workspace {tmp_path / 'away'}")
    assert "reading it needs --allow-outside" in r.stderr
    assert run("validate", out).exit_code == 1 and run("validate", out, "--allow-outside").exit_code == 0
    r = run(*words, "-o", "elsewhere/p.yaml")  # inside the workspace: a reference that works from there
    assert r.exit_code == 0, r.output
    assert "scene: ../examples/scenes/task1.yaml" in (tmp_path / "cell" / "elsewhere" / "p.yaml").read_text()
    assert "note:" not in r.stderr
    assert run("validate", "elsewhere/p.yaml").exit_code == 0


def test_compare_prints_makespans_to_two_decimals_and_json_keeps_them_exact():
    plan = ROOT / "plans" / "task5.yaml"
    text = run("compare", plan, "-p", "online", "-p", "fixed").stdout
    assert "lower bound 22.57 s" in text and "22.57 s" in text and "34.47 s" in text
    assert "22.5694" not in text
    js = json.loads(run("compare", plan, "-p", "online", "-p", "fixed", "--json").stdout)
    assert abs(js["lower_bound"] - 22.569377795) < 1e-9


def test_a_terminal_gantt_label_that_does_not_fit_is_marked_cut():
    from osdag.analysis.report import _fit

    assert _fit("2 place red_cube → red_bowl", 40) == "2 place red_cube → red_bowl"
    assert _fit("2 place red_cube → red_bowl", 20) == "2 place red_cube…"  # no bare arrow before the mark
    assert _fit("2 place red_cube → red_bowl", 22) == "2 place red_cube → re…"
    lanes = [ln for ln in run("simulate", ROOT / "plans" / "task1.yaml").stdout.splitlines()
             if ln.startswith("arm_")]
    assert lanes and all("→ re|" not in ln and "→ |" not in ln for ln in lanes)


GOAL = ["plan", "--from-goal", "--scene", "examples/scenes/task1.yaml"]  # compiled: no model asked


def test_plan_refuses_to_replace_a_file_before_asking_and_force_replaces_it(tmp_path, monkeypatch):
    run("examples", tmp_path / "cell")
    monkeypatch.chdir(tmp_path / "cell")
    mine = Path("plans/mine.yaml")
    mine.write_text("# my edits\n")
    r = run(*GOAL, "-o", mine)
    assert r.exit_code == 1
    assert r.stderr.strip() == ("plans/mine.yaml: already exists; no model was asked and nothing was written "
                                "(--force replaces it, or choose another path)")
    assert mine.read_text() == "# my edits\n"
    r = run(*GOAL, "-o", mine, "--force")
    assert r.exit_code == 0 and "tasks:" in mine.read_text()
    assert run("validate", mine).exit_code == 0
    r = run(*GOAL, "-o", "new/deeper/p.yaml")  # a folder that is not there yet is made
    assert r.exit_code == 0 and run("validate", "new/deeper/p.yaml").exit_code == 0


def test_a_printed_plan_saved_to_a_file_names_its_scene_from_that_file(tmp_path):
    import os
    import subprocess
    import sys

    if not os.path.exists("/proc/self/fd/1"):
        import pytest
        pytest.skip("the system does not say which file standard output is (no /proc)")
    run("examples", tmp_path / "cell")
    cell = tmp_path / "cell"
    (cell / "mine").mkdir()
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    with open(cell / "mine" / "p.yaml", "w") as out:  # osdag plan ... > mine/p.yaml
        r = subprocess.run([sys.executable, "-m", "osdag", *GOAL], cwd=cell, env=env, stdout=out,
                           stderr=subprocess.PIPE, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "scene: ../examples/scenes/task1.yaml" in (cell / "mine" / "p.yaml").read_text()
    assert run("validate", cell / "mine" / "p.yaml").exit_code == 0
    # into a pipe: the reference as given, from the current folder (where a piped plan is read)
    r = subprocess.run([sys.executable, "-m", "osdag", *GOAL], cwd=cell, env=env, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0 and "scene: examples/scenes/task1.yaml" in r.stdout and "note:" not in r.stderr
