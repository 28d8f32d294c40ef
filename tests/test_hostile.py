"""Hostile files, paths and outputs (issue 12), replayed as a user hits them.

Each test runs the command line (Typer's runner, or the real `python -m osdag` where a
hang or a traceback is the risk) and checks what the user sees: the exit status, a
message naming the file and the reason, no traceback, no "internal error" — and that
nothing was written or damaged. Speed is measured in benchmarks/hostile.py, not here.
"""

from __future__ import annotations

import errno
import json
import os
import re
import stat
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from osdag.cli.app import app
from osdag.errors import OsdagError

from conftest import ROOT

PLAN_HEAD = "osdag: 1\nname: bad\nscene: ../examples/scenes/task1.yaml\ntasks:\n"
PICK = "  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}\n"
PLACE = "  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}\n"


def cli(*args, ok: bool = False, code: int | None = None):
    """Run `osdag ARGS`; assert it did not crash and exited as expected; return the output."""
    r = CliRunner().invoke(app, [str(a) for a in args])
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    out = r.output
    assert "Traceback" not in out and "internal error" not in out, out
    if ok:
        assert r.exit_code == 0, out
    else:
        assert r.exit_code == (code if code is not None else r.exit_code) and r.exit_code != 0, out
    return out


def real(*args, cwd: Path | None = None, timeout: float = 60):
    """The real entry point in a fresh process (a hang becomes a test failure, not a freeze)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "osdag", *map(str, args)], capture_output=True,
                          text=True, timeout=timeout, cwd=cwd, env=env)


def without_goal(workspace: Path) -> Path:
    """The workspace's task1 scene with its `goal:` taken out, so that a plan of a task or
    two (PICK, PLACE) is valid: `osdag validate` checks a scene's goal."""
    scene = workspace / "examples" / "scenes" / "task1.yaml"
    text, n = re.subn(r"^goal:\n(?:  .*\n)*", "", scene.read_text(), flags=re.M)
    assert n == 1
    scene.write_text(text)
    return scene


def bad_plan(workspace: Path, text: str, name: str = "bad.yaml") -> Path:
    p = workspace / "plans" / name
    p.write_text(text)
    return p


# -- outputs ------------------------------------------------------------------------------


def test_graph_output_never_replaces_a_device(workspace: Path):
    target = workspace / "fake_null"
    try:
        os.mknod(target, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    except PermissionError:
        pytest.skip("mknod needs privileges here")
    out = cli("graph", workspace / "plans" / "task1.yaml", "-o", target, code=1)
    assert "fake_null: is a character device, not a regular file: not replaced" in out
    assert stat.S_ISCHR(os.lstat(target).st_mode)


def test_graph_output_never_replaces_a_fifo_or_a_folder(workspace: Path):
    fifo = workspace / "pipe.mmd"
    os.mkfifo(fifo)
    out = cli("graph", workspace / "plans" / "task1.yaml", "-o", fifo, code=1)
    assert "pipe.mmd: is a FIFO (named pipe), not a regular file: not replaced" in out
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    (workspace / "folder.mmd").mkdir()
    out = cli("graph", workspace / "plans" / "task1.yaml", "-o", workspace / "folder.mmd", code=1)
    assert "folder.mmd: is a directory, not a regular file" in out


def test_an_existing_output_keeps_its_mode(workspace: Path):
    target = workspace / "graph.mmd"
    target.write_text("old\n")
    os.chmod(target, 0o664)
    cli("graph", workspace / "plans" / "task1.yaml", "-o", target, ok=True)
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o664
    assert target.read_text().startswith("flowchart LR")
    new = workspace / "new.mmd"
    old = os.umask(0o022)
    try:
        cli("graph", workspace / "plans" / "task1.yaml", "-o", new, ok=True)
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(new).st_mode) == 0o644  # 0666 less the umask, not mkstemp's 0600
    assert not [p for p in workspace.iterdir() if p.name.endswith(".tmp")]  # no temporary left


def test_graph_output_over_its_own_plan_is_refused(workspace: Path):
    plan = workspace / "plans" / "task1.yaml"
    before = plan.read_bytes()
    out = cli("graph", plan, "-o", plan, code=1)
    assert "task1.yaml: is an input of this command" in out
    assert plan.read_bytes() == before
    # the scene and a hard link to the plan are inputs too
    scene = workspace / "examples" / "scenes" / "task1.yaml"
    out = cli("graph", plan, "-o", scene, code=1)
    assert "is an input of this command" in out
    os.link(plan, workspace / "alias.yaml")
    out = cli("graph", plan, "-o", workspace / "alias.yaml", code=1)
    assert "is an input of this command" in out and plan.read_bytes() == before


def test_outputs_do_not_follow_symbolic_links(workspace: Path, tmp_path_factory):
    elsewhere = tmp_path_factory.mktemp("elsewhere") / "victim.txt"
    elsewhere.write_text("precious\n")
    link = workspace / "chart.svg"
    link.symlink_to(elsewhere)
    out = cli("graph", workspace / "plans" / "task1.yaml", "-o", link, code=1)
    assert "chart.svg: is a symbolic link" in out
    pytest.importorskip("matplotlib")
    out = cli("simulate", workspace / "plans" / "task1.yaml", "--gantt", link, code=1)
    assert "chart.svg: is a symbolic link" in out
    assert elsewhere.read_text() == "precious\n" and link.is_symlink()


def test_plan_output_over_its_own_scene_is_refused(workspace: Path, no_user_llm_settings):
    scene = workspace / "examples" / "scenes" / "task1.yaml"
    before = scene.read_bytes()
    rec = workspace / "answers.jsonl"
    good = {"moves": [{"object": c, "destination": c.replace("cube", "bowl"), "after": []}
                      for c in ("red_cube", "blue_cube", "green_cube", "yellow_cube")]}
    rec.write_text(json.dumps({"key": None, "answer": json.dumps(good)}) + "\n")
    out = cli("plan", "Put each cube into the bowl of its colour", "--scene", scene,
              "-b", "replay", "--replay", rec, "-o", scene, code=1)
    assert "task1.yaml: is an input of this command" in out
    assert scene.read_bytes() == before
    out = cli("plan", "Put each cube into the bowl of its colour", "--scene", scene,
              "-b", "replay", "--replay", rec, "-o", rec, code=1)
    assert "answers.jsonl: is an input of this command" in out


