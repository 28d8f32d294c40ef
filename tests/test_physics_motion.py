"""Obstacle-aware motion: the planner goes around what the straight line meets; timing
within the URDF's limits; gravity on the links, compensated by the controller."""

from __future__ import annotations

import math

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



def test_effort_and_velocity_limits_come_from_the_urdf_and_gravity_acts_on_the_links():
    w = build(Scene("s", (ARM,), (), {}))
    arm = w.arms["arm_a"]
    assert arm.effort == [87.0] * 4 + [12.0] * 3
    assert arm.vmax == [2.175] * 4 + [2.61] * 3
    assert [j.force_limit for j in arm.arm] == pytest.approx(arm.effort)
    assert not any(ln.disable_gravity for ln in arm.art.links)
    # the controller holds the arm still; without its compensation the arm sags
    for _ in range(100):
        w.step()
    held = float(np.max(np.abs(arm.arm_qpos() - arm.home[arm.arm_idx])))
    w2 = build(Scene("s", (ARM,), (), {}))
    arm2 = w2.arms["arm_a"]
    arm2.compensate = lambda: arm2.art.set_qf(np.zeros(arm2.art.dof))
    for _ in range(100):
        w2.step()
    sag = float(np.max(np.abs(arm2.arm_qpos() - arm2.home[arm2.arm_idx])))
    assert held < 0.002 and sag > 3 * held, (held, sag)


def test_path_seconds_by_hand():
    w = build(Scene("s", (ARM,), (), {}))
    arm = w.arms["arm_a"]
    q0 = arm.home[arm.arm_idx].copy()
    q1 = q0.copy()
    q1[0] += 1.0  # joint 1 by 1 rad
    M = np.asarray(arm.pin.compute_generalized_mass_matrix(arm.seeded(q0)))[np.ix_(arm.arm_idx, arm.arm_idx)]
    vel = 1.875 * 1.0 / (0.7 * 2.175)
    acc = max(math.sqrt(5.7735 * 1.0 * abs(M[j, 0]) / (0.5 * arm.effort[j])) for j in range(7))
    assert motion.path_seconds(arm, [q0, q1]) == pytest.approx(max(vel, acc))
    q2 = q0.copy()
    q2[6] += 1.0  # the wrist: 2.61 rad/s, 12 N·m
    M7 = M[:, 6]
    acc7 = max(math.sqrt(5.7735 * abs(M7[j]) / (0.5 * arm.effort[j])) for j in range(7))
    assert motion.path_seconds(arm, [q0, q2]) == pytest.approx(max(1.875 / (0.7 * 2.61), acc7))


def test_a_move_through_a_box_wall_goes_over_it():
    """From low beside a box to low on its far side: the straight joint line sweeps the
    hand through the box's wall; the planned path does not, and the arm gets there."""
    box = SceneObject("box", "box", (0.45, -0.5, 0.05))
    w = build(Scene("s", (ARM,), (box,), {}))
    arm = w.arms["arm_a"]
    qa = arm.ik([0.45, -0.22, 0.07], 0.0)
    qb = arm.ik([0.45, -0.5, 0.07], 0.0)  # inside the box, below its rim (10 cm)
    assert qa is not None and qb is not None
    _run(w, skills.joint_move(w, arm, qa[arm.arm_idx]))
    body = motion.body_of(arm)
    scene = motion.move_scene(w, arm)
    q0, q1 = arm.arm_qpos(), qb[arm.arm_idx]
    assert not motion._edge_free(body, scene, q0, q1, None)  # the straight line meets the wall
    path, clear = motion.plan(w, arm, q1)
    assert clear and len(path) > 2 and w.motion.planned == 1
    for a, b in zip(path, path[1:]):
        assert motion._edge_free(body, scene, a, b, None)
    out = _run(w, skills.follow(w, arm, path, max(1.0, motion.path_seconds(arm, path)), "the box"))
    assert out.ok
    assert "obj:box" not in w.touched_by(arm.link_names)
    assert float(np.linalg.norm(arm.ee_position() - np.array([0.45, -0.5, 0.07]))) < 0.01


