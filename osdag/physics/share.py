"""Arms that share space: a motion waits until no other arm is in its way.

Every motion an arm follows is committed while it runs (`PhysicsWorld.sweeps`, set by
`skills.follow`). Before a motion starts, `wait_clear` (a line) and `clear_path` (a
joint-space move, planned round the other arms as they stand) hold the arm still while
`motion.in_the_way` names another arm: one whose committed motion sweeps where this one
would go, or one that works where it ends; a joint move with no way round the other
arms as they stand waits for them too and is planned again. Two arms never wait for
each other (a waiting arm is not waited for: `PhysicsWorld.waiting_for`); the wait is
at most `SHARE_WAIT` s, and counts in the robot's `PhysicsWorld.waited`.

An arm in the way that has no task running (`PhysicsWorld.busy`; parked at home, which
for facing arms is over the middle of the table) is moved aside, to its tucked posture,
by the arm it is in the way of (`make_way`; its own next task waits until it is tucked).
Two working arms that each find no way round the other (`PhysicsWorld.no_way`) do not
both wait: the one with the larger id retreats to its tucked posture first.

A work zone (a drawer, a handoff stand, a destination: `core.zones`) is one robot's at a
time: `acquire` holds the arm still until no other robot works over it (counting as
waiting, so the zone's holder does not wait for it in turn), `release_zone` gives it up.
"""

from __future__ import annotations

import math

from osdag.physics import motion

#: the longest a motion waits (s) for another arm to clear its way (8 s was short:
#: crossing3~101's arm_b gave up waiting for arm_a's 10 s place and went, into arm_c),
#: how often it looks
#: again, and how often a joint move with no way round the others is planned again (a
#: search costs up to `motion.RRT_CHECKS` posture checks)
SHARE_WAIT = 15.0
SHARE_RECHECK = 0.2
SHARE_REPLAN = 0.6


def _hold(world, arm, who: str, ticks: int):
    """Hold still for `ticks` control ticks, waiting for robot `who`."""
    world.waiting_for[arm.id] = who
    for _ in range(ticks):
        yield
        world.waited[arm.id] = world.waited.get(arm.id, 0.0) + world.tick


def wait_clear(world, arm, path, held=None):
    """Hold still while another arm is in the way of the joint path `path`, at most
    `SHARE_WAIT` s (a generator over control ticks)."""
    mine = motion.path_spheres(arm, path, held)
    idle = _idle_in_the_way(world, arm, path, held)
    if idle:
        yield from make_way(world, arm, idle)
    every = max(1, round(SHARE_RECHECK / world.tick))
    waited = 0.0
    try:
        while waited < SHARE_WAIT:
            who = motion.in_the_way(world, arm, path, held, mine=mine)
            if who is None:
                return
            yield from _hold(world, arm, who, every)
            waited += every * world.tick
    finally:
        world.waiting_for.pop(arm.id, None)


def _idle_in_the_way(world, arm, path, held=None, along=None):
    """The other arms with no task running, parked (home, not tucked) and not moving,
    whose bodies meet `arm` where its joint path `path` ends, or anywhere along it
    (`along`: its `motion.path_spheres`, where the search found no way round another
    arm) — but for what they meet of it where it starts (facing arms parked at home
    already overlap by the sphere model)."""
    out = []
    body = motion.body_of(arm)
    start = body.spheres(path[0], held=held)
    end = along if along is not None else body.spheres(path[-1], held=held)
    for other in world.arms.values():
        if (other is arm or other.id in world.busy or other.id in world.sweeps or other.id in world.aside
                or other.id in world.waiting_for or not motion.at_rest(other) or motion.tucked(other)):
            continue
        if motion.meets_arm(other, end, start):
            out.append(other)
    return out