def test_a_deeply_nested_llm_answer_is_a_rejected_attempt(workspace: Path, no_user_llm_settings):
    rec = workspace / "deep.jsonl"
    rec.write_text(json.dumps({"key": None, "answer": '{"moves": ' + "[" * 50_000 + "]" * 50_000 + "}"})
                   + "\n" + json.dumps({"key": None, "answer": '{"moves": ' + "[" * 100 + "]" * 100 + "}"})
                   + "\n")
    out = cli("plan", "Put each cube into the bowl of its colour", "--scene",
              workspace / "examples" / "scenes" / "task1.yaml", "-b", "replay", "--replay", rec,
              "--attempts", "2", code=1)
    assert "no valid plan after 2 attempt(s)" in out
    assert "nests too deeply" in out and "more than 64 levels deep" in out


def test_import_writes_atomically_and_never_through_links(tmp_path: Path, monkeypatch):
    jss = tmp_path / "ft.jss"
    jss.write_text("2 2\n0 3 1 2\n1 2 0 5\n")
    out_dir = tmp_path / "out"
    cli("import", "jssp", jss, "-o", out_dir, ok=True)
    plan = out_dir / "plans" / "ft.yaml"
    good = plan.read_bytes()
    assert (out_dir / "osdag.toml").is_file()
    # the imported folder is a workspace of its own; a job-shop machine's `work` runs in the
    # dry run only, so the physics target (the default) says so (review-newuser-31 A9)
    cli("validate", plan, "--for", "dry-run", ok=True)
    # a full disk half-way: nothing changes, no temporary file is left
    import osdag.files.atomic as atomic

    calls = {"n": 0}
    real_fsync = os.fsync

    def failing_fsync(fd):
        calls["n"] += 1
        if calls["n"] == 3:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_fsync(fd)

    monkeypatch.setattr(atomic.os, "fsync", failing_fsync)
    jss.write_text("2 2\n0 9 1 9\n1 9 0 9\n")
    out = cli("import", "jssp", jss, "-o", out_dir, "--force", code=1)
    monkeypatch.undo()
    assert "the disk is full; nothing was changed" in out
    assert plan.read_bytes() == good
    assert not list(out_dir.rglob("*.tmp"))
    # a plan file that is a link, or a plans/ folder that is a link, is not written through
    victim = tmp_path / "victim.yaml"
    victim.write_text("precious\n")
    plan.unlink()
    plan.symlink_to(victim)
    out = cli("import", "jssp", jss, "-o", out_dir, "--force", code=1)
    assert "ft.yaml: is a symbolic link" in out and victim.read_text() == "precious\n"
    plan.unlink()
    (out_dir / "plans").rmdir()
    (tmp_path / "real").mkdir()
    (out_dir / "plans").symlink_to(tmp_path / "real")
    out = cli("import", "jssp", jss, "-o", out_dir, "--force", code=1)
    assert "plans: is a symbolic link" in out and not list((tmp_path / "real").iterdir())


