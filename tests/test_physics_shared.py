"""Issue 27: arms that share space, hands near walls, outcomes judged by the world state."""

from __future__ import annotations

import math

import pytest

sapien = pytest.importorskip("sapien")
pytest.importorskip("pybullet_data")

from osdag.model import Goal, Plan, Robot, Scene, SceneObject, Task  # noqa: E402
from osdag.physics import motion, skills  # noqa: E402
from osdag.physics.build import build  # noqa: E402
from physics_support import run  # noqa: E402

pytestmark = pytest.mark.physics


def _two_arms(objects, goal=()):
    from osdag.files.load import load_plan
    from pathlib import Path

    t1 = load_plan(Path(__file__).resolve().parents[1] / "plans" / "task1.yaml")
    return Scene("shared", t1.scene.robots, tuple(objects), t1.scene.skills, goal=tuple(goal),
                 handoff_defaults=True)


def _crossing_plan() -> Plan:
    """Two arms facing each other (task1's, bases at y = ±0.5), each carrying a cube
    from its own side into a bowl on the other's side, both at once: the carries cross
    over the middle (the benchmark's crossing2~102 layout, written out)."""
    objs = [SceneObject("red_cube", "cube", (0.15, -0.166, 0.02), color="red"),
            SceneObject("red_bowl", "bowl", (0.043, 0.134, 0.03), color="red"),
            SceneObject("green_cube", "cube", (-0.185, 0.198, 0.02), color="green"),
            SceneObject("green_bowl", "bowl", (-0.047, -0.19, 0.03), color="green")]
    scene = _two_arms(objs, (Goal("red_cube", inside="red_bowl"), Goal("green_cube", inside="green_bowl")))
    T = Task
    tasks = (T(1, "arm_a", "pick", "red_cube", None, ()), T(2, "arm_a", "place", "red_cube", "red_bowl", (1,)),
             T(3, "arm_b", "pick", "green_cube", None, ()), T(4, "arm_b", "place", "green_cube", "green_bowl", (3,)))
    return Plan("crossing", scene, tasks)


def test_a_motion_is_in_the_way_of_another_arms_while_committed():
    """Arm b's joint move to the middle crosses the committed sweep of arm a's move to
    the middle; once arm a's motion ends (nothing committed, a at rest) it does not."""
    w = build(_two_arms([]))
    a, b = w.arms["arm_a"], w.arms["arm_b"]
    qa = a.ik([0.0, -0.05, 0.15], 0.0)[a.arm_idx]
    qb = b.ik([0.0, 0.05, 0.15], 0.0)[b.arm_idx]
    w.sweeps["arm_a"] = [a.arm_qpos(), qa]
    assert motion.in_the_way(w, b, [b.arm_qpos(), qb]) == "arm_a"
    del w.sweeps["arm_a"]
    assert motion.in_the_way(w, b, [b.arm_qpos(), qb]) is None


def test_crossing_carries_wait_for_each_other_instead_of_colliding():
    """Before issue 27 the two carries started together on straight joint lines and the
    wrists met over the bowls (every attempt "blocked ... touching arm_b's links"). Now
    the second waits for the first one's committed motion: both done at the first try."""
    from osdag.physics.execute import execute

    res = execute(_crossing_plan())
    outs = {o["id"]: o for o in res.outcomes}
    assert res.success, [o.get("failures") for o in res.outcomes]
    # every task done at its first attempt, no recovery (arm_b's hand may still brush
    # arm_a's, parked over green_bowl, on the way back up: the place is confirmed)
    assert all(o["attempts"] == 1 and not o.get("recoveries") for o in outs.values()), res.outcomes
    assert not outs[2]["failures"]  # arm_a's carry, the first over the middle, met nothing
    assert sum(res.world.waited.values()) > 0.5  # someone waited for the way to clear


