"""The physics world: an osdag `Scene` built in SAPIEN 3, physics only.

`build(scene)` makes one `PhysicsWorld`: a ground plane; every object by its kind (a
cube is a 4 cm box, a bowl a thin base with four low walls, a box a bigger open box,
an apple a sphere, a banana a capsule, a cup a cylinder, a drawer an articulation —
a fixed cabinet and a tray on a prismatic joint with a handle bar); a support pad under
everything that stands above the floor; a small stand at every handoff point that is
above the floor; and the robot arms from their manifest's URDF (`Robot.model`), the
Franka Panda shipped in the `pybullet` wheel when none is given. Nothing is rendered:
the URDF's `<visual>` tags are stripped, because SAPIEN needs a render device for them.

Conventions (the scene file gives one point per object):
* an object's `position` is its centre; when that puts its bottom at or below the floor
  (e.g. a cube at z = 0), it rests on the floor; otherwise a support pad is built under
  it, up to its bottom;
* a drawer's `position` is its cabinet's centre on the floor plane; the tray pulls
  out toward the nearest robot that declares `open`;
* a robot's `base` is the foot of its arm, turned to face its work (its back points
  into the widest empty angle between the points it can reach).

sapien is imported inside `build`, never at import time.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from osdag.model import Robot, Scene, SceneObject, distance

#: physics step (s) and how many steps one control tick spans: 125 Hz physics with the
#: TGS solver holds a friction grasp as well as 250 Hz did, at half the cost
TIMESTEP = 1.0 / 125.0
CONTROL_EVERY = 2

#: PhysX solver iterations (position, velocity): the arms are driven by stiff joint
#: drives and need few; the objects, held by friction between two pads, a few more.
#: (PhysX's default, 10/1 for everything, costs 60% more for the same outcomes.)
ARM_SOLVER = (4, 1)
OBJECT_SOLVER = (6, 1)
#: angular damping of the objects (1/s), standing in for rolling friction
ROLL_DAMPING = 3.0
#: links of a robot model whose collision shapes are dropped (none by default: the
#: Panda's convex meshes cost little, and every link can meet another arm)
NO_COLLISION_LINKS: tuple[str, ...] = ()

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

PANDA_HOME = (0.0, -0.3, 0.0, -2.2, 0.0, 2.0, math.pi / 4)

#: anything whose bottom is closer to the floor than this rests on the floor
SUPPORT_MIN = 0.012

#: handoff stands are no taller than this, so both arms reach their top
STAND_MAX = 0.30
STAND_HALF = 0.045
#: handoff stands closer than this (m) share one work zone
STAND_CLUSTER = 0.5


def default_arm_urdf() -> Path:
    """The Franka Panda URDF (with meshes) shipped in the pybullet wheel."""
    try:
        import pybullet_data
    except ImportError as e:  # pragma: no cover - the extra installs it
        raise RuntimeError(
            "the default arm model needs the pybullet wheel (pip install 'osdag[sapien]')"
        ) from e
    return Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf"


_STRIPPED: dict[str, str] = {}


def strip_visuals(urdf: Path, no_collision: tuple[str, ...] = (), keep_visuals: bool = False) -> str:
    """A copy of `urdf` without `<visual>` tags (kept with `keep_visuals`, for a world
    that renders), without the `<collision>` tags of the links named in `no_collision`,
    with absolute mesh paths (cached)."""
    path = str(Path(urdf).resolve())
    key = path + "|" + ",".join(no_collision) + ("|visual" if keep_visuals else "")
    if key in _STRIPPED and os.path.exists(_STRIPPED[key]):
        return _STRIPPED[key]
    from xml.etree import ElementTree as ET

    tree = ET.parse(path)
    root = tree.getroot()
    here = os.path.dirname(path)
    for link in root.iter("link"):
        for v in [] if keep_visuals else list(link.findall("visual")):
            link.remove(v)
        if link.get("name") in no_collision:
            for v in list(link.findall("collision")):
                link.remove(v)
    for m in root.iter("mesh"):
        fn = m.get("filename", "")
        if fn.startswith("package://"):
            fn = fn[len("package://") :]
        if not os.path.isabs(fn):
            cand = os.path.join(here, fn)
            d = here
            while not os.path.exists(cand) and d != os.path.dirname(d):
                d = os.path.dirname(d)
                cand = os.path.join(d, fn)
            fn = cand
        m.set("filename", fn)
    fd, out = tempfile.mkstemp(prefix="osdag-", suffix=".urdf")
    with os.fdopen(fd, "wb") as f:
        tree.write(f)
    _STRIPPED[key] = out
    return out


# -- small rotation helpers (quaternions are w, x, y, z, as SAPIEN's) ------------------


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def yaw_quat(yaw: float):
    return (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def down_quat(yaw: float):
    """A gripper pointing straight down whose fingers close along direction `yaw`."""
    # grasp frame: z = approach, y = closing direction; Rx(pi) points z down, then yaw
    # turns y; y of Rz(yaw)·Rx(pi) is (-sin yaw, cos yaw, 0)·(-1) -> offset by pi/2
    return qmul(yaw_quat(yaw - math.pi / 2), (0.0, 1.0, 0.0, 0.0))


def grasp_quat(yaw: float, tilt: float = 0.0):
    """`down_quat(yaw)` tilted by `tilt` rad about the fingers' closing direction (the
    approach leans in the plane across it: a reach close to the arm's base)."""
    if not tilt:
        return down_quat(yaw)
    return qmul(down_quat(yaw), (math.cos(tilt / 2), 0.0, math.sin(tilt / 2), 0.0))