def test_two_runs_writing_one_svg_leave_a_whole_svg(workspace: Path):
    pytest.importorskip("matplotlib")
    svg = workspace / "both.svg"
    plan = workspace / "plans" / "task5.yaml"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    procs = [subprocess.Popen([sys.executable, "-m", "osdag", "simulate", str(plan), "--gantt", str(svg)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env) for _ in range(2)]
    codes = [p.wait(timeout=120) for p in procs]
    assert codes == [0, 0], [p.stderr.read() for p in procs]
    import xml.etree.ElementTree as ET

    assert ET.parse(svg).getroot().tag.endswith("svg")  # well-formed: one whole file won
    assert not [p for p in workspace.iterdir() if p.name.endswith(".tmp")]


def test_json_output_is_strict_json(workspace: Path):
    out = cli("simulate", workspace / "plans" / "task5.yaml", "--noise", "inf", "--runs", "3", "--json", code=2)
    assert "--noise" in out and "finite" in out
    out = cli("simulate", workspace / "plans" / "task5.yaml", "--noise", "nan", "--runs", "3", code=2)
    assert "finite" in out
    out = cli("simulate", workspace / "plans" / "task5.yaml", "--noise", "5", "--runs", "3", "--json", ok=True)

    def no_constants(s):
        raise AssertionError(f"{s} is not JSON")

    data = json.loads(out, parse_constant=no_constants)
    assert data["monte_carlo"]["runs"] == 3
    from osdag.files.save import json_text

    assert json.loads(json_text({"a": float("inf"), "b": [float("nan"), 1.5]})) == {"a": None, "b": [None, 1.5]}


@pytest.mark.parametrize("args, what", [
    (["--runs", str(10**30)], "--runs"),
    (["--time-limit", "1e300", "--policy", "sequential"], "--time-limit"),
    (["--time-limit", "inf"], "--time-limit"),
])
def test_cli_numbers_are_finite_and_in_range(workspace: Path, args, what):
    out = cli("simulate", workspace / "plans" / "task1.yaml", *args, code=2)
    assert what in out


# -- inputs: what is read -----------------------------------------------------------------


@pytest.mark.parametrize("which", ["plan", "scene", "manifest"])
def test_a_fifo_is_refused_not_waited_on(workspace: Path, which: str):
    if which == "plan":
        target = workspace / "plans" / "fifo.yaml"
        os.mkfifo(target)
        arg = target
    elif which == "scene":
        os.mkfifo(workspace / "examples" / "scenes" / "fifo.yaml")
        arg = bad_plan(workspace, PLAN_HEAD.replace("task1.yaml", "fifo.yaml") + PICK)
    else:
        scene = workspace / "examples" / "scenes" / "task1.yaml"
        scene.write_text(scene.read_text().replace("../../robots/arm.yaml", "../../robots/fifo.yaml"))
        os.mkfifo(workspace / "robots" / "fifo.yaml")
        arg = workspace / "plans" / "task1.yaml"
    r = real("validate", arg, timeout=60)
    assert r.returncode == 1, r.stderr
    assert "fifo.yaml: is a FIFO (named pipe), not a regular file" in r.stderr
    assert "Traceback" not in r.stderr


def test_a_scene_linked_to_dev_zero_is_refused(workspace: Path):
    (workspace / "examples" / "scenes" / "zero.yaml").symlink_to("/dev/zero")
    plan = bad_plan(workspace, PLAN_HEAD.replace("task1.yaml", "zero.yaml") + PICK)
    out = cli("validate", plan, code=1)
    assert "bad.yaml:3: scene ../examples/scenes/zero.yaml leads through a symbolic link to /dev/zero" in out
    r = real("validate", plan, "--allow-outside", timeout=60)
    assert r.returncode == 1 and "zero.yaml: is a character device, not a regular file" in r.stderr


def test_a_file_growing_past_the_limit_is_refused_while_read(workspace: Path, monkeypatch):
    from osdag.files import paths

    plan = workspace / "plans" / "task1.yaml"
    size = plan.stat().st_size
    real_fstat = os.fstat

    def lying_fstat(fd):  # a file that says it is small (as /proc files do), then is not
        st = real_fstat(fd)
        return os.stat_result((st.st_mode, *st[1:6], 0, *st[7:10]))

    monkeypatch.setattr(paths.os, "fstat", lying_fstat)
    with pytest.raises(OsdagError, match="grew past the limit of 100 bytes"):
        paths.read_bytes(plan, "plan", limit=100)
    assert len(paths.read_bytes(plan, "plan", limit=size)) == size


def test_a_file_that_is_not_an_osdag_file_is_not_echoed(workspace: Path, tmp_path_factory):
    secret = tmp_path_factory.mktemp("etc") / "shadow"
    secret.write_text("root: $6$hunter2$hash\nadmin: swordfish\npassword: hunter2\n")
    link = workspace / "plans" / "innocent.yaml"
    link.symlink_to(secret)
    out = cli("validate", link, code=1)
    assert f"innocent.yaml: the plan {link} leads through a symbolic link to {secret}" in out
    out = cli("validate", link, "--allow-outside", code=1)
    assert "innocent.yaml: not an OSDAG plan: it has no `osdag:` key" in out
    assert "hunter2" not in out and "swordfish" not in out and "unknown field" not in out


@pytest.mark.parametrize("ref, shown", [
    ("../../../../../../../../etc/hostname", "scene ../../../../../../../../etc/hostname is outside the workspace"),
    ("/etc/hostname", "scene /etc/hostname is outside the workspace"),
])
def test_a_plan_cannot_name_files_outside_its_workspace(workspace: Path, ref: str, shown: str):
    plan = bad_plan(workspace, PLAN_HEAD.replace("../examples/scenes/task1.yaml", ref) + PICK)
    out = cli("validate", plan, code=1)
    assert f"bad.yaml:3: {shown} {workspace}" in out and "--allow-outside" in out


def test_manifests_models_and_skills_stay_inside(workspace: Path, tmp_path_factory):
    outside = tmp_path_factory.mktemp("outside")
    (outside / "arm.yaml").write_text((workspace / "robots" / "arm.yaml").read_text())
    scene = workspace / "examples" / "scenes" / "task1.yaml"
    text = scene.read_text()
    scene.write_text(text.replace("../../robots/arm.yaml", str(outside / "arm.yaml")))
    plan = workspace / "plans" / "task1.yaml"
    out = cli("validate", plan, code=1)
    assert f"task1.yaml:8: robot arm_a: manifest {outside / 'arm.yaml'} is outside the workspace" in out
    cli("validate", plan, "--allow-outside", ok=True)  # the explicit way out
    scene.write_text(text)
    # a skill name with a path in it, and a model outside
    arm = workspace / "robots" / "arm.yaml"
    arm.write_text(arm.read_text().replace("handoff]", "handoff, ../../../etc/passwd]"))
    out = cli("validate", plan, code=1)
    assert "arm.yaml:" in out and "skill name '../../../etc/passwd' must use only letters" in out
    arm.write_text(arm.read_text().replace(", ../../../etc/passwd]", "]") + "model: /etc/hostname\n")
    out = cli("validate", plan, code=1)
    assert "arm.yaml:" in out and "robot arm_a: model /etc/hostname is outside the workspace" in out


def test_the_workspace_is_the_folder_above_the_plans_without_a_marker(workspace: Path):
    (workspace / "osdag.toml").unlink()
    # plans/ beside examples/, robots/ and skills/: the folder above plans/ is the workspace
    cli("validate", workspace / "plans" / "task1.yaml", ok=True)
    # two levels down, the folder above the plan's is plans/: the scene is outside it
    deep = workspace / "plans" / "team"
    deep.mkdir()
    plan = deep / "task1.yaml"
    plan.write_text((workspace / "plans" / "task1.yaml").read_text().replace(
        "scene: ../examples/", "scene: ../../examples/"))
    out = cli("validate", plan, code=1)
    assert (f"scene ../../examples/scenes/task1.yaml is outside the workspace {workspace / 'plans'}"
            in out and "put an osdag.toml in the project's top folder" in out), out
    (workspace / ".git").mkdir()  # a repository is a workspace too
    cli("validate", plan, ok=True)


# -- inputs: what the values mean ---------------------------------------------------------

YAML_CASES = {
    # YAML 1.1 quirks: refused with a hint, never read as another value; said at the value
    # (line:column) with the task, which is read on (010 as 10, 0x1F as 31) for the other checks
    "octal-id": (PICK.replace("id: 1,", "id: 010,"),
                 "bad.yaml:5:10: task 10: '010' has a leading zero: YAML 1.1 reads it as an octal number"),
    "sexagesimal": (PICK.replace("[]}", "[], duration: 1:30}"),
                    "bad.yaml:5:87: task 1: '1:30' is a base-60 number in YAML 1.1 (1:30 reads as 90)"),
    "hex": (PICK.replace("id: 1,", "id: 0x1F,"), "bad.yaml:5:10: task 31: '0x1F' is a hexadecimal number"),
    "digit-separators": (PICK.replace("id: 1,", "id: 1_000,"), "'1_000' has digit separators"),
    "yes-no": (PICK.replace("object: red_cube", "object: yes"), "bad.yaml:5:49: task 1: 'yes' is a YAML 1.1 boolean"),
    "boolean-key": (PICK.replace("{id: 1,", "{on: 1, id: 1,"), "bad.yaml:5: key 'on' is a YAML 1.1 boolean"),
    # tags beyond the JSON types
    "binary": (PICK.replace("object: red_cube", "object: !!binary aGVsbG8="),
               "bad.yaml:5: tag !!binary is not allowed: only JSON types"),
    "set": (PICK.replace("dependencies: []", "dependencies: !!set {1, 2}"), "tag !!set is not allowed"),
    "timestamp": (PICK.replace("object: red_cube", "object: !!timestamp 2026-12-12"), "tag !!timestamp is not allowed"),
    "omap": (PICK.replace("dependencies: []", "dependencies: !!omap [a: 1]"), "tag !!omap is not allowed"),
    "custom-tag": (PICK.replace("object: red_cube", "object: !secret red_cube"), "tag !secret is not allowed"),
    "python-tag": (PICK.replace("object: red_cube", "object: !!python/object/apply:os.system [ls]"),
                   "python tags are refused"),
    # numbers: finite and in range
    "huge-float": (PICK.replace("[]}", "[], duration: 1e400}"), "bad.yaml:5: task 1: 'duration' must be a finite number, not inf"),
    "huge-int": (PICK.replace("[]}", "[], duration: 1" + "0" * 400 + "}"), "bad.yaml:5: the integer 1000"),
    "big-id": (PICK.replace("id: 1,", f"id: {2**53},"), "is out of range (at most ±9,007,199,254,740,991)"),
    "long-duration": (PICK.replace("[]}", "[], duration: 1.0e+308}"),
                      "task 1: 'duration' must be between 0 and 1e+09, not 1e+308"),
    "float-id": (PICK.replace("id: 1,", "id: 1.0,"), "task id 1.0 must be a plain integer (write 1)"),
    "infinity": (PICK.replace("[]}", "[], duration: .inf}"), "task 1: 'duration' must be a finite number, not inf"),
    # text: no control characters
    "escape-in-id": (PICK.replace("object: red_cube", 'object: "red\\e[2Jcube"'),
                     "bad.yaml:5: text contains the control character U+001B"),
    "bell-in-key": (PICK.replace("{id: 1,", '{"x-\\a": 1, id: 1,'), "control character U+0007"),
    "deep": (PICK.replace("[]}", "[], x-deep: " + "[" * 80 + "]" * 80 + "}"), "nest more than 64 levels deep"),
}


@pytest.mark.parametrize("name", sorted(YAML_CASES))
def test_yaml_values_mean_what_they_say(workspace: Path, name: str):
    line, expected = YAML_CASES[name]
    plan = bad_plan(workspace, PLAN_HEAD + line)
    out = cli("validate", plan, code=1)
    assert expected in out, out
    assert str(plan) in out  # the file is named


from hypothesis import HealthCheck, example, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

_SOUP = ["osdag: 1\n", "a", "1", "010", "0x1F", "1:30", ".nan", "1e400", "on", "~", ": ", ", ", "- ",
         "\n", "\n  ", "[", "]", "{", "}", "? ", "&x ", "*x ", "<<: ", "!!map ", "!!seq ", "!!str ",
         "!!int ", "!!float ", "!!bool ", "!!null ", "!!binary ", "!!set ", "!!merge ", "!x ",
         '"\\e"', "'q'", "|\n  t\n", "#c\n", "---\n", "1" * 30]


@settings(max_examples=int(os.environ.get("OSDAG_FUZZ_EXAMPLES", 300)), deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.sampled_from(_SOUP), max_size=30).map("".join))
@example("? !!merge {}")  # a merge key that is a mapping crashed PyYAML's flatten_mapping
def test_any_yaml_gives_data_or_a_problem_naming_the_file(text):
    from osdag.files.document import parse_yaml

    try:
        data = parse_yaml("osdag: 1\n" + text, "soup.yaml")
    except OsdagError as e:
        assert all(p.file == "soup.yaml" and p.message for p in e.problems)
        return
    # what comes out holds JSON types only
    assert json.loads(json.dumps(data, allow_nan=False)) == data