def test_an_object_that_fell_into_its_destination_and_rests_there_is_placed(monkeypatch):
    """The hand opens over the bowl at carry height and the cube falls in and lies
    still there: the place is done, confirmed by physics (`confirmed_after_failure`),
    with no recovery pick (before: "a drop from above is no place", the cube was picked
    out again — a false failure, which on layouts near walls then failed for good)."""
    from osdag.physics.execute import execute
    from test_physics import _one_arm_plan

    real = skills.handler

    def drop_first(world, arm, action, oid, dest, *, fault=False):
        if action != "place":
            return (yield from real(world, arm, action, oid, dest, fault=fault))
        bx, by, _ = world.position(dest)
        yield from skills.move_to(world, arm, [bx, by, 0.2], skills._hand_yaw(arm), dest)
        arm.set_gripper(1.0)
        yield from skills.wait(world, 1.0)
        return skills.Outcome(False, "let go from above")

    monkeypatch.setattr(skills, "handler", drop_first)
    res = execute(_one_arm_plan())
    out = {o["id"]: o for o in res.outcomes}
    assert out[2]["failures"][0]["reason"] == "let go from above"
    assert out[2]["status"] == "done" and out[2].get("confirmed_after_failure") is True
    assert "recoveries" not in out[2] and out[2]["attempts"] == 1
    assert res.success and res.world.rests_in("red_cube", "red_bowl")


