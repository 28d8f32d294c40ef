"""The physics world: a built SAPIEN scene and the questions the skills ask of it.

`PhysicsWorld` holds the bodies (`Body`, one per scene object), the arms
(`osdag.physics.arm.Arm`), the handoff stands, and the clock (control ticks of a few
physics steps). Its queries read poses and contacts only: where an object is, its yaw,
whether a cup lies on its side, a container's inside, whether an object is in one,
free spots to set something down, whether a drawer is open, which fingers touch what,
and which of the scene's goals the poses do not satisfy. Work zones (one robot at a
time over a shared container or stand) are kept here too. `osdag.physics.build` makes
one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from osdag.model import Scene
from osdag.core.zones import zone_names
from osdag.physics.geometry import quat_yaw
from osdag.shapes import CAB_HALF, DRAWER_CLOSED_AT, DRAWER_OPEN_AT, DRAWER_WALL, TRAY_HALF, TRAY_X, ON_TOP, Shape

if TYPE_CHECKING:
    from osdag.physics.arm import Arm

#: an object moving slower than this (m/s) is at rest
RESTING_SPEED = 0.05
#: an object is in a container when its bottom is at least this far below the rim (m)
RIM_MARGIN = 0.005
#: physics step (s) and how many steps one control tick spans: 125 Hz physics with the
#: TGS solver holds a friction grasp as well as 250 Hz did, at half the cost
TIMESTEP = 1.0 / 125.0
CONTROL_EVERY = 2


@dataclass
class Body:
    """One object of the scene in physics."""

    id: str
    kind: str
    spec: Shape
    entity: Any  # sapien.Entity (static or dynamic actor), None for a drawer
    dynamic: bool
    link: Any = None  # the drawer's tray link (PhysxArticulationLinkComponent)
    joint: Any = None  # the drawer's prismatic joint
    articulation: Any = None
    yaw: float = 0.0  # the object's yaw; a drawer's pull direction
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)  # a drawer's cabinet centre
    handle: tuple[float, float, float] = (0.0, 0.0, 0.0)  # grasp point, in the tray frame


class PhysicsWorld:
    """A SAPIEN scene built from an osdag Scene, plus what the skills need to know."""

    def __init__(self, scene: Scene, timestep: float = TIMESTEP, control_every: int = CONTROL_EVERY):
        self.scene = scene
        self.timestep = timestep
        self.control_every = control_every
        self.steps = 0
        self.bodies: dict[str, Body] = {}
        self.arms: dict[str, Arm] = {}
        self.stands: dict[tuple[str, str], tuple[float, float, float]] = {}
        #: a destination (container, handoff stand) → the robot working over it now
        self.zones: dict[str, str] = {}
        #: robot → seconds it has waited so far for a zone another robot held
        self.waited: dict[str, float] = {}
        #: robot → (when it last asked for a zone, when it last let one go), simulated s
        self.zone_times: dict[str, list[float]] = {}
        #: objects the current carry let go of at the release height (set down, not
        #: dropped from above): only those may be confirmed after a failed carry
        self.lowered: set[str] = set()
        self.sapien_scene = None
        self.render = False  # built with visual shapes (for cameras)
        #: objects a person holds (`osdag.physics.human`): parked out of the scene
        self.parked: dict[str, str] = {}
        #: set when a person's report moved something: settle before judging the goal
        self.settle_after = False
        #: the table top and the pedestals, as `footprint.Box`es (set by `build`)
        self.table_box = None
        self.fixed_boxes: list = []
        #: robot → the arm joints' waypoints of the motion it follows now (committed:
        #: other arms' moves wait until it is out of their way, `motion.in_the_way`)
        self.sweeps: dict[str, list] = {}
        #: robot → the robot it waits for now (two arms never wait for each other)
        self.waiting_for: dict[str, str] = {}
        #: robots with a task running now (set by the executor): an arm not among
        #: them that stands in another's way is moved aside (`share.make_way`)
        self.busy: set[str] = set()
        #: robot being moved aside → the robot moving it (its own next task waits)
        self.aside: dict[str, str] = {}
        #: robot → what its hand carries, as the planner sees it (`skills.held_sphere`:
        #: offset from the grasp frame, radius), from a pick's lift to the release: the
        #: other arms keep clear of it as of the arm (`motion.sweep_spheres`, `move_scene`)
        self.carrying: dict[str, tuple] = {}
        #: robots waiting with no way round the other arms as they stand
        #: (`share.clear_path`): two such wait no longer, one of them retreats
        self.no_way: set[str] = set()
        #: how the arms' moves were found (`osdag.physics.motion`)
        from osdag.physics.motion import MotionStats

        self.motion = MotionStats()
        #: object → grasp candidates that failed on it (not by an injected fault): a
        #: retry takes the next candidate (`osdag.physics.grasps`)
        self.failed_grasps: dict[str, set[str]] = {}

    @property
    def now(self) -> float:
        return round(self.steps * self.timestep, 9)

    @property
    def tick(self) -> float:
        return self.timestep * self.control_every

    def step(self) -> None:
        """One control tick: `control_every` physics steps."""
        s = self.sapien_scene
        arms = list(self.arms.values())
        for _ in range(self.control_every):
            for a in arms:  # each arm's controller holds its links up against gravity
                a.compensate()
            s.step()
        self.steps += self.control_every

    def _zone_name(self, x: float, y: float) -> str:
        """One work zone per group of stands closer than `core.zones.STAND_CLUSTER` to one another
        (two arms working over two stands 40 cm apart meet in between), named by the
        group's first stand."""
        me = (round(x, 3), round(y, 3))
        pts = {(round(sx, 3), round(sy, 3)) for sx, sy, _t in self.stands.values()}
        if getattr(self, "_stand_names", (None, None))[0] != pts:  # the stands are built once
            self._stand_names = (pts, zone_names(pts))
        names = self._stand_names[1]
        return names[me] if me in names else zone_names(pts | {me})[me]

    def stand_zone(self, giver: str, receiver: str) -> str:
        """The work zone of a handoff point: one name per physical stand (or group of
        stands close together), whichever way the object goes, so two arms never work
        over one stand at once."""
        x, y, _top = self.stands.get((giver, receiver), self.scene.handoff_point(giver, receiver))
        return self._zone_name(x, y)

    def zone_at(self, p, radius: float = 0.20):
        """The handoff stand zone that point `p` lies over (within `radius`), or None."""
        for (x, y, _top) in self.stands.values():
            if math.hypot(float(p[0]) - x, float(p[1]) - y) <= radius:
                return self._zone_name(x, y)
        return None

    def zones_near(self, p, radius: float = 0.20, fallen_radius: float = 0.35) -> list[str]:
        """The handoff stand zones a pick at `p` works in (sorted, to be taken in order):
        the stand it lies on (within `radius`), and, for an object lying on the table
        well below a stand's top (one that fell off it), every stand within
        `fallen_radius` — the middle between two stands is where the arms meet."""
        out = set()
        for (x, y, top) in self.stands.values():
            d = math.hypot(float(p[0]) - x, float(p[1]) - y)
            if d <= radius or (d <= fallen_radius and float(p[2]) < top - 0.05):
                out.add(self._zone_name(x, y))
        return sorted(out)

    # -- geometry ---------------------------------------------------------------------

    def position(self, oid: str):
        """Where an object is now (a drawer: its tray's centre)."""
        import numpy as np

        b = self.bodies[oid]
        if b.link is not None:
            return np.asarray(b.link.entity.pose.p)
        return np.asarray(b.entity.pose.p)

    def object_yaw(self, oid: str) -> float:
        b = self.bodies[oid]
        if b.entity is None:
            return b.yaw
        return quat_yaw(b.entity.pose.q)

    def lying_axis(self, oid: str):
        """The horizontal direction (yaw) of an upright-built cylinder's axis when it
        has fallen over onto its side; None while it stands (or for other shapes)."""
        b = self.bodies[oid]
        if b.entity is None or b.spec.shape != "cylinder":
            return None
        w, x, y, z = (float(v) for v in b.entity.pose.q)
        # the body's z axis in the world (third column of the rotation matrix)
        ax, ay, az = 2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)
        if abs(az) > 0.5:
            return None
        return math.atan2(ay, ax)

    def drawer_qpos(self, oid: str) -> float:
        b = self.bodies[oid]
        return float(b.articulation.get_qpos()[0])

    def handle_position(self, oid: str):
        """The drawer handle's grasp point, in the world."""
        import numpy as np
        import sapien

        b = self.bodies[oid]
        return np.asarray((b.link.entity.pose * sapien.Pose(list(b.handle))).p)

    def inner(self, cid: str):
        """(centre, yaw, inner half x, inner half y, floor z, rim z) of a container."""
        b = self.bodies[cid]
        p = self.position(cid)
        # rim − floor is `osdag.shapes.depth_of(kind)`, which the dry run reads (a test
        # keeps them equal)
        if b.kind == "drawer":
            w = DRAWER_WALL
            return (p, b.yaw, TRAY_HALF[0] - w, TRAY_HALF[1] - w,
                    p[2] - TRAY_HALF[2] + w, p[2] + TRAY_HALF[2])
        h = b.spec.half
        if b.spec.shape == "open_box":
            w = b.spec.wall
            return (p, self.object_yaw(cid), h[0] - w, h[1] - w, p[2] - h[2] + w, p[2] + h[2])
        # a plain object: "on" it
        return (p, self.object_yaw(cid), h[0], h[1], p[2] + h[2], p[2] + h[2] + ON_TOP)

    def is_in(self, oid: str, cid: str, slack: float = 0.01) -> bool:
        """Whether object `oid` lies in (or on) container/object `cid`, judged by poses."""
        p = self.position(oid)
        c, yaw, hx, hy, floor, rim = self.inner(cid)
        dx, dy = p[0] - c[0], p[1] - c[1]
        lx = math.cos(yaw) * dx + math.sin(yaw) * dy
        ly = -math.sin(yaw) * dx + math.cos(yaw) * dy
        return (
            abs(lx) <= hx + slack
            and abs(ly) <= hy + slack
            and floor - slack <= p[2] <= rim + 0.06
        )

    def speed(self, oid: str) -> float:
        """How fast an object moves now (m/s); 0 for static and articulated bodies."""
        import numpy as np
        import sapien

        b = self.bodies[oid]
        if b.entity is None or not b.dynamic:
            return 0.0
        rb = b.entity.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
        if rb is None or rb.kinematic:
            return 0.0
        return float(np.linalg.norm(rb.linear_velocity))

    def rests_in(self, oid: str, cid: str) -> bool:
        """Whether `oid` is *in* container `cid` as a goal means it: its centre inside the
        walls, its bottom below the rim (not balanced on it), and at rest. On a plain
        object (not a container): `is_in`, and at rest."""
        if self.speed(oid) > RESTING_SPEED:
            return False
        b = self.bodies[cid]
        if b.spec.shape != "open_box" and b.kind != "drawer":
            return self.is_in(oid, cid)
        p = self.position(oid)
        c, yaw, hx, hy, floor, rim = self.inner(cid)
        dx, dy = p[0] - c[0], p[1] - c[1]
        lx = math.cos(yaw) * dx + math.sin(yaw) * dy
        ly = -math.sin(yaw) * dx + math.cos(yaw) * dy
        low = min(self.bodies[oid].spec.half)  # the bottom, however the object lies
        return abs(lx) <= hx and abs(ly) <= hy and floor - 0.01 <= p[2] - low < rim - RIM_MARGIN

    def footprint(self, oid: str) -> float:
        """Radius of the circle an object covers on the floor of a container."""
        h = self.bodies[oid].spec.half
        return max(h[0], h[1])

    def free_spot(self, oid: str, cid: str, near=None) -> tuple[float, float]:
        return self.free_spots(oid, cid, near)[0]

    def free_spots(self, oid: str, cid: str, near=None) -> list[tuple[float, float]]:
        """Where in container `cid` to set `oid` down: clear of what lies there already.

        The points of a grid over the container's floor that keep `oid` clear of the
        walls and of the objects already in it, nearest the middle (leaning toward
        `near`, the robot's base, so that two arms keep to their own sides) first, then
        the others, most room first; in a drawer, only the part of the tray pulled out of
        the cabinet counts.
        """
        c, yaw, hx, hy, _floor, _rim = self.inner(cid)
        b = self.bodies[cid]
        if b.spec.shape != "open_box" and b.kind != "drawer":
            return [(float(c[0]), float(c[1]))]
        r = self.footprint(oid)
        ux, uy = max(hx - r - 0.005, 0.0), max(hy - r - 0.005, 0.0)
        lo_x = -ux
        if b.kind == "drawer":
            # tray-frame x of the cabinet's front, plus room for the hand
            q = self.drawer_qpos(cid)
            lo_x = max(lo_x, CAB_HALF[0] + 0.04 - (TRAY_X + q) + r)
        hi_x = max(ux, lo_x)
        mid_x = (lo_x + hi_x) / 2
        others = [
            (self.position(k), self.footprint(k))
            for k, ob in self.bodies.items()
            if k != oid and ob.dynamic and self.is_in(k, cid)
        ]
        cy, sy = math.cos(yaw), math.sin(yaw)
        scored = []
        n = 7
        for i in range(n):
            lx = lo_x + (hi_x - lo_x) * i / (n - 1)
            for j in range(n):
                ly = -uy + 2 * uy * j / (n - 1)
                wx, wy = c[0] + cy * lx - sy * ly, c[1] + sy * lx + cy * ly
                clear = min(
                    (math.hypot(wx - p[0], wy - p[1]) - pr - r for p, pr in others),
                    default=1.0,
                )
                mid = math.hypot(lx - mid_x, ly)
                if near is not None:
                    mid += 0.5 * math.hypot(wx - near[0], wy - near[1])
                key = (0, round(mid, 6)) if clear >= 0.01 else (1, -clear)
                scored.append((key, (float(wx), float(wy))))
        scored.sort()
        return [p for _k, p in scored]

    def is_open(self, oid: str) -> bool | None:
        b = self.bodies.get(oid)
        if b is None or b.kind != "drawer":
            return None
        q = self.drawer_qpos(oid)
        if q >= DRAWER_OPEN_AT:
            return True
        if q <= DRAWER_CLOSED_AT:
            return False
        return None  # half open: neither

    def contacts(self, a_names: set[str], b_name: str) -> int:
        """How many of the bodies named `a_names` touch the body named `b_name`."""
        touching = set()
        for c in self.sapien_scene.get_contacts():
            n0, n1 = c.bodies[0].entity.name, c.bodies[1].entity.name
            if n1 == b_name and n0 in a_names:
                other = n0
            elif n0 == b_name and n1 in a_names:
                other = n1
            else:
                continue
            if any(pt.separation < 0.002 for pt in c.points):
                touching.add(other)
        return len(touching)

    def boxes(self, exclude=()) -> list:
        """What stands in the way of a hand or an arm now, as upright boxes
        (`osdag.physics.footprint.Box`): the table top, every container's floor and
        walls, a drawer's cabinet and tray (where its slide is now), the handoff
        stands, the pedestals and every object not in `exclude` (by its pose)."""
        from osdag.physics.footprint import Box
        from osdag.shapes import HANDLE_HALF, HANDLE_OUT, STAND_HALF

        out = []
        t = self.table_box
        if t is not None:
            out.append(t)

        def parts(owner, p, yaw, items):
            c, s_ = math.cos(yaw), math.sin(yaw)
            for what, (lx, ly, lz), half in items:
                out.append(Box(owner, what, (float(p[0]) + c * lx - s_ * ly, float(p[1]) + s_ * lx + c * ly,
                                             float(p[2]) + lz), half, yaw))
        for oid, b in self.bodies.items():
            if oid in exclude or oid in self.parked:
                continue
            if b.kind == "drawer":
                cab = b.articulation.links[0].entity.pose.p
                w = DRAWER_WALL
                cx, cy, cz = CAB_HALF
                parts(oid, cab, b.yaw, [
                    ("cabinet", (0, 0, -cz + w / 2), (cx, cy, w / 2)),
                    ("cabinet", (0, 0, cz - w / 2), (cx, cy, w / 2)),
                    ("cabinet", (-cx + w / 2, 0, 0), (w / 2, cy, cz)),
                    ("cabinet", (0, cy - w / 2, 0), (cx, w / 2, cz)),
                    ("cabinet", (0, -(cy - w / 2), 0), (cx, w / 2, cz))])
                tx, ty, tz = TRAY_HALF
                hx = tx + HANDLE_OUT
                top = b.handle[2] + 0.02
                parts(oid, self.position(oid), b.yaw, [
                    ("tray", (0, 0, -tz + w / 2), (tx, ty, w / 2)),
                    ("tray", (tx - w / 2, 0, 0), (w / 2, ty, tz)),
                    ("tray", (-(tx - w / 2), 0, 0), (w / 2, ty, tz)),
                    ("tray", (0, ty - w / 2, 0), (tx, w / 2, tz)),
                    ("tray", (0, -(ty - w / 2), 0), (tx, w / 2, tz)),
                    ("handle", (hx, 0, top / 2), (HANDLE_HALF, HANDLE_HALF, top / 2))])
                continue
            p = self.position(oid)
            h = b.spec.half
            if b.spec.shape == "open_box":
                w = b.spec.wall
                parts(oid, p, self.object_yaw(oid), [
                    ("floor", (0, 0, -h[2] + w / 2), (h[0], h[1], w / 2)),
                    ("wall", (h[0] - w / 2, 0, 0), (w / 2, h[1], h[2])),
                    ("wall", (-(h[0] - w / 2), 0, 0), (w / 2, h[1], h[2])),
                    ("wall", (0, h[1] - w / 2, 0), (h[0], w / 2, h[2])),
                    ("wall", (0, -(h[1] - w / 2), 0), (h[0], w / 2, h[2]))])
            else:
                r = max(h) if self.lying_axis(oid) is not None else None
                half = (r, r, h[0]) if r is not None else h
                out.append(Box(oid, "body", tuple(float(v) for v in p), half, self.object_yaw(oid)))
        for name, (x, y, top) in {f"stand {g}->{r}": v for (g, r), v in self.stands.items()}.items():
            if top > 0:
                out.append(Box(name, "stand", (x, y, top / 2), (STAND_HALF, STAND_HALF, top / 2)))
        out.extend(self.fixed_boxes)
        return out

    def touched_by(self, names: set[str]) -> list[str]:
        """The bodies (by entity name) that the bodies named `names` touch now."""
        out = set()
        for c in self.sapien_scene.get_contacts():
            n0, n1 = c.bodies[0].entity.name, c.bodies[1].entity.name
            if not any(pt.separation < 0.002 for pt in c.points):
                continue
            if n0 in names and n1 not in names:
                out.add(n1)
            elif n1 in names and n0 not in names:
                out.add(n0)
        return sorted(out)

    def goal_unmet(self) -> list[str]:
        """Sentences for each goal of the scene that the final poses do not satisfy."""
        out = []
        for g in self.scene.goal:
            if g.object not in self.bodies:
                out.append(f"{g.object} is not in the physics world")
                continue
            if g.inside is not None:
                if g.inside not in self.bodies:
                    out.append(f"{g.object} is not in {g.inside} ({g.inside} is not an object)")
                elif not self.rests_in(g.object, g.inside):
                    p = self.position(g.object)
                    out.append(
                        f"{g.object} is not in {g.inside} (it is at "
                        f"[{p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}])"
                    )
            for k, v in (g.state or {}).items():
                if k == "open":
                    have = self.is_open(g.object)
                    if have is None and self.bodies[g.object].kind == "drawer":
                        out.append(f"{g.object} is half open ({self.drawer_qpos(g.object):.3f} m)")
                    elif have != v:
                        out.append(f"{g.object}: open is {have!r}, goal {v!r}")
        return out