def test_validate_reports_the_loaders_value_problems_beside_schema_errors(workspace: Path):
    # the loader stops at the schema; validate still says, in the loader's words, what
    # it would refuse next (a float id, a duration past the limit), all in one pass
    plan = bad_plan(workspace, PLAN_HEAD + PICK.replace("[]}", "[], colour: x}")
                    + PLACE.replace("id: 2,", "id: 2.0,")
                    + PICK.replace("id: 1,", "id: 3,").replace("red_cube", "blue_cube")
                    .replace("[]}", "[], duration: 1.0e+308}"))
    out = cli("validate", plan, code=1)
    lines = [ln.split("bad.yaml:")[1] for ln in out.splitlines() if "bad.yaml:" in ln]
    assert lines == ["5:77: task 1: unknown field 'colour'",
                     "6: task id 2.0 must be a plain integer (write 2)",
                     "7:78: task 3: 'duration' must be between 0 and 1e+09, not 1e+308"], out  # the column of duration:
    assert out.endswith("3 problems\n"), out


def test_dates_are_text_and_json_numbers_are_numbers(workspace: Path):
    # a date stays the text it is (YAML 1.1 would make it a datetime); 2.5e0 is a number
    without_goal(workspace)
    plan = bad_plan(workspace, PLAN_HEAD.replace("name: bad", "name: 2026-12-12") + PICK
                    + PLACE.replace("[1]}", "[1], duration: 2.5e0}"))
    cli("validate", plan, ok=True)
    from osdag.files.load import load_plan

    p = load_plan(plan)
    assert p.name == "2026-12-12" and p.task(2).duration == 2.5


JSON_CASES = {
    "nan-literal": ('"duration": NaN', "bad.json:3: NaN is not a number JSON allows"),
    "infinity-literal": ('"duration": -Infinity', "bad.json:3: -Infinity is not a number JSON allows"),
    "overflow": ('"duration": 1e400', "bad.json:3: 1e400 is not a finite number"),
    "huge-int": ('"duration": 1' + "0" * 5000, "bad.json:3: the integer 100000"),
    "escape": ('"x-note": "\\u001b]0;owned\\u0007"', "bad.json: text contains the control character U+001B"),
}


@pytest.mark.parametrize("name", sorted(JSON_CASES))
def test_json_values_mean_what_they_say(workspace: Path, name: str):
    field, expected = JSON_CASES[name]
    plan = bad_plan(workspace, '{"osdag": 1, "name": "bad", "scene": "../examples/scenes/task1.yaml",\n'
                    ' "tasks": [\n  {"id": 1, "robot": "arm_a", "action": "pick", "object": "red_cube", '
                    f'"dependencies": [], {field}}}]}}\n', "bad.json")
    out = cli("validate", plan, code=1)
    assert expected in out, out


