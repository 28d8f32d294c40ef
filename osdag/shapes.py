"""What each kind of object is made of in physics, and the fixed dimensions (metres).

A cube is a 4 cm box, cutlery a flat bar, a bowl a thin base with four low walls, a box a bigger open box,
an apple a sphere, a banana a capsule, a cup a cylinder; a drawer is an articulation (a
fixed cabinet and a tray on a prismatic joint with a handle bar), its dimensions below.
Things that stand above the floor get a support pad, handoff points a stand.
Pure data: `osdag.physics.build` turns it into bodies, and the dry run reads a
destination's depth from it (`depth_of`: how far a place lowers the object below the
rim, which its duration model may count).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: kinds that are destinations, built static (or articulated), never picked
CONTAINERS = {"bowl", "box", "drawer", "basket", "tray", "plate", "bin"}


@dataclass(frozen=True)
class Shape:
    """What an object kind is made of.

    `shape` is box/sphere/capsule/cylinder for pickable objects, `open_box` for
    containers; `half` holds half extents (x, y, z) of its bounding box; `grip` the
    width between the fingers when held (m); `symmetry` the finger yaw period (rad),
    0 for round things (any yaw).
    """

    shape: str
    half: tuple[float, float, float]
    grip: float = 0.04
    symmetry: float = math.pi / 2
    wall: float = 0.01


SHAPES: dict[str, Shape] = {
    "cube": Shape("box", (0.02, 0.02, 0.02)),
    "block": Shape("box", (0.02, 0.02, 0.02)),
    "apple": Shape("sphere", (0.035, 0.035, 0.035), grip=0.07, symmetry=0.0),
    "orange": Shape("sphere", (0.03, 0.03, 0.03), grip=0.06, symmetry=0.0),
    "ball": Shape("sphere", (0.025, 0.025, 0.025), grip=0.05, symmetry=0.0),
    # a capsule lying along x: the fingers close across it (along y)
    "banana": Shape("capsule", (0.07, 0.018, 0.018), grip=0.036, symmetry=math.pi),
    # cutlery: a flat bar lying along x (a spoon's handle, chunky enough to pinch)
    "spoon": Shape("box", (0.075, 0.012, 0.01), grip=0.024, symmetry=math.pi),
    "fork": Shape("box", (0.075, 0.012, 0.01), grip=0.024, symmetry=math.pi),
    "knife": Shape("box", (0.08, 0.01, 0.01), grip=0.02, symmetry=math.pi),
    # an upright cylinder
    "cup": Shape("cylinder", (0.028, 0.028, 0.045), grip=0.056, symmetry=0.0),
    "can": Shape("cylinder", (0.028, 0.028, 0.045), grip=0.056, symmetry=0.0),
    "bowl": Shape("open_box", (0.09, 0.09, 0.03)),
    "plate": Shape("open_box", (0.09, 0.09, 0.012)),
    "tray": Shape("open_box", (0.12, 0.12, 0.02)),
    "box": Shape("open_box", (0.14, 0.14, 0.05)),
    "basket": Shape("open_box", (0.11, 0.11, 0.05)),
    "bin": Shape("open_box", (0.11, 0.11, 0.05)),
}
DEFAULT_SHAPE = Shape("box", (0.02, 0.02, 0.02))


def shape_of(kind: str) -> Shape:
    """The shape of an object kind (a small box for a kind not listed)."""
    return SHAPES.get(kind, DEFAULT_SHAPE)


def depth_of(kind: str) -> float:
    """How far a destination's floor lies below its rim (m): what a place lowers an
    object through. A container's inner depth; for a plain object (placed on top) the
    headroom `ON_TOP` a place keeps above it — the rim − floor of `PhysicsWorld.inner`.

    >>> round(depth_of("bowl"), 3), round(depth_of("box"), 3), round(depth_of("drawer"), 3)
    (0.05, 0.09, 0.07)
    """
    if kind == "drawer":
        return 2 * TRAY_HALF[2] - DRAWER_WALL
    s = shape_of(kind)
    return 2 * s.half[2] - s.wall if s.shape == "open_box" else ON_TOP


#: a place on a plain object (not a container) keeps its "rim" this far above its top (m)
ON_TOP = 0.05

# the drawer, in its own frame (+x = the way the tray pulls out), metres
CAB_HALF = (0.15, 0.17, 0.07)  # cabinet outer half extents (depth, width, height)
TRAY_HALF = (0.13, 0.14, 0.04)  # tray outer half extents
TRAY_TRAVEL = 0.34  # joint upper limit
DRAWER_OPEN_TO = 0.32  # where `open` pulls the tray to
DRAWER_OPEN_AT = 0.25  # joint position that counts as open
DRAWER_CLOSED_AT = 0.02  # ... and as closed
TRAY_X = -0.005  # the closed tray's centre, ahead of the cabinet centre
HANDLE_OUT = 0.06  # the upright handle bar's axis, in front of the tray's front face
HANDLE_HALF = 0.008  # its half thickness
HANDLE_RISE = 0.025  # how far its top stands above the cabinet
HANDLE_GRIP_BELOW = 0.02  # the grasp point, below the bar's top
#: wall (and floor) thickness of the drawer's cabinet and tray
DRAWER_WALL = 0.01

#: anything whose bottom is closer to the floor than this rests on the floor
SUPPORT_MIN = 0.012
#: a support pad reaches this far beyond an object's footprint on each side
SUPPORT_MARGIN = 0.04
#: a raised robot base stands on a pedestal of these half extents (x, y)
PEDESTAL_HALF = 0.12

#: handoff stands are no taller than this, so both arms reach their top
STAND_MAX = 0.30
STAND_HALF = 0.045
