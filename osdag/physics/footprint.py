"""Where things stand: each scene object as pure-Python boxes, and the scene check.

No sapien, no numpy: `osdag validate` calls `scene_problems` whether or not the physics
extra is installed, and `osdag.physics.build` refuses the same scenes. Each object is
one or more oriented boxes (centre, half extents, yaw) from its shape's dimensions
(`osdag.shapes`), placed by the same conventions `build` uses
(`object_centre`, `drawer_frame`): its body, its support pad when it stands above the
table, a drawer's cabinet, its tray's whole travel (closed to open, handle included),
a handoff stand, a raised robot's pedestal and every arm's base link.

`scene_problems(scene)` names every pair of things that would be built overlapping
(they would be pushed apart by the solver during the settle steps — a cup ejected
27 cm, a tray built touching a cup pushing it 2.6 cm) and every object inside a
drawer's travel, with both positions. An object that starts inside a container is
refused too: `build` rests it on the table (or on a pad), through the container's floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from osdag.model import Robot, Scene, SceneObject
from osdag.shapes import (
    CAB_HALF, DRAWER_OPEN_TO, DRAWER_WALL, HANDLE_GRIP_BELOW, HANDLE_HALF, HANDLE_OUT, HANDLE_RISE,
    PEDESTAL_HALF, STAND_HALF, STAND_MAX, SUPPORT_MARGIN, SUPPORT_MIN, TRAY_HALF, TRAY_X, shape_of,
)

#: two boxes closer than this overlap (m): contact at build time is not an overlap
TOLERANCE = 0.002
#: the table reaches this far (m) beyond everything that stands on it
TABLE_MARGIN = 0.25
#: an arm's base link, as a box (half x, y, z) about the base point: the Panda's link0
ARM_BASE_HALF = (0.09, 0.09, 0.07)


@dataclass(frozen=True)
class Box:
    """An upright box: centre (x, y, z), half extents (x, y, z), turned `yaw` about z;
    `owner` the scene id it belongs to, `what` which part ("body", "pad", ...)."""

    owner: str
    what: str
    centre: tuple[float, float, float]
    half: tuple[float, float, float]
    yaw: float = 0.0

    def corners(self) -> list[tuple[float, float]]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        hx, hy = self.half[0], self.half[1]
        return [(self.centre[0] + c * x - s * y, self.centre[1] + s * x + c * y)
                for x, y in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))]


def penetration(a: Box, b: Box) -> float:
    """How deep two boxes overlap (m; ≤ 0: apart), by separating axes (the z axis and
    the four horizontal edge normals)."""
    dz = a.half[2] + b.half[2] - abs(a.centre[2] - b.centre[2])
    best = dz
    ca, cb = a.corners(), b.corners()
    for yaw in (a.yaw, a.yaw + math.pi / 2, b.yaw, b.yaw + math.pi / 2):
        ux, uy = math.cos(yaw), math.sin(yaw)
        pa = [x * ux + y * uy for x, y in ca]
        pb = [x * ux + y * uy for x, y in cb]
        best = min(best, min(max(pa) - min(pb), max(pb) - min(pa)))
    return best


def object_centre(o: SceneObject) -> tuple[float, float, float, float]:
    """(x, y, centre z, bottom z) of a non-drawer object as `build` places it: at its
    position, resting on the table when its bottom would be at or below it."""
    spec = shape_of(o.kind)
    x, y, z = o.position
    hz = spec.half[2]
    cz = max(z, hz)
    bottom = cz - hz
    if bottom < SUPPORT_MIN:
        cz, bottom = hz, 0.0
    return x, y, cz, bottom


def drawer_yaw(o: SceneObject, scene: Scene) -> float:
    """The way a drawer's tray pulls out: toward the robots that open (close) it."""
    openers = [r for r in scene.robots if "open" in r.skills or "close" in r.skills] or list(scene.robots)
    hx0, hy0, _ = o.position
    if not openers:
        return 0.0
    mx = sum(r.base[0] for r in openers) / len(openers)
    my = sum(r.base[1] for r in openers) / len(openers)
    if math.hypot(mx - hx0, my - hy0) < 1e-6:
        mx, my = openers[0].base[0], openers[0].base[1]
    return math.atan2(my - hy0, mx - hx0)


@dataclass(frozen=True)
class DrawerFrame:
    """Where `build` puts a drawer: the cabinet's centre (x, y, z), its yaw, the
    bottom of the cabinet (a pad below it when above the table), the tray centre's
    height in the cabinet frame and the handle's top above the tray centre."""

    x: float
    y: float
    z: float
    yaw: float
    bottom: float
    tray_z: float
    top_rel: float


def drawer_frame(o: SceneObject, scene: Scene) -> DrawerFrame:
    """The drawer's frame from its handle's grasp point (`o.position`)."""
    yaw = drawer_yaw(o, scene)
    cx, cy, cz = CAB_HALF
    tz = TRAY_HALF[2]
    tray_z = -cz + DRAWER_WALL + tz + 0.002
    top_rel = cz - tray_z + HANDLE_RISE
    front = TRAY_X + TRAY_HALF[0] + HANDLE_OUT
    hx0, hy0, hz0 = o.position
    x, y = hx0 - math.cos(yaw) * front, hy0 - math.sin(yaw) * front
    zc = hz0 - (tray_z + top_rel - HANDLE_GRIP_BELOW)
    bottom = zc - cz
    if bottom < SUPPORT_MIN:
        zc, bottom = cz, 0.0
    return DrawerFrame(x, y, zc, yaw, bottom, tray_z, top_rel)


