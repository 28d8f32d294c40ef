"""People in a physics run: a human robot's task is a handler that completes at its due tick.

`osdag execute PLAN --ask-humans` gives the tasks of `kind: human` robots to a person
through `osdag.human.TerminalHumans` (the same hooks as `osdag simulate --ask-humans`):
the task is shown when the dispatcher starts it (`on_start`), and when it is due — its
start plus the dispatcher's expected duration (`Start.duration`: the skill model × the
person's speed) on the physics clock — the person is asked done / failed (`outcome`).
Meanwhile the arms go on: the world keeps stepping, and a human task is just one more
handler that yields once per tick until its due tick.

On "done" the physics world is made to agree with what the person reports — their word,
not a physics confirmation (the executor marks the outcome `reported_by: <robot id>`):

* pick: the object leaves the table: it is made kinematic and parked above the person's
  base (`PARK_HEIGHT`, out of every arm's reach), so nothing collides with it;
* place: the object is set down, dynamic again, resting in the destination (a free spot
  of a bowl/box/drawer tray, as `PhysicsWorld.free_spots` finds it), or on the handoff
  stand for a robot receiver; the world lets it settle;
* handoff: as a place onto the stand of the handoff point;
* open / close: the drawer's slide is set open / closed.

On "failed" (or when the input ends) the handler fails with the person's reason; the
executor retries it as it retries any failed task.
"""

from __future__ import annotations

from typing import Any

from osdag.physics.skills import Outcome

#: where a person's held objects are parked: this high above their base (m), one above
#: the other (out of reach of every arm: a Panda reaches ~1.2 m up from its base)
PARK_HEIGHT = 1.5
PARK_STEP = 0.1
#: simulated seconds the world settles after the last human-reported effect
SETTLE = 0.5


def human_task(world: Any, s: Any, humans: Any):
    """The handler of one task of a person: yield until due, ask, apply what they say."""
    due = s.time + s.duration
    while world.now + 1e-9 < due:
        yield
    why = humans.outcome(s, world.now)
    if why is not None:
        return Outcome(False, why)
    t = s.task
    err = apply_report(world, s.robot, t.action, t.object, t.destination)
    if err:
        return Outcome(False, f"{s.robot} reported it done, but {err}")
    return Outcome(True)


def _rigid(world, oid):
    import sapien

    b = world.bodies.get(oid)
    if b is None or not b.dynamic or b.entity is None:
        return None
    return b.entity.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)


def park(world: Any, robot: str, oid: str) -> None:
    """Take `oid` out of the physical scene: kinematic, above `robot`'s base."""
    import sapien

    rb = _rigid(world, oid)
    parked = world.parked
    parked[oid] = robot
    n = sum(1 for k, r in parked.items() if r == robot and k != oid)
    base = world.scene.robot(robot).base
    if rb is not None:
        rb.set_linear_velocity([0.0, 0.0, 0.0])
        rb.set_angular_velocity([0.0, 0.0, 0.0])
        rb.set_kinematic(True)
    world.bodies[oid].entity.set_pose(
        sapien.Pose([float(base[0]), float(base[1]), float(base[2]) + PARK_HEIGHT + PARK_STEP * n]))


def set_down(world: Any, oid: str, x: float, y: float, bottom: float) -> None:
    """Put `oid` upright with its bottom at `bottom` over (x, y), dynamic, at rest."""
    import sapien

    b = world.bodies[oid]
    rb = _rigid(world, oid)
    if rb is not None and rb.kinematic:
        rb.set_kinematic(False)
    b.entity.set_pose(sapien.Pose([x, y, bottom + b.spec.half[2] + 0.002]))
    if rb is not None:
        rb.set_linear_velocity([0.0, 0.0, 0.0])
        rb.set_angular_velocity([0.0, 0.0, 0.0])
        rb.wake_up()
    world.parked.pop(oid, None)
    world.settle_after = True


def apply_report(world: Any, robot: str, action: str, oid: str, dest: str | None) -> str | None:
    """Make physics show what the person reports done; None, or why it cannot."""
    from osdag.shapes import DRAWER_OPEN_TO

    if action in ("open", "close"):
        b = world.bodies.get(oid)
        if b is None or b.kind != "drawer":
            return f"{oid} is not a drawer in the physics world"
        b.articulation.set_qpos([DRAWER_OPEN_TO if action == "open" else 0.0])
        b.articulation.set_qvel([0.0])
        world.settle_after = True
        return None
    if oid not in world.bodies or not world.bodies[oid].dynamic:
        return f"{oid} is not a movable object in the physics world"
    if action == "pick":
        park(world, robot, oid)
        return None
    if action not in ("place", "handoff"):
        return f"there is no way to show a person's {action!r} in physics"
    if dest is None:
        return f"{action} needs a destination"
    robots = {r.id for r in world.scene.robots}
    if action == "handoff" or dest in robots:
        x, y, top = world.stands.get((robot, dest), world.scene.handoff_point(robot, dest))
        set_down(world, oid, float(x), float(y), float(top))
        return None
    if dest not in world.bodies:
        return f"destination {dest} is not in the physics world"
    if world.bodies[dest].kind == "drawer" and not world.is_open(dest):
        return f"{dest} is not open"
    _c, _yaw, _hx, _hy, floor, _rim = world.inner(dest)
    x, y = world.free_spots(oid, dest, world.scene.robot(robot).base)[0]
    set_down(world, oid, x, y, float(floor))
    return None
