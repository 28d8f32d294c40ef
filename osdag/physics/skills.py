"""Skill handlers: pick, place, handoff, open, close, as step-wise state machines.

Each handler is a generator over control ticks: the executor calls `next()` on every
running handler once per tick (all robots in one world, no thread per robot), and a
handler's `return` value is its `Outcome`. A handler commands its arm (joint targets from
IK, the gripper) and reads the physics state to decide when a phase is over — so a
task's duration is whatever the physics clock says it took — and whether the task
succeeded:

* pick — open, move above the object, descend, close; the grasp counts only if both
  fingers touch the object and have not closed on air; lift, and the pick is done only
  if the object really came up with the hand. The descent is planned before the arm
  moves: of the object's grasp candidates (`osdag.physics.grasps`: faces, rim or body,
  across a long axis; tilts) whose open fingers meet nothing else and that have a
  planned descent (`plan_descent`: IK from several seeds, the whole line at 5 mm
  steps, no IK branch jumps), the cheapest — or one nearly as cheap that the arm
  reaches with a shorter joint move (`choose_grasp`); a grasp that failed on the
  object is tried last next time. The lift goes back up the same joint path;
* place — carry over the destination, lower into it, open, retreat; the line down is
  planned before the arm moves, as a pick's is (no wrist flip on the way), at a spot
  where the arm on its way down meets nothing but the destination (where there is
  such a spot); done only if the object now rests in/on the destination (by its pose) and no finger
  touches it;
* handoff — the same onto the handoff stand between the two robots (or the floor when
  the handoff point is on it), then the giver goes home, clearing the way;
* open / close — grasp the drawer's handle bar, pull (push) it along its slide, let go;
  done only if the drawer's joint position says open (closed).

Objects are never welded to the gripper: they are held by friction between the
finger pads, as a real gripper holds them.

Fault injection (`fault=True`) opens the gripper halfway through a pick's lift, or as
a place's or handoff's carry begins, so the object drops and the task is (correctly)
judged failed; the executor then finds the object where physics left it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Generator

from osdag.physics.arm import Arm
from osdag.physics.geometry import hand_tilt, hand_yaw
from osdag.physics import motion
from osdag.physics.motion import path_seconds
from osdag.physics.share import SHARE_WAIT, acquire, clear_path, release_zone, wait_clear, while_aside  # noqa: F401
# the planning halves, re-exported: skills.plan_descent, skills.choose_grasp, ... as before
from osdag.physics.lines import (  # noqa: F401
    APPROACH, DESCENT_STEP, LINE_MIN, LINE_SPEED, MAX_JUMP, SLOW_LINE, line_seconds, plan_descent, plan_line)
from osdag.physics.choose import (  # noqa: F401
    GRASP_SLACK, RISES, SLOW_COST, TRAVEL_COST, choose_grasp, choose_setdown, grasp_score)
from osdag.shapes import DRAWER_CLOSED_AT, DRAWER_OPEN_AT, DRAWER_OPEN_TO
from osdag.physics.world import PhysicsWorld

SWEEP_UPDATE = 12  # every this many ticks a motion's commitment shrinks to what is left
JOINT_MOVE_MIN = 0.4  # the shortest joint-space move (s), however short the way
#: the held object's bottom this far above what it passes over (m)
CARRY_CLEARANCE = 0.10
#: how long (s) the arm lowering an object to its release height waits to arrive there
#: before it lets go (blocked by the floor a few millimetres early, it would wait 1 s)
RELEASE_SETTLE = 0.25
#: whether a failed arm goes home after letting go, before the retry (off while arms
#: planned only against where the others stood: a fold-back swept through the other
#: arm's workspace; now the move waits for the others' motions, `share.clear_path`)
FAIL_HOME = True


@dataclass
class Outcome:
    ok: bool
    reason: str = ""


class SkillFailed(Exception):
    """Raised inside a handler when a phase cannot be done; becomes a failed Outcome."""


Ticks = Generator[None, None, Outcome]


def _minjerk(s: float) -> tuple[float, float]:
    """Position and velocity factor of a minimum-jerk profile at phase s in [0, 1]."""
    s = min(max(s, 0.0), 1.0)
    return 10 * s**3 - 15 * s**4 + 6 * s**5, 30 * s**2 - 60 * s**3 + 30 * s**4


def follow(world: PhysicsWorld, arm: Arm, waypoints, seconds: float, what: str = "its goal",
           settle: float = 1.0) -> Ticks:
    """Track a piecewise-linear joint path through `waypoints` in `seconds`, min-jerk,
    then wait up to `settle` seconds for the arm to arrive (within 0.01 rad)."""
    import numpy as np

    qs = np.asarray(waypoints, dtype=float)  # (n, n_arm)
    seg = np.linalg.norm(np.diff(qs, axis=0), axis=1) if len(qs) > 1 else np.zeros(0)
    # parametrise by cumulative joint distance
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    total = cum[-1]
    seconds *= arm.robot.speed
    dt = world.tick
    n = max(1, int(math.ceil(seconds / dt)))
    if len(world.arms) > 1 and arm.id not in world.waiting_for:  # a line, too, waits for the way
        yield from wait_clear(world, arm, list(qs))
    world.sweeps[arm.id] = list(qs)  # committed: other arms' moves keep out of its way
    try:
        return (yield from _track(world, arm, qs, seg, cum, total, n, what, settle))
    finally:
        world.sweeps.pop(arm.id, None)


def _track(world, arm, qs, seg, cum, total, n, what, settle) -> Ticks:
    """`follow`'s tracking: the min-jerk run over `n` ticks, then the settle."""
    import numpy as np
    dt = world.tick
    for k in range(1, n + 1):
        s, ds = _minjerk(k / n)
        if total <= 1e-9:
            q, qd = qs[-1], np.zeros(qs.shape[1])
        else:
            d = s * total
            i = min(int(np.searchsorted(cum, d, side="right")) - 1, len(seg) - 1)
            f = 0.0 if seg[i] <= 1e-12 else (d - cum[i]) / seg[i]
            q = qs[i] + f * (qs[i + 1] - qs[i])
            direction = (qs[i + 1] - qs[i]) / max(seg[i], 1e-12)
            qd = direction * ds * total / (n * dt)
            if k % SWEEP_UPDATE == 0 and arm.id in world.sweeps:  # what is left of it
                world.sweeps[arm.id] = [q] + list(qs[i + 1:])
        arm.set_arm_target(q, qd)
        yield
    arm.set_arm_target(qs[-1], None)
    # settle: the arm has arrived when it tracks its target closely
    err, worst = 0.0, 0
    for _ in range(int(settle / dt)):
        q = arm.qpos()[arm.arm_idx]
        e = np.abs(q - qs[-1])
        err, worst = float(np.max(e)), int(np.argmax(e))
        if err < 0.01:
            break
        yield
    if err > 0.12:  # something stops the arm: another arm, an object, the table
        touch = [n for n in world.touched_by(arm.link_names - arm.finger_names)]
        raise SkillFailed(f"robot {arm.id} was blocked on its way to {what} (joint error {err:.2f} rad "
                          f"at joint {worst + 1}" + (f"; touching {', '.join(touch)}" if touch else "") + ")")
    return Outcome(True)