def _along(x, y, yaw, d):
    return x + math.cos(yaw) * d, y + math.sin(yaw) * d


def object_boxes(o: SceneObject, scene: Scene) -> list[Box]:
    """The boxes object `o` occupies when built (a drawer: also its tray's travel)."""
    if o.kind == "drawer":
        f = drawer_frame(o, scene)
        out = [Box(o.id, "cabinet", (f.x, f.y, f.z), CAB_HALF, f.yaw)]
        # the tray and handle from closed to DRAWER_OPEN_TO, as one box along the slide
        front = TRAY_X + TRAY_HALF[0] + HANDLE_OUT + HANDLE_HALF + DRAWER_OPEN_TO
        lo, hi = CAB_HALF[0], front  # the part outside the cabinet
        mx, my = _along(f.x, f.y, f.yaw, (lo + hi) / 2)
        zlo, zhi = f.z + f.tray_z - TRAY_HALF[2], f.z + f.tray_z + f.top_rel
        out.append(Box(o.id, "travel", (mx, my, (zlo + zhi) / 2),
                       ((hi - lo) / 2, TRAY_HALF[1], (zhi - zlo) / 2), f.yaw))
        if f.bottom > 0:
            out.append(Box(o.id, "pad", (f.x, f.y, f.bottom / 2), (CAB_HALF[0], CAB_HALF[1], f.bottom / 2)))
        return out
    spec = shape_of(o.kind)
    x, y, cz, bottom = object_centre(o)
    out = [Box(o.id, "body", (x, y, cz), spec.half)]
    if bottom > 0:
        out.append(Box(o.id, "pad", (x, y, bottom / 2),
                       (spec.half[0] + SUPPORT_MARGIN, spec.half[1] + SUPPORT_MARGIN, bottom / 2)))
    return out


def robot_boxes(r: Robot) -> list[Box]:
    """An arm's base link, and its pedestal when raised (people take no room here)."""
    if r.kind == "human":
        return []
    x, y, z = r.base
    out = [Box(r.id, "base", (x, y, z + ARM_BASE_HALF[2]), ARM_BASE_HALF)]
    if z > 0.003:
        out.append(Box(r.id, "pedestal", (x, y, z / 2), (PEDESTAL_HALF, PEDESTAL_HALF, z / 2)))
    return out


def stand_boxes(scene: Scene) -> list[Box]:
    """The handoff stands `build` puts up (one per point above the table)."""
    out, seen = [], set()
    for g in scene.robots:
        for r in scene.robots:
            if g.id == r.id:
                continue
            if not any(h.giver == g.id and h.receiver == r.id for h in scene.handoffs) and "handoff" not in g.skills:
                continue
            x, y, z = scene.handoff_point(g.id, r.id)
            top = min(max(z, 0.0), STAND_MAX)
            key = (round(x, 4), round(y, 4))
            if top >= SUPPORT_MIN and key not in seen:
                seen.add(key)
                out.append(Box(f"stand {g.id}->{r.id}", "stand", (x, y, top / 2), (STAND_HALF, STAND_HALF, top / 2)))
    return out


def _at(b: Box, scene: Scene) -> str:
    o = next((o for o in scene.objects if o.id == b.owner), None)
    p = o.position if o is not None else b.centre
    return f"[{p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}]"


def _name(b: Box) -> str:
    if b.what in ("body", "stand", "base"):
        return b.owner if b.what != "base" else f"robot {b.owner}'s base"
    if b.what == "travel":
        return f"{b.owner}'s travel (its tray pulled open)"
    if b.what == "pedestal":
        return f"robot {b.owner}'s pedestal"
    return f"{b.owner}'s {b.what}"


def scene_problems(scene: Scene) -> list[str]:
    """Sentences naming what would be built overlapping (or inside a drawer's travel)."""
    boxes = [b for o in scene.objects for b in object_boxes(o, scene)]
    boxes += [b for r in scene.robots for b in robot_boxes(r)]
    boxes += stand_boxes(scene)
    out = []
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            if a.owner == b.owner:
                continue
            depth = penetration(a, b)
            if depth <= TOLERANCE:
                continue
            if "travel" in (a.what, b.what):
                t, other = (a, b) if a.what == "travel" else (b, a)
                out.append(f"{_name(other)} at {_at(other, scene)} is inside {t.owner}'s travel: its tray, "
                           f"pulled open, would push it (drawer at {_at(t, scene)})")
            else:
                out.append(f"{_name(a)} at {_at(a, scene)} overlaps {_name(b)} at {_at(b, scene)} "
                           f"by {depth * 100:.1f} cm: physics would push them apart")
    return out


def scene_check(scene: Scene) -> list:
    """`scene_problems` as `Problem`s naming the scene file (for validate and build)."""
    from osdag.errors import Problem

    where = str(scene.source) if scene.source else scene.name
    return [Problem(where, f"scene {scene.name}: {m}") for m in scene_problems(scene)]


def table_extent(scene: Scene) -> tuple[tuple[float, float], tuple[float, float]]:
    """The table's corners ((x0, y0), (x1, y1)): everything built on it, with
    `TABLE_MARGIN` to spare."""
    boxes = [b for o in scene.objects for b in object_boxes(o, scene)]
    boxes += [b for r in scene.robots for b in robot_boxes(r)] + stand_boxes(scene)
    pts = [c for b in boxes for c in b.corners()] or [(0.0, 0.0)]
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    m = TABLE_MARGIN
    return (min(xs) - m, min(ys) - m), (max(xs) + m, max(ys) + m)
