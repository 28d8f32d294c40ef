"""Self-collision of an arm, as PhysX sees it: its forearm and hand against its base column.

Fault-free runs stalled where a Panda reached close to its base with the elbow folded
(joint 4 near its limit): link 5 (the forearm) met link 1 (the column) and joint 5, at
12 N·m, could not push through ("blocked on its way to the carry height (joint error
0.20 rad at joint 5)"; 7 of 34 fault-free runs of `benchmarks/physics_calibration.py`).
IK happily returned such postures, and the motion planner's sphere model did not see
them.

`SelfModel` checks exactly the collision shapes PhysX uses: the convex hulls of the
URDF's collision meshes, read from the articulation (`link.collision_shapes`). A hull is
kept as its vertices and its support function h(d) = max over vertices of d·v on
`DIRECTIONS` fixed unit directions, so {x : d·x ≤ h(d) for every d} is a tight outer
polytope of the hull. The gap of a pair is the least, over the vertices of one hull
(put in the other's frame), of max_d (d·x − h(d)): negative when a vertex is inside.
`gap(q)` is the least over the pairs, both ways round (one forward kinematics, six
matrix products).

Checked against PhysX on 8,494 postures of seven fault-free runs (every fourth control
tick, all arms; 256 with the forearm or hand touching the column): every touching
posture has a gap < 0 (largest −1.3 mm); with `MARGIN` = 1 cm, 27 free postures
(0.3 %) are refused too (most of them moments before PhysX reports the contact). The
test is of one hull's vertices inside the other's outer polytope, both ways round: two
hulls crossing edge on edge with no vertex inside are missed (none were, above).

Only arms whose links carry the Panda's names have pairs (`FOREARM`, `COLUMN`: matched
by the end of the link's name); another arm gets no pairs and never clashes here.
"""

from __future__ import annotations

import math

from osdag.physics.geometry import rotation_matrix as _rot
from osdag.physics.geometry import rotation_rows as _rows

#: the links that met the column in the runs above, and the column's links
FOREARM = ("link5", "link6", "link7", "hand")
COLUMN = ("link0", "link1")
#: a posture whose gap is below this (m) is refused
MARGIN = 0.01
#: directions of the support function (a fixed spiral over the sphere)
DIRECTIONS = 256
#: `gap` first bounds each vertex by every FEW-th direction (16 of the 256)
FEW = 16


def _directions(n: int):
    """`n` unit vectors spread over the sphere (a Fibonacci spiral: the same every run)."""
    import numpy as np

    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    r = np.sqrt(1.0 - z * z)
    a = np.pi * (1.0 + 5 ** 0.5) * k
    return np.column_stack([r * np.cos(a), r * np.sin(a), z])



def link_vertices(link):
    """Every vertex of `link`'s convex collision shapes, scaled and placed in the link's
    own frame (one array), or None for a link with none."""
    import numpy as np

    vs = []
    for sh in link.collision_shapes:
        v = getattr(sh, "vertices", None)
        if v is None:
            continue
        pose = sh.get_local_pose()
        v = np.asarray(v, dtype=float) * np.asarray(sh.scale, dtype=float)
        vs.append(v @ _rot(pose.q).T + np.asarray(pose.p, dtype=float))
    return np.vstack(vs) if vs else None

class _Hull:
    def __init__(self, index: int, verts, dirs):
        import numpy as np

        self.index = index
        self.v = verts  # (n, 3) in the link frame
        self.h = (verts @ dirs.T).max(axis=0)  # support values
        self.centre = verts.mean(axis=0)
        self.radius = float(np.linalg.norm(verts - self.centre, axis=1).max())
        self.centre_xyz = tuple(float(v) for v in self.centre)


class SelfModel:
    """An arm's self-collision pairs from its articulation's collision hulls."""

    def __init__(self, articulation, pin):
        import numpy as np

        self.pin = pin
        self.dirs = _directions(DIRECTIONS)
        self._few = self.dirs[::FEW]
        hulls: dict[str, _Hull] = {}
        for i, ln in enumerate(articulation.links):
            V = link_vertices(ln)
            if V is not None:
                hulls[ln.name] = _Hull(i, V, self.dirs)

        def pick(ends):
            return [h for n, h in hulls.items() if any(n.endswith(e) for e in ends)]
        self.fore, self.column = pick(FOREARM), pick(COLUMN)
        self.pairs = [(f, c) for f in self.fore for c in self.column]

    def gap(self, q_full) -> float:
        """The least gap (m, negative: overlap) between the paired hulls at full joint
        positions `q_full`, or `MARGIN` when every pair is at least that far apart (by
        their bounding spheres); inf when the arm has no pairs."""
        import numpy as np

        if not self.pairs:
            return float("inf")
        pin = self.pin
        pin.compute_forward_kinematics(np.asarray(q_full, dtype=float))
        # the links' frames and the hulls' centres in plain floats (a numpy call on three
        # numbers costs more than the sums): most pairs end at the bounding spheres
        rows, centre = {}, {}
        for h in self.fore + self.column:
            p = pin.get_link_pose(h.index)
            R, t = _rows(p.q), p.p.tolist()
            rows[h.index] = (R, t)
            cx, cy, cz = h.centre_xyz
            centre[h.index] = tuple(r[0] * cx + r[1] * cy + r[2] * cz + t[k] for k, r in enumerate(R))
        frame = {}  # hull index -> (R, t, centre) as arrays, when a pair needs them
        placed = {}  # hull index -> its vertices in the base frame, when a pair needs them

        def framed(h):
            if h.index not in frame:
                R, t = rows[h.index]
                frame[h.index] = (np.array(R), np.array(t, dtype=float), np.array(centre[h.index]))
            return frame[h.index]

        def world(h):
            if h.index not in placed:
                R, t, _c = framed(h)
                placed[h.index] = h.v @ R.T + t
            return placed[h.index]
        best = float(MARGIN)
        for f, c in self.pairs:
            if math.dist(centre[f.index], centre[c.index]) >= f.radius + c.radius + MARGIN:
                continue  # the bounding spheres are apart
            for other, h, (R, t, ch) in ((world(f), c, framed(c)), (world(c), f, framed(f))):
                # only vertices within h's bounding sphere (plus the margin) can be near it
                near = np.einsum("ij,ij->i", other - ch, other - ch) < (h.radius + MARGIN) ** 2
                if near.any():
                    x = (other[near] - t) @ R
                    # a vertex's value over every FEW-th direction bounds its value over
                    # all from below: one not below `best` there cannot lower it
                    x = x[((x @ self._few.T) - h.h[::FEW]).max(axis=1) < best + 1e-9]
                    if len(x):
                        best = min(best, float(((x @ self.dirs.T) - h.h).max(axis=1).min()))
        return best

    def clashes(self, q_full) -> bool:
        """Whether the posture puts the forearm or hand within `MARGIN` of the column."""
        return self.gap(q_full) < MARGIN
