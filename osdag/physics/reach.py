"""Reach by the arm's kinematics: every grasp and set-down a plan will ask for, by IK.

`reach_problems(plan)` rolls the (valid) plan forward symbolically
(`osdag.core.validate.roll_forward`), builds its world once (no clock runs) and, task
by task, asks the arm doing it what execution will ask: a pick needs a grasp candidate
that is clear and has a planned descent (`osdag.physics.skills.choose_grasp`, the very
function a pick uses) where the object will be by then; a place needs a free spot of
the destination reachable at the carry height and at the release height; a handoff
the same over the stand; open/close the handle. Objects are moved in this scratch
world as the roll-forward moves them (into the destination's first free spot, onto the
stand), so a later pick is checked where the object will lie. A `Problem` per task
that fails, naming the robot, the object and where. Each joint move the executor
makes between those (from where the arm's last task left it to above the grasp, with
the object to above the set-down, then to its tucked posture) is asked of the motion
planner too (`motion.plan`, the other arms left out: they move at run time): a move
with no collision-free path by its model is refused, with what the straight move meets.

`osdag validate` runs it where the physics extra is installed (and says so); without
it, reach is the radius check of `osdag.core.world`.
"""

from __future__ import annotations

import math

from osdag.errors import Problem
from osdag.model import Plan
from osdag.physics import motion


def _move(w, oid: str, pos) -> None:
    import sapien

    b = w.bodies[oid]
    if b.entity is not None and b.dynamic:
        b.entity.set_pose(sapien.Pose([float(v) for v in pos]))


