"""Grasps per object: candidates from an object's geometry, ranked, checked before moving.

`candidates(kind, position, yaw, lying_axis, base)` lists the ways a two-finger hand
may take an object, best first — pure geometry, no sapien:

* a cube (block): across either pair of faces (yaw = the object's yaw, or a quarter
  turn), the pair nearer the arm's radial first;
* a cup standing: by the body (the pads 3 cm below the rim) or by the rim (1.2 cm
  below it: less of the hand goes down, for a cup beside a wall), at yaws around the
  radial; a cup lying on its side: across its axis, at its middle or 1.5 cm either side;
* fruit (a sphere): at its equator, any yaw (around the radial first);
* a banana, a spoon, a fork, a knife (long things lying along their x axis): across the long
  axis, at the middle or 2 cm either side, the hand turned a little at most;
* containers (bowls, plates, boxes, the drawer) are never picked: they are where
  things go (a drawer is opened by its handle).

Each candidate is tried at several hand tilts (`GRASP_TILTS`, straight down first),
ranked by a cost (tilt, turn from the radial, offset from the middle, rim after body).
`check_clear(world, cand, oid)` says whether the fingers, open at the grasp or closing
on the object, would meet anything but the object (a bowl's wall, another object, the table, a stand) —
by the world's obstacle boxes (`PhysicsWorld.boxes`). `osdag.physics.skills.pick`
takes, of the candidates that are clear and have a planned descent (IK), the cheapest
or one nearly as cheap with a shorter joint move (`skills.choose_grasp`), trying those
that failed on this object before last (`PhysicsWorld.failed_grasps`): a retry takes the
next candidate, not the same motion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from osdag.physics.footprint import TOLERANCE, Box, penetration
from osdag.shapes import shape_of

#: tilts (rad) of the hand about the fingers' closing direction, straight down first
#: (0.7: a cube 16.6 cm from the base has no grasp tilted less, issue 27's near-base layouts)
GRASP_TILTS = (0.0, 0.3, -0.3, 0.5, -0.5, 0.7, -0.7)
#: a finger pad, in the grasp frame: its half extents (along the hand, across it, up),
#: its centre's height above the grasp point and its distance out from the middle when
#: the hand is open (the Panda: 4 cm per finger)
PAD_HALF = (0.011, 0.008, 0.021)
PAD_UP = 0.013
PAD_OUT = 0.048


@dataclass(frozen=True)
class Grasp:
    """One way to take an object: the grasp point, the fingers' closing direction
    (yaw), the hand's tilt, a label (what it is, for logs and for skipping what
    failed) and its rank cost (lower first)."""

    label: str
    point: tuple[float, float, float]
    yaw: float
    tilt: float
    cost: float
    #: half the object's width across the closing direction (m): what the pads close on
    width: float


def _radial(p, base) -> float:
    """The closing direction across the arm's radial toward point `p`."""
    return math.atan2(p[1] - base[1], p[0] - base[0]) + math.pi / 2


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


def _turn_cost(yaw: float, radial: float) -> float:
    """How far `yaw` turns from the radial (mod the gripper's half-turn symmetry)."""
    d = abs(_wrap(yaw - radial)) % math.pi
    return min(d, math.pi - d)


