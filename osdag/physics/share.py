"""Arms that share space: a motion waits until no other arm is in its way.

Every motion an arm follows is committed while it runs (`PhysicsWorld.sweeps`, set by
`skills.follow`). Before a motion starts, `wait_clear` (a line) and `clear_path` (a
joint-space move, planned round the other arms as they stand) hold the arm still while
`motion.in_the_way` names another arm: one whose committed motion sweeps where this one
would go, or one that works where it ends; a joint move with no way round the other
arms as they stand waits for them too and is planned again. Two arms never wait for
each other (a waiting arm is not waited for: `PhysicsWorld.waiting_for`); the wait is
at most `SHARE_WAIT` s, and counts in the robot's `PhysicsWorld.waited`.
"""

from __future__ import annotations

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


def clear_path(world, arm, q_goal, *, exclude=(), held=None):
    """The joint waypoints of a move of `arm` to arm joints `q_goal` (`motion.plan`),
    once no other arm is in its way: its generator returns them. After `SHARE_WAIT` s
    it goes as planned then (noted in `world.motion`)."""
    import numpy as np

    straight = [np.asarray(arm.arm_qpos(), dtype=float), np.asarray(q_goal, dtype=float)]
    every = max(1, round(SHARE_RECHECK / world.tick))
    mine = motion.path_spheres(arm, straight, held) if len(world.arms) > 1 else None
    waited = 0.0
    try:
        while waited < SHARE_WAIT:
            who, pause = motion.in_the_way(world, arm, straight, held, mine=mine), every
            if who is None:
                path, clear = motion.plan(world, arm, q_goal, exclude=exclude, held=held)
                who = motion.in_the_way(world, arm, path, held) if len(path) > 2 else None
                if who is None and not clear and world.motion.last_block == "another arm" and any(
                        o is not arm and (o.id in world.sweeps or not motion.at_rest(o)) for o in world.arms.values()):
                    # no way round the other arms as they stand, and one of them works:
                    # wait for it to move on (waiting for a parked arm is no use: walls~202)
                    who, pause = "another arm", max(every, round(SHARE_REPLAN / world.tick))
                    world.motion.unplanned -= 1  # counted once, when it goes
                if who is None:
                    return path
            yield from _hold(world, arm, who, pause)
            waited += pause * world.tick
        world.motion.notes.append(f"t={world.now:.2f} {arm.id}: waited {SHARE_WAIT:g} s for "
                                  f"{world.waiting_for.get(arm.id)} to clear the way")
        return motion.plan(world, arm, q_goal, exclude=exclude, held=held)[0]
    finally:
        world.waiting_for.pop(arm.id, None)