def joint_move(world: PhysicsWorld, arm: Arm, q_goal, what: str = "its goal", *, exclude=(),
               held=None) -> Ticks:
    """A joint-space move from where the arm is to arm joints `q_goal`: the straight
    line when it is clear, else a path around the obstacles (`motion.plan`; `exclude`
    the objects it may touch, `held` the sphere of what it carries), timed within the
    URDF's velocity and effort limits (`motion.path_seconds`), once no other arm is
    in its way (`share.clear_path`: it may wait first)."""
    path = yield from clear_path(world, arm, q_goal, exclude=exclude, held=held)
    yield from follow(world, arm, path, max(JOINT_MOVE_MIN, path_seconds(arm, path)), what)
    return Outcome(True)


def held_sphere(world: PhysicsWorld, arm: Arm, oid: str):
    """What `arm` carries, as the planner sees it: (offset from the grasp frame, radius)."""
    import numpy as np

    off = np.asarray(world.position(oid), dtype=float) - np.asarray(arm.ee_position(), dtype=float)
    return off, float(max(world.bodies[oid].spec.half))


def move_to(world: PhysicsWorld, arm: Arm, pos, yaw: float, what: str, *, exclude=(), held=None) -> Ticks:
    """Joint-space move to put the grasp frame at `pos`, pointing down."""
    q = arm.ik(pos, yaw)
    if q is None:
        raise SkillFailed(f"robot {arm.id} cannot reach {what} (no IK solution for "
                          f"[{pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f}])")
    return (yield from joint_move(world, arm, q[arm.arm_idx], what, exclude=exclude, held=held))