def test_escape_sequences_never_reach_the_terminal(workspace: Path):
    scene = workspace / "examples" / "scenes" / "task1.yaml"
    scene.write_text(scene.read_text().replace("name: task1", 'name: "task1\\e]0;owned\\a\\e[2J"'))
    r = real("validate", workspace / "plans" / "task1.yaml")
    assert r.returncode == 1 and "\x1b" not in r.stdout + r.stderr and "\x07" not in r.stderr
    assert "task1.yaml:6: text contains the control character U+001B" in r.stderr
    # a file name with an escape in it is printed escaped
    odd = workspace / "plans" / "x\x1b[2J.yaml"
    odd.write_text("nothing")
    r = real("validate", odd)
    assert r.returncode == 1 and "\x1b" not in r.stderr and "x\\x1b[2J.yaml" in r.stderr


def test_yaml_nodes_are_counted_while_composing(workspace: Path, monkeypatch):
    from osdag.files import document, limits, prescan

    monkeypatch.setattr(document, "MAX_YAML_NODES", 500)  # the composer's count ...
    monkeypatch.setattr(limits, "MAX_YAML_NODES", 500)  # ... and the separators' bound
    plan = bad_plan(workspace, "osdag: 1\nx: [" + "a, " * 1000 + "a]\n")
    # the separators show it before parsing (issue 24) ...
    out = cli("validate", plan, code=1)
    assert "bad.yaml: more than 500 YAML nodes (at least 1,000 from its separators); refused before parsing" in out
    # ... and the composer counts them too, where the separators could not tell
    monkeypatch.setattr(prescan, "yaml_nodes_at_least", lambda text: 0)
    constructed = []
    monkeypatch.setattr(document._Loader, "construct_document",
                        lambda self, node: constructed.append(1))
    out = cli("validate", plan, code=1)
    assert "bad.yaml: more than 500 YAML nodes; refused while reading" in out
    assert not constructed  # refused before the document was built
    # a big plan without aliases is too big, not an "alias-expansion bomb"
    assert "bomb" not in out


def test_limits_are_enforced_before_work(workspace: Path, monkeypatch):
    from osdag.files import load

    monkeypatch.setattr(load, "MAX_TASKS", 3)
    tasks = "".join(PICK.replace("id: 1", f"id: {i}") for i in range(1, 6))
    plan = bad_plan(workspace, PLAN_HEAD + tasks)
    out = cli("validate", plan, code=1)
    assert out == f"{plan}: 5 tasks, over the limit of 3\n", out  # and nothing checked past it
    monkeypatch.undo()
    monkeypatch.setattr(load, "MAX_ROBOTS", 1)  # a scene alone, and the scene of a plan
    scene = workspace / "examples" / "scenes" / "task1.yaml"
    assert cli("validate", scene, code=1) == f"{scene}: 2 robots, over the limit of 1\n"
    out = cli("validate", workspace / "plans" / "task1.yaml", code=1)
    assert out.endswith("task1.yaml: 2 robots, over the limit of 1\n") and out.count("\n") == 1, out


# -- importers ------------------------------------------------------------------------------


def test_import_refuses_a_cyclic_graph_and_huge_headers(tmp_path: Path):
    stg = tmp_path / "cyclic.stg"
    stg.write_text("3\n0 0 0\n1 2 1 3\n2 2 1 1\n3 2 1 2\n4 0 1 3\n")
    out = cli("import", "stg", stg, "--robots", "2", "-o", tmp_path / "o", code=1)
    assert "cyclic.stg: the task graph has a cycle: 1 → 2 → 3 → 1; no schedule can finish it" in out
    assert not (tmp_path / "o").exists()
    jss = tmp_path / "huge.jss"
    jss.write_text("1000000000 1000000000\n0 1\n")
    out = cli("import", "jssp", jss, "-o", tmp_path / "o", code=1)
    assert "huge.jss:1: 1,000,000,000 machines, over the limit of 10,000 robots" in out
    jss.write_text("1000000 100\n0 1\n")
    out = cli("import", "jssp", jss, "-o", tmp_path / "o", code=1)
    assert "huge.jss:1: 1,000,000 jobs × 100 machines is 100,000,000 tasks, over the limit of 1,000,000" in out
    jss.write_text("1 1\n0 " + "9" * 5000 + "\n")
    out = cli("import", "jssp", jss, "-o", tmp_path / "o", code=1)
    assert "huge.jss:2: number '99999999999999999999'… is out of range" in out
    out = cli("import", "stg", stg, "--robots", str(10**9), "-o", tmp_path / "o", code=2)
    assert "--robots" in out


# -- pictures of the graph ------------------------------------------------------------------

INJECT = 'arm_a"]\n  click t1 "javascript:alert(1)"\n  x["'


def test_mermaid_and_dot_escape_ids_and_labels(workspace: Path):
    scene = without_goal(workspace)
    text = scene.read_text().replace("{id: arm_a,", "{id: " + json.dumps(INJECT) + ",")
    scene.write_text(text.replace("red_bowl", '"red_bowl --> t9"'))
    plan = bad_plan(workspace, PLAN_HEAD + PICK.replace("robot: arm_a", "robot: " + json.dumps(INJECT))
                    + PLACE.replace("robot: arm_a", "robot: " + json.dumps(INJECT))
                    .replace("red_bowl", '"red_bowl --> t9"'))
    cli("validate", plan, ok=True)
    mermaid = cli("graph", plan, ok=True)
    lines = mermaid.strip().splitlines()
    assert [ln for ln in lines if ln.strip().startswith("t") and "[" in ln] == [
        ln for ln in lines if re.fullmatch(r'  t\d+\["[^"]*"\]', ln)]  # every node: one quoted label
    assert not any(ln.strip().startswith("click") for ln in lines)
    assert sum("-->" in ln or "==>" in ln for ln in lines) == 1  # the one real edge
    dot = cli("graph", plan, "-f", "dot", ok=True)
    for ln in dot.splitlines():
        # outside quoted strings there is nothing but DOT syntax: no URL, no extra attributes
        bare = re.sub(r'"(?:[^"\\]|\\.)*"', '""', ln)
        assert "URL" not in bare and "javascript" not in bare and "click" not in bare, ln


# -- what must keep working -------------------------------------------------------------------


@pytest.mark.parametrize("plan", sorted(p.name for p in (ROOT / "plans").glob("*.yaml")))
def test_every_shipped_plan_still_validates(plan: str):
    cli("validate", ROOT / "plans" / plan, ok=True)


