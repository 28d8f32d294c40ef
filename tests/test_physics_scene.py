"""Scenes that build true: overlaps and objects in a drawer's travel are refused, named.

Pure geometry (`osdag.physics.footprint`): these run without the physics extra.
"""

from __future__ import annotations

import math
from pathlib import Path

from typer.testing import CliRunner

from osdag.cli.app import app
from osdag.files.load import load_plan
from osdag.model import Robot, Scene, SceneObject
from osdag.physics.footprint import Box, drawer_frame, penetration, scene_problems
from physics_support import write_clash

ROOT = Path(__file__).resolve().parents[1]


def _scene(*objs, robots=None):
    rs = robots or (Robot("arm_a", "manipulator", (0.0, -0.5, 0.0), 0.85, ("pick", "place", "open")),)
    return Scene("s", tuple(rs), tuple(objs), {})


def test_penetration_by_hand():
    a = Box("a", "body", (0, 0, 0.02), (0.02, 0.02, 0.02))
    # 3 cm apart in x: the 2 cm half extents overlap by 1 cm
    assert math.isclose(penetration(a, Box("b", "body", (0.03, 0, 0.02), (0.02, 0.02, 0.02))), 0.01)
    assert penetration(a, Box("b", "body", (0.05, 0, 0.02), (0.02, 0.02, 0.02))) < 0
    # turned 45°: its corner reaches 2·√2 = 2.83 cm out; at 4.5 cm it overlaps by 0.33 cm
    d = penetration(a, Box("b", "body", (0.045, 0, 0.02), (0.02, 0.02, 0.02), math.pi / 4))
    assert math.isclose(d, 0.02 + 0.02 * math.sqrt(2) - 0.045, abs_tol=1e-9)
    # one above the other, not touching
    assert penetration(a, Box("b", "body", (0, 0, 0.07), (0.02, 0.02, 0.02))) < 0


def test_shipped_scenes_build_true():
    for p in sorted((ROOT / "plans").glob("*.yaml")):
        assert scene_problems(load_plan(p).scene) == [], p


def test_a_cup_overlapping_a_box_is_named_with_both_positions():
    s = _scene(SceneObject("box", "box", (0.3, 0.0, 0.05)), SceneObject("cup", "cup", (0.3, -0.15, 0.05)))
    probs = scene_problems(s)
    assert len(probs) == 1
    # the box's half width is 14 cm, the cup's radius 2.8: 15 cm apart → 1.8 cm deep
    assert "box at [0.300, 0.000, 0.050] overlaps cup at [0.300, -0.150, 0.050] by 1.8 cm" in probs[0]


def test_a_cube_built_in_a_bowl_is_refused():
    """`build` rests an object on the table (or a pad under it): inside a bowl that is
    through the bowl's floor."""
    probs = scene_problems(_scene(SceneObject("bowl", "bowl", (0.3, 0.0, 0.03)),
                                  SceneObject("cube", "cube", (0.3, 0.0, 0.03))))
    assert len(probs) == 1 and "overlaps cube at [0.300, 0.000, 0.030]" in probs[0]


def test_an_object_in_the_drawers_travel_is_refused():
    """Task 3's authors' layout, shrunk: a cup in front of the drawer, where the tray pulls to."""
    drawer = SceneObject("drawer", "drawer", (0.55, 0.0, 0.15), state={"open": False})
    robots = (Robot("arm_a", "manipulator", (0.0, -0.5, 0.0), 0.85, ("pick", "place", "open")),
              Robot("arm_b", "manipulator", (0.0, 0.5, 0.0), 0.85, ("pick", "place", "open")))
    f = drawer_frame(drawer, _scene(drawer, robots=robots))
    assert math.isclose(f.yaw, math.pi)  # it pulls toward the robots' middle, -x
    cup = SceneObject("cup", "cup", (0.35, 0.05, 0.05))
    probs = scene_problems(_scene(drawer, cup, robots=robots))
    assert len(probs) == 1 and "cup at [0.350, 0.050, 0.050] is inside drawer's travel" in probs[0]
    # 14 cm to the side of the slide (the tray is 28 cm wide): clear
    assert scene_problems(_scene(drawer, SceneObject("cup", "cup", (0.35, 0.2, 0.05)), robots=robots)) == []


def test_validate_refuses_an_overlapping_scene(tmp_path):
    write_clash(tmp_path)
    r = CliRunner().invoke(app, ["validate", str(tmp_path / "plan.yaml")])
    assert r.exit_code == 1, r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)
    assert "scene.yaml" in r.output and "overlaps cup at [0.300, -0.150, 0.050]" in r.output
