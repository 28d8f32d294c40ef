"""Obstacle-aware arm motion: collision checks, RRT-Connect in joint space, timing.

Why this planner: `mplib` (SAPIEN's own) needs numpy < 2 and SAPIEN 3.0.3 here runs
on numpy 2; OMPL's and coal's Python wheels would add a second kinematics and mesh
stack beside SAPIEN's pinocchio model, which the arms already use for IK. So the
planner is a plain RRT-Connect (Kuffner & LaValle 2000) in the arm's joint space, with
shortcutting, on that same pinocchio model: forward kinematics gives the link frames,
and the arm is checked as spheres against the world as boxes.

The collision model (`ArmBody`): spheres along the arm's skeleton (the segments
between successive link origins, `LINK_RADIUS`), the hand's width (`HAND_SPHERES`) and
its open fingers, and a held object as one sphere at its place in the hand. The world:
`PhysicsWorld.boxes()` (the table top, bowl and box walls and floors, the drawer's
cabinet and tray where its slide is now, the stands, pedestals, every object but the
one being picked or carried) and the other arms' bodies where they are now (their
spheres, base column included). Boxes the arm already touches at the start of a
move, or will touch at its end (the table under a grasp, the object being let go),
are the contacts the move begins or ends with, not in its way: they are left out;
another arm never is.
Self-collision is checked where it stalled the arm: the forearm or hand against the
arm's own base column, on the collision hulls PhysX uses (`Arm.clashes`,
`selfcollide`): IK returns no such posture and a path passes through none (unless
the move starts or ends in one); a grasp's descent also may not fold the wrist
(links 5–6) near the column's axis (`ArmBody.self_clash`, `skills.plan_descent`).
Other self-contacts PhysX shows as tracking error, a failed move.

Arms that share space (issue 27): every motion an arm follows is committed while it
runs (`PhysicsWorld.sweeps`: its joint waypoints); before a joint-space move starts,
`in_the_way` checks it against the swept volume of every other arm's committed motion
and against an arm working where it ends, and the move waits until the way is clear
(`skills.joint_move`); a move that starts or ends touching another arm by the model
leaves out just the spheres touched and is searched around the rest.

`plan(world, arm, q_goal, ...)` returns the straight joint-space line when it is clear
(most moves: no planning cost), else an RRT-Connect path (seeded per world tick and
budgeted in posture checks, `RRT_CHECKS`, not seconds: a run is the same every time,
however loaded the machine), else the straight line again with `planned=False` (the
move is tried, physics judges it). `path_seconds` times a path so that no joint passes
its URDF velocity limit (scaled by `VELOCITY_SHARE`) and, with the arm's mass matrix
along the path, no joint needs more than `EFFORT_SHARE` of its URDF effort to
accelerate (gravity is compensated separately, `Arm.compensate`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

from osdag.physics.geometry import rotation_matrix as _rot
from osdag.physics.selfcollide import link_vertices

#: radius (m) of the spheres along the arm's skeleton, and their spacing
LINK_RADIUS = 0.06
SPHERE_STEP = 0.05
#: the links as spheres fitted to their own collision hulls (`ArmBody._hull_layout`),
#: not the skeleton between link origins: on the Panda, the skeleton's 6 cm spheres
#: left hull vertices of links 1–5 up to 7 cm outside (the forearm's elbow end lies
#: 8 cm off the line between link origins; walls~202: a carried apple met the other
#: arm's link 5 where the model saw 5 cm to spare)
HULL_SPHERES = True
#: the hand: sphere centres in the hand link's frame (across the fingers, along the
#: approach) and their radius; the open fingers as small spheres by the grasp point.
#: Two rows of five: every vertex of the Panda hand's collision hull (21 cm across,
#: 9 cm along the approach) lies inside one, 3 mm to spare (three spheres in one row
#: left its lower corners 3.8 cm out: one met a handoff stand, task5 layout 103)
HAND_SPHERES = tuple((across, up) for up in (0.0, 0.04) for across in (0.0, 0.045, -0.045, 0.08, -0.08))
HAND_RADIUS = 0.035
FINGER_RADIUS = 0.012
FINGER_OUT = 0.045
#: self-collision, as the Panda shows it folded close to its base: the wrist (links
#: from the fifth on) nearer the base column's axis than this (m), below the column's
#: top plus `COLUMN_ABOVE`, meets the column (PhysX holds it there, the joint stalls)
WRIST_CLEAR = 0.2
COLUMN_ABOVE = 0.1
#: the search's constants (`osdag.physics.rrt`): CHECK_STEP, RRT_STEP, RRT_ITERS,
#: SHORTCUTS; RRT_CHECKS — the posture checks one `plan` may spend — is read here, at
#: each search, so it can be changed on this module
from osdag.physics.rrt import CHECK_STEP, RRT_ITERS, RRT_STEP, SHORTCUTS  # noqa: E402
from osdag.physics.rrt import OutOfChecks as _OutOfChecks  # noqa: E402,F401
from osdag.physics.rrt import edge_free as _edge_free  # noqa: E402
from osdag.physics.rrt import rrt_connect as _rrt_connect  # noqa: E402
from osdag.physics.rrt import rrt_search as _rrt_search  # noqa: E402,F401
from osdag.physics.rrt import shortcut as _shortcut  # noqa: E402

RRT_CHECKS = 1000
#: how fast a planned motion may go (`osdag.physics.pace`): VELOCITY_SHARE, EFFORT_SHARE,
#: MINJERK_PEAK, MINJERK_ACCEL and `path_seconds`
from osdag.physics.pace import EFFORT_SHARE, MINJERK_ACCEL, MINJERK_PEAK, VELOCITY_SHARE  # noqa: E402,F401
from osdag.physics.pace import path_seconds  # noqa: E402,F401


@dataclass
class MotionStats:
    """How the moves of a run were found: straight, planned, or not found."""

    straight: int = 0
    planned: int = 0
    unplanned: int = 0  # straight line collides and no path was found: tried anyway
    seconds: float = 0.0  # wall seconds spent planning
    cpu: float = 0.0  # CPU seconds of this process spent planning
    checks: int = 0  # RRT posture checks spent (the search's budget is `RRT_CHECKS` each)
    notes: list[str] = field(default_factory=list)
    #: what the last move found no path around ("another arm", a box's name), or ""
    last_block: str = ""


class ArmBody:
    """An arm's collision spheres at given joint positions (world frame)."""

    def __init__(self, arm):
        import numpy as np

        self.arm = arm
        names = [ln.name for ln in arm.art.links]
        fingers = {ln.name for ln in arm.finger_links}
        self.chain = [i for i, n in enumerate(names[: arm.ee_index + 1]) if n not in fingers]
        self.hand = next((i for i, n in enumerate(names) if n.endswith("hand")), arm.ee_index)
        self.R = _rot(arm.base_pose.q)
        self.t = np.asarray(arm.base_pose.p, dtype=float)

    def self_clash(self, q_arm) -> bool:
        """Whether the arm folds its wrist into its own base column at `q_arm` (see
        `WRIST_CLEAR`); only for 7-joint arms (the Panda's layout)."""
        import numpy as np

        if self.arm.n_arm != 7 or len(self.chain) < 7:
            return False
        pin = self.arm.pin
        pin.compute_forward_kinematics(self.arm.seeded(q_arm))
        pts = [np.asarray(pin.get_link_pose(i).p, dtype=float) for i in self.chain]
        top = pts[1][2] + COLUMN_ABOVE
        return any(float(np.hypot(p[0], p[1])) < WRIST_CLEAR and p[2] < top for p in pts[5:7])

    def _layout(self):
        """Which link origins make the skeleton's segments, and where along each the
        spheres sit (fixed by the kinematics: worked out once, at the home posture);
        with `HULL_SPHERES` the links' own spheres instead (`_hull_layout`)."""
        import numpy as np

        if HULL_SPHERES and self._hull_layout():
            return

        pin = self.arm.pin
        pin.compute_forward_kinematics(self.arm.home)
        pts = [np.asarray(pin.get_link_pose(i).p, dtype=float) for i in self.chain]
        hand_p = np.asarray(pin.get_link_pose(self.hand).p, dtype=float)
        keep = [0]
        for k in range(1, len(pts)):
            if np.linalg.norm(pts[k] - pts[keep[-1]]) > 1e-3:
                keep.append(k)
        ia, ib, f = [], [], []
        for seg, (u, v) in enumerate(zip(keep, keep[1:])):
            if np.linalg.norm(pts[u] - hand_p) < 1e-3:
                break  # the hand and fingers have spheres of their own
            n = max(1, int(math.ceil(np.linalg.norm(pts[v] - pts[u]) / SPHERE_STEP)))
            for k in range(n + 1):
                ia.append(u)
                ib.append(v)
                f.append(k / n)
        first = [i for i, u in enumerate(ia) if u != keep[0]]
        self._ia, self._ib, self._f = np.array(ia), np.array(ib), np.array(f)[:, None]
        self._upper = np.array(first)  # the spheres above the base column
        self._hand = np.array([[0.0, across, up] for across, up in HAND_SPHERES])
        self._fingers = np.array([[0.0, side * FINGER_OUT, -0.01] for side in (-1, 1)])
        self._radii = np.concatenate([np.full(len(ia), LINK_RADIUS), np.full(len(HAND_SPHERES), HAND_RADIUS),
                                      np.full(2, FINGER_RADIUS)])

    def _hull_layout(self) -> bool:
        """Spheres fitted to each link's collision hulls (what PhysX collides), in the
        link's frame: along the hull's principal axis every `SPHERE_STEP`, each as big as
        the farthest hull vertex nearest to it; the base and first link are the base
        column. False when the links carry no hull vertices (then the skeleton)."""
        import numpy as np

        arm = self.arm
        fingers = {ln.name for ln in arm.finger_links}
        links = arm.art.links
        names = [ln.name for ln in links]
        per_link, column = [], []
        for i in self.chain:
            if i == self.hand or names[i] in fingers:
                continue
            V = link_vertices(links[i])
            if V is None:
                continue
            mid = V.mean(axis=0)
            axis = np.linalg.svd(V - mid, full_matrices=False)[2][0]
            t = (V - mid) @ axis
            n = max(1, int(math.ceil((t.max() - t.min()) / SPHERE_STEP)))
            cs = mid + np.outer(np.linspace(t.min(), t.max(), n + 1) if n else [0.0], axis)
            near = np.argmin(np.linalg.norm(V[:, None, :] - cs[None], axis=2), axis=1)
            rs = np.array([float(np.linalg.norm(V[near == k] - cs[k], axis=1).max()) if (near == k).any()
                           else 0.0 for k in range(len(cs))])
            keep = rs > 0
            per_link.append((i, cs[keep], rs[keep]))
            column.append(len(column) < 2)  # the base and the first link: the column
        if not per_link:
            return False
        self._link_ids = [i for i, _c, _r in per_link]
        self._link_of = np.concatenate([np.full(len(c), k) for k, (_i, c, _r) in enumerate(per_link)])
        self._link_c = np.vstack([c for _i, c, _r in per_link])
        counts = [len(c) for _i, c, _r in per_link]
        skel_r = np.concatenate([r for _i, _c, r in per_link])
        col = np.concatenate([np.full(k, flag) for k, flag in zip(counts, column)])
        self._ia = None
        self._upper = np.flatnonzero(~col)
        self._n_skel = len(skel_r)
        self._hand = np.array([[0.0, across, up] for across, up in HAND_SPHERES])
        self._fingers = np.array([[0.0, side * FINGER_OUT, -0.01] for side in (-1, 1)])
        self._radii = np.concatenate([skel_r, np.full(len(HAND_SPHERES), HAND_RADIUS), np.full(2, FINGER_RADIUS)])
        return True

    def spheres(self, q_arm, base_column: bool = False, held=None, fingers: bool = True):
        """(centres (n, 3), radii (n,)) of the arm at arm joints `q_arm`, in the world;
        `base_column` includes the column from the base (another arm's body); `held`: an
        (offset from the grasp frame in world axes, radius) sphere carried along."""
        import numpy as np

        if not hasattr(self, "_radii"):
            self._layout()
        pin = self.arm.pin
        pin.compute_forward_kinematics(self.arm.seeded(q_arm))
        if self._ia is None:  # the links' own spheres (`_hull_layout`), placed in one go
            m = np.array([pin.get_link_pose(i).to_transformation_matrix() for i in self._link_ids])
            m = m[self._link_of]
            skel = np.einsum("nij,nj->ni", m[:, :3, :3], self._link_c) + m[:, :3, 3]
        else:
            pts = np.array([pin.get_link_pose(i).p for i in self.chain], dtype=float)
            skel = pts[self._ia] + (pts[self._ib] - pts[self._ia]) * self._f
        ee = pin.get_link_pose(self.arm.ee_index)
        hand = pin.get_link_pose(self.hand)
        hand_s = np.asarray(hand.p, dtype=float) + self._hand @ _rot(hand.q).T  # hand frame: y across
        ee_p = np.asarray(ee.p, dtype=float)
        fing = ee_p + self._fingers @ _rot(ee.q).T
        c = np.vstack([skel, hand_s, fing] if fingers else [skel, hand_s]) @ self.R.T + self.t
        r = self._radii if fingers else self._radii[:-2]
        if not base_column:
            keep = np.concatenate([self._upper, np.arange(len(skel), len(r))])
            c, r = c[keep], r[keep]
        if held is not None:
            off, rad = held
            e = self.R @ ee_p + self.t
            c = np.vstack([c, e + np.asarray(off)])
            r = np.append(r, rad)
        return c, r


    def spheres_many(self, qs, base_column: bool = False, held=None, fingers: bool = True):
        """`spheres` at each of the arm-joint postures `qs` at once: (centres (N, n, 3),
        radii (n,)), the same spheres in the same order, placed by one batched forward
        kinematics (`osdag.physics.fk`; one posture at a time through pinocchio where
        the chain cannot be reproduced)."""
        import numpy as np

        if not hasattr(self, "_radii"):
            self._layout()
        if not hasattr(self, "_fk"):
            from osdag.physics.fk import ChainFK

            self._fk = ChainFK.for_arm(self.arm) if self._ia is None else None
        qs = [np.asarray(q, dtype=float) for q in qs]
        if self._fk is None or not qs:
            cr = [self.spheres(q, base_column=base_column, held=held, fingers=fingers) for q in qs]
            r = cr[0][1] if cr else self._radii[:0]
            return np.array([c for c, _ in cr]).reshape(len(cr), -1, 3), r
        arm = self.arm
        full = np.repeat(arm.home[None, :], len(qs), axis=0)
        full[:, arm.arm_idx] = np.array(qs)
        T = self._fk.poses(full, self._link_ids + [arm.ee_index, self.hand])
        m = T[:, :len(self._link_ids)][:, self._link_of]
        skel = np.einsum("knij,nj->kni", m[..., :3, :3], self._link_c) + m[..., :3, 3]
        ee, hand = T[:, -2], T[:, -1]
        hand_s = hand[:, None, :3, 3] + np.einsum("nj,kij->kni", self._hand, hand[:, :3, :3])
        ee_p = ee[:, :3, 3]
        parts = [skel, hand_s]
        if fingers:
            parts.append(ee_p[:, None, :] + np.einsum("nj,kij->kni", self._fingers, ee[:, :3, :3]))
        c = np.concatenate(parts, axis=1) @ self.R.T + self.t
        r = self._radii if fingers else self._radii[:-2]
        if not base_column:
            keep = np.concatenate([self._upper, np.arange(len(self._link_c), len(r))])
            c, r = c[:, keep], r[keep]
        if held is not None:
            off, rad = held
            e = ee_p @ self.R.T + self.t + np.asarray(off, dtype=float)
            c = np.concatenate([c, e[:, None, :]], axis=1)
            r = np.append(r, rad)
        return c, r