def quat_yaw(q) -> float:
    w, x, y, z = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def facing_yaw(base, points) -> float:
    """The yaw that turns an arm's back into the widest empty angle between `points`.

    >>> round(facing_yaw((0, 0, 0), [(1, 0, 0)]), 6)
    0.0
    >>> round(facing_yaw((0, 0, 0), [(1, 0, 0), (0, 1, 0)]), 4)  # between the two
    0.7854
    """
    angs = sorted(
        math.atan2(p[1] - base[1], p[0] - base[0])
        for p in points
        if math.hypot(p[0] - base[0], p[1] - base[1]) > 1e-6
    )
    if not angs:
        return 0.0
    if len(angs) == 1:
        return angs[0]
    best, back = -1.0, 0.0
    for i, a in enumerate(angs):
        b = angs[(i + 1) % len(angs)] + (2 * math.pi if i == len(angs) - 1 else 0.0)
        if b - a > best:
            best, back = b - a, (a + b) / 2
    y = back + math.pi
    return math.atan2(math.sin(y), math.cos(y))


# -- the world ------------------------------------------------------------------------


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


class Arm:
    """One robot arm: its articulation, IK model and drives."""

    def __init__(self, world: "PhysicsWorld", robot: Robot, articulation, yaw: float):
        import numpy as np
        import sapien

        self.robot = robot
        self.id = robot.id
        self.art = articulation
        self.yaw = yaw
        self.base_pose = sapien.Pose(list(robot.base), list(yaw_quat(yaw)))
        self.base_inv = self.base_pose.inv()
        art = articulation
        art.set_root_pose(self.base_pose)
        joints = art.get_active_joints()
        self.fingers = [j for j in joints if "finger" in j.name or "gripper" in j.name]
        self.arm = [j for j in joints if j not in self.fingers]
        names = [ln.name for ln in art.links]
        ee = next(
            (n for n in ("panda_grasptarget", "tcp", "grasptarget", "ee_link") if n in names),
            names[-1],
        )
        self.ee_link = art.links[names.index(ee)]
        self.ee_index = names.index(ee)
        self.finger_links = [
            ln for ln in art.links if "finger" in ln.name or "gripper" in ln.name
        ]
        self.finger_names = {ln.entity.name for ln in self.finger_links}
        self.link_names = {ln.entity.name for ln in art.links}
        for ln in art.links:
            ln.disable_gravity = True  # gravity compensation, as a real arm's controller
        for j in self.arm:
            j.set_drive_properties(8000.0, 600.0, 500.0)
        self.finger_open = [float(j.limit[0][1]) for j in self.fingers]
        for j in self.fingers:
            j.set_drive_properties(1500.0, 80.0, 40.0)
        self.pin = art.create_pinocchio_model()
        self.n_arm = len(self.arm)
        self.mask = [1 if j in self.arm else 0 for j in joints]
        self.arm_idx = [joints.index(j) for j in self.arm]
        self.finger_idx = [joints.index(j) for j in self.fingers]
        home = list(PANDA_HOME[: self.n_arm]) + [0.0] * max(0, self.n_arm - len(PANDA_HOME))
        q = np.zeros(len(joints))
        for k, i in enumerate(self.arm_idx):
            lo, hi = joints[i].limit[0]
            q[i] = min(max(home[k], lo), hi)
        for k, i in enumerate(self.finger_idx):
            q[i] = self.finger_open[k]
        self.home = q
        # out of the way of another arm (after a handoff): folded back over the base
        self.tucked = q.copy()
        if self.n_arm == 7:
            for k, v in enumerate((0.0, -0.9, 0.0, -2.8, 0.0, 1.9, math.pi / 4)):
                if k:
                    self.tucked[self.arm_idx[k]] = v
        # IK starting points besides the current pose: elbow up, reaching near and far
        self.seed_poses = [tuple(home)] if self.n_arm != 7 else [
            PANDA_HOME,
            (0.0, 0.0, 0.0, -2.6, 0.0, 2.6, math.pi / 4),
            (0.0, 0.4, 0.0, -1.8, 0.0, 2.2, math.pi / 4),
            (0.0, -0.6, 0.0, -2.7, 0.0, 2.1, math.pi / 4),
            (0.0, 0.8, 0.0, -1.2, 0.0, 2.0, math.pi / 4),
        ]
        art.set_qpos(q)
        self.target = q.copy()
        self.set_arm_target(q[self.arm_idx], None)
        self.set_gripper(1.0)

    # -- state ----------------------------------------------------------------------

    def qpos(self):
        return self.art.get_qpos()

    def ee_position(self):
        return self.ee_link.entity.pose.p

    def finger_gap(self) -> float:
        q = self.art.get_qpos()
        return float(sum(q[i] for i in self.finger_idx))

    # -- commands -------------------------------------------------------------------

    def set_arm_target(self, q_arm, qd_arm) -> None:
        for k, j in enumerate(self.arm):
            j.set_drive_target(float(q_arm[k]))
            j.set_drive_velocity_target(0.0 if qd_arm is None else float(qd_arm[k]))
            self.target[self.arm_idx[k]] = q_arm[k]

    def set_gripper(self, fraction: float) -> None:
        """1.0 = open wide, 0.0 = closed (squeezes whatever is between the fingers)."""
        for k, j in enumerate(self.fingers):
            j.set_drive_target(self.finger_open[k] * fraction)

    def ik(self, position, yaw: float, seed=None, flip: bool = True, tilt: float = 0.0):
        """Joint positions putting the grasp frame at `position`, pointing down; or None.

        The gripper is symmetric, so yaw + pi is tried too (`flip`); of the solutions
        found, the one nearest the current joint positions wins.
        """
        import numpy as np
        import sapien

        joints = self.art.get_active_joints()
        lims = [joints[i].limit[0] for i in self.arm_idx]
        cur = self.art.get_qpos()
        seeds = []
        if seed is not None:
            seeds.append(np.asarray(seed, dtype=float))
        seeds.append(cur)
        local = (self.base_inv * sapien.Pose(list(map(float, position)))).p
        q1 = math.atan2(local[1], local[0])
        for extra in self.seed_poses:
            h = self.home.copy()
            for k, v in enumerate(extra):
                h[self.arm_idx[k]] = v
            h[self.arm_idx[0]] = q1
            seeds.append(h)
        best, best_d = None, float("inf")
        for y in ((yaw, yaw + math.pi) if flip else (yaw,)):
            target = self.base_inv * sapien.Pose(list(map(float, position)), list(grasp_quat(y, tilt)))
            for s in seeds:
                q, ok, _err = self.pin.compute_inverse_kinematics(
                    self.ee_index, target, initial_qpos=s, active_qmask=self.mask,
                    max_iterations=400,
                )
                if not ok:
                    continue
                q = np.asarray(q)
                if not all(lo - 1e-3 <= q[i] <= hi + 1e-3 for i, (lo, hi) in zip(self.arm_idx, lims)):
                    continue
                ref = seeds[0]
                d = float(np.max(np.abs((q - ref)[self.arm_idx])))
                if d < best_d:
                    best, best_d = q, d
                break  # the first seed that works for this yaw
            if best is not None and seed is not None:
                break  # a line keeps its yaw
        return best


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
        self.sapien_scene = None
        self.render = False  # built with visual shapes (for cameras)
        #: objects a person holds (`osdag.physics.human`): parked out of the scene
        self.parked: dict[str, str] = {}
        #: set when a person's report moved something: settle before judging the goal
        self.settle_after = False

    @property
    def now(self) -> float:
        return round(self.steps * self.timestep, 9)

    @property
    def tick(self) -> float:
        return self.timestep * self.control_every

    def step(self) -> None:
        """One control tick: `control_every` physics steps."""
        s = self.sapien_scene
        for _ in range(self.control_every):
            s.step()
        self.steps += self.control_every

    def _zone_name(self, x: float, y: float) -> str:
        """One work zone per group of stands closer than `STAND_CLUSTER` to one another
        (two arms working over two stands 40 cm apart meet in between), named by the
        group's first stand."""
        pts = sorted({(round(sx, 3), round(sy, 3)) for sx, sy, _t in self.stands.values()})
        group = {(round(x, 3), round(y, 3))}
        grew = True
        while grew:
            grew = False
            for q in pts:
                if q not in group and any(math.hypot(q[0] - g[0], q[1] - g[1]) < STAND_CLUSTER for g in group):
                    group.add(q)
                    grew = True
        gx, gy = min(group)
        return f"stand@{gx:.3f},{gy:.3f}"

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
        if b.kind == "drawer":
            w = 0.01
            return (p, b.yaw, TRAY_HALF[0] - w, TRAY_HALF[1] - w,
                    p[2] - TRAY_HALF[2] + w, p[2] + TRAY_HALF[2])
        h = b.spec.half
        if b.spec.shape == "open_box":
            w = b.spec.wall
            return (p, self.object_yaw(cid), h[0] - w, h[1] - w, p[2] - h[2] + w, p[2] + h[2])
        # a plain object: "on" it
        return (p, self.object_yaw(cid), h[0], h[1], p[2] + h[2], p[2] + h[2] + 0.05)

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
                elif not self.is_in(g.object, g.inside):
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