def test_a_clear_move_is_not_planned():
    w = build(Scene("s", (ARM,), (), {}))
    arm = w.arms["arm_a"]
    q = arm.ik([0.4, -0.3, 0.3], 0.0)
    path, clear = motion.plan(w, arm, q[arm.arm_idx])
    assert clear and len(path) == 2 and w.motion.straight == 1 and w.motion.planned == 0


def test_the_hand_spheres_cover_every_vertex_of_the_hands_collision_hull():
    """A second method: the hull PhysX collides the Panda hand with, read from the
    articulation, against the planner's hand spheres at a posture away from home."""
    from osdag.physics.geometry import rotation_matrix

    w = build(Scene("s", (ARM,), (), {}))
    arm = w.arms["arm_a"]
    q = arm.home[arm.arm_idx] + np.array([0.4, 0.3, -0.2, 0.3, 0.5, -0.4, 1.0])
    arm.art.set_qpos(arm.seeded(q))
    hand = next(ln for ln in arm.art.links if ln.name.endswith("hand"))
    pose = hand.entity.pose
    verts = []
    for s in hand.collision_shapes:
        v = np.asarray(s.vertices, dtype=float) * np.asarray(s.scale, dtype=float)
        lp = s.get_local_pose()
        v = v @ rotation_matrix(lp.q).T + np.asarray(lp.p, dtype=float)
        verts.append(v @ rotation_matrix(pose.q).T + np.asarray(pose.p, dtype=float))
    verts = np.vstack(verts)
    c, r = motion.body_of(arm).spheres(q)
    hand_c, hand_r = c[-len(motion.HAND_SPHERES) - 2:-2], r[-len(motion.HAND_SPHERES) - 2:-2]
    assert np.allclose(hand_r, motion.HAND_RADIUS)
    gap = (np.linalg.norm(verts[:, None, :] - hand_c[None], axis=2) - hand_r).min(axis=1)
    assert len(verts) > 20 and float(gap.max()) < 0.0


def test_the_arm_spheres_cover_every_vertex_of_every_links_collision_hull():
    """A second method, as for the hand: each link's hulls as PhysX has them (read from
    the articulation, placed by the simulated link poses, not the planner's kinematics)
    against the planner's spheres (base column included) at three postures. The
    skeleton model before left vertices of links 1–5 up to 7 cm outside."""
    from osdag.physics.geometry import rotation_matrix

    w = build(Scene("s", (ARM,), (), {}))
    arm = w.arms["arm_a"]
    fingers = {ln.name for ln in arm.finger_links}
    for dq in (np.zeros(7), np.array([0.4, 0.3, -0.2, 0.3, 0.5, -0.4, 1.0]),
               np.array([-1.0, 0.9, 0.6, 0.8, -1.2, -0.9, -0.5])):
        q = arm.home[arm.arm_idx] + dq
        arm.art.set_qpos(arm.seeded(q))
        c, r = motion.body_of(arm).spheres(q, base_column=True)
        n = 0
        for link in arm.art.links:
            if link.name in fingers:
                continue
            pose = link.entity.pose
            for s in link.collision_shapes:
                if getattr(s, "vertices", None) is None:
                    continue
                v = np.asarray(s.vertices, dtype=float) * np.asarray(s.scale, dtype=float)
                lp = s.get_local_pose()
                v = v @ rotation_matrix(lp.q).T + np.asarray(lp.p, dtype=float)
                v = v @ rotation_matrix(pose.q).T + np.asarray(pose.p, dtype=float)
                gap = (np.linalg.norm(v[:, None, :] - c[None], axis=2) - r).min(axis=1)
                assert float(gap.max()) < 1e-3, (link.name, float(gap.max()))
                n += len(v)
        assert n > 500
