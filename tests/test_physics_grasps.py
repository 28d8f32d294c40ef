"""Grasps per object (candidates, collision check, next candidate on a retry) and reach by IK."""

from __future__ import annotations

import dataclasses
import math

import pytest

from osdag.model import Robot, Scene, SceneObject
from osdag.physics.footprint import Box
from osdag.physics.grasps import GRASP_TILTS, PAD_HALF, PAD_OUT, PAD_UP, blocked_by, candidates, first_hit

BASE = (0.0, -0.5, 0.0)


def test_a_cube_has_two_face_pairs_at_every_tilt_the_radial_one_first():
    c = candidates("cube", (0.3, -0.5, 0.02), 0.0, None, BASE)
    assert len(c) == 2 * len(GRASP_TILTS)
    assert {g.label.split()[0] for g in c} == {"faces0", "faces1"}
    best = c[0]
    # the cube lies on the +x radial: the fingers close across it, along y (yaw ±π/2)
    assert best.tilt == 0.0 and math.isclose(abs(math.sin(best.yaw)), 1.0, abs_tol=1e-9)


def test_a_cup_by_body_before_rim_and_a_lying_cup_across_its_axis():
    c = candidates("cup", (0.3, -0.5, 0.045), 0.0, None, BASE)
    assert c[0].label.startswith("body") and any(g.label.startswith("rim") for g in c)
    rim = next(g for g in c if g.label.startswith("rim"))
    assert math.isclose(rim.point[2], 0.09 - 0.012)  # 1.2 cm below the rim
    lying = candidates("cup", (0.3, -0.5, 0.028), 0.0, 0.0, BASE)
    # axis along x: the fingers close along y, across it
    assert all(g.label.startswith("lying") for g in lying)
    assert math.isclose(abs(math.sin(lying[0].yaw)), 1.0, abs_tol=1e-9)


def test_a_banana_is_taken_across_its_long_axis():
    c = candidates("banana", (0.0, -0.2, 0.018), 0.0, None, BASE)
    assert c[0].label.startswith("across+0.00+0.0")
    assert math.isclose(abs(math.sin(c[0].yaw)), 1.0, abs_tol=1e-9)


def test_a_pad_that_would_land_on_a_wall_is_blocked():
    """A cube 2.6 cm from a bowl's inner wall: the pad that closes across the wall hits it."""
    wall = Box("bowl", "wall", (0.3 + 0.02 + 0.026 + 0.005, -0.5, 0.03), (0.005, 0.09, 0.03))
    c = candidates("cube", (0.3, -0.5, 0.02), 0.0, None, BASE)
    across_x = [g for g in c if abs(math.cos(g.yaw)) > 0.99 and g.tilt == 0.0]
    along_x = [g for g in c if abs(math.sin(g.yaw)) > 0.99 and g.tilt == 0.0]
    # the pads of a closing direction along x sit 4.8 cm out: inside the wall at 5.1 ± 0.5 cm
    assert blocked_by(across_x[0], [wall]) == "bowl's wall"
    assert blocked_by(along_x[0], [wall]) is None


def test_a_wall_between_the_open_pad_and_the_cube_blocks_the_grasp():
    """task2 layout 301: a cube 0.9 cm outside a bowl's wall. Closing along y, the open
    pad (4.0–5.6 cm from the middle) lands inside the bowl, clear of the wall, but the
    wall (2.9–3.9 cm out) stands between it and the cube's face (2 cm out): the finger
    cannot close. Across x the pads close on nothing but the cube."""
    wall = Box("bowl", "wall", (0.3, -0.5 - 0.034, 0.03), (0.09, 0.005, 0.03))
    c = candidates("cube", (0.3, -0.5, 0.02), 0.0, None, BASE)
    along_y = [g for g in c if abs(math.sin(g.yaw)) > 0.99 and g.tilt == 0.0]
    along_x = [g for g in c if abs(math.cos(g.yaw)) > 0.99 and g.tilt == 0.0]
    assert blocked_by(along_y[0], [wall]) == "bowl's wall"
    assert blocked_by(along_x[0], [wall]) is None
    # the open pad alone (4.8 cm out, 1.3 cm below the grasp point) is clear of the wall
    open_pad = Box("hand", "pad", (0.3, -0.5 - PAD_OUT, along_y[0].point[2] - PAD_UP), PAD_HALF, 0.0)
    assert first_hit(open_pad, [wall]) is None


sapien = pytest.importorskip("sapien")
pytest.importorskip("pybullet_data")


def test_a_retry_takes_the_next_candidate():
    from osdag.physics import skills
    from osdag.physics.build import build

    r = Robot("arm_a", "manipulator", BASE, 0.85, ("pick", "place"))
    w = build(Scene("s", (r,), (SceneObject("c", "cube", (0.3, -0.5, 0.02)),), {}))
    arm = w.arms["arm_a"]
    first, _h, _p = skills.choose_grasp(w, arm, "c")
    w.failed_grasps["c"] = {first.label}
    second, _h, _p = skills.choose_grasp(w, arm, "c")
    assert second.label != first.label


def test_reach_by_ik_refuses_a_cube_against_the_base_that_the_radius_lets_through():
    from osdag.core.validate import validate
    from osdag.physics.reach import reach_problems
    from tests.test_physics import _one_arm_plan

    p = _one_arm_plan()
    assert reach_problems(p) == []
    near = dataclasses.replace(p, scene=dataclasses.replace(
        p.scene, objects=(SceneObject("red_cube", "cube", (0.0, -0.38, 0.02)), p.scene.objects[1])))
    assert validate(near) == []  # 12 cm from the base: inside the 0.85 m radius
    probs = reach_problems(near)
    assert len(probs) == 1 and probs[0].task == 1
    assert "no grasp of red_cube for robot arm_a" in probs[0].message and "-0.380, 0.020]" in probs[0].message


def test_validate_says_which_reach_check_ran():
    from pathlib import Path

    from typer.testing import CliRunner

    from osdag.cli.app import app

    plan = Path(__file__).resolve().parents[1] / "plans" / "task3.yaml"
    r = CliRunner().invoke(app, ["validate", str(plan)])
    assert r.exit_code == 0, r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)
    assert "reach by IK for every grasp and set-down" in r.output


def test_what_physics_places_through_is_the_depth_the_dry_run_counts():
    """`PhysicsWorld.inner`'s rim − floor is `osdag.shapes.depth_of` for every container
    kind, the drawer and a plain object (placed on top)."""
    from osdag.physics.build import build
    from osdag.shapes import CONTAINERS, depth_of

    r = Robot("arm_a", "manipulator", BASE, 0.85, ("pick", "place"))
    for k in sorted(CONTAINERS) + ["cube"]:  # one world each: a drawer's travel stays clear
        w = build(Scene("s", (r,), (SceneObject(k, k, (0.0, 0.15, 0.2 if k == "drawer" else 0.05)),), {}))
        _c, _yaw, _hx, _hy, floor, rim = w.inner(k)
        assert rim - floor == pytest.approx(depth_of(k), abs=1e-6), k  # poses are float32
