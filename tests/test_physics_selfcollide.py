"""Self-collision as PhysX sees it: the model (`physics.selfcollide`) against PhysX's own
contacts, and IK that no longer returns a posture with the forearm against the column."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("sapien")

import numpy as np  # noqa: E402

from osdag.files.load import load_plan  # noqa: E402
from osdag.physics.build import build  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
#: where a fault-free run of a perturbed task2 stalled (joint 5 blocked on the way to the
#: carry height): shoulder back, elbow folded, forearm (link 5) on the column (link 1)
CLASH = (-0.15, -1.31, -1.22, -2.91, -1.44, 1.78, -1.33)


@pytest.fixture(scope="module")
def world():
    return build(load_plan(ROOT / "plans" / "task2.yaml").scene)


def physx_touches(world, arm, q_arm) -> bool:
    """Put the arm at `q_arm`, hold it there a few steps, and ask PhysX whether its
    forearm or hand touches its base column."""
    full = arm.seeded(q_arm)
    arm.art.set_qpos(full)
    arm.set_arm_target(full[arm.arm_idx], None)
    for _ in range(3):
        world.step()
    fore = {f"{arm.id}:panda_link{i}" for i in (5, 6, 7)} | {f"{arm.id}:panda_hand"}
    column = {f"{arm.id}:panda_link0", f"{arm.id}:panda_link1"}
    for c in world.sapien_scene.get_contacts():
        names = {c.bodies[0].entity.name, c.bodies[1].entity.name}
        if names & fore and names & column and any(p.separation < 0.002 for p in c.points):
            return True
    return False


def test_the_model_and_physx_agree_on_a_stalling_posture_and_on_home(world):
    arm = world.arms["arm_a"]
    assert physx_touches(world, arm, CLASH)
    assert arm.clashes(arm.seeded(CLASH))
    home = arm.home[arm.arm_idx]
    assert not physx_touches(world, arm, home)
    assert not arm.clashes(arm.seeded(home))


def test_ik_does_not_return_a_posture_in_self_collision(world, monkeypatch):
    arm = world.arms["arm_a"]
    # a point 34 cm in front of arm_a's base, 17 cm up, seeded from CLASH (found by a
    # search over points near where the run stalled: here IK used to fold into the column)
    target, yaw = [0.006, -0.542, 0.174], -np.pi / 2
    model = arm.clashes
    with monkeypatch.context() as m:  # IK as it was: any solution within the joint limits
        m.setattr(arm, "clashes", lambda q: False)
        old = arm.ik(target, yaw, seed=arm.seeded(CLASH))
    assert old is not None and model(old)  # within the 1 cm margin of the column
    q = arm.ik(target, yaw, seed=arm.seeded(CLASH))
    assert q is not None  # another posture reaches the point
    assert not arm.clashes(q) and not physx_touches(world, arm, q[arm.arm_idx])
