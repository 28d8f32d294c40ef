"""Choosing before moving: which grasp of an object a pick takes, where a place sets down.

`choose_grasp` (the very function `osdag.physics.reach` asks for `osdag validate`)
goes over an object's grasp candidates (`osdag.physics.grasps`), keeps those whose
fingers and hand meet nothing else and that have a planned line down
(`osdag.physics.lines.plan_descent`), and takes the cheapest or one nearly as cheap
that the arm reaches with a shorter joint move (`grasp_score`). `choose_setdown` picks
a place's spot, hand yaw and planned line down into the destination.
"""

from __future__ import annotations

import math

from osdag.physics.arm import Arm
from osdag.physics import motion
from osdag.physics.grasps import Grasp, blocked_by, candidates, first_hit, hand_box
from osdag.physics.lines import APPROACH, SLOW_LINE, line_seconds, plan_descent
from osdag.physics.motion import path_seconds
from osdag.physics.world import PhysicsWorld


def choose_grasp(world: PhysicsWorld, arm: Arm, oid: str):
    """The best grasp of `oid` for `arm` that is clear of everything else and has a
    planned descent: (grasp, rise, plan), or (None, why not).

    Of the workable grasps costing at most `GRASP_SLACK` more than the cheapest one,
    the one with the least `grasp_score` (its cost plus `TRAVEL_COST` per radian of the
    largest joint move to above it plus `SLOW_COST` per second its line down and back up
    is slow) wins: of two grasps alike but for the sign of the
    hand's tilt, the one the wrist turns 0.8 rad for, not 2.3 (the slow turn would be
    made again on the way home). Grasps that failed on this object before come last
    (`PhysicsWorld.failed_grasps`)."""
    body = world.bodies[oid]
    p0 = world.position(oid)
    cands = candidates(body.kind, p0, world.object_yaw(oid), world.lying_axis(oid), arm.robot.base)
    banned = world.failed_grasps.get(oid, set())
    obstacles = world.boxes(exclude=(oid,))
    # the hand and arm on their way down, by the planner's sphere model: against the
    # walls, trays, stands and other objects (not the table or a floor under the object:
    # the pads' boxes keep the fingers off those)
    around = motion.Scene([b for b in obstacles if b.owner != arm.id and b.owner != "table" and b.what != "floor"])
    q_now = arm.arm_qpos()
    blocked: dict[str, int] = {}
    unreached = 0
    for group in ([g for g in cands if g.label not in banned], [g for g in cands if g.label in banned]):
        workable = []  # (score, order, grasp, rise, plan)
        for g in group:
            if workable and g.cost > workable[0][2].cost + GRASP_SLACK:
                break
            hit = blocked_by(g, obstacles)
            if hit is not None:
                blocked[hit] = blocked.get(hit, 0) + 1
                continue
            if arm.ik(g.point, g.yaw, tilt=g.tilt) is None:
                unreached += 1
                continue
            for h in RISES:
                plan = plan_descent(arm, [g.point[0], g.point[1], g.point[2] + h], list(g.point), g.yaw, g.tilt,
                                    quickest=True)
                if plan is not None:
                    hit = motion.first_blocked(arm, [plan[0][arm.arm_idx], *plan[1][::4], plan[1][-1]], around,
                                               fingers=False)
                    if hit is not None:
                        blocked[hit] = blocked.get(hit, 0) + 1
                        break
                    workable.append((grasp_score(arm, g, q_now, plan, h), len(workable), g, h, plan))
                    break
            else:
                unreached += 1
        if workable:
            _score, _k, g, h, plan = min(workable, key=lambda w: w[:2])
            return g, h, plan
    why = ", ".join(f"{n} blocked by {k}" for k, n in sorted(blocked.items()))
    return None, (f"no grasp of {oid} for robot {arm.id}: of {len(cands)} candidates "
                  + (why + ", " if why else "") + f"{unreached} with no IK solution or descent")


#: how much costlier than the cheapest workable grasp another may be and still win by
#: its shorter joint move, and what a radian of that move costs (a grasp's cost is
#: about 0.6 per radian of tilt, 0.5 per radian of turn: `osdag.physics.grasps`)
GRASP_SLACK = 0.25
TRAVEL_COST = 0.3
#: ... and what a second costs by which its line down (and the lift back up it) is
#: slower than `SLOW_LINE` × `line_seconds` (close in, an untilted hand can need the
#: arm to unfold through its elbow and wrist to go straight down: 2.2 s for 10 cm,
#: where the hand tilted 0.3 rad goes down in 1.0 s)
SLOW_COST = 0.25


def grasp_score(arm: Arm, g, q_now, plan, rise: float) -> float:
    """Grasp `g`'s cost plus `TRAVEL_COST` per radian of the largest joint move from
    arm joints `q_now` to above it (the joint the move's time depends on), plus
    `SLOW_COST` per second its planned line down (`plan`, from `plan_descent`) is
    slow, counted twice: the lift goes back up the same way."""
    import numpy as np

    q_above = plan[0][arm.arm_idx]
    travel = float(np.max(np.abs(np.asarray(q_above, dtype=float) - np.asarray(q_now, dtype=float))))
    slow = max(0.0, path_seconds(arm, plan[1]) - SLOW_LINE * line_seconds(rise))
    return g.cost + TRAVEL_COST * travel + SLOW_COST * 2 * slow


#: heights (m) of the approach point above a grasp tried, highest first (near the base
#: the arm cannot rise far above a low grasp)
RISES = (APPROACH, 0.075, 0.055, 0.04, 0.03)


