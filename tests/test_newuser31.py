"""The outside new-user review 31 (notes: review-newuser-31.md), one test per finding
fixed, each asserting what the user saw go wrong: a missing file in a `validate` list
silenced the others, the Python API took values the CLI refuses, …"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from osdag.cli.app import app

from conftest import ROOT

runner = CliRunner()
TASK1 = str(ROOT / "plans" / "task1.yaml")
SCENE1 = str(ROOT / "examples" / "scenes" / "task1.yaml")


def run(*args, env=None):
    r = runner.invoke(app, [str(a) for a in args], env=env)
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    return r


@pytest.fixture
def far_plan(workspace) -> Path:
    """task1's plan with one task given to a robot the scene lacks: one problem."""
    plan = workspace / "plans" / "typo.yaml"
    text = (workspace / "plans" / "task1.yaml").read_text()
    assert "robot: arm_b" in text
    plan.write_text(text.replace("robot: arm_b", "robot: arm_x", 1))
    return plan


# -- A7: every argument gets its problems; machine formats always print their document ----


@pytest.mark.parametrize("other", ["missing.yaml", "a-folder"])
def test_validate_reports_every_file_when_one_is_missing_or_a_folder(far_plan, other):
    (far_plan.parent / "a-folder").mkdir()
    missing = far_plan.parent / other
    r = run("validate", far_plan, missing)
    assert r.exit_code == 1
    assert "unknown robot 'arm_x'" in r.stderr  # the first file's problem, not dropped
    assert str(missing) in r.stderr
    said = "no such plan" if other == "missing.yaml" else "is a directory, not a plan"
    assert said in r.stderr


@pytest.mark.parametrize("other", ["missing.yaml", "a-folder"])
def test_validate_json_and_sarif_print_their_document_with_a_missing_file(far_plan, other):
    (far_plan.parent / "a-folder").mkdir()
    missing = far_plan.parent / other
    doc = json.loads(run("validate", far_plan, missing, "--json").stdout)
    assert doc["valid"] is False
    assert [f["file"] for f in doc["files"]] == [str(far_plan), str(missing)]
    assert {p["file"] for p in doc["problems"]} == {str(far_plan), str(missing)}
    sarif = json.loads(run("validate", far_plan, missing, "--format", "sarif").stdout)
    texts = [x["message"]["text"] for x in sarif["runs"][0]["results"]]
    assert any("arm_x" in t for t in texts) and len(texts) >= 2


# -- A6: the Python API refuses the settings the CLI refuses, by the same check ------------


@pytest.mark.parametrize("kw, says", [
    (dict(noise=float("nan")), "noise must be a finite percentage from 0 to 1000, not nan"),
    (dict(noise=-5), "noise must be a percentage from 0 to 1000, not -5"),
    (dict(noise=1e9), "noise must be a percentage from 0 to 1000"),
    (dict(noise=5, seed="x"), "seed must be a whole number from 0"),
    (dict(noise=5, seed=-1), "seed must be a whole number from 0"),
    (dict(policy="optimal", time_limit=-1), "time_limit must be a finite number of seconds from 0.01"),
])
def test_the_api_refuses_settings_out_of_range(kw, says):
    import osdag

    with pytest.raises(osdag.OsdagError) as e:
        osdag.simulate(TASK1, **kw)
    assert says in str(e.value)


def test_the_api_still_runs_settings_in_range():
    import osdag

    base = osdag.simulate(TASK1).makespan
    assert round(base, 2) == 11.23
    noisy = osdag.simulate(TASK1, noise=10, seed=1).makespan
    assert noisy != base and 0.5 * base < noisy < 2 * base  # σ 10 %: near the nominal, not 1/10 of it


@pytest.mark.parametrize("args, says", [
    (["--noise", "nan", "--runs", "3"], "--noise must be a finite percentage from 0 to 1000"),
    (["--noise", "5", "--runs", "3", "--seed", "-1"], "must be a whole number from 0"),
    (["--policy", "optimal", "--time-limit", "-1"], "must be a finite number of seconds from 0.01"),
])
def test_the_cli_refuses_the_same_ranges_as_a_usage_error(args, says):
    r = run("simulate", TASK1, *args)
    assert r.exit_code == 2 and says in r.output


# -- C3: osdag.validate returns the problems it documents, for a bad file and a scene -------


