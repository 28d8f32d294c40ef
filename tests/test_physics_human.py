"""People in a physics run (`osdag execute --ask-humans`), and robot models that do not load."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

sapien = pytest.importorskip("sapien")
pytest.importorskip("pybullet_data")

from osdag.errors import OsdagError  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PLAN = ROOT / "plans" / "human-robot.yaml"

pytestmark = pytest.mark.physics


def _app():
    import typer

    from osdag.cli.physics import register

    app = typer.Typer()
    register(app)
    return app


def invoke(*args, input=None):
    from typer.testing import CliRunner

    return CliRunner().invoke(_app(), ["execute", *map(str, args)], input=input)


def outcomes(js):
    return {o["id"]: o for o in js["outcomes"]}


HUMAN_TASKS = (3, 4, 7, 8)
ARM_TASKS = (1, 2, 5, 6)


def test_a_plan_with_a_person_is_refused_without_ask_humans():
    r = invoke(PLAN)
    assert r.exit_code == 2
    assert f"{PLAN}: robot worker is a person (kind: human): run with --ask-humans" in r.output
    assert "Traceback" not in r.output and "internal error" not in r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)


def test_ask_humans_on_a_plan_without_people_is_a_clear_message():
    r = invoke(ROOT / "plans" / "task1.yaml", "--ask-humans")
    assert r.exit_code == 2
    assert "no robot of kind human" in r.output


def test_fully_answered_human_robot_run_succeeds_with_the_persons_word_marked():
    r = invoke(PLAN, "--ask-humans", "--json", input="done\n" * 4)
    assert r.exit_code == 0, r.output
    js = json.loads(r.stdout)
    assert js["success"] is True  # every task done and the goal holds in the final poses
    assert "Human worker: task 3 — pick green_cube" in r.stderr  # prompts go to stderr with --json
    assert r.stderr.count("done? [done/failed]") == 4
    out = outcomes(js)
    for tid in HUMAN_TASKS:
        assert out[tid]["status"] == "done" and out[tid]["reported_by"] == "worker"
    for tid in ARM_TASKS:  # the arms' tasks are confirmed by physics, nobody's word
        assert out[tid]["status"] == "done" and "reported_by" not in out[tid]
    rows = {t["id"]: t for t in js["tasks"]}
    # the person's tasks end at their due time (the expected duration), the arms go on
    # meanwhile: both start at 0
    assert rows[1]["start"] == rows[3]["start"] == 0.0
    assert abs((rows[3]["end"] - rows[3]["start"]) - out[3]["expected"]) < 0.02
    assert rows[4]["start"] == rows[3]["end"]


def test_a_failed_answer_is_retried_then_done():
    r = invoke(PLAN, "--ask-humans", input="done\nfailed\ndone\ndone\ndone\n")
    assert r.exit_code == 0, r.output
    assert r.output.count("is task 4 (place green_cube → green_bowl) done?") == 2
    assert "SUCCESS" in r.output
    assert "reported by worker, not confirmed by physics" in r.output


def test_end_of_input_fails_the_task_with_the_reason_and_does_not_hang():
    r = invoke(PLAN, "--ask-humans", "--json", "--max-retries", "1", input="done\n")
    assert r.exit_code == 3, r.output  # the run ended short
    js = json.loads(r.stdout)
    assert js["success"] is False
    out = outcomes(js)
    assert out[3]["status"] == "done" and out[3]["reported_by"] == "worker"
    assert out[4]["status"] == "failed" and out[4]["attempts"] == 2
    assert [f["reason"] for f in out[4]["failures"]] == ["no answer from the person (input ended)"] * 2
    assert all(f["reported_by"] == "worker" for f in out[4]["failures"])
    for tid in ARM_TASKS:  # the arms' work does not depend on the person's and is done
        assert out[tid]["status"] == "done"


class Scripted:
    """A person who answers from a list, and notes where physics put things meanwhile."""

    def __init__(self, plan, answers):
        self.humans = {r.id for r in plan.scene.robots if r.kind == "human"}
        self.answers = list(answers)
        self.world = None
        self.seen = []

    def on_start(self, s):
        self.seen.append(("start", s.task.id, s.time))

    def outcome(self, s, now):
        if self.world is not None and s.task.action == "place":
            # before the place is applied, the picked cube is out of the scene, above the person
            p = self.world.position(s.task.object)
            base = self.world.scene.robot(s.robot).base
            self.seen.append(("held at", s.task.id, float(p[2]), float(p[0] - base[0]), float(p[1] - base[1])))
        self.seen.append(("asked", s.task.id, now))
        return None if (self.answers.pop(0) if self.answers else "failed") == "done" else "said failed"


def test_physics_agrees_with_what_the_person_reports():
    from osdag.files.load import load_plan
    from osdag.physics.execute import execute
    from osdag.physics.build import build

    plan = load_plan(PLAN)
    people = Scripted(plan, ["done"] * 4)
    w = build(plan.scene)
    people.world = w
    res = execute(plan, world=w, humans=people)
    assert res.world is w
    s = res.schedule
    assert s.extra["success"], s.extra["outcomes"]
    held = [e for e in people.seen if e[0] == "held at"]
    assert len(held) == 2
    for _k, _tid, z, dx, dy in held:
        assert z > 1.0 and abs(dx) < 1e-6 and abs(dy) < 1e-6
    for cube, bowl in (("green_cube", "green_bowl"), ("yellow_cube", "yellow_bowl")):
        assert w.rests_in(cube, bowl)
        rb = w.bodies[cube].entity.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
        assert not rb.kinematic  # a real body again, resting in the bowl
        assert float(rb.linear_velocity[2]) == pytest.approx(0.0, abs=0.02)
    assert not w.parked
    asked = {e[1]: e[2] for e in people.seen if e[0] == "asked"}
    rows = s.by_id()
    for tid in HUMAN_TASKS:  # asked at the due tick, which is when the task ends
        assert asked[tid] == rows[tid].end
    # determinism: the same answers give the same schedule
    again = execute(plan, humans=Scripted(plan, ["done"] * 4))
    assert again.to_json() == s.to_json()


def test_execute_without_humans_refuses_a_plan_with_a_person():
    from osdag.files.load import load_plan
    from osdag.physics.execute import execute

    with pytest.raises(OsdagError, match="robot worker is a person"):
        execute(load_plan(PLAN))


# -- robot models that cannot be loaded ------------------------------------------------


def _plan_with_model(tmp: Path, model: str | None, urdf_text: str | None = None) -> Path:
    (tmp / "robots").mkdir()
    if urdf_text is not None:
        (tmp / "robots" / "bad.urdf").write_text(urdf_text)
    (tmp / "robots" / "arm.yaml").write_text(
        "osdag: 1\nname: arm\nkind: manipulator\nreach: 0.85\nskills: [pick, place]\n"
        + (f"model: {model}\n" if model else ""))
    (tmp / "scene.yaml").write_text(
        "osdag: 1\nname: s\nrobots:\n  - {id: arm_a, manifest: robots/arm.yaml, base: [0.0, -0.5, 0.0]}\n"
        "objects:\n  - {id: red_cube, kind: cube, position: [0.3, -0.5, 0.02]}\n"
        "  - {id: red_bowl, kind: bowl, position: [0.0, -0.1, 0.03]}\n"
        "goal:\n  - {object: red_cube, in: red_bowl}\n")
    (tmp / "plan.yaml").write_text(
        "osdag: 1\nname: p\nscene: scene.yaml\ntasks:\n"
        "  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}\n"
        "  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, "
        "dependencies: [1]}\n")
    return tmp / "plan.yaml"


ONE_LINK = """<?xml version="1.0"?>
<robot name="one"><link name="a"><collision><geometry><box size="0.1 0.1 0.1"/></geometry>
</collision></link></robot>
"""


@pytest.mark.parametrize("text, why", [
    (ONE_LINK, "cannot be loaded: URDF contains multiple objects"),
    ("this is not < xml", "not a valid URDF"),
])
def test_an_unloadable_robot_model_is_an_osdag_error_naming_manifest_and_robot(tmp_path, text, why):
    from osdag.files.load import load_plan
    from osdag.physics.build import build

    try:
        plan = load_plan(_plan_with_model(tmp_path, "bad.urdf", text))
    except OsdagError as e:  # a validate-time check may refuse it earlier: fine too
        pytest.skip(f"refused at load time: {e}")
    with pytest.raises(OsdagError) as ei:
        build(plan.scene)
    msg = str(ei.value)
    assert str(tmp_path / "robots" / "arm.yaml") in msg
    assert "robot arm_a" in msg and "bad.urdf" in msg and why in msg

    r = invoke(tmp_path / "plan.yaml")
    assert r.exit_code == 1  # a problem in an input file
    assert "robot arm_a" in r.output and why in r.output
    assert "internal error" not in r.output and "Traceback" not in r.output


def test_a_missing_robot_model_is_an_osdag_error_at_build_time(tmp_path):
    import dataclasses

    from osdag.files.load import load_plan
    from osdag.physics.build import build

    plan = load_plan(_plan_with_model(tmp_path, None))
    r = dataclasses.replace(plan.scene.robots[0], model=tmp_path / "robots" / "gone.urdf")
    scene = dataclasses.replace(plan.scene, robots=(r,))
    with pytest.raises(OsdagError, match=r"arm\.yaml: robot arm_a: model .*gone\.urdf: no such file"):
        build(scene)