_RENDER: list[bool] = []

#: object colours (RGBA) by the scene's colour names; anything else is light grey
COLORS = {
    "red": (0.85, 0.12, 0.10), "green": (0.15, 0.65, 0.20), "blue": (0.12, 0.30, 0.85),
    "yellow": (0.95, 0.82, 0.10), "orange": (0.95, 0.50, 0.08), "purple": (0.55, 0.20, 0.70),
    "white": (0.92, 0.92, 0.92), "black": (0.08, 0.08, 0.08), "brown": (0.50, 0.32, 0.16),
    "pink": (0.95, 0.55, 0.70), "grey": (0.55, 0.55, 0.55), "gray": (0.55, 0.55, 0.55),
}
#: colours of what has no colour in the scene, by kind
KIND_COLORS = {"apple": (0.80, 0.10, 0.10), "banana": (0.95, 0.85, 0.20), "cup": (0.90, 0.90, 0.95),
               "drawer": (0.55, 0.38, 0.22), "support": (0.62, 0.58, 0.52), "stand": (0.45, 0.45, 0.50)}


def render_available() -> bool:
    """Whether SAPIEN can render here (a GPU, or Mesa lavapipe). Probed once per process
    in a child process, so that a driver that crashes cannot take this one down;
    `OSDAG_RENDER=0` says no without probing."""
    if _RENDER:
        return _RENDER[0]
    ok = False
    if os.environ.get("OSDAG_RENDER", "1") != "0":
        import subprocess
        import sys

        code = ("import sapien; sapien.set_log_level('off'); r = sapien.render.RenderSystem(); "
                "print('render-ok', r.device.name if hasattr(r, 'device') else '')")
        try:
            p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
            ok = p.returncode == 0 and "render-ok" in p.stdout
        except (OSError, subprocess.SubprocessError):
            ok = False
    _RENDER.append(ok)
    return ok


