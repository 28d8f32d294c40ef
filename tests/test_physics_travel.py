"""Motion choices that keep physics time predictable: the grasp with the shorter joint
move among near-equal ones, and none whose line down is slow where another's is quick,
place descents planned with no wrist flip and clear of what stands beside the
destination, a tilted hand rising to the carry height as it is.

Each case is a layout where the earlier choice was slow: in layout 1 of task4 the
banana's first workable grasp turns the wrist 2.3 rad (and back on the way home) while
one alike but for the sign of its tilt turns it 0.8; in layout 6 the apple's line
down into the box flipped the wrist mid-line (3.1 rad of joint travel over 18 cm); in
layout 1 of task2 a tilted hand straightened on its way up (2.75 rad, then 4.3); in
layout 103 of task5 the hand met the handoff stand beside the bowl (three retries); in
the shipped task5 the blue cube's cheapest grasp took 2.2 s for its 10 cm line down."""

from __future__ import annotations

from pathlib import Path

import pytest

sapien = pytest.importorskip("sapien")
pytest.importorskip("pybullet_data")

from osdag.files.load import load_plan  # noqa: E402
from osdag.physics import skills  # noqa: E402
from osdag.physics.build import build  # noqa: E402
from osdag.physics.grasps import blocked_by, candidates  # noqa: E402
from osdag.physics.layouts import perturbed  # noqa: E402
from physics_support import run  # noqa: E402

pytestmark = pytest.mark.physics

PLANS = Path(__file__).resolve().parents[1] / "plans"


def _world(seed: int):
    return build(perturbed(load_plan(PLANS / "task4.yaml"), seed, 0.05).scene)


def test_the_grasp_with_the_least_score_among_the_workable_near_cheapest_wins():
    """A second method: every candidate tried by hand (clear, IK, a planned descent);
    of those within GRASP_SLACK of the cheapest workable one, the least cost plus
    TRAVEL_COST per radian of the largest joint move plus SLOW_COST per second its line
    down and back up is slower than SLOW_LINE × line_seconds is the one chosen."""
    from osdag.physics.motion import path_seconds

    import numpy as np

    w = _world(1)
    arm = w.arms["arm_b"]
    body = w.bodies["banana"]
    cands = candidates(body.kind, w.position("banana"), w.object_yaw("banana"), w.lying_axis("banana"),
                       arm.robot.base)
    obstacles = w.boxes(exclude=("banana",))
    q0 = np.asarray(arm.arm_qpos(), dtype=float)
    workable = []  # (cost, travel, slow, label)
    for g in cands:
        if blocked_by(g, obstacles) is not None or arm.ik(g.point, g.yaw, tilt=g.tilt) is None:
            continue
        for h in skills.RISES:
            plan = skills.plan_descent(arm, [g.point[0], g.point[1], g.point[2] + h], list(g.point), g.yaw, g.tilt,
                                       quickest=True)
            if plan is not None:
                travel = float(np.max(np.abs(plan[0][arm.arm_idx] - q0)))
                slow = max(0.0, path_seconds(arm, plan[1]) - skills.SLOW_LINE * skills.line_seconds(h))
                workable.append((g.cost, travel, slow, g.label))
                break
    cheapest = workable[0][0]
    near = [x for x in workable if x[0] <= cheapest + skills.GRASP_SLACK]
    # a choice to make: several workable grasps near the cheapest (until issue 27's faster
    # search one of them was found more than 2 rad round, from a fallback IK seed; the
    # search now tries each extra seed once, and every posture found here is within 1.2 rad)
    assert len(near) >= 2
    best = min(near, key=lambda x: x[0] + skills.TRAVEL_COST * x[1] + 2 * skills.SLOW_COST * x[2])
    g, _rise, plan = skills.choose_grasp(w, arm, "banana")
    assert g.label == best[3]
    travel = float(np.max(np.abs(plan[0][arm.arm_idx] - q0)))
    assert travel < 1.0 and travel == pytest.approx(best[1], abs=1e-6)