def test_every_shipped_scene_and_manifest_still_loads():
    from osdag.files.load import load_robot_manifest, load_scene, load_skill

    for s in (ROOT / "examples" / "scenes").glob("*.yaml"):
        assert load_scene(s).robots
    for r in (ROOT / "robots").glob("*.yaml"):
        load_robot_manifest(r)
    for k in (ROOT / "skills").glob("*.yaml"):
        load_skill(k)


def test_limits_doc_states_every_limit():
    from osdag.files import limits

    doc = (ROOT / "docs" / "limits.md").read_text()
    for name in dir(limits):
        if name.startswith("MAX_"):
            value = getattr(limits, name)
            shown = {f"{value:,}"} if isinstance(value, int) else {f"{value:g}", f"{value:,.0f}"}
            assert name in doc, name
            assert any(s in doc for s in shown), (name, shown)


def test_a_written_plan_reads_back_to_the_same_values(workspace: Path):
    # what `osdag plan` writes reads back to the same values under the stricter loader
    from osdag.files.load import load_plan
    from osdag.files.save import write_plan

    def values(plan):
        return sorted((t.id, t.robot, t.action, t.object, t.destination, t.dependencies, t.duration)
                      for t in plan.tasks)

    p = load_plan(workspace / "plans" / "task5.yaml")
    q = load_plan(write_plan(p, workspace / "plans" / "copy.yaml"))
    assert values(q) == values(p) and q.scene.name == p.scene.name


def test_json_problems_get_the_right_line_in_one_pass(workspace: Path):
    tasks = [{"id": i, "robot": "arm_a", "action": "pick" if i % 2 else "place", "object": "red_cube",
              **({"destination": "red_bowl"} if i % 2 == 0 else {}),
              "dependencies": [i - 1] if i > 1 else []} for i in range(1, 7)]
    tasks[4]["robot"] = "arm_z"  # task 5, on line 7 (two header lines, one task a line)
    text = ('{"osdag": 1, "name": "bad", "scene": "../examples/scenes/task1.yaml",\n "tasks": [\n'
            + ",\n".join("  " + json.dumps(t) for t in tasks) + "\n]}\n")
    plan = bad_plan(workspace, text, "lines.json")
    out = cli("validate", plan, code=1)
    assert "lines.json:7:23: task 5: unknown robot 'arm_z'" in out


def test_an_output_whose_folder_is_a_file_is_a_message(workspace: Path):
    (workspace / "afile").write_text("x")
    out = cli("graph", workspace / "plans" / "task1.yaml", "-o", workspace / "afile" / "g.mmd", code=1)
    assert "g.mmd: cannot write the output: Not a directory" in out


def test_several_refused_outputs_are_all_named_and_none_is_written(tmp_path):
    from osdag.errors import OsdagError
    from osdag.files.atomic import write_files

    a, b, new = tmp_path / "pick.yaml", tmp_path / "place.yaml", tmp_path / "open.yaml"
    a.write_text("a")
    b.write_text("b")
    with pytest.raises(OsdagError) as e:
        write_files([(a, "x"), (b, "y"), (new, "z")], inputs=[a, b], what="skill manifest")
    said = str(e.value)
    assert f"{a}: is an input of this command" in said and f"{b}: is an input of this command" in said
    assert a.read_text() == "a" and b.read_text() == "b" and not new.exists()


def test_calibrate_checks_a_linked_plan_as_given_and_measures_a_repeated_one_once(workspace: Path,
                                                                                  tmp_path_factory):
    # the workspace check sees the path as the user wrote it (not the link's target), as
    # for every other command, before any physics runs
    other = tmp_path_factory.mktemp("other")
    (other / "osdag.toml").write_text("")
    (other / "plans").mkdir()
    target = other / "plans" / "task1.yaml"
    target.write_text((workspace / "plans" / "task1.yaml").read_text())
    link = workspace / "plans" / "link.yaml"
    link.symlink_to(target)
    out = cli("calibrate", link, link, "-o", workspace / "cal", code=1)
    assert f"the plan {link} leads through a symbolic link to {target}" in out
    assert "1 repeated plan file(s) left out" in out


# -- issue 24: files written through links, two outputs on one path, import over edits ---


def test_examples_never_writes_through_a_planted_link(tmp_path: Path):
    dest = tmp_path / "cell"
    outside = tmp_path / "outside"
    outside.mkdir()
    victim = outside / "victim.yaml"
    victim.write_text("precious\n")
    (dest / "plans").mkdir(parents=True)
    (dest / "plans" / "task1.yaml.tmp").symlink_to(victim)  # the old writer's temporary name
    cli("examples", dest, ok=True)
    assert victim.read_text() == "precious\n"
    assert (dest / "plans" / "task1.yaml").is_file() and not (dest / "plans" / "task1.yaml").is_symlink()
    # a plan that is a link to a file outside: refused even with --force, nothing replaced
    (dest / "plans" / "task2.yaml").unlink()
    (dest / "plans" / "task2.yaml").symlink_to(victim)
    out = cli("examples", dest, code=1)
    assert "already exists" in out and victim.read_text() == "precious\n"
    out = cli("examples", dest, "--force", code=1)
    assert "task2.yaml: is a symbolic link" in out and victim.read_text() == "precious\n"


def test_examples_never_writes_into_a_linked_folder(tmp_path: Path):
    dest, outside = tmp_path / "cell", tmp_path / "outside"
    dest.mkdir()
    outside.mkdir()
    (dest / "robots").symlink_to(outside, target_is_directory=True)
    out = cli("examples", dest, "--force", code=1)
    assert "robots: is a symbolic link" in out
    assert list(outside.iterdir()) == []
    assert not (dest / "plans").exists()  # all or nothing: no other file was written either


@pytest.mark.parametrize("first, second", [("--trace", "--csv"), ("--gantt", "--trace"),
                                           ("--histogram", "--csv")])
def test_two_outputs_on_one_path_are_refused(workspace: Path, first: str, second: str):
    plan = workspace / "plans" / "task1.yaml"
    target = workspace / "out.svg"
    args = ["simulate", plan, first, target, second, target]
    if "--histogram" in args:
        args += ["--noise", "5", "--runs", "3"]
    out = cli(*args, code=2)
    assert f"{first} and {second} name one file" in out
    assert not target.exists()
    # two names of one file: ./x and x, a link to it
    (workspace / "real.svg").write_text("keep\n")
    (workspace / "alias.svg").symlink_to(workspace / "real.svg")
    args = ["simulate", plan, first, workspace / "real.svg", second, workspace / "alias.svg"]
    if "--histogram" in args:
        args += ["--noise", "5", "--runs", "3"]
    out = cli(*args, code=2)
    assert "name one file" in out and (workspace / "real.svg").read_text() == "keep\n"