def _material(rgb):
    import sapien

    return sapien.render.RenderMaterial(base_color=[*rgb, 1.0], roughness=0.6, metallic=0.0)


def _support(scene, builder_of, top: float, x: float, y: float, hx: float, hy: float, name: str,
             visual=None):
    """A static pad from the floor up to `top` under (x, y)."""
    import sapien

    if top < SUPPORT_MIN:
        return None
    b = builder_of()
    b.add_box_collision(half_size=[hx, hy, top / 2])
    if visual is not None:
        b.add_box_visual(half_size=[hx, hy, top / 2], material=_material(visual))
    e = b.build_static(name=name)
    e.set_pose(sapien.Pose([x, y, top / 2]))
    return e


def _work_points(scene: Scene, robot: Robot) -> list:
    pts = [o.position for o in scene.objects if robot.reaches(o.position)]
    for other in scene.robots:
        if other.id != robot.id:
            for a, b in ((robot.id, other.id), (other.id, robot.id)):
                p = scene.handoff_point(a, b)
                if robot.reaches(p):
                    pts.append(p)
    return pts


def build(scene: Scene, *, timestep: float = TIMESTEP, control_every: int = CONTROL_EVERY,
          render: bool = False) -> PhysicsWorld:
    """Build the physics world of `scene`; with `render` (only where `render_available()`)
    also its visual shapes — objects in the scene's colours, the arms' URDF meshes — and
    lights, for cameras. Visual shapes have no physical effect: the same run either way."""
    import sapien

    sapien.set_log_level("error")
    w = PhysicsWorld(scene, timestep, control_every)
    systems = [sapien.physx.PhysxCpuSystem()]
    if render:
        systems.append(sapien.render.RenderSystem())
    s = sapien.Scene(systems)
    s.set_timestep(timestep)
    w.render = render
    if render:
        s.add_ground(0, render=True, render_material=_material((0.40, 0.34, 0.28)))
        s.set_ambient_light([0.45, 0.45, 0.45])
        s.add_directional_light([0.4, 0.3, -1.0], [0.75, 0.75, 0.72], shadow=True)
        s.add_point_light([0.0, 0.0, 1.6], [0.6, 0.6, 0.6])
    else:
        s.add_ground(0, render=False)
    vis = (lambda rgb: rgb) if render else (lambda rgb: None)  # noqa: E731
    w.sapien_scene = s
    grip_mat = sapien.physx.PhysxMaterial(1.5, 1.5, 0.0)
    ab = s.create_actor_builder

    for o in scene.objects:
        if o.kind == "drawer":
            w.bodies[o.id] = _drawer(w, s, o, scene)
            continue
        spec = SHAPES.get(o.kind, DEFAULT_SHAPE)
        x, y, z = o.position
        hz = spec.half[2]
        cz = max(z, hz)
        bottom = cz - hz
        if bottom < SUPPORT_MIN:
            cz, bottom = hz, 0.0
        _support(s, ab, bottom, x, y, spec.half[0] + 0.04, spec.half[1] + 0.04, f"support:{o.id}",
                 vis(KIND_COLORS["support"]))
        b = ab()
        rgb = COLORS.get((o.color or "").lower(), KIND_COLORS.get(o.kind, (0.75, 0.75, 0.75)))
        mat = _material(rgb) if render else None
        if spec.shape == "open_box":
            hx, hy, _ = spec.half
            t = spec.wall
            parts = [(sapien.Pose([0, 0, -hz + t / 2]), [hx, hy, t / 2])]
            for sx in (-1, 1):
                parts.append((sapien.Pose([sx * (hx - t / 2), 0, 0]), [t / 2, hy, hz]))
            for sy in (-1, 1):
                parts.append((sapien.Pose([0, sy * (hy - t / 2), 0]), [hx - t, t / 2, hz]))
            for pose, half in parts:
                b.add_box_collision(pose, half)
                if render:
                    b.add_box_visual(pose, half, material=mat)
            e = b.build_static(name=f"obj:{o.id}")
            dynamic = False
        else:
            upright = sapien.Pose([0, 0, 0], [math.cos(math.pi / 4), 0, math.sin(math.pi / 4), 0])
            if spec.shape == "box":
                b.add_box_collision(half_size=list(spec.half), material=grip_mat, density=500)
                if render:
                    b.add_box_visual(half_size=list(spec.half), material=mat)
            elif spec.shape == "sphere":
                b.add_sphere_collision(radius=spec.half[0], material=grip_mat, density=300)
                if render:
                    b.add_sphere_visual(radius=spec.half[0], material=mat)
            elif spec.shape == "capsule":
                r = spec.half[1]
                b.add_capsule_collision(radius=r, half_length=spec.half[0] - r, material=grip_mat,
                                        density=300)
                if render:
                    b.add_capsule_visual(radius=r, half_length=spec.half[0] - r, material=mat)
            elif spec.shape == "cylinder":
                # SAPIEN's cylinder axis is x: turn it upright
                b.add_cylinder_collision(
                    upright, radius=spec.half[0], half_length=spec.half[2], material=grip_mat, density=300,
                )
                if render:
                    b.add_cylinder_visual(upright, radius=spec.half[0], half_length=spec.half[2], material=mat)
            e = b.build(name=f"obj:{o.id}")
            rb = e.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
            if rb is not None:
                rb.set_solver_position_iterations(OBJECT_SOLVER[0])
                rb.set_solver_velocity_iterations(OBJECT_SOLVER[1])
                # rolling resistance, which PhysX lacks: a dropped apple or banana stops
                # near where it fell instead of rolling off the table
                rb.set_angular_damping(ROLL_DAMPING)
            dynamic = True
        e.set_pose(sapien.Pose([x, y, cz]))
        w.bodies[o.id] = Body(o.id, o.kind, spec, e, dynamic)

    # handoff stands
    for g in scene.robots:
        for r in scene.robots:
            if g.id == r.id:
                continue
            if not any(h.giver == g.id and h.receiver == r.id for h in scene.handoffs) and not (
                "handoff" in g.skills
            ):
                continue
            x, y, z = scene.handoff_point(g.id, r.id)
            top = min(max(z, 0.0), STAND_MAX)
            key = (round(x, 4), round(y, 4))
            if key not in {(round(p[0], 4), round(p[1], 4)) for p in w.stands.values()}:
                _support(s, ab, top, x, y, STAND_HALF, STAND_HALF, f"stand:{g.id}->{r.id}",
                         vis(KIND_COLORS["stand"]))
            w.stands[(g.id, r.id)] = (x, y, top if top > 0.003 else 0.0)

    loader = s.create_urdf_loader()
    loader.fix_root_link = True
    loader.set_material(1.5, 1.5, 0.0)
    for r in scene.robots:
        if r.kind == "human":
            continue
        path = Path(r.model) if r.model else default_arm_urdf()
        if r.base[2] > 0.003:
            _support(s, ab, r.base[2], r.base[0], r.base[1], 0.12, 0.12, f"pedestal:{r.id}",
                     vis(KIND_COLORS["stand"]))
        art = _load_arm(loader, r, path, keep_visuals=render)
        art.set_name(r.id)
        art.set_solver_position_iterations(ARM_SOLVER[0])
        art.set_solver_velocity_iterations(ARM_SOLVER[1])
        for ln in art.links:
            ln.entity.name = f"{r.id}:{ln.name}"
        yaw = facing_yaw(r.base, _work_points(scene, r))
        try:
            w.arms[r.id] = Arm(w, r, art, yaw)
        except Exception as e:  # noqa: BLE001 - a URDF that loads but is no usable arm
            raise _model_error(r, path, f"it is not a usable arm ({type(e).__name__}: {e})") from e
    # let everything settle onto its support
    for _ in range(10):
        w.step()
    w.steps = 0
    return w


