"""The joint-space search under `osdag.physics.motion.plan`: RRT-Connect, then shortcuts.

Both work on an arm's sphere model (`motion.ArmBody`) against a `motion.Scene`; a
straight joint line is clear when every posture on it, every `CHECK_STEP` rad, is. The
search's budget is a count of posture checks (a one-item list, spent one a posture),
not wall seconds, so that a run is a pure function of the plan, the scene and the seed
however loaded the machine is (a wall-clock budget let a busy CPU cut a search short:
a different path, or none). A check costs 0.25-0.45 ms of CPU: `motion.RRT_CHECKS` =
1000 is about the 0.3 s the old wall budget allowed on a quiet core.
"""

from __future__ import annotations

import math

__all__ = ["CHECK_STEP", "RRT_STEP", "RRT_ITERS", "SHORTCUTS", "OutOfChecks", "edge_free", "rrt_connect",
           "rrt_search", "shortcut"]

#: joint-space resolution (rad, max-norm) at which a path is checked
CHECK_STEP = 0.04
#: RRT-Connect: step (rad) and iterations; shortcut tries after a path is found
RRT_STEP = 0.25
RRT_ITERS = 3000
SHORTCUTS = 60


class OutOfChecks(Exception):
    """The search spent its budget of posture checks (`motion.RRT_CHECKS`)."""


def edge_free(body, scene, a, b, held, budget=None) -> bool:
    """Whether the straight joint line a -> b is clear (checked every `CHECK_STEP`);
    `budget` (a one-item list: the posture checks left) is spent one per posture, and
    `OutOfChecks` raised when none is left."""
    import numpy as np

    n = max(1, int(math.ceil(float(np.max(np.abs(b - a))) / CHECK_STEP)))
    # the postures' spheres placed all at once (`ArmBody.spheres_many`), then checked
    # one by one in order, as far as the first that meets something, each spending one
    # check: the same answer and the same checks spent as one at a time
    qs = [a + (b - a) * k / n for k in range(1, n + 1)]
    if budget is not None:
        qs = qs[:max(0, budget[0])]
    if qs:
        cs, r = body.spheres_many(qs, held=held)
        hit = scene.collides_each(cs, r)
    for k, q in enumerate(qs):
        if budget is not None:
            budget[0] -= 1
        if hit[k] or (scene.self_check and body.arm.clashes(body.arm.seeded(q))):
            return False
    if len(qs) < n:
        raise OutOfChecks
    return True


def rrt_connect(body, scene, q0, q1, lo, hi, rng, held, budget):
    """RRT-Connect between q0 and q1 (both collision-free); a list of waypoints, or None
    when none is found within `RRT_ITERS` iterations and the posture checks `budget`
    (a one-item list, spent by `_edge_free`)."""
    try:
        return rrt_search(body, scene, q0, q1, lo, hi, rng, held, budget)
    except OutOfChecks:
        return None


def rrt_search(body, scene, q0, q1, lo, hi, rng, held, budget):
    import numpy as np

    trees = [([q0], [-1]), ([q1], [-1])]

    def nearest(tree, q):
        nodes = np.asarray(tree[0])
        return int(np.argmin(np.max(np.abs(nodes - q), axis=1)))

    def steer(a, b):
        d = b - a
        m = float(np.max(np.abs(d)))
        return b if m <= RRT_STEP else a + d * (RRT_STEP / m)

    def extend(tree, q):
        i = nearest(tree, q)
        new = steer(tree[0][i], q)
        if not edge_free(body, scene, tree[0][i], new, held, budget):
            return None, "trapped"
        tree[0].append(new)
        tree[1].append(i)
        return len(tree[0]) - 1, ("reached" if np.allclose(new, q) else "advanced")

    def connect(tree, q):
        while True:
            i, st = extend(tree, q)
            if st != "advanced":
                return i, st

    def path(tree, i):
        out = []
        while i != -1:
            out.append(tree[0][i])
            i = tree[1][i]
        return out

    for it in range(RRT_ITERS):
        a, b = trees[it % 2], trees[(it + 1) % 2]
        sample = lo + rng.random(len(lo)) * (hi - lo)
        i, st = extend(a, sample)
        if st == "trapped":
            continue
        j, st2 = connect(b, a[0][i])
        if st2 == "reached":
            pa, pb = path(a, i), path(b, j)
            p = pa[::-1] + pb[1:]
            return p if it % 2 == 0 else p[::-1]
    return None


def shortcut(body, scene, qs, rng, held):
    import numpy as np

    qs = list(qs)
    for _ in range(SHORTCUTS):
        if len(qs) <= 2:
            break
        i, j = sorted(rng.choice(len(qs), 2, replace=False))
        if j - i < 2:
            continue
        if edge_free(body, scene, qs[i], qs[j], held):
            qs = qs[: i + 1] + qs[j:]
    return [np.asarray(q) for q in qs]