def test_plan_output_and_record_on_one_path_are_refused(workspace: Path, no_user_llm_settings):
    target = workspace / "plans" / "mine.yaml"
    out = cli("plan", "Put each cube into the bowl of its colour", "--scene",
              workspace / "examples" / "scenes" / "task1.yaml", "-b", "replay", "--replay",
              workspace / "none.jsonl", "-o", target, "--record", target, code=2)
    assert "--output and --record name one file" in out and not target.exists()


def test_import_over_an_edited_instance_needs_force(tmp_path: Path):
    jss = tmp_path / "ft.jss"
    jss.write_text("2 2\n0 3 1 2\n1 2 0 5\n")
    out_dir = tmp_path / "out"
    cli("import", "jssp", jss, "-o", out_dir, ok=True)
    cli("import", "jssp", jss, "-o", out_dir, ok=True)  # the same files again: nothing to lose
    plan = out_dir / "plans" / "ft.yaml"
    plan.write_text(plan.read_text().replace("duration: 3", "duration: 4"))  # the user's edit
    edited = plan.read_text()
    out = cli("import", "jssp", jss, "-o", out_dir, code=1)
    assert "ft.yaml: already exists with other contents" in out and "--force" in out
    assert plan.read_text() == edited
    # a second instance into the same folder shares skills/ and robots/: no clash
    jss2 = tmp_path / "la.jss"
    jss2.write_text("1 2\n0 1 1 1\n")
    cli("import", "jssp", jss2, "-o", out_dir, ok=True)
    assert plan.read_text() == edited
    cli("import", "jssp", jss, "-o", out_dir, "--force", ok=True)
    assert "duration: 3" in plan.read_text()


def test_an_import_past_the_yaml_limit_is_written_as_json(tmp_path: Path, monkeypatch):
    from osdag.files import importers, limits
    from osdag.files.load import load_plan

    jss = tmp_path / "big.jss"
    n = 30  # 30 × 30 = 900 tasks: about 13,500 YAML nodes; the limit lowered to 10,000
    rows = [" ".join(f"{(j + k) % n} {1 + (j * k) % 9}" for k in range(n)) for j in range(n)]
    jss.write_text(f"{n} {n}\n" + "\n".join(rows) + "\n")
    monkeypatch.setattr(limits, "MAX_YAML_NODES", 10_000)
    path = importers.import_jssp(jss, tmp_path / "out")
    assert path.suffix == ".json" and not (tmp_path / "out" / "plans" / "big.yaml").exists()
    plan = load_plan(path)  # reads back, past the YAML limit
    assert len(plan.tasks) == 900
    # the mapping, its 2 keys, the list and its 2 items, the inner mapping, its key, its value
    assert importers.yaml_nodes({"a": [1, 2], "b": {"c": None}}) == 9


# -- issue 24: one rule for control characters; CSV cells that start like formulas ------


@pytest.mark.parametrize("raw, code", [("\u009b2J", "U+009B"), ("\u0085", "U+0085"), ("\u007f", "U+007F"),
                                       ("\\u009b2J", "U+009B")])
def test_c1_control_characters_are_refused_in_json_as_in_yaml(workspace: Path, raw: str, code: str):
    text = ('{"osdag": 1, "name": "bad", "scene": "../examples/scenes/task1.yaml",\n "tasks": [\n'
            '  {"id": 1, "robot": "arm_a%s", "action": "pick", "object": "red_cube", "dependencies": []}]}\n' % raw)
    plan = bad_plan(workspace, text, "bad.json")
    out = cli("validate", plan, code=1)
    assert f"bad.json: text contains the control character {code}" in out, out
    # the YAML reader says the same of the same id
    yplan = bad_plan(workspace, PLAN_HEAD + '  - {id: 1, robot: "arm_a\\x9b2J", action: pick, object: red_cube, '
                     "dependencies: []}\n")
    assert "text contains the control character U+009B" in cli("validate", yplan, code=1)


def test_the_ask_humans_prompt_prints_no_control_character(workspace: Path):
    from osdag.core.dispatch import Start
    from osdag.model import Task
    from osdag.run.human import TerminalHumans, announce
    import io

    task = Task(5, "worker", "pick", "cube\x9b2J\x1b]0;owned\x07", None, (), 1.0)
    s = Start(task, "worker", 0.0, 1.0)
    assert "\x9b" not in announce(s) and "\\x9b2J" in announce(s) and "\x1b" not in announce(s)

    class P:
        scene = type("S", (), {"robots": [type("R", (), {"id": "worker", "kind": "human"})()]})()

    tell = io.StringIO()
    people = TerminalHumans(P(), io.StringIO("done\n"), tell)
    people.on_start(s)
    assert people.outcome(s, 1.0) is None
    said = tell.getvalue()
    assert "task 5" in said and not any(0x80 <= ord(c) <= 0x9f or c in "\x1b\x07" for c in said), said


def test_an_imported_files_name_with_escapes_is_printed_escaped(tmp_path: Path):
    jss = tmp_path / "ft\x1b]0;owned\x07\x9b2J.jss"
    jss.write_text("2 2\n0 3 1 2\n1 2 0 5\n")
    r = real("import", "jssp", jss, "-o", tmp_path / "out")
    said = r.stdout + r.stderr
    assert r.returncode == 0, said
    assert "wrote" in said and not any(c in said for c in "\x1b\x07\x9b"), said
    assert "\\x1b]0;owned\\x07\\x9b2J" in said
    bad = tmp_path / "bad\x1b[2J.jss"
    bad.write_text("x y\n")
    r = real("import", "jssp", bad, "-o", tmp_path / "out2")
    assert r.returncode == 1 and "\x1b" not in r.stdout + r.stderr and "bad\\x1b[2J.jss" in r.stderr