#: `Scene.collides_each` checks this many postures at a time
EACH_BLOCK = 8


class Scene:
    """The obstacles of one move, as arrays: boxes (centre, half, yaw) and spheres."""

    def __init__(self, boxes, spheres=None):
        import numpy as np

        self.n = len(boxes)
        self.c = np.array([b.centre for b in boxes], dtype=float).reshape(-1, 3)
        self.h = np.array([b.half for b in boxes], dtype=float).reshape(-1, 3)
        yaw = np.array([b.yaw for b in boxes], dtype=float)
        self.cos, self.sin = np.cos(yaw), np.sin(yaw)
        self.names = [f"{b.owner}'s {b.what}" if b.what not in ("body", "top") else b.owner for b in boxes]
        self.sc, self.sr = spheres if spheres is not None else (np.zeros((0, 3)), np.zeros(0))
        self.keep_boxes = np.ones(self.n, dtype=bool)
        self.keep_spheres = np.ones(len(self.sr), dtype=bool)
        #: whether a path's postures are checked for self-collision (`Arm.clashes`):
        #: not when the move starts or ends in one (nothing to plan around then)
        self.self_check = False

    def hits(self, c, r):
        """(box mask, sphere mask): which obstacles the spheres (c, r) meet."""
        import numpy as np

        if self.n:
            d = c[None, :, :] - self.c[:, None, :]  # (boxes, spheres, 3)
            lx = self.cos[:, None] * d[..., 0] + self.sin[:, None] * d[..., 1]
            ly = -self.sin[:, None] * d[..., 0] + self.cos[:, None] * d[..., 1]
            ex = np.maximum(np.abs(lx) - self.h[:, None, 0], 0.0)
            ey = np.maximum(np.abs(ly) - self.h[:, None, 1], 0.0)
            ez = np.maximum(np.abs(d[..., 2]) - self.h[:, None, 2], 0.0)
            box = ((ex * ex + ey * ey + ez * ez) < (r[None, :] ** 2)).any(axis=1)
        else:
            box = np.zeros(0, dtype=bool)
        if len(self.sr):
            dd = np.linalg.norm(c[None, :, :] - self.sc[:, None, :], axis=2)
            sph = (dd < r[None, :] + self.sr[:, None]).any(axis=1)
        else:
            sph = np.zeros(0, dtype=bool)
        return box, sph

    def ignore_contacts(self, c, r) -> None:
        """Leave out the boxes these spheres touch already (a move's start or end
        contacts: the table under a grasp). Another arm is never left out."""
        box, _sph = self.hits(c, r)
        self.keep_boxes &= ~box

    def spheres_now(self):
        """(centres, radii) of the sphere obstacles (the other arms)."""
        return self.sc, self.sr

    def ignore_spheres(self, c, r) -> None:
        """Leave out the other arms' spheres these spheres touch (a move that starts or
        ends touching another arm by the model: the rest of that arm still counts)."""
        _box, sph = self.hits(c, r)
        self.keep_spheres &= ~sph

    def collides(self, c, r) -> bool:
        """Whether the spheres (c, r) meet a kept obstacle (the same test as `hits`, on
        the kept boxes and spheres near them: `_near`)."""
        return bool(self._collides_block(c[None], r)[0])

    def _near(self, c, r):
        """The kept obstacles (box centres, halves, cos, sin of their yaw; sphere centres,
        radii) whose bounding boxes meet the bounding box of the spheres (c, r) (any
        (..., 3) shape): the only ones the element-wise tests can find met (exact)."""
        import numpy as np

        key = (self.keep_boxes.tobytes(), self.keep_spheres.tobytes())
        if getattr(self, "_kept_key", None) != key:
            kb, ks = self.keep_boxes, self.keep_spheres
            self._kept = (self.c[kb], self.h[kb], self.cos[kb], self.sin[kb], self.sc[ks], self.sr[ks])
            bc, bh, cos, sin, sc, sr = self._kept
            ext = np.column_stack([np.abs(cos) * bh[:, 0] + np.abs(sin) * bh[:, 1],
                                   np.abs(sin) * bh[:, 0] + np.abs(cos) * bh[:, 1], bh[:, 2]]) + 1e-9
            self._bounds = (bc - ext, bc + ext, sc - sr[:, None] - 1e-9, sc + sr[:, None] + 1e-9)
            self._kept_key = key
        bc, bh, cos, sin, sc, sr = self._kept
        blo, bhi, slo, shi = self._bounds
        flat, rr = c.reshape(-1, 3), np.broadcast_to(r, c.shape[:-1]).reshape(-1, 1)
        lo, hi = (flat - rr).min(axis=0), (flat + rr).max(axis=0)
        kb = np.all((blo <= hi) & (bhi >= lo), axis=1)
        ks = np.all((slo <= hi) & (shi >= lo), axis=1)
        return bc[kb], bh[kb], cos[kb], sin[kb], sc[ks], sr[ks]

    def collides_each(self, cs, r):
        """`collides` for each of N sets of spheres (cs (N, n, 3), radii r (n,) shared), in
        order, `EACH_BLOCK` sets at a time, as far as the first block with one that
        collides: a boolean per set, exact up to the first True (the same element-wise
        test as `collides`), False after it."""
        import numpy as np

        cs = np.asarray(cs, dtype=float)
        out = np.zeros(len(cs), dtype=bool)
        if not len(cs):
            return out
        for k in range(0, len(cs), EACH_BLOCK):
            out[k:k + EACH_BLOCK] = self._collides_block(cs[k:k + EACH_BLOCK], r)
            if out[k:k + EACH_BLOCK].any():
                break
        return out

    def _collides_block(self, cs, r):
        """`collides` of each of the sets of spheres cs (N, n, 3), radii r (n,)."""
        import numpy as np

        bc, bh, cos, sin, sc, sr = self._near(cs, np.broadcast_to(r, cs.shape[:-1]))
        N, n = cs.shape[0], cs.shape[1]
        out = np.zeros(N, dtype=bool)
        c = cs.reshape(-1, 3)
        rr = np.tile(r, N)
        if len(bc):
            d = c[None, :, :] - bc[:, None, :]
            lx = cos[:, None] * d[..., 0] + sin[:, None] * d[..., 1]
            ly = -sin[:, None] * d[..., 0] + cos[:, None] * d[..., 1]
            ex = np.maximum(np.abs(lx) - bh[:, None, 0], 0.0)
            ey = np.maximum(np.abs(ly) - bh[:, None, 1], 0.0)
            ez = np.maximum(np.abs(d[..., 2]) - bh[:, None, 2], 0.0)
            out |= ((ex * ex + ey * ey + ez * ez) < (rr[None, :] ** 2)).reshape(len(bc), N, n).any(axis=(0, 2))
        if len(sr):
            d = c[None, :, :] - sc[:, None, :]
            dd = np.sqrt((d * d).sum(axis=2))  # np.linalg.norm's own sum, without its checks
            out |= (dd < rr[None, :] + sr[:, None]).reshape(len(sr), N, n).any(axis=(0, 2))
        return out

    def what(self, c, r) -> str:
        box, sph = self.hits(c, r)
        hit = [self.names[i] for i in range(self.n) if box[i] and self.keep_boxes[i]]
        return hit[0] if hit else ("another arm" if (sph & self.keep_spheres).any() else "nothing")