def candidates(kind: str, position, yaw: float, lying_axis: float | None, base) -> list[Grasp]:
    """Every grasp of an object of `kind` at `position` (its centre) turned `yaw`,
    lying along `lying_axis` (a cylinder on its side) or standing (None), for an arm
    whose base is at `base`; best first."""
    spec = shape_of(kind)
    x, y, z = (float(v) for v in position)
    rad = _radial((x, y), base)
    top = z + spec.half[2]
    # the pads' lower edges stay clear of what the object lies on (a flat spoon is
    # pinched by its upper part)
    bottom = z - (spec.half[0] if lying_axis is not None else spec.half[2])
    low = bottom + PAD_HALF[2] - PAD_UP + 0.004
    out: list[tuple[str, tuple[float, float, float], float, float, float]] = []

    def add(label, pt, yw, cost, width):
        out.append((label, pt, yw, cost, width))

    if spec.shape == "box" and spec.half[0] == spec.half[1]:  # a cube: two face pairs
        for k in (0, 1):
            yw = yaw + k * math.pi / 2
            yw = yw + round((rad - yw) / math.pi) * math.pi
            add(f"faces{k}", (x, y, max(z, top - 0.03)), yw, _turn_cost(yw, rad), spec.half[1])
    elif spec.shape in ("capsule", "box"):  # long things lying along x: across the long axis
        across = yaw + math.pi / 2
        across += round((rad - across) / math.pi) * math.pi
        ux, uy = math.cos(yaw), math.sin(yaw)
        for off in (0.0, 0.02, -0.02):
            for turn in (0.0, 0.3, -0.3):
                add(f"across{off:+.2f}{turn:+.1f}", (x + ux * off, y + uy * off, z), across + turn,
                    abs(off) * 10 + abs(turn) * 0.5 + 0.3 * _turn_cost(across, rad), spec.half[1])
    elif spec.shape == "cylinder" and lying_axis is not None:  # a cup on its side
        across = lying_axis + math.pi / 2
        across += round((rad - across) / math.pi) * math.pi
        ux, uy = math.cos(lying_axis), math.sin(lying_axis)
        for off in (0.0, 0.015, -0.015):
            for turn in (0.0, 0.3, -0.3):
                add(f"lying{off:+.3f}{turn:+.1f}", (x + ux * off, y + uy * off, z), across + turn,
                    abs(off) * 10 + abs(turn) * 0.5, spec.half[0])
    else:  # round things: a standing cup (body or rim), fruit, a ball: any yaw
        heights = [("body", max(z, top - 0.03), 0.0)]
        if spec.shape == "cylinder":
            heights.append(("rim", top - 0.012, 0.4))
        for name, zg, extra in heights:
            for turn in (0.0, 0.5, -0.5, 1.0, -1.0, math.pi / 2):
                add(f"{name}{turn:+.1f}", (x, y, zg), rad + turn, extra + abs(_wrap(turn)) * 0.3, spec.half[0])
    grasps = [
        Grasp(f"{label} tilt{tilt:+.1f}", (pt[0], pt[1], max(pt[2], low)), yw, tilt, cost + abs(tilt) * 0.6, width)
        for label, pt, yw, cost, width in out
        for tilt in GRASP_TILTS
    ]
    grasps.sort(key=lambda g: g.cost)
    return grasps


def pad_boxes(g: Grasp, owner: str = "hand") -> list[Box]:
    """The space each finger pad sweeps at grasp `g`, from open to where it meets the
    object (`g.width` out from the middle), as upright boxes (a tilt moves their
    centres; their boxes stay upright — a few millimetres of slack). An open pad clear
    of a bowl's wall can still have the wall between it and the object."""
    from osdag.physics.geometry import grasp_quat

    q = grasp_quat(g.yaw, g.tilt)
    outer = PAD_OUT + PAD_HALF[1]  # the open pad's outer face
    inner = min(g.width, PAD_OUT - PAD_HALF[1])  # the closed pad's inner face
    half = (PAD_HALF[0], (outer - inner) / 2, PAD_HALF[2])
    out = []
    for side in (-1, 1):
        # in the grasp frame: y = closing direction, z = approach (down into the object)
        local = (0.0, side * (outer + inner) / 2, -PAD_UP)
        wx, wy, wz = _rotate(q, local)
        out.append(Box(owner, "pad", (g.point[0] + wx, g.point[1] + wy, g.point[2] + wz), half,
                       g.yaw - math.pi / 2))
    return out


def _rotate(q, v):
    w, x, y, z = q
    vx, vy, vz = v
    # v' = q v q*, expanded
    tx = 2 * (y * vz - z * vy)
    ty = 2 * (z * vx - x * vz)
    tz = 2 * (x * vy - y * vx)
    return (vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx))


#: the hand's body (the Panda's: 21 cm across the fingers, 6 cm deep), as a box in the
#: grasp frame: half extents (along, across, up) and its centre's height above the grasp
HAND_HALF = (0.03, 0.105, 0.03)
HAND_UP = 0.075


def hand_box(point, yaw: float) -> Box:
    """The hand's body when its grasp frame is at `point`, pointing down, the fingers
    closing along `yaw`."""
    return Box("hand", "body", (float(point[0]), float(point[1]), float(point[2]) + HAND_UP), HAND_HALF,
               yaw - math.pi / 2)


def first_hit(box: Box, obstacles: list[Box]) -> str | None:
    """The first obstacle `box` overlaps (its name), or None."""
    for b in obstacles:
        if penetration(box, b) > TOLERANCE:
            return f"{b.owner}'s {b.what}" if b.what not in ("body", "top") else b.owner
    return None


def blocked_by(g: Grasp, obstacles: list[Box]) -> str | None:
    """What the pads at grasp `g` would meet, open or closing (its name), or None when
    clear."""
    for pad in pad_boxes(g):
        hit = first_hit(pad, obstacles)
        if hit is not None:
            return hit
    return None


def check_clear(world, g: Grasp, oid: str) -> str | None:
    """`blocked_by` against everything in `world` but the object itself."""
    return blocked_by(g, world.boxes(exclude=(oid,)))