def test_csv_cells_that_start_like_formulas_are_neutralised(workspace: Path):
    import csv as csvmod

    scene = without_goal(workspace)
    text = scene.read_text()
    for old, new in (("red_cube", "=HYPERLINK(\"http://evil.example\",\"x\")"), ("arm_a", "@arm"),
                     ("red_bowl", "-2+3")):
        text = text.replace(f"id: {old}", f"id: '{new}'")
    scene.write_text(text)
    plan = bad_plan(workspace, "osdag: 1\nname: csv\nscene: ../examples/scenes/task1.yaml\ntasks:\n"
                    "  - {id: 1, robot: '@arm', action: pick, object: '=HYPERLINK(\"http://evil.example\",\"x\")', dependencies: []}\n"
                    "  - {id: 2, robot: '@arm', action: place, object: '=HYPERLINK(\"http://evil.example\",\"x\")', "
                    "destination: '-2+3', dependencies: [1]}\n")
    out_csv = workspace / "s.csv"
    cli("simulate", plan, "--csv", out_csv, ok=True)
    rows = list(csvmod.DictReader(out_csv.read_text().splitlines()))
    assert [r["robot"] for r in rows] == ["'@arm", "'@arm"]
    assert rows[0]["object"] == "'=HYPERLINK(\"http://evil.example\",\"x\")"
    assert rows[1]["destination"] == "'-2+3"
    assert float(rows[1]["start"]) > 0 and not rows[1]["start"].startswith("'")  # numbers stay numbers
    for r in rows:
        assert not any(v.startswith(("=", "+", "-", "@", "\t", "\r")) for v in r.values()), r


# -- issue 24: slow inputs refused by size and token length before parsing ---------------


@pytest.mark.parametrize("name", ["flow list of 3.2M scalars", "flow list one per line", "block list",
                                  "mapping of 1.6M keys", "60 MB key", "5 MB robot id", "5 MB id in JSON"])
def test_slow_inputs_are_refused_before_parsing_naming_the_file(workspace: Path, name: str):
    head = "osdag: 1\nname: big\nscene: ../examples/scenes/task1.yaml\n"
    ext = ".yaml"
    if name == "flow list of 3.2M scalars":
        text, said = head + "x: [" + ",".join(["1"] * 3_200_000) + "]\ntasks: []\n", "line is longer than 262,144"
    elif name == "flow list one per line":
        text, said = head + "x: [\n" + ",\n".join(["1"] * 3_200_000) + "]\n", "more than 3,000,000 YAML nodes (at least"
    elif name == "block list":
        text, said = head + "x:\n" + "  - 1\n" * 3_200_000, "more than 3,000,000 YAML nodes (at least"
    elif name == "mapping of 1.6M keys":
        text, said = head + "x:\n" + "".join(f"  k{i}: 1\n" for i in range(1_600_000)), "more than 3,000,000 YAML"
    elif name == "60 MB key":
        text, said = head + "k" * 60_000_000 + ": 1\n", "big.yaml:4: the line is longer than 262,144 characters"
    elif name == "5 MB robot id":
        text, said = head + "tasks:\n  - {id: 1, robot: " + "r" * 5_000_000 + ", action: pick, object: red_cube, " \
            "dependencies: []}\n", "big.yaml:5: the line is longer than 262,144 characters"
    else:
        ext = ".json"
        text = ('{"osdag": 1, "name": "big", "scene": "../examples/scenes/task1.yaml",\n "tasks": [\n'
                '  {"id": 1, "robot": "' + "r" * 5_000_000 + '", "action": "pick", "object": "red_cube", '
                '"dependencies": []}]}\n')
        said = "big.json:3: a text is longer than 262,144 characters"
    plan = bad_plan(workspace, text, "big" + ext)
    out = cli("validate", plan, code=1)
    assert said in out, out[:300]
    assert len(out) < 2000  # the id is not echoed back


def test_the_separator_bound_is_a_lower_bound_on_real_plans():
    """Every shipped plan and scene: the bound from the separators never passes the nodes
    the composer counts (so no valid file is refused by it)."""
    from osdag.files import document, limits, prescan

    files = sorted((ROOT / "plans").glob("*.yaml")) + sorted((ROOT / "examples" / "scenes").glob("*.yaml"))
    assert len(files) >= 8
    for f in files:
        text = f.read_text()
        loader = document._Loader(text)
        loader.get_single_node()
        saved = limits.MAX_YAML_NODES
        try:
            limits.MAX_YAML_NODES = 0  # count every part, whatever its size
            bound = prescan.yaml_nodes_at_least(text)
        finally:
            limits.MAX_YAML_NODES = saved
        assert 0 < bound <= loader.nodes, (f.name, bound, loader.nodes)
        loader.dispose()
    assert prescan.long_line("a\n" + "b" * 11 + "\nc", 10) == 2 and prescan.long_line("a\n" + "b" * 10, 10) is None


# -- issue 24: the did-you-mean hint is bounded, long ids are cut in messages ------------


@pytest.mark.parametrize("fuzzy", ["rapidfuzz", "difflib"])
def test_did_you_mean_over_200000_ids_names_the_close_ones(monkeypatch, fuzzy):
    from osdag.core.validate import did_you_mean

    if fuzzy == "difflib":
        monkeypatch.setitem(sys.modules, "rapidfuzz", None)  # not installed: the bounded fallback
    else:
        pytest.importorskip("rapidfuzz")
    ids = [f"part_{i:06d}" for i in range(200_000)] + ["gripper_left"]
    hint = did_you_mean("part_001234x", ids)
    assert hint.startswith("did you mean part_001234"), hint
    assert did_you_mean("griper_left", ids) == "did you mean gripper_left?"
    assert did_you_mean("arm_c", ["arm_a", "arm_b", "worker"]) == "did you mean arm_a or arm_b?"
    far = did_you_mean("r" * 1_000_000, ["arm_a", "arm_b"])
    assert far == "the scene has: arm_a, arm_b"
    assert len(did_you_mean("x", ["y" * 10_000])) < 600  # a long id is cut in the hint


def test_ten_tasks_with_long_robot_ids_print_a_few_lines(workspace: Path):
    rid = "r" * 200_000  # under MAX_LINE_CHARS: read, and each message cuts it
    tasks = "".join(f"  - {{id: {i}, robot: {rid}, action: pick, object: red_cube, dependencies: []}}\n"
                    for i in range(1, 11))
    plan = bad_plan(workspace, PLAN_HEAD + tasks)
    out = cli("validate", plan, code=1)
    assert out.count("unknown robot") >= 10, out[:500]
    assert "more characters)" in out and len(out) < 20_000, len(out)
    # 1 MB ids: the first such line is refused before parsing
    plan = bad_plan(workspace, PLAN_HEAD + tasks.replace(rid, "r" * 1_000_000))
    out = cli("validate", plan, code=1)
    assert "bad.yaml:5: the line is longer than 262,144 characters" in out and len(out) < 1000