def choose_setdown(world: PhysicsWorld, arm: Arm, oid: str, zone: str, spots, carry: float, release: float,
                   yaw: float, *, fixed_yaw: bool = False, turn_with: bool = False, home_after: bool = True,
                   ee=None):
    """Where and how a carry of `oid` sets it down, chosen before the arm moves:
    ((x, y), the hand's yaw, line) — line the `plan_descent` plan from the carry height
    `carry` down to the release height `release` (None: none was planned; the arm
    lowers on a line as it goes). `spots` are the destination's free spots in order
    (`PhysicsWorld.free_spots`, or the handoff point), `zone` the destination (what
    lies in it does not count against the arm on its way down), `yaw` the hand's yaw
    now (`fixed_yaw`: the destination sets it, a drawer), `turn_with` (a bowl or a box)
    the hand may turn with the arm about its base; `home_after` the arm goes home
    after (both hand yaws are planned: the one whose moves there and on home take least).
    `ee`: where the grasp frame was when the carry began (the hand turns with the arm
    from there; default: where it is now). `osdag.physics.reach` asks this same
    question for `osdag validate`."""
    ee = arm.ee_position() if ee is None else ee
    # the spots the arm reaches, both above them and down at the release height,
    # with the hand's body clear of the walls there (a hand 21 cm across lowered
    # beside a box's wall meets it); the hand may turn a quarter turn to fit
    yaws = [yaw] if fixed_yaw else [yaw, yaw + math.pi / 2]
    bx0, by0 = arm.robot.base[0], arm.robot.base[1]

    def yaws_at(s):
        if not turn_with:
            return yaws
        a = math.atan2(s[1] - by0, s[0] - bx0) - math.atan2(ee[1] - by0, ee[0] - bx0)
        return [yaw + math.atan2(math.sin(a), math.cos(a))] + yaws
    obstacles = world.boxes(exclude=(oid,))
    fits = ((s, yw) for s in spots[:12] for yw in yaws_at(s)
            if arm.ik([s[0], s[1], carry], yw) is not None
            and arm.ik([s[0], s[1], release], yw) is not None)
    # the line down is planned first (`plan_descent`: no wrist flip on the way).
    # Of the spots whose hand is clear: the first with a line down (the hand either
    # way round, `line_at`) from the joints nearest the arm's (IK from other seeds
    # may put the arm far round) along which
    # the arm meets nothing but the destination container and what lies in it (a
    # stand beside a bowl; a drawer's cabinet counts: `motion.postures_clear`), else
    # the first with such a line, else the first with any line down; else as it
    # was: the first clear spot (none: the first reached with a line down, else the
    # first reached) and a line at 2 cm steps, planned as it goes
    inside = {oid, zone, *(k for k in world.bodies if k != oid and world.is_in(k, zone))} \
        if zone in world.bodies else {oid}
    # ... and the other arms where they stand (one parked over the destination)
    blocks = motion.Scene([b for b in obstacles if b.owner != arm.id
                           and not (b.owner in inside and b.what not in ("cabinet", "handle", "wall"))],
                          motion.move_scene(world, arm).spheres_now())
    grip_half = float(min(world.bodies[oid].spec.half[:2]))

    q_now = arm.arm_qpos()
    q_home = arm.tucked[arm.arm_idx] if home_after else None

    def line_at(sx: float, sy: float, yw: float, nearest_only: bool):
        # the hand either way round (the fingers do not care): the one whose joint
        # moves there and on home take least (nearest by IK, a wrist at its limit
        # may have to unwind a whole turn on the way home)
        best = None
        for y in (yw, yw + math.pi):
            ln = plan_descent(arm, [sx, sy, carry], [sx, sy, release], y, nearest_only=nearest_only,
                              flip=False)
            if ln is None:
                continue
            q = ln[0][arm.arm_idx]
            secs = path_seconds(arm, [q_now, q]) + (0.0 if q_home is None else path_seconds(arm, [q, q_home]))
            if best is None or secs < best[0]:
                best = (secs, ln)
        return None if best is None else best[1]

    def free(line) -> bool:
        return motion.postures_clear(arm, [line[0][arm.arm_idx], *line[1][::4], line[1][-1]], blocks)
    seen, chosen, fallback = [], None, None  # (spot, yaw, clear); (spot, yaw, line) x2
    for s_, yw in fits:
        # the hand's body and the fingers opening at the release point (a finger on
        # the rim tips the object) clear of the walls
        # (the pads' boxes raised 6 mm off the floor they are lowered to)
        at = (s_[0], s_[1], release)
        ok = first_hit(hand_box(at, yw), obstacles) is None \
            and blocked_by(Grasp("set-down", (at[0], at[1], at[2] + 0.006), yw, 0.0, 0.0, grip_half),
                           obstacles) is None
        seen.append((s_, yw, ok))
        line = line_at(s_[0], s_[1], yw, True) if ok else None
        if line is not None and free(line):
            chosen = (s_, yw, line)
            break
        if line is not None and fallback is None:
            fallback = (s_, yw, line)
    chosen = chosen or fallback
    for s_, yw, ok in (seen if chosen is None else ()):
        line = line_at(s_[0], s_[1], yw, False) if ok else None
        if line is not None:
            chosen = (s_, yw, line)
            break
    if chosen is None and seen and not any(f[2] for f in seen):
        # no spot has the hand clear (none was tried): the first reached with a line down
        chosen = next(((s_, yw, ln) for s_, yw, _ok in seen
                       if (ln := line_at(s_[0], s_[1], yw, False)) is not None), None)
    if chosen is None:  # no line planned: the first clear spot, else the first reached
        s_, yw, _ok = next((f for f in seen if f[2]), seen[0]) if seen else (spots[0], yaw, True)
        chosen = (s_, yw, None)
    return chosen