def test_close_in_a_pick_takes_a_grasp_whose_line_down_is_quick():
    """task5's blue cube lies close in front of arm_a, far round from its rest heading.
    Straight down from above it, the untilted (cheapest) grasp needs the arm to unfold
    elbow and wrist: over 2 s for 10 cm, from every IK posture, and the lift goes back
    the same way. A grasp a little costlier whose line is quick wins, and the pick is
    quicker for it (6.3 s before)."""
    from osdag.physics.motion import path_seconds

    w = build(load_plan(PLANS / "task5.yaml").scene)
    arm = w.arms["arm_a"]
    body = w.bodies["blue_cube"]
    g0 = candidates(body.kind, w.position("blue_cube"), w.object_yaw("blue_cube"),
                    w.lying_axis("blue_cube"), arm.robot.base)[0]
    rise0 = skills.RISES[0]
    plan0 = skills.plan_descent(arm, [g0.point[0], g0.point[1], g0.point[2] + rise0], list(g0.point),
                                g0.yaw, g0.tilt)
    assert plan0 is not None and path_seconds(arm, plan0[1]) > 2.0  # the slow one
    g, rise, plan = skills.choose_grasp(w, arm, "blue_cube")
    assert g.label != g0.label and g.cost <= g0.cost + skills.GRASP_SLACK
    assert path_seconds(arm, plan[1]) <= skills.SLOW_LINE * skills.line_seconds(rise)
    t0 = w.now
    out = run(w, skills.pick(w, arm, "blue_cube"))
    assert out.ok, out.reason
    assert w.now - t0 < 4.5


def _placed(monkeypatch, w, arm, oid: str, dest: str) -> list:
    """Pick `oid` with `arm`, then place it in `dest`, both succeeding; every path the
    place followed: (joint waypoints, seconds asked, seconds taken, what, hand tilt)."""
    import numpy as np

    from osdag.physics.geometry import hand_tilt

    out = run(w, skills.pick(w, arm, oid))
    assert out.ok, out.reason
    paths = []
    follow = skills.follow

    def logged(world, a, waypoints, seconds, what="its goal", **kw):
        t0 = world.now
        r = yield from follow(world, a, waypoints, seconds, what, **kw)
        paths.append((np.asarray(waypoints, dtype=float), seconds, world.now - t0, what,
                      hand_tilt(a.ee_link.entity.pose.q)))
        return r

    monkeypatch.setattr(skills, "follow", logged)
    out = run(w, skills.place(w, arm, oid, dest))
    assert out.ok, out.reason
    return paths


def test_a_place_lowers_into_the_box_with_no_wrist_flip(monkeypatch):
    """The lines down into the box and back up (the last two paths over it, after the
    joint-space move there) are planned at 5 mm steps before the arm moves and move no
    joint more than MAX_JUMP between two waypoints."""
    import numpy as np

    w = _world(6)
    paths = _placed(monkeypatch, w, w.arms["arm_a"], "apple", "box")
    lines = [(qs, secs, took) for qs, secs, took, what, _t in paths if what == "box"][-2:]
    for qs, _secs, _took in lines:
        assert len(qs) >= 0.1 / skills.DESCENT_STEP  # planned at 5 mm steps (a line_to: 2 cm)
        assert float(np.max(np.abs(np.diff(qs, axis=0)))) <= skills.MAX_JUMP
        assert float(np.abs(np.diff(qs, axis=0)).sum(axis=0).max()) < 1.0  # joint travel (rad)


def test_over_a_bowl_the_hand_turns_with_the_arm_not_back_against_it(monkeypatch):
    """task2 layout 104: arm_a carries the blue cube round to its bowl. Keeping the
    hand's yaw in the world, the wrist turned back 1.55 rad against the arm's turn on the
    way (and 1.96 home again); in a bowl (or a box, whose spots keep the object's larger
    half-size and 5 mm from the walls) it does not matter how the cube lies, so the hand
    may turn with the arm, and the wrist (the last joint) hardly moves."""
    w = build(perturbed(load_plan(PLANS / "task2.yaml"), 104, 0.05).scene)
    paths = _placed(monkeypatch, w, w.arms["arm_a"], "blue_cube", "blue_bowl")
    over = [qs for qs, _s, _t, what, _tilt in paths if what == "blue_bowl"]
    assert over, [p[3] for p in paths]
    move = over[0]  # the joint-space move over the bowl
    assert float(abs(move[-1][-1] - move[0][-1])) < 0.3
    assert float(abs(move[-1][0] - move[0][0])) > 0.8  # the arm did turn round to it


