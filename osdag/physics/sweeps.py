"""Arms that share space: the volume a committed motion sweeps, and whether a move meets it.

Every motion an arm follows is committed while it runs (`PhysicsWorld.sweeps`: its
joint waypoints). `sweep_spheres` is the arm's sphere model (`motion.ArmBody`) along
such a motion, merged on a 2 cm grid; `path_spheres` the spheres of a path a move would
follow; `in_the_way` names the other arm whose committed motion a path meets, or whose
body stands working where it ends (`osdag.physics.share` waits while there is one);
`meets_arm`, `at_rest`, `tucked` ask about another arm where it stands. Re-exported by
`osdag.physics.motion` (`motion.in_the_way`, ...), where they were written first.
"""

from __future__ import annotations

import math


def body_of(arm):
    """`motion.body_of` (imported when first asked: motion re-exports this module)."""
    from osdag.physics.motion import body_of as _body_of

    return _body_of(arm)


#: the other arms' committed motions are checked at this joint-space step (rad)
SWEEP_STEP = 0.04


def sweep_spheres(world, other):
    """The spheres `other` arm sweeps along the motion it follows now (its committed
    joint waypoints, `PhysicsWorld.sweeps`), base column included, merged on a 2 cm grid;
    None when it stands still. Worked out once per motion."""
    import numpy as np

    qs = world.sweeps.get(other.id)
    if qs is None:
        return None
    cache = getattr(world, "_sweep_cache", {})
    world._sweep_cache = cache
    hit = cache.get(other.id)
    if hit is not None and hit[0] is qs:
        return hit[1]
    out = _merged(path_spheres(other, qs, held=world.carrying.get(other.id), base_column=True, first=True))
    cache[other.id] = (qs, out)
    return out


def _merged(cr):
    """Spheres (c, r) merged on a 2 cm grid: one per cell, the largest radius, grown by
    the cell's half diagonal."""
    import numpy as np

    c, r = cr
    keys = np.round(c / 0.02).astype(np.int64)
    _u, idx, inv = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    rr = np.zeros(len(idx))
    np.maximum.at(rr, inv.ravel(), r)
    return _u * 0.02, rr + 0.0175


def path_spheres(arm, path, held=None, base_column: bool = False, first: bool = False):
    """Every sphere of `arm` along the joint path `path` sampled at `SWEEP_STEP` (from the
    first step on; `first` includes the start), stacked: (centres, radii)."""
    import numpy as np

    body = body_of(arm)
    qs = [np.asarray(q, dtype=float) for q in path]
    steps = qs[:1] if first or len(qs) < 2 else []
    for a, b in zip(qs, qs[1:]):
        n = max(1, int(math.ceil(float(np.max(np.abs(b - a))) / SWEEP_STEP)))
        steps += [a + (b - a) * k / n for k in range(1, n + 1)]
    c, r = body.spheres_many(steps, base_column=base_column, held=held)
    return c.reshape(-1, 3), np.tile(r, len(steps))


def _meets(c, r, sc, sr) -> bool:
    """Whether spheres (c, r) meet any of spheres (sc, sr) (a box prefilter, then
    squared distances by one matrix product per block)."""
    import numpy as np

    lo, hi = sc.min(axis=0) - 0.15, sc.max(axis=0) + 0.15
    near = np.all((c >= lo) & (c <= hi), axis=1)
    if not near.any():
        return False
    c, r = c[near], r[near]
    # two meet only where every coordinate differs by less than their radii: keep the
    # spheres of each set within the other set's bounding box grown by those (exact)
    g = float(sr.max())
    near = np.all((c >= sc.min(axis=0) - r[:, None] - g) & (c <= sc.max(axis=0) + r[:, None] + g), axis=1)
    if not near.any():
        return False
    c, r = c[near], r[near]
    g = float(r.max())
    near = np.all((sc >= c.min(axis=0) - sr[:, None] - g) & (sc <= c.max(axis=0) + sr[:, None] + g), axis=1)
    if not near.any():
        return False
    sc, sr = sc[near], sr[near]
    # both sets sorted by x: a block of `MEETS_BLOCK` of (c, r) can meet only the
    # spheres of (sc, sr) within its x span grown by the radii (exact, as above), and
    # the first block with a pair that meets ends it (most calls meet: 6 -> 1 ms)
    o = np.argsort(sc[:, 0], kind="stable")
    sc, sr = sc[o], sr[o]
    o = np.argsort(c[:, 0], kind="stable")
    c, r = c[o], r[o]
    sx = sc[:, 0]
    cc = (c * c).sum(axis=1)
    ss = (sc * sc).sum(axis=1)
    g = float(sr.max())
    for k in range(0, len(c), MEETS_BLOCK):
        cb, rb = c[k:k + MEETS_BLOCK], r[k:k + MEETS_BLOCK]
        reach = float(rb.max()) + g
        a = int(np.searchsorted(sx, cb[0, 0] - reach, side="left"))
        b = int(np.searchsorted(sx, cb[-1, 0] + reach, side="right"))
        if a >= b:
            continue
        d2 = cc[k:k + MEETS_BLOCK, None] + ss[None, a:b] - 2.0 * (cb @ sc[a:b].T)
        lim = rb[:, None] + sr[None, a:b]
        if (d2 < lim * lim).any():
            return True
    return False