def test_a_pick_stalled_short_of_its_grasp_fails_before_closing(monkeypatch):
    """A hand held up 2 cm above the grasp point (as a box's wall held it: a joint error
    under the 0.12 rad of "blocked") fails the pick as stalled, naming how far short,
    instead of closing on air above the cube."""
    from test_physics import one_arm_scene

    w = build(one_arm_scene())
    arm = w.arms["arm_a"]
    real = skills.descend

    def short(world, a, above, grasp, plan, what):  # the line down stops 80 % of the way
        yield from real(world, a, above, grasp, (plan[0], plan[1][: max(2, len(plan[1]) * 4 // 5)]), what)
        return skills.Outcome(True)

    monkeypatch.setattr(skills, "descend", short)
    out = run(w, skills.pick(w, arm, "red_cube"))
    assert not out.ok
    assert "stalled" in out.reason and "cm short of the grasp of red_cube" in out.reason, out.reason


def test_a_line_with_no_ik_solution_is_made_as_a_joint_move(monkeypatch):
    """Where a straight line has no IK solution somewhere (the OSDAG authors' Task 2:
    robot3's set-down "no IK solution on a line"), a place's line down is a
    joint-space move to its end instead of a failure."""
    from test_physics import one_arm_scene

    w = build(one_arm_scene())
    arm = w.arms["arm_a"]
    monkeypatch.setattr(skills, "plan_line", lambda *a, **k: (None, [0.3, -0.3, 0.1]))
    target = [0.3, -0.3, 0.12]
    out = run(w, skills.line_to(w, arm, target, 0.0, "the bowl", joint_ok=True))
    assert out.ok
    assert math.dist([float(v) for v in arm.ee_position()], target) < 0.01
    with pytest.raises(skills.SkillFailed, match="no IK solution"):
        run(w, skills.line_to(w, arm, [0.3, -0.35, 0.12], 0.0, "the bowl"))


def test_a_grasp_whose_hand_meets_a_wall_is_refused():
    """A cube 1 cm outside a box's wall: the pads closing along the wall are clear, but
    with the hand straight down its body (3 cm either side of the fingers) comes down
    on the 10 cm wall by the planner's sphere model; the other face pair puts a pad into
    the 1 cm gap. The grasp taken is one whose hand and arm meet nothing on the way
    down (before: the pads-only check took the straight-down one and the hand stalled
    on the wall)."""
    from osdag.physics.grasps import candidates

    r = Robot("arm_a", "manipulator", (0.0, -0.5, 0.0), 0.85, ("pick", "place"))
    objs = (SceneObject("box", "box", (0.30, -0.10, 0.05)),
            SceneObject("red_cube", "cube", (0.30, -0.10 - 0.14 - 0.01 - 0.02, 0.02)))
    w = build(Scene("wall", (r,), objs, {}))
    arm = w.arms["arm_a"]
    around = motion.Scene([b for b in w.boxes(exclude=("red_cube",)) if b.owner == "box"])
    straight = next(g for g in candidates("cube", w.position("red_cube"), 0.0, None, arm.robot.base)
                    if g.tilt == 0.0 and skills.plan_descent(arm, [g.point[0], g.point[1], g.point[2] + 0.1],
                                                             list(g.point), g.yaw, 0.0) is not None)
    plan = skills.plan_descent(arm, [straight.point[0], straight.point[1], straight.point[2] + 0.1],
                               list(straight.point), straight.yaw, 0.0)
    assert motion.first_blocked(arm, [plan[0][arm.arm_idx], *plan[1]], around, fingers=False) == "box's wall"
    g, rise, plan = skills.choose_grasp(w, arm, "red_cube")
    assert g is not None and g.label != straight.label
    assert motion.first_blocked(arm, [plan[0][arm.arm_idx], *plan[1]], around, fingers=False) is None


def test_a_cube_17_cm_from_the_base_is_grasped_with_the_hand_tilted_more():
    """near-base~102 at P = 0.2: a faulted lift dragged the cube to 16.6 cm from arm_a's
    base, where no grasp tilted 0.5 rad or less has IK and a descent: three retries
    "no grasp ... 10 with no IK solution or descent", the task failed. The hand may
    tilt 0.7 rad too (tried last, by cost), and the cube is taken."""
    r = Robot("arm_a", "manipulator", (0.0, -0.5, 0.0), 0.85, ("pick", "place"))
    w = build(Scene("near", (r,), (SceneObject("red_cube", "cube", (-0.1223, -0.3877, 0.02)),), {}))
    g, _rise, _plan = skills.choose_grasp(w, w.arms["arm_a"], "red_cube")
    assert g is not None and abs(g.tilt) == pytest.approx(0.7)


def test_no_wait_for_an_arm_parked_at_rest(monkeypatch):
    """walls~202: arm_b stood parked at home (its tasks waited on arm_a's), the search
    found no way round it, and arm_a waited 15 s for it to move on, each time. A move
    with no way round arms that are all at rest goes at once (as planned, noted); one
    round an arm that works (away from rest) still waits."""
    import numpy as np

    from osdag.physics import share

    w = build(_two_arms([]))
    a = w.arms["arm_a"]
    w.busy.add("arm_b")  # it has a task (waiting on arm_a's): not another arm's to move aside

    def no_way(world, arm, q_goal, exclude=(), held=None):
        world.motion.last_block = "another arm"
        return [np.asarray(arm.arm_qpos(), dtype=float), np.asarray(q_goal, dtype=float)], False
    monkeypatch.setattr(motion, "plan", no_way)
    goal = a.ik([0.2, -0.2, 0.2], 0.0)[a.arm_idx]
    gen = share.clear_path(w, a, goal)
    ticks = 0
    try:
        while True:
            next(gen)
            ticks += 1
    except StopIteration:
        pass
    assert ticks == 0  # arm_b is at home: no use waiting for it
    b = w.arms["arm_b"]
    q_b = b.ik([0.0, 0.1, 0.2], 0.0)[b.arm_idx]
    b.art.set_qpos(b.seeded(q_b))
    b.set_arm_target(q_b, None)  # the shared-space model reads the commanded joints (Arm.commanded)
    gen = share.clear_path(w, a, goal)
    for _ in range(20):
        next(gen)  # arm_b works away from rest: a holds still, waiting for it
    assert w.waiting_for.get("arm_a") == "another arm"


def test_an_idle_arm_parked_in_the_way_is_moved_aside():
    """walls~202 and the idle-arm family: arm_b has no task and stands parked at home,
    its hand 40 cm over the middle; arm_a's move ends right under it (its hand at 20
    cm over the middle). arm_a moves arm_b to its tucked posture first, then goes; once
    arm_b is tucked the two arms do not touch (parked at home they already do: arm_b's
    link 6 rests on arm_a's hand in PhysX)."""
    import numpy as np

    w = build(_two_arms([]))
    a, b = w.arms["arm_a"], w.arms["arm_b"]
    assert motion.at_rest(b) and not motion.tucked(b)
    goal = a.ik([0.0, 0.0, 0.2], 0.0)[a.arm_idx]
    touched = set()
    gen = skills.joint_move(w, a, goal, "the middle")
    try:
        while True:
            next(gen)
            w.step()
            if "arm_b" not in w.aside:
                touched |= set(w.touched_by(a.link_names)) & b.link_names
    except StopIteration as e:
        assert e.value.ok
    assert motion.tucked(b), b.arm_qpos()
    assert float(np.max(np.abs(a.arm_qpos() - goal))) < 0.02
    assert not touched
    assert any("moves idle arm_b aside" in n for n in w.motion.notes)


def test_an_arm_with_a_task_running_is_not_moved_aside():
    """The same move while arm_b has a task running (`PhysicsWorld.busy`): arm_b is
    not another arm's to move; it stays where it stands."""
    import numpy as np

    from osdag.physics import share

    w = build(_two_arms([]))
    a, b = w.arms["arm_a"], w.arms["arm_b"]
    goal = a.ik([0.0, 0.0, 0.2], 0.0)[a.arm_idx]
    path = [a.arm_qpos(), goal]
    assert [o.id for o in share._idle_in_the_way(w, a, path)] == ["arm_b"]
    w.busy.add("arm_b")
    assert share._idle_in_the_way(w, a, path) == []
    q_b = b.arm_qpos().copy()
    assert float(np.max(np.abs(q_b - b.home[b.arm_idx]))) < 0.25


def test_two_arms_with_no_way_round_each_other_do_not_both_wait(monkeypatch):
    """Each arm's search finds no way round the other, which works away from rest. Before,
    both held the full `SHARE_WAIT` (15 s). Now, once one of them waits with no way round
    (`PhysicsWorld.no_way`), the other does not wait on it: the one with the larger id
    (arm_b) retreats to its tucked posture at once, the smaller (arm_a) waits."""
    import numpy as np

    from osdag.physics import share

    w = build(_two_arms([]))
    a, b = w.arms["arm_a"], w.arms["arm_b"]

    def no_way(world, arm, q_goal, exclude=(), held=None):
        world.motion.last_block = "another arm"
        return [np.asarray(arm.arm_qpos(), dtype=float), np.asarray(q_goal, dtype=float)], False
    monkeypatch.setattr(motion, "plan", no_way)
    for arm, p in ((a, [0.1, -0.15, 0.25]), (b, [-0.1, 0.15, 0.25])):  # both away from rest
        arm.art.set_qpos(arm.seeded(arm.ik(p, 0.0)[arm.arm_idx]))
        arm.set_arm_target(arm.arm_qpos(), None)
    # arm_a first: arm_b works and does not wait: arm_a waits (no way round), noted
    ga = share.clear_path(w, a, a.ik([0.35, -0.2, 0.2], 0.0)[a.arm_idx])
    for _ in range(5):
        next(ga)
        w.step()
    assert w.waiting_for.get("arm_a") == "another arm" and "arm_a" in w.no_way
    # arm_b now: the only arm that works (arm_a) waits with no way round: arm_b retreats
    gb = share.clear_path(w, b, b.ik([-0.35, 0.2, 0.2], 0.0)[b.arm_idx])
    ticks = 0
    while not motion.tucked(b) and ticks < round(3.0 / w.tick):
        next(gb)
        try:
            next(ga)
        except StopIteration:
            pass
        w.step()
        ticks += 1
    assert motion.tucked(b), "arm_b did not retreat"
    assert ticks * w.tick < 3.0  # not the 15 s hold
    assert any("arm_b: no way round arm_a, which wait too: retreats" in n for n in w.motion.notes)
    assert "arm_a" in w.no_way and not motion.tucked(a)  # the smaller id waits on


def test_validate_refuses_a_move_the_motion_planner_finds_no_path_for(monkeypatch):
    """validate's reach check asks the executor's path question: for each joint move the
    executor will make (home to above the grasp, ...) `motion.plan` with the other arms
    left out. Where it finds no collision-free path (here: made to say so for the move
    above arm_a's first grasp), the plan is refused for that task, naming what the
    straight move meets; every other move is asked too and passes."""
    import numpy as np

    from osdag.files.load import load_plan
    from osdag.physics import reach
    from pathlib import Path

    plan = load_plan(Path(__file__).resolve().parents[1] / "plans" / "task1.yaml")
    assert reach.reach_problems(plan) == []
    asked = []
    real = motion.plan

    def plan_(world, arm, q_goal, *, exclude=(), held=None, others=True, q_start=None):
        asked.append((arm.id, others))
        if len(asked) == 1:
            world.motion.last_block = "the_wall"
            return [np.asarray(q_start, dtype=float), np.asarray(q_goal, dtype=float)], False
        return real(world, arm, q_goal, exclude=exclude, held=held, others=others, q_start=q_start)
    monkeypatch.setattr(motion, "plan", plan_)
    probs = reach.reach_problems(plan)
    assert len(probs) == 1, [p.message for p in probs]
    first = plan.tasks[0]
    assert probs[0].task == first.id and first.action == "pick"
    assert "no collision-free joint path to above its grasp of" in probs[0].message
    assert "the_wall" in probs[0].message and "(motion planner)" in probs[0].message
    # 4 picks (1 move each) and 4 places (2 each: to above the set-down, then tucked) = 12;
    # after the refused pick, arm_a's next place starts from a posture not known: only
    # its move to tucked (from above the set-down) is asked, 11
    assert len(asked) == 11 and not any(o for _a, o in asked)