def move_scene(world, arm, exclude=(), held=None, others: bool = True):
    """The obstacles `arm` must avoid now: the world's boxes (less `exclude`, the arm's
    own pedestal) and the other arms' bodies where they are (not with `others=False`:
    `osdag.physics.reach` asks about the world alone, the other arms move at run time)."""
    import numpy as np

    boxes = [b for b in world.boxes(exclude=exclude) if b.owner != arm.id]
    cs, rs = [], []
    for other in world.arms.values():
        if other is arm or not others:
            continue
        c, r = body_of(other).spheres(other.commanded(), base_column=True, held=world.carrying.get(other.id))
        cs.append(c)
        rs.append(r)
    spheres = (np.vstack(cs), np.concatenate(rs)) if cs else None
    return Scene(boxes, spheres)


def postures_clear(arm, postures, scene: Scene, fingers: bool = True) -> bool:
    """Whether the arm at each of arm joints `postures` is clear, by the model, of the
    obstacles of `scene` (a place checks its line down against the world's boxes
    before it picks the spot); `fingers=False` leaves the open fingers' spheres out
    (a grasp checks its pads on their own boxes, `grasps.pad_boxes`)."""
    return first_blocked(arm, postures, scene, fingers) is None


def first_blocked(arm, postures, scene: Scene, fingers: bool = True) -> str | None:
    """What the arm at the first of `postures` that meets an obstacle of `scene`
    meets (its name), or None when every posture is clear."""
    body = body_of(arm)
    if not len(postures):
        return None
    cs, r = body.spheres_many(postures, fingers=fingers)
    hit = scene.collides_each(cs, r)
    return scene.what(cs[int(hit.argmax())], r) if hit.any() else None