#: `_meets` checks the spheres of a path this many at a time
MEETS_BLOCK = 128


def at_rest(arm) -> bool:
    """Whether `arm` stands at (within `AT_REST` rad of) its home or tucked posture
    (parked: waiting for it to move is no use); by its commanded joints (`Arm.commanded`)."""
    import numpy as np

    q = np.asarray(arm.commanded(), dtype=float)
    return any(float(np.max(np.abs(q - rest[arm.arm_idx]))) <= AT_REST for rest in (arm.tucked, arm.home))


def tucked(arm) -> bool:
    """Whether `arm` stands within `AT_REST` rad of its tucked posture (commanded joints)."""
    import numpy as np

    q = np.asarray(arm.commanded(), dtype=float)
    return float(np.max(np.abs(q - arm.tucked[arm.arm_idx]))) <= AT_REST


def meets_arm(other, spheres, start=None, q=None) -> bool:
    """Whether `other` arm's body where it stands now (base column included; at arm
    joints `q` when given) meets `spheres` (centres, radii: `path_spheres` of another
    arm's path); with `start` (the spheres of that path's first posture) those of its
    spheres the start already touches are left out (as `plan` leaves out the contacts a
    move begins with)."""
    import numpy as np

    c, r = body_of(other).spheres(other.commanded() if q is None else q, base_column=True)
    if start is not None:
        keep = np.array([not _meets(start[0], start[1], c[i:i + 1], r[i:i + 1]) for i in range(len(c))])
        c, r = c[keep], r[keep]
        if not len(c):
            return False
    return _meets(*spheres, c, r)


#: how near its home or tucked posture (rad, any joint) an arm counts as parked (an arm
#: just built sags 0.17 rad from home at joint 6 before its drives settle)
AT_REST = 0.25


def in_the_way(world, arm, path, held=None, mine=None):
    """The other arm whose committed motion (`sweep_spheres`) the joint path `path` of
    `arm` would meet, or whose body stands where the path ends while it works (it is
    away from its rest posture and not itself waiting: no two arms wait for each
    other); None when no arm is
    in the way. `mine`: the path's `path_spheres`, when known. `osdag.physics.skills.
    joint_move` waits while one is."""
    import numpy as np

    if len(world.arms) < 2:
        return None
    c_all, r_all = mine if mine is not None else path_spheres(arm, path, held)
    c_end, r_end = None, None
    for other in world.arms.values():
        if other is arm:
            continue
        sw = sweep_spheres(world, other)
        if sw is not None and _meets(c_all, r_all, *sw):
            return other.id
        if sw is None and other.id not in world.waiting_for:  # a waiting arm is not waited for
            q_o = np.asarray(other.commanded(), dtype=float)
            if not at_rest(other):
                if c_end is None:
                    c_end, r_end = body_of(arm).spheres(np.asarray(path[-1], dtype=float), held=held)
                oc, orr = body_of(other).spheres(q_o, base_column=True, held=world.carrying.get(other.id))
                if _meets(c_end, r_end, oc, orr):
                    return other.id
    return None
