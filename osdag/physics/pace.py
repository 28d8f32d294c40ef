"""How fast an arm's planned motion may run: minimum-jerk timing within the URDF's limits.

A joint motion along waypoints is timed as one minimum-jerk run: no joint faster than
`VELOCITY_SHARE` of its URDF velocity limit, and, with the arm's mass matrix along the
path, no joint needing more than `EFFORT_SHARE` of its URDF effort to accelerate it
(`path_seconds`). The executor's joint moves and lines (`osdag.physics.lines`), its
grasp choice (`osdag.physics.choose`) and the kinematic dry run all time motions so.
"""

from __future__ import annotations

import math

__all__ = ["VELOCITY_SHARE", "EFFORT_SHARE", "MINJERK_PEAK", "MINJERK_ACCEL", "path_seconds"]

#: share of the URDF velocity limit a planned motion may reach, and of its effort
#: limit the acceleration may take (the rest: what the drives need to track, and what
#: a held object weighs)
VELOCITY_SHARE = 0.7
EFFORT_SHARE = 0.5
#: a minimum-jerk move's peak speed and acceleration over D/T and D/T²
MINJERK_PEAK = 1.875
MINJERK_ACCEL = 5.7735


def path_seconds(arm, qs) -> float:
    """The shortest time a minimum-jerk run along joint waypoints `qs` may take:
    every joint under `VELOCITY_SHARE` of its URDF velocity limit, and the torque to
    accelerate the arm (mass matrix at each waypoint) under `EFFORT_SHARE` of its
    effort limit."""
    import numpy as np

    qs = [np.asarray(q, dtype=float) for q in qs]
    seg = [b - a for a, b in zip(qs, qs[1:])]
    total = sum(float(np.linalg.norm(s)) for s in seg)
    if total <= 1e-9:
        return 0.0
    vmax = np.asarray(arm.vmax) * VELOCITY_SHARE
    effort = np.asarray(arm.effort) * EFFORT_SHARE
    t = 0.0
    for a, s in zip(qs, seg):
        n = float(np.linalg.norm(s))
        if n <= 1e-12:
            continue
        u = np.abs(s) / n  # joint speed per unit of path speed
        t = max(t, MINJERK_PEAK * total * float(np.max(u / vmax)))
        full = arm.seeded(a)
        M = np.asarray(arm.pin.compute_generalized_mass_matrix(full))[np.ix_(arm.arm_idx, arm.arm_idx)]
        tau = np.abs(M @ (s / n))  # torque per unit of path acceleration
        t = max(t, math.sqrt(MINJERK_ACCEL * total * float(np.max(tau / effort))))
    return t
