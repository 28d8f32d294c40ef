"""Rotations and headings: quaternions (w, x, y, z, as SAPIEN's), grasp frames.

Pure math, no sapien: what the arm, the world queries and the skills share about
turning a frame. A grasp frame's z axis is the approach direction, its y axis the
direction the fingers close along.
"""

from __future__ import annotations

import math


def qmul(a, b):
    """The Hamilton product a·b of two quaternions (w, x, y, z)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def yaw_quat(yaw: float):
    """A turn by `yaw` rad about the world's z axis."""
    return (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def down_quat(yaw: float):
    """A gripper pointing straight down whose fingers close along direction `yaw`."""
    # grasp frame: z = approach, y = closing direction; Rx(pi) points z down, then yaw
    # turns y; y of Rz(yaw)·Rx(pi) is (-sin yaw, cos yaw, 0)·(-1) -> offset by pi/2
    return qmul(yaw_quat(yaw - math.pi / 2), (0.0, 1.0, 0.0, 0.0))


def grasp_quat(yaw: float, tilt: float = 0.0):
    """`down_quat(yaw)` tilted by `tilt` rad about the fingers' closing direction (the
    approach leans in the plane across it: a reach close to the arm's base)."""
    if not tilt:
        return down_quat(yaw)
    return qmul(down_quat(yaw), (math.cos(tilt / 2), 0.0, math.sin(tilt / 2), 0.0))


def quat_yaw(q) -> float:
    """The heading (rad) of a quaternion's x axis in the horizontal plane.

    >>> round(quat_yaw(yaw_quat(0.5)), 6)
    0.5
    """
    w, x, y, z = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def hand_yaw(q) -> float:
    """The fingers' closing direction of a hand whose grasp frame has orientation `q`
    (the inverse of `down_quat`'s offset)."""
    return quat_yaw(q) + math.pi / 2


def hand_tilt(q) -> float:
    """The tilt (rad) of a hand whose grasp frame has orientation `q` about its
    fingers' closing direction (the inverse of `grasp_quat`'s tilt, given its yaw
    `hand_yaw(q)`).

    >>> round(hand_tilt(grasp_quat(0.7, -0.5)), 6), round(hand_tilt(down_quat(2.0)), 6)
    (-0.5, 0.0)
    """
    w, x, y, z = down_quat(hand_yaw(q))
    rw, _rx, ry, _rz = qmul((w, -x, -y, -z), tuple(float(v) for v in q))
    if rw < 0:  # q and -q are one rotation
        rw, ry = -rw, -ry
    return 2 * math.atan2(ry, rw)


def rotation_matrix(q):
    """The rotation matrix (numpy) of a quaternion (w, x, y, z).

    >>> [round(float(v), 6) for v in rotation_matrix(yaw_quat(math.pi / 2)) @ [1.0, 0.0, 0.0]]
    [0.0, 1.0, 0.0]
    """
    import numpy as np

    return np.array(rotation_rows(q))


def rotation_rows(q) -> tuple[tuple[float, float, float], ...]:
    """`rotation_matrix(q)` as three rows of plain floats (the same numbers: quicker
    than numpy where a handful of points are turned).

    >>> rotation_rows(yaw_quat(0.0))
    ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    """
    w, x, y, z = (float(v) for v in q)
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
            (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
            (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)))
