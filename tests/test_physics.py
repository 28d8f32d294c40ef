"""Physics execution in SAPIEN: real grasps, verified outcomes, recovery, determinism."""

from __future__ import annotations

from pathlib import Path

import pytest

sapien = pytest.importorskip("sapien")
pytest.importorskip("pybullet_data")

from osdag.model import Robot, Scene, SceneObject, Skill, DurationModel, Task, Plan  # noqa: E402
from osdag.physics import skills  # noqa: E402
from osdag.physics.build import build  # noqa: E402
from physics_support import run  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PLANS = ROOT / "plans"

pytestmark = pytest.mark.physics



def one_arm_scene():
    r = Robot("arm_a", "manipulator", (0.0, -0.5, 0.0), 0.85, ("pick", "place"))
    objs = (
        SceneObject("red_cube", "cube", (0.3, -0.5, 0.02)),
        SceneObject("red_bowl", "bowl", (0.0, -0.1, 0.03)),
    )
    return Scene("one-arm", (r,), objs, {})


def test_pick_really_lifts_the_cube():
    w = build(one_arm_scene())
    z0 = float(w.position("red_cube")[2])
    out = run(w, skills.pick(w, w.arms["arm_a"], "red_cube"))
    assert out.ok, out.reason
    # the cube came up with the hand, by about the 10 cm lift
    assert float(w.position("red_cube")[2]) - z0 > 0.08
    assert w.contacts(w.arms["arm_a"].finger_names, "obj:red_cube") == 2
    out = run(w, skills.place(w, w.arms["arm_a"], "red_cube", "red_bowl"))
    assert out.ok, out.reason
    assert w.rests_in("red_cube", "red_bowl")
    assert w.now > 3.0  # durations come from the physics clock, not from a table


def test_missed_grasp_is_a_failure():
    w = build(one_arm_scene())
    arm = w.arms["arm_a"]
    gen = skills.pick(w, arm, "red_cube")
    next(gen)  # the handler has read where the cube is ...
    w.bodies["red_cube"].entity.set_pose(sapien.Pose([0.5, -0.2, 0.02]))  # ... and it moves away
    try:
        while True:
            w.step()
            next(gen)
    except StopIteration as e:
        out = e.value
    assert not out.ok
    assert "missed" in out.reason


def test_injected_fault_drops_the_object_and_fails():
    w = build(one_arm_scene())
    out = run(w, skills.pick(w, w.arms["arm_a"], "red_cube", fault=True))
    assert not out.ok
    assert "did not come up" in out.reason
    assert float(w.position("red_cube")[2]) < 0.05  # it is back on the table


def _plan(name):
    from osdag.files.load import load_plan

    p = PLANS / f"{name}.yaml"
    if not p.exists():
        pytest.skip(f"{p} not there yet")
    return load_plan(p)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["task1", "task2", "task3", "task4", "task5"])
def test_scenarios_execute_successfully(name):
    from osdag.physics.execute import execute

    plan = _plan(name)
    res = execute(plan)
    s = res.schedule
    assert s.extra["success"], s.extra["outcomes"]
    assert s.complete and not s.unmet_goals
    js = s.to_json()
    assert set(js) >= {"plan", "policy", "makespan", "tasks", "success"}
    assert len(js["tasks"]) == len(plan.tasks)
    # dependencies are respected in simulated time
    rows = s.by_id()
    for t in plan.tasks:
        for dep in t.dependencies:
            assert rows[dep].end <= rows[t.id].start + 1e-9
    if name == "task3":  # the drawer is opened first, and closed at the end
        first = min(rows.values(), key=lambda r: r.end)
        assert plan.task(first.id).action in ("open", "pick")
        opened = rows[1].end
        for t in plan.tasks:
            if t.action == "place":
                assert rows[t.id].start >= opened
        assert res.world.is_open("drawer") is False


@pytest.mark.slow
def test_fault_injected_run_recovers_and_is_deterministic():
    from osdag.physics.execute import execute

    plan = _plan("task1")
    a = execute(plan, seed=3, faults=0.3, max_retries=3).schedule
    b = execute(plan, seed=3, faults=0.3, max_retries=3).schedule
    assert a.to_json() == b.to_json()  # one seed, one run
    faults = [f for o in a.extra["outcomes"] for f in o["failures"] if f["fault"]]
    assert faults, "seed 3 at P=0.3 injects at least one fault"
    assert a.extra["success"]
    assert max(o["attempts"] for o in a.extra["outcomes"]) >= 2


def test_failed_for_good_cancels_dependents_and_reports():
    from osdag.physics.execute import execute

    s = execute(_one_arm_plan(), faults=1.0, max_retries=1).schedule
    assert not s.extra["success"]
    out = {o["id"]: o for o in s.extra["outcomes"]}
    assert out[1]["status"] == "failed" and out[1]["attempts"] == 2
    assert out[2]["status"] == "cancelled"
    assert [b["id"] for b in s.blocked] == [2]
    # and no task is reported done that was not
    assert all(t.status != "done" for t in s.tasks)