def test_a_drawer_place_takes_the_hand_the_way_round_that_moves_least_there_and_home():
    """task3: over the drawer the hand has one yaw (its thin side to the cabinet), and
    IK nearest the arm's joints put the wrist where it unwound most of a turn on the way
    home: the apple's place took 9.15 s. Planned with the hand either way round (the
    fingers do not care), the way whose joint moves there and home take least, it takes
    about 7."""
    from osdag.physics.execute import execute

    s = execute(load_plan(PLANS / "task3.yaml"), "online").schedule
    assert s.extra["success"]
    apple = next(o for o in s.extra["outcomes"] if o["id"] == 3)  # arm_b places the apple
    assert apple["status"] == "done" and apple["attempts"] == 1
    assert apple["seconds"] - apple.get("waited", 0.0) < 8.0


def test_a_tilted_grasp_near_the_base_rises_keeping_its_tilt(monkeypatch):
    """task2 layout 1: the blue cube, close to arm_a's base, is grasped with the hand
    tilted 0.5 rad. Straightening the hand on the way up to the carry height found no
    line and made a joint move of 2.75 rad, then 4.3 rad over to the bowl; keeping the
    tilt straight up, no path of the place turns a joint more than 1.5 rad."""
    import numpy as np

    w = build(perturbed(load_plan(PLANS / "task2.yaml"), 1, 0.05).scene)
    arm = w.arms["arm_a"]
    g, _rise, _plan = skills.choose_grasp(w, arm, "blue_cube")
    assert abs(g.tilt) >= 0.3  # the case this is about
    paths = _placed(monkeypatch, w, arm, "blue_cube", "blue_bowl")
    qs, _s, _t, what, tilt = paths[0]
    # a line up (2 cm steps, not a 2-waypoint joint move) with the hand as it was
    assert what == "the carry height" and len(qs) > 3 and tilt == pytest.approx(g.tilt, abs=0.05)
    for qs, _s, _t, what, _tilt in paths:
        assert float(np.abs(np.diff(qs, axis=0)).sum(axis=0).max()) < 1.5, what


def test_a_place_beside_a_stand_takes_a_spot_whose_line_down_clears_it(monkeypatch):
    """task5 layout 103: the green bowl stands beside the A→B handoff stand. The first
    spot with a line down put arm_b's hand against the stand (PhysX stopped it there:
    "blocked … touching stand:arm_a->arm_b", three retries, 64 s for a 42 s plan); the
    place now takes a spot whose line down clears everything but the bowl and the cube,
    by the arm's collision model, and the hand never touches the stand."""
    import numpy as np

    from osdag.physics import motion

    w = build(perturbed(load_plan(PLANS / "task5.yaml"), 103, 0.05).scene)
    arm = w.arms["arm_b"]
    out = run(w, skills.pick(w, arm, "green_cube"))
    assert out.ok, out.reason
    paths, touched = [], set()
    follow = skills.follow

    def logged(world, a, waypoints, seconds, what="its goal", **kw):
        paths.append((np.asarray(waypoints, dtype=float), what))
        for _ in follow(world, a, waypoints, seconds, what, **kw):
            touched.update(n for n in world.touched_by(a.link_names) if n.startswith("stand"))
            yield
        return skills.Outcome(True)

    monkeypatch.setattr(skills, "follow", logged)
    out = run(w, skills.place(w, arm, "green_cube", "green_bowl"))
    assert out.ok, out.reason
    down = [qs for qs, what in paths if what == "green_bowl"][-2]  # the line down
    scene = motion.Scene([b for b in w.boxes(exclude=("green_cube", "green_bowl")) if b.owner != arm.id])
    assert motion.postures_clear(arm, list(down), scene)
    assert not touched
    assert w.is_in("green_cube", "green_bowl")
