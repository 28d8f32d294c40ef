"""Straight lines of the grasp frame, planned in joint space before the arm moves.

`line_seconds` (how long a line of so many metres takes), `plan_line` (the joint path of
a straight Cartesian line, IK at every step, refused where IK jumps branches) and
`plan_descent` (the posture above a grasp and the planned line down from it, over
several IK seeds). Pure planning: no clock runs, nothing moves; the skill handlers
(`osdag.physics.skills`, which re-exports these names) follow what they plan, and
`osdag.physics.reach` asks the same questions before a run.
"""

from __future__ import annotations

import math

from osdag.physics.arm import Arm
from osdag.physics.motion import MINJERK_PEAK, body_of, path_seconds

#: Cartesian speed (m/s) of straight lines; joint speeds and accelerations are bounded
#: by the URDF's velocity and effort limits (`osdag.physics.motion.path_seconds`)
LINE_SPEED = 0.30
#: the shortest straight line (s), however short the way
LINE_MIN = 0.3
APPROACH = 0.10  # height of the approach point above a grasp (m)
#: IK spacing (m) of a planned descent onto a grasp, and the most any joint may move
#: (rad) between two of its steps (more: IK jumped to another branch)
DESCENT_STEP = 0.005
MAX_JUMP = 0.25
#: a planned line down slower than this many times `line_seconds` sends `plan_descent`
#: on to the other IK postures above the grasp for a quicker one
SLOW_LINE = 1.5


def line_seconds(metres: float) -> float:
    """How long a straight line of `metres` takes at `LINE_SPEED` (min-jerk peak)."""
    return max(LINE_MIN, MINJERK_PEAK * metres / LINE_SPEED)


def plan_line(arm: Arm, q_start, start, end, yaw: float, step: float = 0.02, tilt: float = 0.0,
              max_jump: float | None = None):
    """The joint path of a straight Cartesian line of the grasp frame from `start` (where
    full joint positions `q_start` put it) to `end`: (path, None), or (None, the first
    point on the line with no IK solution — or, with `max_jump`, where a joint would
    jump by more than that between two steps: IK switching branches, a wrist flip)."""
    import numpy as np

    start = np.asarray(start, dtype=float)
    end = np.asarray(end, dtype=float)
    dist = float(np.linalg.norm(end - start))
    n = max(1, int(math.ceil(dist / step)))
    seed = np.asarray(q_start, dtype=float)
    qs = [seed[arm.arm_idx]]
    for k in range(1, n + 1):
        p = start + (end - start) * k / n
        # with a jump limit, one solve from the last step (`Arm.ik_step`): a solution
        # from any other seed would be a jump (a failed step cost every seed twice over)
        # (self-collision checked every other 5 mm step and at the end: the check keeps a
        # 1 cm margin, and half the time went into it)
        q = arm.ik(p, yaw, seed=seed, tilt=tilt) if max_jump is None else \
            arm.ik_step(p, yaw, seed, tilt, check=k % 2 == 0 or k == n)
        if q is None or (max_jump is not None
                         and float(np.max(np.abs(q[arm.arm_idx] - qs[-1]))) > max_jump):
            return None, p
        seed = q
        qs.append(q[arm.arm_idx])
    return qs, None


def plan_descent(arm: Arm, above, grasp, yaw: float, tilt: float = 0.0, *, nearest_only: bool = False,
                 quickest: bool = False, flip: bool = True):
    """Joint positions above a grasp point and the joint path of the straight line
    down from there, planned before the arm moves; None when there is none.

    The IK solution above nearest the arm's current joints is tried first; when no
    straight line down exists from it (an arm left in an odd posture by a failed try),
    the solution nearest the home posture, then ones from the other IK seeds — unless
    `nearest_only` (those may be far round from where the arm is). With `quickest` (a
    pick), a workable line that is slow (more than `SLOW_LINE` times `line_seconds`: a
    posture reached by a long turn can need a lot of joint travel to go straight down)
    sends it on to the next posture too, and of those with a line the quickest wins: the
    joint move there plus the line down and back up, each timed by `motion.path_seconds`.
    (Not for a place: its posture above decides how the wrist meets the destination.)
    `flip` as for `Arm.ik`: the hand at `yaw` or half a turn round, whichever is nearer."""
    import numpy as np

    body = body_of(arm)
    now = arm.qpos()[arm.arm_idx]
    least = line_seconds(float(np.linalg.norm(np.asarray(above, dtype=float) - np.asarray(grasp, dtype=float))))
    best = None  # (seconds, q, qs)
    tried = []

    def from_seed(seed):
        # one solve per hand yaw from this seed alone, the nearest to it (`Arm.ik` would
        # fall back to every other seed: the postures the first call found already)
        import numpy as np

        # the nearest solution that does not clash (`Arm.clashes`, the costly check:
        # asked nearest first, only as far as needed); none when every solution folds
        # the wrist into the column (`self_clash`: the loop below would skip any of
        # them; near the base most do)
        got = [q for y in ((yaw, yaw + math.pi) if flip else (yaw,))
               if (q := arm.ik_step(above, y, seed, tilt, check=False)) is not None]
        if all(body.self_clash(q[arm.arm_idx]) for q in got):
            return None
        got.sort(key=lambda q: float(np.max(np.abs((q - seed)[arm.arm_idx]))))
        return next((q for q in got if not arm.clashes(q)), None)

    def cands():
        first = arm.ik(above, yaw, flip=flip, tilt=tilt)  # every seed: none, no posture above
        yield first
        if nearest_only or first is None:
            return
        yield from_seed(arm.home)
        for extra in arm.seed_poses[1:]:
            yield from_seed(arm.seeded(extra))
    for q in cands():
        if q is None or any(float(abs(q - t).max()) < 1e-3 for t in tried):
            continue
        tried.append(q)
        if best is not None and path_seconds(arm, [now, q[arm.arm_idx]]) + 2 * least >= best[0]:
            continue  # even a quick line down could not make this posture the quickest
        # a posture above that already folds the wrist into the column fails the check
        # below whatever its line (the line's first posture is it): not planned at all
        # (near the base, 248 of 250 such rejections were of the posture above)
        if body.self_clash(q[arm.arm_idx]):
            continue
        # fine steps: close to the base a 2 cm step in joint space bows the line by a
        # centimetre or more, enough for a finger to knock the object away
        qs, _p = plan_line(arm, q, above, grasp, yaw, step=DESCENT_STEP, tilt=tilt, max_jump=MAX_JUMP)
        # a descent that folds the wrist into the arm's own base column stalls there
        if qs is None or any(body.self_clash(v) for v in qs[::4] + [qs[-1]]):
            continue
        if not quickest:
            return q, qs
        line = max(least, path_seconds(arm, qs))  # as `follow_line` times it
        secs = path_seconds(arm, [now, q[arm.arm_idx]]) + 2 * line
        if best is None or secs < best[0]:
            best = (secs, q, qs)
        if line <= SLOW_LINE * least:  # the first workable posture, or a quick one
            break
    return None if best is None else best[1:]