def test_api_validate_returns_every_problem_of_a_schema_invalid_file(workspace):
    import osdag

    bad = workspace / "plans" / "bad.yaml"
    text = (workspace / "plans" / "task1.yaml").read_text()
    bad.write_text(text.replace("robot: arm_b", "robot: arm_x", 1).replace("osdag: 1\n", "osdag: 1\ncolour: red\n", 1)
                   .replace("dependencies: []", "dependencies: [99]", 1))
    problems = osdag.validate(bad)  # returned, not raised
    words = " | ".join(p.message for p in problems)
    assert "arm_x" in words and "99" in words and "colour" in words, words
    assert all(p.file == str(bad) for p in problems)


def test_api_validate_checks_a_scene_file_as_the_cli_does():
    import osdag

    assert osdag.validate(SCENE1) == []
    assert osdag.validate(osdag.load_scene(SCENE1)) == []
    assert osdag.validate(TASK1) == []


# -- A9: a skill physics has no handler for: validate says so, execute stops at once -----------


@pytest.fixture
def custom_skill_plan(tmp_path) -> Path:
    (tmp_path / "osdag.toml").write_text("")
    for d in ("skills", "robots", "scenes", "plans"):
        (tmp_path / d).mkdir()
    (tmp_path / "skills" / "work.yaml").write_text(
        "osdag: 1\nname: work\nneeds_destination: false\nduration: {base: 1.0}\npreconditions: []\neffects: []\n")
    (tmp_path / "robots" / "bot.yaml").write_text("osdag: 1\nname: bot\nkind: mobile\nreach: 10\nskills: [work]\n")
    (tmp_path / "scenes" / "s.yaml").write_text(
        "osdag: 1\nname: s\nrobots:\n  - {id: r0, manifest: ../robots/bot.yaml, base: [0.0, 0.0, 0.0]}\n"
        "objects:\n  - {id: o0, kind: part, position: [0.5, 1.0, 0.0]}\n"
        "  - {id: o1, kind: part, position: [1.5, 1.0, 0.0]}\n")
    plan = tmp_path / "plans" / "p.yaml"
    plan.write_text("osdag: 1\nname: p\nscene: ../scenes/s.yaml\ntasks:\n"
                    + "".join(f"  - {{id: {i}, robot: r0, action: work, object: o{i % 2}, dependencies: "
                              f"[{i - 1 if i > 1 else ''}]}}\n" for i in range(1, 31)))
    return plan


def test_validate_says_physics_has_no_handler_for_a_custom_skill(custom_skill_plan):
    r = run("validate", custom_skill_plan)
    assert r.exit_code == 1
    assert "task 1: for physics: skill work has no physics handler (30 tasks use it" in r.stderr
    ok = run("validate", custom_skill_plan, "--for", "dry-run")
    assert ok.exit_code == 0  # the dry run can run it
    doc = json.loads(run("validate", custom_skill_plan, "--json").stdout)
    assert [p["code"] for p in doc["problems"]] == ["physics-skill"]
    assert run("simulate", custom_skill_plan).exit_code == 0


def test_execute_refuses_a_custom_skill_before_building_a_world(custom_skill_plan):
    pytest.importorskip("sapien", reason="osdag execute needs the physics extra")
    r = run("execute", custom_skill_plan)
    assert r.exit_code == 1
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and "skill work has no physics handler" in lines[0], r.output
    assert "cancelled" not in r.output


def test_the_api_execute_raises_a_physics_error_for_a_custom_skill(custom_skill_plan):
    pytest.importorskip("sapien", reason="osdag.execute needs the physics extra")
    import osdag

    with pytest.raises(osdag.PhysicsError, match="skill work has no physics handler"):
        osdag.execute(custom_skill_plan)


# -- A10: --from-goal reads no instruction: given one, it is refused, never recorded ----------


def test_from_goal_with_an_instruction_is_a_usage_error_and_writes_nothing(workspace):
    out = workspace / "plans" / "g.yaml"
    r = run("plan", "Put the apple in the box", "--from-goal", "--scene",
            workspace / "examples" / "scenes" / "task3.yaml", "-o", out)
    assert r.exit_code == 2
    assert "--from-goal compiles the scene's goal and reads no instruction" in r.output
    assert not out.exists()