def _model_error(r: Robot, path: Path, reason: str):
    """An OsdagError naming the robot manifest, the robot and why its model is unusable."""
    from osdag.errors import OsdagError, Problem

    where = str(r.source) if r.source else (r.manifest_name or None)
    return OsdagError(Problem(where, f"robot {r.id}: model {path}: {reason}"))


def _load_arm(loader, r: Robot, path: Path, *, keep_visuals: bool):
    """Load robot `r`'s URDF as one articulation, or raise an OsdagError saying why not
    (missing file, not XML, not loadable by SAPIEN, several or no articulations)."""
    from xml.etree.ElementTree import ParseError

    if not Path(path).is_file():
        raise _model_error(r, path, "no such file")
    try:
        art = loader.load(strip_visuals(path, () if r.model else NO_COLLISION_LINKS,
                                        keep_visuals=keep_visuals))
    except ParseError as e:
        raise _model_error(r, path, f"not a valid URDF (XML: {e})") from e
    except Exception as e:  # noqa: BLE001 - SAPIEN raises plain Exception / RuntimeError
        msg = " ".join(str(e).split()) or type(e).__name__  # one line
        raise _model_error(r, path, f"cannot be loaded: {msg}") from e
    if isinstance(art, (list, tuple)):
        art = art[0] if len(art) == 1 else None
    if art is None or not hasattr(art, "get_active_joints"):
        raise _model_error(r, path, "cannot be loaded: it holds no robot articulation")
    return art