def _parked_in_the_way(world, arm, path, held=None):
    """The other arm that stands — no motion committed, not being moved aside, and
    either parked (at its home or tucked posture by its commanded joints) or holding
    still waiting — whose body meets `arm` where the joint path `path` ends (but for
    what it meets of it where the path starts), or None. (One that stands away from
    rest and does not wait is `motion.in_the_way`'s.) The planner lets a move end
    touching another arm (it leaves the touched spheres out); in physics that is a
    push, and the pushed arm's drives then fight the mover's (crossing2~103: the
    mover's next motions took 2 s longer; crossing2~201: the mover was blocked)."""
    body = motion.body_of(arm)
    start = body.spheres(path[0], held=held)
    end = body.spheres(path[-1], held=held)
    for other in world.arms.values():
        if (other is arm or other.id in world.sweeps or other.id in world.aside
                or not (other.id in world.waiting_for or motion.at_rest(other))):
            continue
        if motion.meets_arm(other, end, start):
            return other
    return None


def parking_postures(other):
    """(name, arm joints) where an idle arm may wait out of another's way: tucked, home,
    and (a 7-joint arm) tucked with its first joint turned a quarter turn either way,
    within its limits (folded over its base, reaching neither forward nor back)."""
    import numpy as np

    out = [("tucked", other.tucked[other.arm_idx]), ("home", other.home[other.arm_idx])]
    if other.n_arm == 7:
        lo, hi = (float(v) for v in other.limits()[0])
        for turn, name in ((math.pi / 2, "tucked, turned left"), (-math.pi / 2, "tucked, turned right")):
            q = np.array(other.tucked[other.arm_idx], dtype=float)
            q[0] = min(max(q[0] + turn, lo), hi)
            out.append((name, q))
    return out


def _aside_posture(world, other, along, start):
    """The first of `parking_postures(other)` (but where it stands) whose body meets
    neither the spheres `along` (another arm's path, `start`: the spheres of its first
    posture, whose contacts are left out) nor the world's boxes: (name, joints), or None."""
    import numpy as np

    here = np.asarray(other.commanded(), dtype=float)
    boxes = motion.move_scene(world, other, others=False)
    for name, q in parking_postures(other):
        if float(np.max(np.abs(np.asarray(q) - here))) <= 1e-6:
            continue
        if not motion.meets_arm(other, along, start, q=q) and motion.postures_clear(other, [q], boxes):
            return name, q
    return None


def make_way(world, arm, others, goal=None, label: str = "tucked"):
    """Move each arm of `others` (idle, in the way of `arm`) to its tucked posture (or
    arm joints `goal`, named `label`), one after the other, `arm` holding still
    meanwhile (a generator over control ticks)."""
    from osdag.physics.skills import JOINT_MOVE_MIN, SkillFailed, follow

    for other in others:
        world.aside[other.id] = arm.id
        world.waiting_for[arm.id] = other.id
        world.motion.notes.append(f"t={world.now:.2f} {arm.id}: moves idle {other.id} aside ({label})")
        try:
            path, _clear = motion.plan(world, other, other.tucked[other.arm_idx] if goal is None else goal)
            yield from follow(world, other, path, max(JOINT_MOVE_MIN, motion.path_seconds(other, path)),
                              "its tucked posture")
        except SkillFailed:
            pass
        finally:
            world.aside.pop(other.id, None)
            world.waiting_for.pop(arm.id, None)


def while_aside(world, arm, gen):
    """Task generator `gen` of `arm`, started once `arm` is no longer being moved aside."""
    while arm.id in world.aside:
        yield
    return (yield from gen)