def test_from_goal_alone_writes_a_plan_without_an_instruction(workspace):
    import osdag

    out = workspace / "plans" / "g.yaml"
    r = run("plan", "--from-goal", "--scene", workspace / "examples" / "scenes" / "task3.yaml", "-o", out)
    assert r.exit_code == 0, r.output
    assert "tasks compiled from the scene's goal (no model asked)" in r.stdout
    assert "from-goal none" not in r.stdout and "0 attempt(s)" not in r.stdout
    plan = osdag.load_plan(out)
    assert plan.instruction is None and plan.provenance["backend"] == "from-goal"


# -- B1, B13: a self-dependency hides no other cycle; the duplicate-id hint creates no new fault -


def _plan_file(workspace, name: str, tasks: str) -> Path:
    p = workspace / "plans" / name
    p.write_text(f"osdag: 1\nname: {name.split('.')[0]}\nscene: ../examples/scenes/task1.yaml\ntasks:\n{tasks}")
    return p


def test_a_self_dependency_does_not_hide_a_cycle_elsewhere(workspace):
    p = _plan_file(workspace, "cyc3.yaml",
                   "  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: [2]}\n"
                   "  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, "
                   "dependencies: [1]}\n"
                   "  - {id: 3, robot: arm_a, action: pick, object: blue_cube, dependencies: [3]}\n")
    r = run("validate", p)
    assert r.exit_code == 1
    assert "task 1: dependency cycle 1 → 2 → 1" in r.stderr
    assert "task 3: depends on itself" in r.stderr
    assert "wait on those" not in r.stderr  # tasks 1 and 2 wait on each other, not on task 3


def test_the_duplicate_id_hint_names_the_id_another_task_waits_for(workspace):
    p = _plan_file(workspace, "dup.yaml",
                   "  - {id: 5, robot: arm_a, action: pick, object: blue_cube, dependencies: []}\n"
                   "  - {id: 6, robot: arm_a, action: place, object: blue_cube, destination: blue_bowl, "
                   "dependencies: [5]}\n"
                   "  - {id: 6, robot: arm_b, action: pick, object: yellow_cube, dependencies: [9]}\n"
                   "  - {id: 8, robot: arm_b, action: place, object: yellow_cube, destination: yellow_bowl, "
                   "dependencies: [7]}\n")
    r = run("validate", p)
    # not 9: the duplicate itself depends on 9, so 9 would make it depend on itself
    assert "duplicate task id 6 (first on line 6); give it an unused id: 7? (task 8 depends on 7" in r.stderr
    alone = _plan_file(workspace, "dup2.yaml",
                       "  - {id: 1, robot: arm_a, action: pick, object: blue_cube, dependencies: []}\n"
                       "  - {id: 1, robot: arm_a, action: place, object: blue_cube, destination: blue_bowl, "
                       "dependencies: [2]}\n"
                       "  - {id: 2, robot: arm_b, action: pick, object: red_cube, dependencies: []}\n")
    r = run("validate", alone)
    assert "give it an unused id, e.g. 3" in r.stderr  # 3 = the largest id + 1, not one it waits on


# -- B2, B3: schema refusals say what is wanted ------------------------------------------------


def _scene_file(workspace, edit) -> Path:
    text = (workspace / "examples" / "scenes" / "task1.yaml").read_text()
    new = edit(text)
    assert new != text
    p = workspace / "examples" / "scenes" / "edited.yaml"
    p.write_text(new)
    return p


def test_a_zero_reach_is_told_it_must_be_above_zero(workspace):
    import re

    p = _scene_file(workspace, lambda t: re.sub(r"(base: \[[^]]*\])", r"\1, reach: 0", t, count=1))
    r = run("validate", p)
    assert r.exit_code == 1
    assert "'reach' must be > 0, not 0" in r.stderr and "≥ 0, not 0" not in r.stderr


def test_a_goal_entry_without_in_or_state_says_it_needs_one(workspace):
    import re

    p = _scene_file(workspace, lambda t: re.sub(r"\{object: red_cube, in: red_bowl\}", "{object: red_cube}", t))
    r = run("validate", p)
    assert "a goal entry needs 'in'" in r.stderr and "'state'" in r.stderr
    assert "is not valid under any of the given schemas" not in r.stderr


def _sweep(workspace, body: str) -> Path:
    d = workspace / "examples" / "sweeps"
    d.mkdir(exist_ok=True)
    p = d / "s.yaml"
    p.write_text("osdag: 1\nname: s\nrun: simulate\nplans: [../../plans/task1.yaml]\n" + body)
    return p


