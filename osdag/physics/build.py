"""Building the physics world: an osdag `Scene` made into one SAPIEN 3 world.

`build(scene)` makes a `PhysicsWorld`: a table (its top at z = 0, reaching
`TABLE_MARGIN` beyond everything on it; the floor 72 cm below); every object by its kind, one
builder per shape in `SHAPE_BUILDERS` (and a drawer by `_drawer`: a fixed cabinet with
a tray on a prismatic joint and a handle bar); a support pad under everything that
stands above the floor; a small stand at every handoff point above the floor; and the
robot arms from their manifest's URDF (`Robot.model`), the Franka Panda shipped in the
`pybullet` wheel when none is given. Nothing is rendered unless asked (`render=True`,
where `render_available()`): the URDF's `<visual>` tags are stripped, because SAPIEN
needs a render device for them.

Conventions (the scene file gives one point per object):
* an object's `position` is its centre; when that puts its bottom at or below the floor
  (e.g. a cube at z = 0), it rests on the floor; otherwise a support pad is built under
  it, up to its bottom;
* a drawer's `position` is its handle's grasp point; the tray pulls out toward the
  robots that declare `open` (or `close`);
* a robot's `base` is the foot of its arm, turned to face its work (its back points
  into the widest empty angle between the points it can reach).

sapien is imported inside `build`, never at import time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from osdag.model import Robot, Scene, SceneObject
from . import colors
from osdag.physics.arm import Arm
from osdag.physics.footprint import Box, drawer_frame, object_centre, robot_boxes, table_extent
from osdag.core.world import facing_yaw, work_points
from osdag.physics.geometry import yaw_quat
from osdag.shapes import (
    CAB_HALF, DEFAULT_SHAPE, DRAWER_OPEN_TO, DRAWER_WALL, HANDLE_GRIP_BELOW, HANDLE_HALF, HANDLE_OUT,
    PEDESTAL_HALF, STAND_HALF, STAND_MAX, SUPPORT_MARGIN, SUPPORT_MIN, TRAY_HALF, TRAY_TRAVEL,
    TRAY_X, Shape, shape_of,
)
from osdag.physics.urdf import default_arm_urdf, joint_limits, load_arm, model_error
from osdag.physics.world import CONTROL_EVERY, TIMESTEP, Body, PhysicsWorld

#: PhysX solver iterations (position, velocity): the arms are driven by stiff joint
#: drives and need few; the objects, held by friction between two pads, a few more.
#: (PhysX's default, 10/1 for everything, costs 60% more for the same outcomes.)
ARM_SOLVER = (4, 1)
OBJECT_SOLVER = (6, 1)
#: angular damping of the objects (1/s), standing in for rolling friction
ROLL_DAMPING = 3.0
#: friction (static, dynamic) and restitution of what a hand grips: objects, fingers
GRIP_FRICTION = (1.5, 1.5, 0.0)
#: densities (kg/m³): a cube; the other pickable things
BOX_DENSITY = 500
DENSITY = 300
#: settle steps after building, before the clock starts
SETTLE_TICKS = 10
#: the table: its height above the floor, top thickness, leg half width (m)
TABLE_HEIGHT = 0.72
TABLE_TOP = 0.04
TABLE_LEG = 0.03


@dataclass
class _Builder:
    """What every object builder needs: the SAPIEN scene, and how to colour things."""

    scene: Any  # sapien.Scene
    render: bool
    grip: Any  # sapien.physx.PhysxMaterial of pickable things
    world: Any = None  # the PhysicsWorld being built

    def actor(self):
        return self.scene.create_actor_builder()

    def material(self, rgb):
        from osdag.physics.render import material

        return material(rgb) if self.render else None

    def support(self, top: float, x: float, y: float, hx: float, hy: float, name: str, kind: str):
        """A static pad from the floor up to `top` under (x, y); None below `SUPPORT_MIN`."""
        import sapien

        if top < SUPPORT_MIN:
            return None
        b = self.actor()
        b.add_box_collision(half_size=[hx, hy, top / 2])
        if self.render:
            b.add_box_visual(half_size=[hx, hy, top / 2], material=self.material(colors.KIND_COLORS[kind]))
        e = b.build_static(name=name)
        e.set_pose(sapien.Pose([x, y, top / 2]))
        return e


# -- one builder per shape: add its collision (and visual) shapes to an actor builder ---


def _box(ctx: _Builder, b, spec: Shape, mat) -> None:
    b.add_box_collision(half_size=list(spec.half), material=ctx.grip, density=BOX_DENSITY)
    if mat is not None:
        b.add_box_visual(half_size=list(spec.half), material=mat)


def _sphere(ctx: _Builder, b, spec: Shape, mat) -> None:
    b.add_sphere_collision(radius=spec.half[0], material=ctx.grip, density=DENSITY)
    if mat is not None:
        b.add_sphere_visual(radius=spec.half[0], material=mat)


def _capsule(ctx: _Builder, b, spec: Shape, mat) -> None:
    r = spec.half[1]
    b.add_capsule_collision(radius=r, half_length=spec.half[0] - r, material=ctx.grip, density=DENSITY)
    if mat is not None:
        b.add_capsule_visual(radius=r, half_length=spec.half[0] - r, material=mat)


#: sides of the prism that stands in for a cylinder's collision shape
PRISM_SIDES = 24
_PRISMS: dict[tuple[float, float], str] = {}


def prism_obj(radius: float, half_z: float, sides: int = PRISM_SIDES) -> str:
    """An OBJ file (cached) of an upright prism of `sides` sides around a cylinder:
    PhysX's own cylinder, lying on its side on a box (the table), rolls away by itself
    (at a steady ~15 cm/s, damping or not); a convex mesh rests as on a plane."""
    import os
    import tempfile

    key = (round(radius, 6), round(half_z, 6))
    if key in _PRISMS and os.path.exists(_PRISMS[key]):
        return _PRISMS[key]
    lines = []
    for z in (-half_z, half_z):
        for k in range(sides):
            a = 2 * math.pi * k / sides
            lines.append(f"v {radius * math.cos(a):.6f} {radius * math.sin(a):.6f} {z:.6f}")
    bottom = " ".join(str(k + 1) for k in reversed(range(sides)))
    top = " ".join(str(sides + k + 1) for k in range(sides))
    lines += [f"f {bottom}", f"f {top}"]
    for k in range(sides):
        a, b2 = k + 1, (k + 1) % sides + 1
        lines.append(f"f {a} {b2} {b2 + sides} {a + sides}")
    fd, out = tempfile.mkstemp(prefix="osdag-prism-", suffix=".obj")
    with os.fdopen(fd, "w") as f:
        f.write("\n".join(lines) + "\n")
    _PRISMS[key] = out
    return out


def _cylinder(ctx: _Builder, b, spec: Shape, mat) -> None:
    import sapien

    b.add_convex_collision_from_file(prism_obj(spec.half[0], spec.half[2]), material=ctx.grip,
                                     density=DENSITY)
    # SAPIEN's cylinder axis is x: turn it upright
    upright = sapien.Pose([0, 0, 0], [math.cos(math.pi / 4), 0, math.sin(math.pi / 4), 0])
    if mat is not None:
        b.add_cylinder_visual(upright, radius=spec.half[0], half_length=spec.half[2], material=mat)


def _open_box(ctx: _Builder, b, spec: Shape, mat) -> None:
    """A container: a floor and four walls of thickness `spec.wall`, open at the top."""
    import sapien

    hx, hy, hz = spec.half
    t = spec.wall
    parts = [(sapien.Pose([0, 0, -hz + t / 2]), [hx, hy, t / 2])]
    for sx in (-1, 1):
        parts.append((sapien.Pose([sx * (hx - t / 2), 0, 0]), [t / 2, hy, hz]))
    for sy in (-1, 1):
        parts.append((sapien.Pose([0, sy * (hy - t / 2), 0]), [hx - t, t / 2, hz]))
    for pose, half in parts:
        b.add_box_collision(pose, half)
        if mat is not None:
            b.add_box_visual(pose, half, material=mat)


#: shape → (builder, static): containers are static, everything else is dynamic
SHAPE_BUILDERS: dict[str, tuple[Callable[[_Builder, Any, Shape, Any], None], bool]] = {
    "box": (_box, False),
    "sphere": (_sphere, False),
    "capsule": (_capsule, False),
    "cylinder": (_cylinder, False),
    "open_box": (_open_box, True),
}


def _object(ctx: _Builder, o: SceneObject, scene: Scene) -> Body:
    """One object of the scene, by its shape, on its support pad (if it stands above the floor)."""
    import sapien

    spec = shape_of(o.kind)
    x, y, cz, bottom = object_centre(o)
    ctx.support(bottom, x, y, spec.half[0] + SUPPORT_MARGIN, spec.half[1] + SUPPORT_MARGIN,
                f"support:{o.id}", "support")
    b = ctx.actor()
    add, static = SHAPE_BUILDERS[spec.shape]
    add(ctx, b, spec, ctx.material(colors.color_of(o.color, o.kind)))
    if static:
        e = b.build_static(name=f"obj:{o.id}")
    else:
        e = b.build(name=f"obj:{o.id}")
        rb = e.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
        if rb is not None:
            rb.set_solver_position_iterations(OBJECT_SOLVER[0])
            rb.set_solver_velocity_iterations(OBJECT_SOLVER[1])
            # rolling resistance, which PhysX lacks: a dropped apple or banana stops
            # near where it fell instead of rolling off the table
            rb.set_angular_damping(ROLL_DAMPING)
    e.set_pose(sapien.Pose([x, y, cz]))
    return Body(o.id, o.kind, spec, e, not static)


def _drawer(ctx: _Builder, o: SceneObject, scene: Scene) -> Body:
    """A cabinet (fixed root) with a tray on a prismatic joint and a handle bar."""
    import sapien

    s = ctx.scene
    f = drawer_frame(o, scene)
    x, y, zc, yaw, bottom, tray_z, top_rel = f.x, f.y, f.z, f.yaw, f.bottom, f.tray_z, f.top_rel
    cx, cy, cz = CAB_HALF
    t = DRAWER_WALL
    tz = TRAY_HALF[2]
    ctx.support(bottom, x, y, cx, cy, f"support:{o.id}", "support")
    mat = ctx.material(colors.KIND_COLORS["drawer"])
    hmat = ctx.material(colors.HANDLE)

    def box(link, pose, half, m=None):
        link.add_box_collision(pose, half)
        if ctx.render:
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


#: object kinds with a builder of their own (everything else: `_object`, by its shape)
KIND_BUILDERS: dict[str, Callable[[_Builder, SceneObject, Scene], Body]] = {"drawer": _drawer}


def _stands(ctx: _Builder, w: PhysicsWorld, scene: Scene) -> None:
    """A stand at every handoff point above the floor (one per place), noted in `w.stands`."""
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
                ctx.support(top, x, y, STAND_HALF, STAND_HALF, f"stand:{g.id}->{r.id}", "stand")
            w.stands[(g.id, r.id)] = (x, y, top if top > 0.003 else 0.0)


def _arms(ctx: _Builder, w: PhysicsWorld, scene: Scene) -> None:
    """Every robot arm (not the people), on a pedestal where its base is raised."""
    loader = ctx.scene.create_urdf_loader()
    loader.fix_root_link = True
    loader.set_material(*GRIP_FRICTION)
    for r in scene.robots:
        if r.kind == "human":
            continue
        path = Path(r.model) if r.model else default_arm_urdf()
        if r.base[2] > 0.003:
            ctx.support(r.base[2], r.base[0], r.base[1], PEDESTAL_HALF, PEDESTAL_HALF, f"pedestal:{r.id}",
                        "stand")
        art = load_arm(loader, r, path, keep_visuals=ctx.render)
        art.set_name(r.id)
        art.set_solver_position_iterations(ARM_SOLVER[0])
        art.set_solver_velocity_iterations(ARM_SOLVER[1])
        for ln in art.links:
            ln.entity.name = f"{r.id}:{ln.name}"
        yaw = facing_yaw(r.base, work_points(scene, r))
        try:
            w.arms[r.id] = Arm(w, r, art, yaw, joint_limits(path))
        except Exception as e:  # noqa: BLE001 - a URDF that loads but is no usable arm
            raise model_error(r, path, f"it is not a usable arm ({type(e).__name__}: {e})") from e


def _stage(ctx: _Builder, scene: Scene) -> None:
    """The table under the scene (its top at z = 0, where the scene's heights start),
    the floor below it, and for a world that renders, the lights."""
    import sapien

    s, render = ctx.scene, ctx.render
    (x0, y0), (x1, y1) = table_extent(scene)
    cx, cy, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
    b = ctx.actor()
    top = sapien.Pose([0, 0, -TABLE_TOP / 2])
    b.add_box_collision(top, [hx, hy, TABLE_TOP / 2])
    legs = [sapien.Pose([sx * (hx - TABLE_LEG), sy * (hy - TABLE_LEG), -(TABLE_HEIGHT + TABLE_TOP) / 2])
            for sx in (-1, 1) for sy in (-1, 1)]
    leg = [TABLE_LEG, TABLE_LEG, (TABLE_HEIGHT - TABLE_TOP) / 2]
    for pose in legs:
        b.add_box_collision(pose, leg)
    if render:
        m = ctx.material(colors.TABLE)
        b.add_box_visual(top, [hx, hy, TABLE_TOP / 2], material=m)
        for pose in legs:
            b.add_box_visual(pose, leg, material=m)
    e = b.build_static(name="table")
    e.set_pose(sapien.Pose([cx, cy, 0.0]))
    ctx.world.table_box = Box("table", "top", (cx, cy, -TABLE_TOP / 2), (hx, hy, TABLE_TOP / 2))
    if render:
        from osdag.physics.render import material

        s.add_ground(-TABLE_HEIGHT, render=True, render_material=material(colors.GROUND))
        s.set_ambient_light([0.45, 0.45, 0.45])
        s.add_directional_light([0.4, 0.3, -1.0], [0.75, 0.75, 0.72], shadow=True)
        s.add_point_light([0.0, 0.0, 1.6], [0.6, 0.6, 0.6])
    else:
        s.add_ground(-TABLE_HEIGHT, render=False)


def build(scene: Scene, *, timestep: float = TIMESTEP, control_every: int = CONTROL_EVERY,
          render: bool = False) -> PhysicsWorld:
    """Build the physics world of `scene`; with `render` (only where `render_available()`)
    also its visual shapes — objects in the scene's colours, the arms' URDF meshes — and
    lights, for cameras. Visual shapes have no physical effect: the same run either way."""
    from osdag.errors import OsdagError
    from osdag.physics.footprint import scene_check

    problems = scene_check(scene)
    if problems:  # built overlapping, the solver would push things apart: refused
        raise OsdagError(problems)
    import sapien

    sapien.set_log_level("error")
    w = PhysicsWorld(scene, timestep, control_every)
    systems = [sapien.physx.PhysxCpuSystem()]
    if render:
        systems.append(sapien.render.RenderSystem())
    s = sapien.Scene(systems)
    s.set_timestep(timestep)
    w.render = render
    w.sapien_scene = s
    ctx = _Builder(s, render, sapien.physx.PhysxMaterial(*GRIP_FRICTION), w)
    _stage(ctx, scene)
    w.fixed_boxes = [b for r in scene.robots for b in robot_boxes(r) if b.what == "pedestal"]
    for o in scene.objects:
        w.bodies[o.id] = KIND_BUILDERS.get(o.kind, _object)(ctx, o, scene)
    _stands(ctx, w, scene)
    _arms(ctx, w, scene)
    for _ in range(SETTLE_TICKS):  # let everything settle onto its support
        w.step()
    w.steps = 0
    return w