def follow_line(world: PhysicsWorld, arm: Arm, qs, metres: float, what: str, settle: float = 1.0) -> Ticks:
    """Follow the joint path `qs` of a planned straight line `metres` long, at
    `LINE_SPEED` or slower where the joints need it."""
    return (yield from follow(world, arm, qs, max(line_seconds(metres), path_seconds(arm, qs)), what, settle=settle))


def line_to(world: PhysicsWorld, arm: Arm, pos, yaw: float, what: str, step: float = 0.02,
            tilt: float = 0.0, settle: float = 1.0, *, joint_ok: bool = False, exclude=(), held=None) -> Ticks:
    """A straight Cartesian line of the grasp frame to `pos` (IK at every `step` metres).
    `joint_ok`: where the line has no IK solution somewhere, a joint-space move to `pos`
    instead (`exclude`, `held` as for `joint_move`; not for a drawer's pull)."""
    import numpy as np

    start = np.asarray(arm.ee_position(), dtype=float)
    end = np.asarray(pos, dtype=float)
    dist = float(np.linalg.norm(end - start))
    qs, p = plan_line(arm, arm.qpos(), start, end, yaw, step, tilt)
    if qs is None and joint_ok:
        # no IK solution somewhere on the straight line: a joint-space move to the end
        # (planned around what is in the way, `joint_move`), as `reach` assumed
        q = arm.ik(end, yaw, seed=arm.qpos(), tilt=tilt)
        if q is not None:
            world.motion.notes.append(f"t={world.now:.2f} {arm.id}: no line to {what} "
                                      f"([{p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}] has no IK solution): a joint move")
            return (yield from joint_move(world, arm, q[arm.arm_idx], what, exclude=exclude, held=held))
    if qs is None:
        raise SkillFailed(f"robot {arm.id} cannot reach {what} (no IK solution for "
                          f"[{p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}] on a line)")
    yield from follow_line(world, arm, qs, dist, what, settle)
    return Outcome(True)


def descend(world: PhysicsWorld, arm: Arm, above, grasp, plan, what: str) -> Ticks:
    """Follow a `plan_descent` plan: a joint-space move above, then the line down as
    planned (not a fresh line from wherever the arm settled: near the edge of the
    workspace a small tracking error can leave no IK solution there)."""
    import numpy as np

    q, qs = plan
    yield from joint_move(world, arm, q[arm.arm_idx], what, exclude=(what,))
    dist = float(np.linalg.norm(np.asarray(grasp, dtype=float) - np.asarray(above, dtype=float)))
    yield from follow_line(world, arm, qs, dist, what)
    return Outcome(True)


def grip(world: PhysicsWorld, arm: Arm, fraction: float, least: float = 0.25) -> Ticks:
    """Open (1) or close (0) the gripper and wait until the fingers stop moving."""
    arm.set_gripper(fraction)
    dt = world.tick
    last = arm.finger_gap()
    for k in range(int(1.5 / dt)):
        yield
        gap = arm.finger_gap()
        if k * dt >= least and abs(gap - last) < 2e-4:
            break
        last = gap
    return Outcome(True)


def wait(world: PhysicsWorld, seconds: float) -> Ticks:
    for _ in range(max(1, int(round(seconds / world.tick)))):
        yield
    return Outcome(True)


def holding(world: PhysicsWorld, arm: Arm, oid: str) -> bool:
    """Both fingers touch the object, and it is close to the grasp frame."""
    import numpy as np

    near = float(np.linalg.norm(world.position(oid) - arm.ee_position())) < 0.08
    return near and world.contacts(arm.finger_names, f"obj:{oid}") >= 2