def test_sweep_schema_refusals_are_in_words_in_line_order_and_counted(workspace):
    p = _sweep(workspace, "axes:\n  noise: [-1, 10]\n  seed: {from: 0, count: 0}\nsettings:\n  colour: red\n")
    r = run("sweep", p, "--list")
    assert r.exit_code == 1
    lines = r.stderr.strip().splitlines()
    assert "'noise' values must be numbers ≥ 0 (σ in %) or 'calibrated', not -1" in lines[0]
    assert "'seed' must be a list of whole numbers ≥ 0 or {from: N ≥ 0, count: N ≥ 1}" in lines[1]
    assert "unknown field 'colour'" in lines[2]
    assert lines[3] == "3 problems"
    assert "is not valid under any" not in r.stderr


def test_a_huge_seed_count_is_refused_from_its_size_not_after_expanding_it(workspace):
    import time

    p = _sweep(workspace, "axes:\n  noise: [0, 10]\n  seed: {from: 0, count: 100000000}\n")
    t0 = time.process_time()
    r = run("sweep", p, "--list")
    assert r.exit_code == 1 and "the grid has 200,000,000 runs, over the limit of 1,000,000" in r.stderr
    assert time.process_time() - t0 < 5  # expanding 10^8 seeds first took minutes and GBs


def test_the_sweep_progress_line_reads_as_english(workspace):
    p = _sweep(workspace, "axes:\n  policy: [online]\n")
    r = run("sweep", p, "-o", workspace / "out", "--workers", "1")
    assert r.exit_code == 0, r.output
    assert "s: 1 simulate run in this process →" in r.stderr
    r = run("sweep", p, "-o", workspace / "out2", "--workers", "2")
    assert "s: 1 simulate run on 2 local workers →" in r.stderr


# -- B10, plurals: the summary of a valid file -----------------------------------------------------


def test_validate_summaries_count_in_words_and_name_a_pools_robots(workspace):
    r = run("validate", SCENE1, TASK1)
    assert f"{SCENE1}: valid scene — 2 robots, 8 objects, 0 handoff points, 4 goals" in r.stdout
    assert f"{TASK1}: valid — 8 tasks for 2 robots (arm_a, arm_b), scene task1" in r.stdout
    pooled = workspace / "plans" / "pool.yaml"
    pooled.write_text((workspace / "plans" / "task1.yaml").read_text().replace("robot: arm_b", "robot: any"))
    r = run("validate", pooled)
    assert r.exit_code == 0, r.output
    assert "valid — 8 tasks for 2 robots (arm_a, arm_b), 4 of them pooled" in r.stdout
    assert "robot assignment(s)" not in r.stdout


# -- B4: a scene, a sweep or a manifest given as a plan: what it is and what to run ----------------


@pytest.mark.parametrize("command", ["simulate", "validate"])
@pytest.mark.parametrize("rel, what, todo", [
    ("robots/arm.yaml", "this is a robot manifest, not a plan", "osdag schema robot"),
    ("skills/pick.yaml", "this is a skill manifest, not a plan", "osdag schema skill"),
    ("examples/sweeps/policies.yaml", "this is a sweep, not a plan", "osdag sweep"),
])
def test_another_kind_of_file_given_as_a_plan_is_named(command, rel, what, todo):
    r = run(command, ROOT / rel)
    assert r.exit_code == 1
    assert what in r.stderr and todo in r.stderr
    assert "missing required field 'tasks'" not in r.stderr and "unknown field" not in r.stderr


def test_a_scene_given_to_simulate_says_how_to_get_a_plan():
    r = run("simulate", SCENE1)
    assert r.exit_code == 1
    assert "this is a scene, not a plan" in r.stderr and "osdag plan --from-goal --scene" in r.stderr
    assert "missing required field" not in r.stderr


# -- D: paths as people read them; B11: the known names once --------------------------------


def test_a_manifest_problem_is_named_by_a_relative_path_and_says_the_known_names_once(workspace, monkeypatch):
    skill = workspace / "skills" / "pick.yaml"
    skill.write_text(skill.read_text().replace("hand_empty", "is_hot"))
    monkeypatch.chdir(workspace)
    r = run("validate", "plans/task1.yaml")
    line = next(ln for ln in r.stderr.splitlines() if "is_hot" in ln)
    assert line.startswith("skills/pick.yaml: skill pick: unknown precondition 'is_hot'; known: "), line
    assert line.count("destination_open") == 1  # was listed in the message and again in the hint
    assert str(workspace) not in r.stderr