def reach_problems(plan: Plan) -> list[Problem]:
    """A problem for every task whose arm cannot reach what the task asks of it."""
    import numpy as np

    from osdag.core.validate import roll_forward
    from osdag.physics import skills
    from osdag.physics.build import build
    from osdag.shapes import DRAWER_OPEN_TO

    rf = roll_forward(plan)
    w = build(plan.scene)
    file = str(plan.source) if plan.source else None
    out: list[Problem] = []
    #: robot → the arm joints where its last task leaves it (None: not known) and what
    #: it holds (the held sphere, `skills.held_sphere`'s form)
    at = {rid: (a.arm_qpos().copy(), None) for rid, a in w.arms.items()}
    for tid in rf.order:
        t = plan.task(tid)
        arm = w.arms.get(rf.robot_of[tid])

        def bad(msg: str, who: bool = True, why: str = "IK") -> None:
            msg = f"robot {rf.robot_of[tid]}: {msg}" if who else msg
            out.append(Problem(file, f"{msg} ({why})", line=t.line, task=tid))

        def no_path(q_goal, what: str, exclude=(), held=None) -> bool:
            """Whether the executor's joint move of `arm` from where its last task left
            it to `q_goal` has no path by the planner's model (`motion.plan`, the other
            arms left out: they move at run time); refused with the reason."""
            q0 = at[arm.id][0]
            if q0 is None:
                return False
            _path, clear = motion.plan(w, arm, q_goal, exclude=exclude, held=held, others=False, q_start=q0)
            if clear:
                return False
            bad(f"no collision-free joint path to {what} (the straight move meets "
                f"{w.motion.last_block or 'an obstacle'} and the motion search finds no way round it)",
                why="motion planner")
            return True
        if t.action in ("open", "close") and t.object in w.bodies and w.bodies[t.object].kind == "drawer":
            if arm is not None:
                h = w.handle_position(t.object)
                if arm.ik([h[0], h[1], h[2] + skills.APPROACH], w.bodies[t.object].yaw + math.pi / 2) is None:
                    bad(f"cannot reach {t.object}'s handle at [{h[0]:.3f}, {h[1]:.3f}, {h[2]:.3f}]")
                at[arm.id] = (None, None)  # where a drawer's pull leaves the arm: not followed here
            b = w.bodies[t.object]
            if t.action == "open":  # later places go into the open tray
                b.articulation.set_qpos([DRAWER_OPEN_TO])
            else:
                b.articulation.set_qpos([0.0])
            continue
        if t.object not in w.bodies or not w.bodies[t.object].dynamic:
            continue
        half_z = w.bodies[t.object].spec.half[2]
        if t.action == "pick":
            if arm is not None:
                g = skills.choose_grasp(w, arm, t.object)
                p = w.position(t.object)
                if g[0] is None:
                    bad(f"{g[1]} (it lies at [{p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}])", who=False)
                    at[arm.id] = (None, None)
                    continue
                q_above = g[2][0][arm.arm_idx]
                if no_path(q_above, f"above its grasp of {t.object}", exclude=(t.object,)):
                    at[arm.id] = (None, None)
                    continue
                # the pick ends back above the grasp, holding the object
                held = (np.asarray(p, dtype=float) - np.asarray(g[0].point, dtype=float),
                        float(max(w.bodies[t.object].spec.half)))
                at[arm.id] = (np.asarray(q_above, dtype=float), held)
            continue
        dest = t.destination
        if dest in w.arms or dest in {r.id for r in plan.scene.robots}:  # a handoff
            x, y, top = w.stands.get((rf.robot_of[tid], dest), plan.scene.handoff_point(rf.robot_of[tid], dest))
            spots, floor, rim = [(x, y)], top, top
        elif dest in w.bodies:
            _c, _yaw, _hx, _hy, floor, rim = w.inner(dest)
            spots = w.free_spots(t.object, dest, arm.robot.base if arm is not None else None)
        else:
            continue
        if arm is not None:
            carry = max(rim, floor) + skills.CARRY_CLEARANCE + half_z
            release = floor + 0.012 + half_z
            drawer = dest in w.bodies and w.bodies[dest].kind == "drawer"
            yaw = w.bodies[dest].yaw + math.pi / 2 if drawer else arm_yaw(arm, spots[0])
            # the question the place asks (`choose.choose_setdown`: a spot, the hand's
            # yaw and its line down); where it plans no line, the place lowers on a line
            # or, where the line has no IK solution, by a joint move: IK at both heights
            p0 = w.position(t.object)
            spot, yw, line = skills.choose_setdown(
                w, arm, t.object, dest if dest in w.bodies else "", spots, carry, release, yaw,
                fixed_yaw=drawer, turn_with=dest in w.bodies and w.bodies[dest].kind in ("bowl", "box"),
                home_after=True, ee=(float(p0[0]), float(p0[1]), carry))
            if line is None and any(arm.ik([spot[0], spot[1], z], yw) is None for z in (carry, release)):
                bad(f"cannot set {t.object} down in {dest}: no spot of its {len(spots[:12])} reachable "
                    f"at the carry height {carry:.3f} m and down at {release:.3f} m")
                continue
            if line is not None:
                # the carry: from above the grasp (where the pick left the arm) to above
                # the spot, holding the object; then home (tucked) with the hand empty
                if no_path(line[0][arm.arm_idx], f"above its set-down of {t.object} in {dest}",
                           exclude=(t.object,), held=at[arm.id][1]):
                    continue
                at[arm.id] = (np.asarray(line[0][arm.arm_idx], dtype=float), None)
                if no_path(arm.tucked[arm.arm_idx], f"its tucked posture after setting {t.object} down",
                           exclude=(t.object,)):
                    continue
                at[arm.id] = (np.asarray(arm.tucked[arm.arm_idx], dtype=float), None)
            else:
                at[arm.id] = (None, None)
            spots = [spot]
        _move(w, t.object, (spots[0][0], spots[0][1], floor + half_z + 0.002))
    return out


def arm_yaw(arm, spot) -> float:
    """The closing direction across the arm's radial toward `spot` (how a carry
    arrives when the destination does not set it)."""
    return math.atan2(spot[1] - arm.robot.base[1], spot[0] - arm.robot.base[0]) + math.pi / 2