def _fail(world: PhysicsWorld, arm: Arm, reason: str) -> Ticks:
    """Let go and leave: the arm opens its hand, rises a little and goes home (out of
    the way of the other arms and ready for a fresh try) before failing."""
    for z in [z for z, who in world.zones.items() if who == arm.id]:
        del world.zones[z]
    world.carrying.pop(arm.id, None)
    try:
        yield from grip(world, arm, 1.0)
        p = arm.ee_position()
        yield from line_to(world, arm, [p[0], p[1], p[2] + 0.06], _hand_yaw(arm), "a retreat")
    except SkillFailed:
        pass
    if not FAIL_HOME:
        return Outcome(False, reason)
    try:
        yield from joint_move(world, arm, arm.home[arm.arm_idx], "home")
    except SkillFailed:
        pass
    return Outcome(False, reason)


def _hand_yaw(arm: Arm) -> float:
    return hand_yaw(arm.ee_link.entity.pose.q)



def pick(world: PhysicsWorld, arm: Arm, oid: str, *, fault: bool = False) -> Ticks:
    body = world.bodies.get(oid)
    if body is None or not body.dynamic:
        return Outcome(False, f"{oid} cannot be picked (kind {body.kind if body else '?'})")
    p0 = world.position(oid).copy()
    chosen = choose_grasp(world, arm, oid)
    if chosen[0] is None:  # nothing clear and reachable: fail before moving
        yield
        return Outcome(False, chosen[1])
    g, rise, plan = chosen
    yaw, tilt = g.yaw, g.tilt
    grasp = list(g.point)
    zg = grasp[2]

    def failed(reason: str) -> Ticks:
        """This grasp failed on this object: a retry takes the next candidate."""
        world.failed_grasps.setdefault(oid, set()).add(g.label)
        return _fail(world, arm, f"{reason} (grasp {g.label})")
    above = [grasp[0], grasp[1], zg + rise]
    # an object on a handoff stand: one arm at a time works over the stand
    zones = world.zones_near(p0)
    try:
        arm.set_gripper(1.0)
        for zone in zones:
            yield from acquire(world, arm, zone)
        yield from descend(world, arm, above, grasp, plan, oid)
        short = grasp_shortfall(arm, grasp)
        if short > STALL_SHORT:  # held up short of the grasp (a wall, the tray) under
            touch = world.touched_by(arm.link_names)  # the joint error a block shows as
            raise SkillFailed(f"robot {arm.id} stalled {short * 100:.1f} cm short of the grasp of {oid}"
                              + (f" (touching {', '.join(touch)})" if touch else ""))
        yield from grip(world, arm, 0.0, least=0.3)
    except SkillFailed as e:
        return (yield from failed(str(e)))
    gap = arm.finger_gap()
    touching = world.contacts(arm.finger_names, f"obj:{oid}")
    if touching < 2 or gap < 0.25 * body.spec.grip:
        return (yield from failed(f"grasp of {oid} missed: {touching} finger(s) touch it, gap {gap * 100:.1f} cm"))
    # lift, confirming the object comes with the hand
    try:
        # back up the planned descent (a fresh line from where the fingers closed may
        # find no IK solution near the edge of the workspace)
        up = [q for q in reversed(plan[1])]
        if len(up) < 2:
            up = None
        secs = max(line_seconds(rise), path_seconds(arm, plan[1]))
        if fault:
            if up is not None:
                half = len(up) // 2
                yield from follow(world, arm, [arm.qpos()[arm.arm_idx]] + up[1:half + 1], secs / 2, oid)
                up = up[half:]
            else:
                yield from line_to(world, arm, [grasp[0], grasp[1], zg + rise * 0.5], yaw, oid, tilt=tilt)
            arm.set_gripper(1.0)  # the injected fault: the hand opens mid-lift
        if up is not None:
            yield from follow(world, arm, [arm.qpos()[arm.arm_idx]] + up[1:],
                              secs / 2 if fault else secs, oid)
        else:
            yield from line_to(world, arm, above, yaw, oid, tilt=tilt)
        yield from wait(world, 0.1)
    except SkillFailed as e:
        return (yield from _fail(world, arm, str(e)))
    finally:
        for zone in zones:
            release_zone(world, arm, zone)
    p1 = world.position(oid)
    rose = float(p1[2] - p0[2])
    if rose < 0.6 * rise or not holding(world, arm, oid):
        why = f"{oid} did not come up with the hand (rose {rose * 100:.1f} cm)"
        if fault:  # the grasp was good: the injected fault opened the hand
            return (yield from _fail(world, arm, why + " [injected fault: gripper opened mid-lift]"))
        return (yield from failed(why))
    world.failed_grasps.pop(oid, None)
    world.carrying[arm.id] = held_sphere(world, arm, oid)  # the other arms keep clear of it too
    return Outcome(True)