def clear_path(world, arm, q_goal, *, exclude=(), held=None):
    """The joint waypoints of a move of `arm` to arm joints `q_goal` (`motion.plan`),
    once no other arm is in its way: its generator returns them. After `SHARE_WAIT` s
    it goes as planned then (noted in `world.motion`)."""
    import numpy as np

    straight = [np.asarray(arm.arm_qpos(), dtype=float), np.asarray(q_goal, dtype=float)]
    every = max(1, round(SHARE_RECHECK / world.tick))
    mine = motion.path_spheres(arm, straight, held) if len(world.arms) > 1 else None
    t0 = world.now
    moved: set[str] = set()  # the idle arms this move has moved aside already
    try:
        while world.now - t0 < SHARE_WAIT:
            if (yield from _make_room(world, arm, held)):
                straight[0] = np.asarray(arm.commanded(), dtype=float)
                mine = motion.path_spheres(arm, straight, held)
                continue
            who, pause = motion.in_the_way(world, arm, straight, held, mine=mine), every
            if who is None:
                path, clear = motion.plan(world, arm, q_goal, exclude=exclude, held=held)
                who = motion.in_the_way(world, arm, path, held) if len(path) > 2 else None
                if who is None and not clear and world.motion.last_block == "another arm":
                    idle = [o for o in _idle_in_the_way(world, arm, straight, held, along=mine)
                            if o.id not in moved]
                    if idle:  # a parked arm with nothing to do: moved aside (once), then plan again
                        moved.update(o.id for o in idle)
                        world.motion.unplanned -= 1
                        yield from make_way(world, arm, idle)
                        continue
                    working = [o for o in world.arms.values()
                               if o is not arm and (o.id in world.sweeps or not motion.at_rest(o))]
                    stuck = [o for o in working if o.id in world.no_way and o.id in world.waiting_for]
                    if (working and len(stuck) == len(working) and arm.id > min(o.id for o in stuck)
                            and not motion.tucked(arm)):
                        # every arm that works waits with no way round, as this one would:
                        # the one with the larger id retreats (tucked), the others wait for it
                        world.motion.unplanned -= 1
                        world.motion.notes.append(f"t={world.now:.2f} {arm.id}: no way round "
                                                  f"{', '.join(o.id for o in stuck)}, which wait too: retreats")
                        world.no_way.discard(arm.id)
                        yield from _retreat(world, arm, held)
                        continue
                    if working:
                        # no way round the other arms as they stand, and one of them works:
                        # wait for it to move on (waiting for a parked arm is no use: walls~202)
                        who, pause = "another arm", max(every, round(SHARE_REPLAN / world.tick))
                        world.motion.unplanned -= 1  # counted once, when it goes
                        world.no_way.add(arm.id)
                if who is None:
                    parked = _parked_in_the_way(world, arm, path, held)
                    if parked is not None and parked.id in world.waiting_for and parked.id in _zone_waits(world):
                        pass  # it waits for a work zone: it will not move for this arm (left out, as before)
                    elif parked is not None and parked.id in world.waiting_for:
                        # it holds still, waiting (for this arm, often): going into it would
                        # push it (crossing2~201, ~301: both attempts blocked). Wait with no
                        # way round; of two such, the larger id retreats (as above)
                        if parked.id in world.no_way and arm.id > parked.id and not motion.tucked(arm):
                            world.motion.notes.append(f"t={world.now:.2f} {arm.id}: its move ends in "
                                                      f"{parked.id}, which waits too: retreats")
                            world.no_way.discard(arm.id)
                            yield from _retreat(world, arm, held)
                            continue
                        who, pause = parked.id, max(every, round(SHARE_REPLAN / world.tick))
                        world.no_way.add(arm.id)
                        # and asks it to make room: it parks itself clear of this move
                        # (`_make_room`, in its own wait), if it has a posture for that
                        _rooms(world)[parked.id] = (motion.path_spheres(arm, path, held, first=True),
                                                    motion.body_of(arm).spheres(path[0], held=held))
                    elif parked is not None and parked.id in world.busy:
                        who = parked.id  # parked between the motions of its task: it moves on soon
                    elif parked is not None and parked.id not in moved:
                        moved.add(parked.id)
                        aside = _aside_posture(world, parked, motion.path_spheres(arm, path, held, first=True),
                                               motion.body_of(arm).spheres(path[0], held=held))
                        if aside is not None:  # idle: moved to a parking posture clear of this move
                            yield from make_way(world, arm, [parked], aside[1], aside[0])
                            continue
                if who is None:
                    return path
            yield from _hold(world, arm, who, pause)
        world.motion.notes.append(f"t={world.now:.2f} {arm.id}: waited {SHARE_WAIT:g} s for "
                                  f"{world.waiting_for.get(arm.id)} to clear the way")
        return motion.plan(world, arm, q_goal, exclude=exclude, held=held)[0]
    finally:
        world.waiting_for.pop(arm.id, None)
        world.no_way.discard(arm.id)
        _rooms(world).pop(arm.id, None)