def test_the_scene_a_plan_names_is_shown_normalised(workspace):
    scene = workspace / "examples" / "scenes" / "task1.yaml"
    scene.write_text(scene.read_text().replace("goal:", "handoffs:\n  - {from: arm_a, to: arm_b, "
                                                        "position: [0.55, -0.2, 0.8]}\ngoal:", 1))
    r = run("validate", workspace / "plans" / "task1.yaml")
    assert r.exit_code == 1
    assert f"{scene}: robot arm_a cannot reach its handoff point" in r.stderr
    assert "plans/../" not in r.stderr


# -- D: conflicting and bad option values are usage errors; B12, B14, B9: the words -----------


def test_json_and_an_explicit_format_text_conflict():
    r = run("validate", TASK1, "--json", "--format", "text")
    assert r.exit_code == 2 and "--json and --format text ask for two outputs" in r.output
    assert run("validate", TASK1, "--json").exit_code == 0
    assert run("validate", TASK1, "--json", "--format", "json").exit_code == 0


@pytest.mark.parametrize("command", ["simulate", "execute"])
def test_a_bad_serve_address_is_a_usage_error(command):
    r = run(command, TASK1, "--serve", "1.2.3.4:99999")
    assert r.exit_code == 2 and "the port must be a number from 0 to 65535" in r.output


def test_a_bad_max_file_bytes_is_said_not_ignored_silently():
    import subprocess
    import sys

    env = {**__import__("os").environ, "OSDAG_MAX_FILE_BYTES": "abc", "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", "import osdag.files.limits as l; print(l.MAX_FILE_BYTES)"],
                         capture_output=True, text=True, env=env, timeout=60)
    assert out.stdout.strip() == str(128 * 1024 * 1024)
    assert "OSDAG_MAX_FILE_BYTES='abc' is not a whole number above 0: ignored" in out.stderr


def test_an_unknown_backend_lists_none_too(no_user_llm_settings):
    r = run("plan", "put the red cube in the red bowl", "--scene", SCENE1, "--backend", "gpt")
    assert r.exit_code != 0
    assert "unknown backend 'gpt' (known: ollama, openai, llamacpp, replay; or none:" in r.output


def test_bench_with_a_missing_plans_folder_says_no_such_folder(tmp_path):
    r = run("bench", "--plans", tmp_path / "nope")
    assert r.exit_code == 1 and f"{tmp_path / 'nope'}: no such folder" in r.stderr


def test_skills_given_by_hand_are_not_called_fitted_in_physics(workspace):
    r = run("simulate", workspace / "plans" / "task1.yaml", "--skills", workspace / "skills")
    assert r.exit_code == 0, r.output
    assert "the models fitted in physics" not in r.output
    assert "the skill manifests of --skills DIR: fitted in physics by `osdag calibrate`, or written by hand" \
        in r.output


# -- B15 (decided: documented), C6, C7, C8: the docs and --help say what the tools do --------------


def test_monte_carlo_exit_status_is_the_nominal_runs_as_formats_md_says():
    # a guard of the documented decision (it behaved so before): every noisy run incomplete,
    # the nominal run complete → exit 0, complete true, monte_carlo.incomplete = runs
    r = run("simulate", ROOT / "plans" / "task5.yaml", "--faults", "1", "--runs", "3", "--json")
    doc = json.loads(r.stdout)
    assert r.exit_code == 0 and doc["complete"] is True and doc["monte_carlo"]["incomplete"] == 3
    text = (ROOT / "docs" / "formats.md").read_text()
    assert "the exit status and `complete` are those of the nominal run" in text


def test_help_and_schemas_name_a_file_users_have():
    assert "FORMATS.md" not in run("simulate", "--help").output
    assert "FORMATS.md" not in run("schema", "plan").stdout
    assert "that breaks\n    the format" in run("graph", "--help").output or \
        "breaks the format" in " ".join(run("graph", "--help").output.split())


def test_limits_md_gives_the_runs_range_the_cli_takes():
    limits = (ROOT / "docs" / "limits.md").read_text()
    assert "| `osdag simulate --runs` | 1 to MAX_RUNS" in limits
    r = run("simulate", TASK1, "--noise", "5", "--runs", "0")
    assert r.exit_code == 2