def test_cli_bad_plan_is_a_clear_message(tmp_path):
    import typer
    from typer.testing import CliRunner

    from osdag.cli.physics import register

    app = typer.Typer()
    register(app)
    bad = tmp_path / "bad.yaml"
    bad.write_text("osdag: 1\nname: x\n")
    r = CliRunner().invoke(app, ["execute", str(bad)])
    # CliRunner catches every exception: a crash would also exit non-zero with no
    # traceback in the output, so check that it exited on purpose, and said why
    assert isinstance(r.exception, SystemExit), repr(r.exception)
    assert r.exit_code == 1  # problems in the input (osdag.cli.exits)
    assert r.output.splitlines() == [f"{bad}:1: missing required field 'scene'",
                                     f"{bad}:1: missing required field 'tasks'"]


def _one_arm_plan():
    sk = {
        "pick": Skill("pick", False, DurationModel(2.0), ("hand_empty", "object_reachable"), ("grasp",)),
        "place": Skill("place", True, DurationModel(2.0), ("holding_object", "destination_reachable"),
                       ("release",)),
    }
    base = one_arm_scene()
    scene = Scene(base.name, base.robots, base.objects, sk)
    return Plan("drop", scene, (
        Task(1, "arm_a", "pick", "red_cube"),
        Task(2, "arm_a", "place", "red_cube", "red_bowl", (1,)),
    ))


def test_drop_during_carry_is_recovered_by_a_recovery_pick():
    """The object slips out as the carry begins: the executor sees it on the table (not
    in hand), picks it again itself and places it — one task, two attempts."""
    from osdag.physics.execute import execute

    res = execute(_one_arm_plan(), seed=DROP_SEED, drops=0.5)
    s = res.schedule
    out = {o["id"]: o for o in s.extra["outcomes"]}
    assert s.extra["success"], out
    assert out[2]["status"] == "done" and out[2]["attempts"] >= 2
    assert "slipped out" in out[2]["failures"][0]["reason"]
    rec = out[2]["recoveries"][0]
    assert rec["pick"] == "done"
    assert rec["object_at"][2] < 0.05  # it lay on the table when the recovery began
    assert res.world.rests_in("red_cube", "red_bowl")


def test_drop_with_no_retries_left_fails_with_the_reason_and_frees_the_hand():
    from osdag.physics.execute import execute

    res = execute(_one_arm_plan(), drops=1.0, max_retries=0)
    s = res.schedule
    out = {o["id"]: o for o in s.extra["outcomes"]}
    assert not s.extra["success"]
    assert out[2]["status"] == "failed"
    assert "dropped at" in s.by_id()[2].note and "no retries left" in s.by_id()[2].note
    # the hand is free and the cube lies on the table where it fell, not in the bowl
    w = res.world
    assert not skills.holding(w, w.arms["arm_a"], "red_cube")
    assert w.contacts(w.arms["arm_a"].finger_names, "obj:red_cube") == 0
    assert float(w.position("red_cube")[2]) < 0.05
    assert not w.is_in("red_cube", "red_bowl")


DROP_SEED = 1  # the first place attempt drops the cube, the recovery succeeds


def test_a_fallen_cup_is_gripped_across_and_lifted():
    """A cup knocked onto its side (as a dropped one lands): the hand closes across it."""
    import math

    r = Robot("arm_a", "manipulator", (0.0, -0.5, 0.0), 0.85, ("pick", "place"))
    scene = Scene("cup", (r,), (SceneObject("cup", "cup", (0.3, -0.45, 0.05)),), {})
    w = build(scene)
    c = math.cos(math.pi / 4)
    w.bodies["cup"].entity.set_pose(sapien.Pose([0.3, -0.45, 0.029], [c, c, 0.0, 0.0]))  # on its side
    for _ in range(20):
        w.step()
    assert w.lying_axis("cup") is not None
    out = run(w, skills.pick(w, w.arms["arm_a"], "cup"))
    assert out.ok, out.reason
    assert float(w.position("cup")[2]) > 0.08


def _render_or_skip():
    from osdag.physics.render import render_available

    if not render_available():
        pytest.skip("no render device (a GPU, or Mesa lavapipe: scripts/install-lavapipe.sh): "
                    "SAPIEN cannot render here")