def _zone_waits(world) -> set:
    """The arms waiting in `acquire` for a work zone: not waited for, asked for no room
    (shared~301..305: the mover would wait for the arm that waits for its zone)."""
    return world.__dict__.setdefault("zone_waits", set())


def _rooms(world) -> dict:
    """Arm id → (the spheres of a move that would end in it, of that move's start): the
    requests for room an arm that waits still has to answer (`_make_room`)."""
    return world.__dict__.setdefault("room_asked", {})


def _make_room(world, arm, held=None):
    """Answer a request for room made of waiting `arm` (crossing2~102: two arms each
    wanted the other's place; the one with the larger id went back to tucked, which was
    still in the other's way, and both held 15 s): move to the first parking posture clear
    of the asking move (`_aside_posture`), planned round the others. Whether it moved."""
    from osdag.physics.skills import JOINT_MOVE_MIN, SkillFailed, follow

    ask = _rooms(world).pop(arm.id, None)
    if ask is None:
        return False
    aside = _aside_posture(world, arm, *ask)
    if aside is None:
        return False
    world.motion.notes.append(f"t={world.now:.2f} {arm.id}: makes room ({aside[0]})")
    world.waiting_for.pop(arm.id, None)  # it moves: the others' committed motions count (`follow`)
    path, _clear = motion.plan(world, arm, aside[1], held=held)
    try:
        yield from follow(world, arm, path, max(JOINT_MOVE_MIN, motion.path_seconds(arm, path)), "room")
    except SkillFailed:
        pass
    return True


def _retreat(world, arm, held=None):
    """`arm` to its tucked posture (planned round the others as they stand; tried as
    planned when no path is found), for a deadlock of two arms with no way round."""
    from osdag.physics.skills import JOINT_MOVE_MIN, SkillFailed, follow

    path, _clear = motion.plan(world, arm, arm.tucked[arm.arm_idx], held=held)
    try:
        yield from follow(world, arm, path, max(JOINT_MOVE_MIN, motion.path_seconds(arm, path)), "a retreat")
    except SkillFailed:
        pass


# -- work zones: one robot at a time over a drawer, a handoff stand, a destination ---------


def acquire(world, arm, zone: str, limit: float = 30.0):
    """Wait (holding still) until no other robot works over `zone`, then take it. While
    it waits it counts as waiting (`PhysicsWorld.waiting_for`): the zone's holder does
    not wait for it in turn (shared~301: the holder waited 15 s for this arm to clear its
    way while this arm waited 30 s for the zone)."""
    from osdag.physics.skills import Outcome, SkillFailed

    waited = 0.0
    world.zone_times.setdefault(arm.id, [world.now, world.now])[0] = world.now
    marked = False
    try:
        while world.zones.get(zone, arm.id) != arm.id:
            if waited > limit:
                raise SkillFailed(f"waited {limit:g} s for robot {world.zones[zone]} to clear {zone}")
            world.waiting_for[arm.id] = world.zones[zone]
            _zone_waits(world).add(arm.id)
            marked = True
            yield
            waited += world.tick
            world.waited[arm.id] = world.waited.get(arm.id, 0.0) + world.tick
    finally:
        if marked:
            world.waiting_for.pop(arm.id, None)
            _zone_waits(world).discard(arm.id)
    world.zones[zone] = arm.id
    return Outcome(True)


def release_zone(world, arm, zone: str) -> None:
    """Give `zone` up if `arm` holds it (and note when its work there ended)."""
    if world.zones.get(zone) == arm.id:
        del world.zones[zone]
        world.zone_times.setdefault(arm.id, [world.now, world.now])[1] = world.now