#: a pick's hand this far (m) from its grasp point after the line down has stalled
#: short of it (a hand held up 1.1–1.7 cm by a box's wall showed a joint error under the
#: 0.12 rad that counts as blocked); it fails before closing, and the grasp goes last
STALL_SHORT = 0.008


def grasp_shortfall(arm: Arm, grasp) -> float:
    """How far (m) the grasp frame is from the grasp point `grasp` now."""
    return math.dist([float(v) for v in arm.ee_position()], [float(v) for v in grasp])


def _release_into(world: PhysicsWorld, arm: Arm, oid: str, zone: str, spot, floor_z: float,
                  pass_z: float, what: str, *, yaw: float | None = None,
                  home_after: bool = True, drop: bool = False, turn_with: bool = False) -> Ticks:
    """Carry `oid` over `spot` (x, y, or a function giving it), lower its bottom to just
    above `floor_z`, open, retreat. Only one robot at a time works over `zone`.

    `drop` (fault injection) opens the hand as the carry begins: the object slips out.
    `turn_with` (a bowl or a box: which way the object lies there does not matter; a
    box's spots keep the object's larger half-size and 5 mm from the walls,
    `PhysicsWorld.free_spots`, whichever way it lies): the hand
    may also turn with the arm about its base, as far as the arm turns to the spot, so
    the wrist need not turn back against it (and again on the way home)."""
    body = world.bodies[oid]
    world.lowered.discard(oid)
    if not holding(world, arm, oid):
        return Outcome(False, f"robot {arm.id} does not hold {oid}")
    ee = arm.ee_position()
    offset = float(world.position(oid)[2] - ee[2])  # object centre relative to the grasp frame
    half_z = body.spec.half[2]
    fixed_yaw = yaw is not None
    if yaw is None:
        yaw = _hand_yaw(arm)
    carry = max(pass_z, floor_z) + CARRY_CLEARANCE + half_z - offset
    carry = max(carry, float(ee[2]))
    release = floor_z + 0.012 + half_z - offset
    try:
        if carry > float(ee[2]) + 1e-3:
            # straight up, the hand keeping its tilt (a tilted grasp close to the base:
            # the hand straightens on the joint move to the destination); where the arm
            # cannot rise straight up, up and out along the radial (so the held object
            # never sweeps low through whatever stands between it and the destination):
            # a line with no wrist flip, else (none, or the arm blocked on it) a
            # joint-space move to the first such point it reaches with the hand level
            bx, by = arm.robot.base[0], arm.robot.base[1]
            rd = math.hypot(ee[0] - bx, ee[1] - by) or 1.0
            ox, oy = (ee[0] - bx) / rd, (ee[1] - by) / rd
            hy, ht = _hand_yaw(arm), hand_tilt(arm.ee_link.entity.pose.q)
            tilts = (ht, 0.0) if abs(ht) > 0.05 else (0.0,)
            ups = [[ee[0] + ox * o, ee[1] + oy * o, carry] for o in (0.0, 0.04, 0.08, 0.12, 0.16)]

            def rise_line():
                for u in ups:
                    for t in tilts:
                        if arm.ik(u, hy, tilt=t) is not None:
                            qs, _p = plan_line(arm, arm.qpos(), ee, u, hy, 0.02, t, max_jump=MAX_JUMP)
                            if qs is not None:
                                return qs, u
                return None
            line, rose = rise_line(), False
            if line is not None:
                try:
                    yield from follow_line(world, arm, line[0], math.dist(line[1], ee), "the carry height")
                    rose = True
                except SkillFailed:  # blocked on the way up
                    pass
            if not rose:
                up = next((u for u in ups if arm.ik(u, hy) is not None), None)
                if up is not None:
                    yield from move_to(world, arm, up, hy, "the carry height", exclude=(oid,),
                                       held=held_sphere(world, arm, oid))
        if drop:
            arm.set_gripper(1.0)  # the injected fault: the object slips out of the hand
            yield from wait(world, 0.4)
            return (yield from _fail(world, arm, f"{oid} slipped out of the hand at the start of the "
                                                 f"carry [injected fault: gripper opened]"))
        yield from acquire(world, arm, zone)
        spots = spot() if callable(spot) else [spot]
        chosen = choose_setdown(world, arm, oid, zone, spots, carry, release, yaw, fixed_yaw=fixed_yaw,
                                turn_with=turn_with, home_after=home_after, ee=ee)
        (x, y), yaw, line = chosen
        held = held_sphere(world, arm, oid)
        if line is None:
            yield from move_to(world, arm, [x, y, carry], yaw, what, exclude=(oid,), held=held)
        else:
            yield from joint_move(world, arm, line[0][arm.arm_idx], what, exclude=(oid,), held=held)
        if not holding(world, arm, oid):
            return (yield from _fail(world, arm, f"{oid} was dropped on the way to {what}"))
        # what the hand holds may meet the floor (or what lies there) a little early:
        # it lets go there, as a gripper that feels the contact would
        if line is None:
            yield from line_to(world, arm, [x, y, release], yaw, what, settle=RELEASE_SETTLE, joint_ok=True,
                               exclude=(oid,), held=held)
        else:
            yield from follow_line(world, arm, line[1], carry - release, what, settle=RELEASE_SETTLE)
        yield from grip(world, arm, 1.0)
        world.carrying.pop(arm.id, None)
        world.lowered.add(oid)  # let go at the release height: set down, not dropped
        if line is None:
            yield from line_to(world, arm, [x, y, carry], yaw, what, joint_ok=True, exclude=(oid,))
        else:
            yield from follow_line(world, arm, [arm.arm_qpos()] + line[1][::-1][1:], carry - release, what)
        if home_after:
            yield from joint_move(world, arm, arm.tucked[arm.arm_idx], exclude=(oid,))
        release_zone(world, arm, zone)
        yield from wait(world, 0.2)
    except SkillFailed as e:
        release_zone(world, arm, zone)
        return (yield from _fail(world, arm, str(e)))
    finally:
        release_zone(world, arm, zone)
    return Outcome(True)


