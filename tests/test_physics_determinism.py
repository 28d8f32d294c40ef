"""A physics run is a pure function of the plan, the scene and the seed, however loaded
the machine is: the motion planner's search is budgeted in posture checks
(`motion.RRT_CHECKS`), not in wall seconds (issue 27, round 2)."""

from __future__ import annotations

import itertools
import subprocess
import sys

import pytest

sapien = pytest.importorskip("sapien")
pytest.importorskip("pybullet_data")
import numpy as np  # noqa: E402

from osdag.model import Robot, Scene, SceneObject  # noqa: E402
from osdag.physics import motion, skills  # noqa: E402
from osdag.physics.build import build  # noqa: E402
from physics_support import run as _run  # noqa: E402

pytestmark = pytest.mark.physics
ARM = Robot("arm_a", "manipulator", (0.0, -0.5, 0.0), 0.85, ("pick", "place"))


def _over_the_wall():
    """The arm low beside a box, and its goal low on the far side of the wall: the
    straight joint line meets the wall, so `motion.plan` searches (RRT-Connect)."""
    w = build(Scene("s", (ARM,), (SceneObject("box", "box", (0.45, -0.5, 0.05)),), {}))
    arm = w.arms["arm_a"]
    qa = arm.ik([0.45, -0.22, 0.07], 0.0)
    qb = arm.ik([0.45, -0.5, 0.07], 0.0)
    _run(w, skills.joint_move(w, arm, qa[arm.arm_idx]))
    return w, arm, qb[arm.arm_idx]


def test_a_search_finds_the_same_path_however_slow_the_clock_runs(monkeypatch):
    """The same search on a machine whose clock runs 10 s per reading (a CPU so busy
    that any wall budget is spent at once): before, the search gave up at its first
    iteration (no path, the straight line into the wall tried); now the same path."""
    w, arm, goal = _over_the_wall()
    path, clear = motion.plan(w, arm, goal)
    assert clear and len(path) > 2 and w.motion.planned == 1
    assert 0 < w.motion.checks <= motion.RRT_CHECKS

    w2, arm2, goal2 = _over_the_wall()
    ticks = itertools.count()
    monkeypatch.setattr(motion.time, "perf_counter", lambda: 10.0 * next(ticks))
    path2, clear2 = motion.plan(w2, arm2, goal2)
    assert clear2 and w2.motion.planned == 1 and w2.motion.checks == w.motion.checks
    assert len(path2) == len(path) and all(np.array_equal(a, b) for a, b in zip(path, path2))


def test_a_search_gives_up_after_its_checks(monkeypatch):
    """With a budget of 5 posture checks the search stops after exactly 5 (the straight
    line is tried, marked not planned)."""
    monkeypatch.setattr(motion, "RRT_CHECKS", 5)
    w, arm, goal = _over_the_wall()
    path, clear = motion.plan(w, arm, goal)
    assert not clear and len(path) == 2 and w.motion.unplanned == 1 and w.motion.checks == 5


def _fingerprint(res):
    w = res.world
    poses = {oid: tuple(float(x) for x in w.position(oid)) for oid in sorted(w.bodies)}
    return (res.makespan, res.success, [(o["id"], o["status"], o["attempts"], o.get("end")) for o in res.outcomes],
            res.world.motion.planned, res.world.motion.checks, poses)


def _crossing_103():
    """The benchmark's crossing2~103 layout written out: two carries that cross, three
    of the joint moves searched (RRT-Connect)."""
    from osdag.model import Goal, Plan, Task
    from test_physics_shared import _two_arms

    objs = [SceneObject("red_cube", "cube", (-0.187, -0.211, 0.02), color="red"),
            SceneObject("red_bowl", "bowl", (0.047, 0.178, 0.03), color="red"),
            SceneObject("green_cube", "cube", (-0.150, 0.227, 0.02), color="green"),
            SceneObject("green_bowl", "bowl", (0.095, -0.186, 0.03), color="green")]
    scene = _two_arms(objs, (Goal("red_cube", inside="red_bowl"), Goal("green_cube", inside="green_bowl")))
    tasks = (Task(1, "arm_a", "pick", "red_cube", None, ()), Task(2, "arm_a", "place", "red_cube", "red_bowl", (1,)),
             Task(3, "arm_b", "pick", "green_cube", None, ()),
             Task(4, "arm_b", "place", "green_cube", "green_bowl", (3,)))
    return Plan("crossing103", scene, tasks)


def test_the_same_run_under_a_cpu_hog_gives_identical_results():
    """A crossing layout (two carries that cross: the planner searches) run twice, the
    second time with a busy process on every core: the same makespan, outcomes,
    searches and final object poses, to the bit."""
    import os

    from osdag.physics.execute import execute

    quiet = execute(_crossing_103(), seed=1, faults=0.3)
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(os.cpu_count() or 2)]
    try:
        busy = execute(_crossing_103(), seed=1, faults=0.3)
    finally:
        for h in hogs:
            h.kill()
            h.wait()
    assert quiet.world.motion.planned > 0  # the search ran (else nothing was at stake)
    assert _fingerprint(busy) == _fingerprint(quiet)