def _drawer(w: PhysicsWorld, s, o: SceneObject, scene: Scene) -> Body:
    """A cabinet (fixed root) with a tray on a prismatic joint and a handle bar."""
    import sapien

    openers = [r for r in scene.robots if "open" in r.skills or "close" in r.skills] or list(
        scene.robots
    )
    hx0, hy0, hz0 = o.position  # the handle's grasp point
    if openers:  # the tray pulls out toward the robots that open it
        mx = sum(r.base[0] for r in openers) / len(openers)
        my = sum(r.base[1] for r in openers) / len(openers)
        if math.hypot(mx - hx0, my - hy0) < 1e-6:
            mx, my = openers[0].base[0], openers[0].base[1]
        yaw = math.atan2(my - hy0, mx - hx0)
    else:
        yaw = 0.0
    cx, cy, cz = CAB_HALF
    t = 0.01
    tz = TRAY_HALF[2]
    tray_z = -cz + t + tz + 0.002  # tray centre height in the cabinet frame
    top_rel = cz - tray_z + HANDLE_RISE  # handle top above the tray centre
    front = TRAY_X + TRAY_HALF[0] + HANDLE_OUT  # handle axis ahead of the cabinet centre
    x = hx0 - math.cos(yaw) * front
    y = hy0 - math.sin(yaw) * front
    zc = hz0 - (tray_z + top_rel - HANDLE_GRIP_BELOW)  # cabinet centre height
    bottom = zc - cz
    if bottom < SUPPORT_MIN:
        zc, bottom = cz, 0.0
    render = getattr(w, "render", False)
    _support(s, s.create_actor_builder, bottom, x, y, cx, cy, f"support:{o.id}",
             KIND_COLORS["support"] if render else None)
    mat = _material(KIND_COLORS["drawer"]) if render else None
    hmat = _material((0.25, 0.25, 0.28)) if render else None

    def box(link, pose, half, m=None):
        link.add_box_collision(pose, half)
        if render:
            link.add_box_visual(pose, half, material=m or mat)
    ab = s.create_articulation_builder()
    cab = ab.create_link_builder()
    cab.set_name(f"obj:{o.id}:cabinet")
    # bottom, top, back, left, right (front open)
    box(cab, sapien.Pose([0, 0, -cz + t / 2]), [cx, cy, t / 2])
    box(cab, sapien.Pose([0, 0, cz - t / 2]), [cx, cy, t / 2])
    box(cab, sapien.Pose([-cx + t / 2, 0, 0]), [t / 2, cy, cz])
    for sy in (-1, 1):
        box(cab, sapien.Pose([0, sy * (cy - t / 2), 0]), [cx, t / 2, cz])
    tray = ab.create_link_builder(cab)
    tray.set_name(f"obj:{o.id}")
    tx, ty, _ = TRAY_HALF
    box(tray, sapien.Pose([0, 0, -tz + t / 2]), [tx, ty, t / 2])
    for sx in (-1, 1):
        box(tray, sapien.Pose([sx * (tx - t / 2), 0, 0]), [t / 2, ty, tz])
    for sy in (-1, 1):
        box(tray, sapien.Pose([0, sy * (ty - t / 2), 0]), [tx - t, t / 2, tz])
    # the handle: an upright bar in front of the tray, on an arm; its top stands above
    # the cabinet so that a hand coming from above clears it
    hx = tx + HANDLE_OUT
    box(tray, sapien.Pose([hx, 0, top_rel / 2]), [HANDLE_HALF, HANDLE_HALF, top_rel / 2], hmat)
    box(tray, sapien.Pose([tx + HANDLE_OUT / 2, 0, 0.0]), [HANDLE_OUT / 2, HANDLE_HALF, HANDLE_HALF], hmat)
    tray.set_joint_name(f"{o.id}:slide")
    tray.set_joint_properties(
        "prismatic",
        limits=[[0.0, TRAY_TRAVEL]],
        pose_in_parent=sapien.Pose([TRAY_X, 0, tray_z]),
        pose_in_child=sapien.Pose(),
        friction=0.0,
        damping=5.0,
    )
    ab.set_initial_pose(sapien.Pose([x, y, zc], list(yaw_quat(yaw))))
    art = ab.build(fix_root_link=True)
    art.set_name(o.id)
    q0 = DRAWER_OPEN_TO if o.state.get("open") else 0.0
    art.set_qpos([q0])
    joint = art.get_active_joints()[0]
    tray_link = art.links[1]
    return Body(o.id, "drawer", DEFAULT_SHAPE, None, False, link=tray_link, joint=joint,
                articulation=art, yaw=yaw, origin=(x, y, zc),
                handle=(hx, 0.0, top_rel - HANDLE_GRIP_BELOW))