def verify(world: PhysicsWorld, arm: Arm, action: str, oid: str, dest: str | None) -> Outcome:
    """Whether the physics state shows a place/handoff of `oid` to `dest` done: the
    object rests in (on) the destination, or at the handoff point, untouched by `arm`."""
    import numpy as np

    if dest is None or oid not in world.bodies:
        return Outcome(False, "nothing to verify")
    if action == "handoff" or dest in world.arms or dest in {r.id for r in world.scene.robots}:
        x, y, top = world.stands.get((arm.id, dest), world.scene.handoff_point(arm.id, dest))
        p = world.position(oid)
        off = float(np.hypot(p[0] - x, p[1] - y))
        if off > 0.05 or abs(p[2] - (top + world.bodies[oid].spec.half[2])) > 0.02:
            return Outcome(False, f"{oid} did not come to rest at the handoff point "
                                  f"({off * 100:.1f} cm off, z {p[2]:.3f})")
    else:
        if dest not in world.bodies:
            return Outcome(False, f"destination {dest} is not in the physics world")
        if not world.rests_in(oid, dest):
            p = world.position(oid)
            return Outcome(False, f"{oid} did not come to rest in {dest} (it is at "
                                  f"[{p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}], {world.speed(oid):.2f} m/s)")
    if world.contacts(arm.finger_names, f"obj:{oid}"):
        return Outcome(False, f"{oid} is still touching robot {arm.id}'s fingers")
    return Outcome(True)