def body_of(arm) -> ArmBody:
    """The arm's collision model (made once per arm)."""
    if getattr(arm, "_body", None) is None:
        arm._body = ArmBody(arm)
    return arm._body


def plan(world, arm, q_goal, *, exclude=(), held=None, others: bool = True, q_start=None):
    """Joint waypoints from where `arm` is (or arm joints `q_start`) to `q_goal` avoiding
    the obstacles, and whether they are collision-free by the model (see the module
    doc); `others=False` leaves the other arms out."""
    import numpy as np

    stats = world.motion
    stats.last_block = ""
    q0 = np.asarray(arm.arm_qpos() if q_start is None else q_start, dtype=float)
    q1 = np.asarray(q_goal, dtype=float)
    body = body_of(arm)
    scene = move_scene(world, arm, exclude, held, others)
    for q in (q0, q1):
        c, r = body.spheres(q, held=held)
        scene.ignore_contacts(c, r)
    scene.self_check = not any(arm.clashes(arm.seeded(q)) for q in (q0, q1))
    if _edge_free(body, scene, q0, q1, held):
        stats.straight += 1
        return [q0, q1], True
    t0, c0 = time.perf_counter(), time.process_time()
    for q in (q0, q1):  # an end the model has touching another arm: those spheres of it
        c, r = body.spheres(q, held=held)  # are left out (as a box touched at an end), the
        if scene.collides(c, r):           # rest of that arm still counts: searched, not skipped
            stats.notes.append(f"t={world.now:.2f} {arm.id}: {'starts' if q is q0 else 'ends'} "
                               f"touching {scene.what(c, r)}")
            scene.ignore_spheres(c, r)
    if _edge_free(body, scene, q0, q1, held):
        stats.straight += 1
        return [q0, q1], True
    lim = np.array(arm.limits(), dtype=float)
    rng = np.random.default_rng([world.steps, sum(map(ord, arm.id))])
    budget = [RRT_CHECKS]
    path = _rrt_connect(body, scene, q0, q1, lim[:, 0], lim[:, 1], rng, held, budget)
    stats.checks += RRT_CHECKS - budget[0]
    if path is not None:
        path = _shortcut(body, scene, path, rng, held)
    stats.seconds += time.perf_counter() - t0
    stats.cpu += time.process_time() - c0
    if path is None:
        stats.unplanned += 1
        # what the straight line would meet, for the notes
        n = max(1, int(math.ceil(float(np.max(np.abs(q1 - q0))) / CHECK_STEP)))
        for k in range(1, n + 1):
            q = q0 + (q1 - q0) * k / n
            c, r = body.spheres(q, held=held)
            if scene.collides(c, r):
                stats.last_block = scene.what(c, r)
                stats.notes.append(f"t={world.now:.2f} {arm.id}: no path around {stats.last_block}")
                break
            if scene.self_check and arm.clashes(arm.seeded(q)):
                stats.notes.append(f"t={world.now:.2f} {arm.id}: no path that keeps its forearm off "
                                   "its own base column")
                break
        return [q0, q1], False
    stats.planned += 1
    return path, True


# arms that share space (issue 27): the swept-volume checks, in their own module,
# re-exported here (`motion.in_the_way`, `motion.path_spheres`, ... as before)
from osdag.physics.sweeps import AT_REST, SWEEP_STEP, _meets, _merged, at_rest, in_the_way  # noqa: E402,F401
from osdag.physics.sweeps import meets_arm, path_spheres, sweep_spheres, tucked  # noqa: E402,F401