@pytest.mark.slow
def test_record_saves_frames_and_a_gif_and_changes_nothing(tmp_path):
    """--record: PNG frames and a GIF of a real run; the schedule is the same without."""
    _render_or_skip()
    from osdag.physics.execute import execute

    plan = _one_arm_plan()
    a = execute(plan, seed=1, faults=0.5, record=tmp_path / "rec", fps=2)
    b = execute(plan, seed=1, faults=0.5)
    assert a.frames and a.frames == sorted((tmp_path / "rec").glob("frame_*.png"))
    a, b = a.schedule, b.schedule
    assert a.to_json() == b.to_json()  # recording changes nothing in the run
    frames = sorted((tmp_path / "rec").glob("frame_*.png"))
    assert len(frames) >= 0.8 * 2 * a.makespan
    png = frames[len(frames) // 2].read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    try:
        from PIL import Image
    except ImportError:
        return
    im = Image.open(frames[len(frames) // 2]).convert("RGB")
    colours = im.getcolors(1 << 20)
    assert colours is not None and len(colours) > 50  # a picture, not a blank frame
    assert (tmp_path / "rec" / "run.gif").stat().st_size > 1000


def test_record_without_a_render_device_is_a_clear_message(tmp_path, monkeypatch):
    import typer
    from typer.testing import CliRunner

    from osdag.physics import render
    from osdag.cli.physics import register

    monkeypatch.setattr(render, "_RENDER", [False])
    app = typer.Typer()
    register(app)
    r = CliRunner().invoke(app, ["execute", str(PLANS / "task1.yaml"), "--record", str(tmp_path / "r")])
    assert r.exit_code == 2
    assert "render device" in r.output and "Traceback" not in r.output


def test_a_failed_attempt_never_tried_again_ends_failed_with_both_reasons(monkeypatch):
    """The cube is knocked out of reach by a failed pick: the retry can never start. The
    task ends failed (not `running`), saying why; what depends on it is cancelled."""
    from osdag.physics.execute import execute

    def knocked(world, arm, action, oid, dest, *, fault=False):
        world.bodies[oid].entity.set_pose(sapien.Pose([2.0, 2.0, 0.02]))
        yield
        return skills.Outcome(False, "knocked away")

    monkeypatch.setattr(skills, "handler", knocked)
    s = execute(_one_arm_plan()).schedule
    out = {o["id"]: o for o in s.extra["outcomes"]}
    assert out[1]["status"] == "failed" and out[1]["attempts"] == 1
    assert out[1]["reason"].startswith("knocked away; not tried again: robot arm_a cannot reach red_cube")
    assert out[2]["status"] == "cancelled" and out[2]["reason"] == "never started: waits on task 1"
    assert s.by_id()[1].status == "failed" and "not tried again" in s.by_id()[1].note
    assert {o["status"] for o in out.values()} <= {"done", "failed", "cancelled"}
    assert not s.extra["success"] and [b["id"] for b in s.blocked] == [1, 2]


def test_a_task_that_can_never_start_is_cancelled_with_the_reason():
    from osdag.physics.execute import execute

    plan = _one_arm_plan()
    far = tuple(SceneObject("red_bowl", "bowl", (0.0, 1.2, 0.03)) if o.id == "red_bowl" else o
                for o in plan.scene.objects)
    plan = Plan(plan.name, Scene(plan.scene.name, plan.scene.robots, far, plan.scene.skills), plan.tasks)
    s = execute(plan).schedule
    out = {o["id"]: o for o in s.extra["outcomes"]}
    assert out[1]["status"] == "done"
    assert out[2]["status"] == "cancelled"
    assert out[2]["reason"].startswith("never started: robot arm_a cannot reach red_bowl")


def test_in_means_inside_the_walls_below_the_rim_and_at_rest():
    w = build(one_arm_scene())
    cube = w.bodies["red_cube"].entity
    bx, by, _ = w.position("red_bowl")
    rb = cube.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
    cube.set_pose(sapien.Pose([bx + 0.085, by, 0.08]))  # balanced on the rim wall
    assert w.is_in("red_cube", "red_bowl") and not w.rests_in("red_cube", "red_bowl")
    cube.set_pose(sapien.Pose([bx, by, 0.031]))  # on the bottom, in the middle
    assert w.rests_in("red_cube", "red_bowl")
    rb.set_linear_velocity([0.3, 0.0, 0.0])  # ... but sliding
    assert not w.rests_in("red_cube", "red_bowl")


# a drop from above into the bowl that rests there is a place now (issue 27):
# tests/test_physics_shared.py::test_an_object_that_fell_into_its_destination_and_rests_there_is_placed


def test_execute_json_is_the_object_of_simulate_with_physics_keys():
    import json

    from typer.testing import CliRunner

    from osdag.cli.app import app

    r = CliRunner().invoke(app, ["execute", str(PLANS / "task1.yaml"), "--json"])
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    assert d["success"] and d["executor"] == "sapien" and (d["seed"], d["faults"], d["drops"]) == (0, 0.0, 0.0)
    # the schedule's critical path: a chain of tasks each starting as the one before ends
    rows = {t["id"]: t for t in d["tasks"]}
    path = d["critical_path"]
    assert path and rows[path[-1]]["end"] == pytest.approx(d["makespan"])
    assert all(rows[b]["start"] == pytest.approx(rows[a]["end"]) for a, b in zip(path, path[1:]))
    assert "lower_bound" not in d and "gap" not in d  # the dry run's bound is no bound on physics