def place(world: PhysicsWorld, arm: Arm, oid: str, dest: str, *, drop: bool = False) -> Ticks:
    if dest in world.arms or dest in {r.id for r in world.scene.robots}:
        return (yield from handoff(world, arm, oid, dest, drop=drop))
    if dest not in world.bodies:
        return Outcome(False, f"destination {dest} is not in the physics world")
    b = world.bodies[dest]
    if b.kind == "drawer" and not world.is_open(dest):
        return Outcome(False, f"{dest} is not open")
    _c, cyaw, _hx, _hy, floor, rim = world.inner(dest)
    spot = lambda: world.free_spots(oid, dest, arm.robot.base)  # noqa: E731 - once the zone is ours
    # over a drawer the hand's thin side faces the cabinet
    yaw = b.yaw + math.pi / 2 if b.kind == "drawer" else None
    out = yield from _release_into(world, arm, oid, dest, spot, floor, rim, dest, yaw=yaw, drop=drop,
                                   turn_with=b.kind in ("bowl", "box"))
    if not out.ok:
        return out
    return verify(world, arm, "place", oid, dest)


def handoff(world: PhysicsWorld, arm: Arm, oid: str, receiver: str, *, drop: bool = False) -> Ticks:
    x, y, top = world.stands.get((arm.id, receiver), world.scene.handoff_point(arm.id, receiver))
    out = yield from _release_into(world, arm, oid, world.stand_zone(arm.id, receiver), (x, y), top, top,
                                   f"the handoff point to {receiver}", home_after=True, drop=drop)
    if not out.ok:
        return out
    return verify(world, arm, "handoff", oid, receiver)


def _drawer_move(world: PhysicsWorld, arm: Arm, oid: str, opening: bool) -> Ticks:
    b = world.bodies.get(oid)
    if b is None or b.kind != "drawer":
        return Outcome(False, f"{oid} is not a drawer")
    h = world.handle_position(oid)
    yaw = b.yaw + math.pi / 2  # fingers close across the upright bar
    q0 = world.drawer_qpos(oid)
    goal_q = DRAWER_OPEN_TO if opening else 0.0
    d = goal_q - q0
    ux, uy = math.cos(b.yaw), math.sin(b.yaw)
    end = [h[0] + ux * d, h[1] + uy * d, h[2]]
    verb = "open" if opening else "close"
    try:
        arm.set_gripper(1.0)
        yield from move_to(world, arm, [h[0], h[1], h[2] + APPROACH], yaw, f"{oid}'s handle")
        yield from line_to(world, arm, h, yaw, f"{oid}'s handle")
        yield from grip(world, arm, 0.0, least=0.3)
        if world.contacts(arm.finger_names, f"obj:{oid}") < 1:
            return (yield from _fail(world, arm, f"missed {oid}'s handle"))
        yield from line_to(world, arm, end, yaw, f"{verb} {oid}", step=0.02)
        yield from grip(world, arm, 1.0)
        yield from line_to(world, arm, [end[0], end[1], end[2] + APPROACH], yaw, "a retreat")
        yield from wait(world, 0.1)
    except SkillFailed as e:
        return (yield from _fail(world, arm, str(e)))
    q = world.drawer_qpos(oid)
    ok = q >= DRAWER_OPEN_AT if opening else q <= DRAWER_CLOSED_AT
    if not ok:
        return Outcome(False, f"{oid} did not {verb}: its slide is at {q * 100:.1f} cm")
    return Outcome(True)


def open_(world, arm, oid):
    return (yield from _drawer_move(world, arm, oid, True))


def close(world, arm, oid):
    return (yield from _drawer_move(world, arm, oid, False))


def handler(world: PhysicsWorld, arm: Arm, action: str, oid: str, dest: str | None,
            *, fault: bool = False) -> Ticks:
    """The handler generator for one task, or a generator that fails at once.

    `fault` injects the skill's fault: a pick's hand opens mid-lift; a place's or a
    handoff's object slips out of the hand as the carry begins."""
    if action == "pick":
        return pick(world, arm, oid, fault=fault)
    if action == "place":
        return (place(world, arm, oid, dest, drop=fault) if dest
                else _now(Outcome(False, "place needs a destination")))
    if action == "handoff":
        return (handoff(world, arm, oid, dest, drop=fault) if dest
                else _now(Outcome(False, "handoff needs a receiver")))
    if action == "open":
        return open_(world, arm, oid)
    if action == "close":
        return close(world, arm, oid)
    return _now(Outcome(False, f"no physics handler for skill {action!r}"))


def _now(out: Outcome) -> Ticks:
    yield
    return out
