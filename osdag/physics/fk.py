"""Forward kinematics of an arm for many postures at once, in numpy.

The motion layer places an arm's collision spheres at every posture along a path
(`motion.path_spheres`: a few hundred postures a move; `rrt.edge_free`: every
`CHECK_STEP` of an edge). One posture at a time through SAPIEN's pinocchio model costs
a forward-kinematics call and a Python round trip per link (~0.3 ms a posture, most of
it call overhead); `ChainFK.poses` does all the postures of a path in one pass of
stacked 4x4 matrix products (~20 us a posture for a path of 100).

The chain is read from the articulation: each link's joint (its pose in the parent and
in the child, the joint's x axis its axis, as PhysX has it), so the poses are those
`PinocchioModel.get_link_pose` gives (in the articulation's root frame) to its
float32 rounding
(checked against it at random postures when a `ChainFK` is made: `ChainFK.for_arm`
returns None, and callers fall back to pinocchio, for a chain it cannot reproduce).
"""

from __future__ import annotations

#: largest difference (m, and rotation-matrix entry) from pinocchio's poses accepted
#: when a chain is checked (SAPIEN hands its poses over in float32: ~1e-7 apart)
TOLERANCE = 1e-5


def _matrix(pose):
    import numpy as np

    return np.asarray(pose.to_transformation_matrix(), dtype=float)


class ChainFK:
    """The link poses of one articulation as functions of its joint positions."""

    def __init__(self, articulation):
        import numpy as np

        links = articulation.links
        names = [ln.name for ln in links]
        active = articulation.get_active_joints()
        self.n_links = len(links)
        self.parent, self.kind, self.dof, self.A, self.B = [], [], [], [], []
        for ln in links:
            j = ln.joint
            par = j.parent_link
            self.parent.append(-1 if par is None else names.index(par.name))
            t = str(j.type)
            self.kind.append("revolute" if t.startswith("revolute") else "prismatic" if t == "prismatic"
                             else "fixed")
            self.dof.append(next((k for k, a in enumerate(active) if a.name == j.name), -1)
                            if self.kind[-1] != "fixed" else -1)
            self.A.append(_matrix(j.get_pose_in_parent()))
            self.B.append(np.linalg.inv(_matrix(j.get_pose_in_child())))
        if any(p >= i for i, p in enumerate(self.parent)):
            raise ValueError("links not in parent-first order")

    @classmethod
    def for_arm(cls, arm):
        """The arm's chain, checked against its pinocchio model at a few random
        postures; None when it does not reproduce it (or cannot be read)."""
        import numpy as np

        try:
            fk = cls(arm.art)
        except (AttributeError, ValueError):
            return None
        joints = arm.art.get_active_joints()
        lims = np.clip(np.array([j.limit[0] for j in joints], dtype=float), -3.0, 3.0)
        rng = np.random.default_rng(1)
        Q = rng.uniform(lims[:, 0], lims[:, 1], (4, len(joints)))
        T = fk.poses(Q, range(fk.n_links))
        for n, q in enumerate(Q):
            arm.pin.compute_forward_kinematics(q)
            for i in range(fk.n_links):
                if np.abs(_matrix(arm.pin.get_link_pose(i)) - T[n, i]).max() > TOLERANCE:
                    return None
        return fk

    def poses(self, Q, links):
        """(N, len(links), 4, 4) poses, in the root frame, of `links` (indices) at the
        N full joint positions `Q` (N, dof)."""
        import numpy as np

        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        n = len(Q)
        links = list(links)
        need = set()
        for i in links:
            while i >= 0 and i not in need:
                need.add(i)
                i = self.parent[i]
        T = {}
        for i in sorted(need):
            p = self.parent[i]
            m = self.A[i] if p < 0 else T[p] @ self.A[i]
            if self.kind[i] == "fixed" or self.dof[i] < 0:
                m = m @ self.B[i]
            else:
                q = Q[:, self.dof[i]]
                J = np.zeros((n, 4, 4))
                J[:, 3, 3] = 1.0
                if self.kind[i] == "revolute":  # about the joint frame's x axis
                    c, s = np.cos(q), np.sin(q)
                    J[:, 0, 0] = 1.0
                    J[:, 1, 1] = c
                    J[:, 1, 2] = -s
                    J[:, 2, 1] = s
                    J[:, 2, 2] = c
                else:  # prismatic: along it
                    J[:, 0, 0] = J[:, 1, 1] = J[:, 2, 2] = 1.0
                    J[:, 0, 3] = q
                m = (m @ J) @ self.B[i]
            T[i] = np.broadcast_to(m, (n, 4, 4)) if m.ndim == 2 else m
        return np.stack([T[i] for i in links], axis=1)
