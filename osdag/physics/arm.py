"""One robot arm in physics: its articulation, joint drives, gripper and IK.

`Arm` wraps a SAPIEN articulation loaded from the robot's URDF: which joints are the
arm's and which the fingers', the grasp frame (the end-effector link), joint drives
(stiffness, damping, force limit), the home, tucked and IK-seed postures, and `ik`,
which puts the grasp frame at a point pointing down (or tilted), trying several seeds.
Gravity acts on the links; the arm's controller compensates it, as a real one does:
every physics step each joint gets the torque that holds the links up
(`compensate`: gravity, Coriolis and centrifugal terms, `compute_passive_force`), and
the joint drives (PD) track the motion on top, their force limited to the URDF's
`effort` (the Panda: 87 N·m for joints 1–4, 12 N·m for 5–7) and their speed to its
`velocity` (2.175 / 2.61 rad/s).
"""

from __future__ import annotations

import math
from typing import Any

from osdag.model import Robot
from osdag.physics.geometry import grasp_quat, yaw_quat

PANDA_HOME = (0.0, -0.3, 0.0, -2.2, 0.0, 2.0, math.pi / 4)
#: folded back over the base, out of the way of another arm (after a handoff); joint 0
#: keeps the home value
PANDA_TUCKED = (0.0, -0.9, 0.0, -2.8, 0.0, 1.9, math.pi / 4)
#: IK starting points besides the current pose: elbow up, reaching near and far
PANDA_SEEDS = (
    PANDA_HOME,
    (0.0, 0.0, 0.0, -2.6, 0.0, 2.6, math.pi / 4),
    (0.0, 0.4, 0.0, -1.8, 0.0, 2.2, math.pi / 4),
    (0.0, -0.6, 0.0, -2.7, 0.0, 2.1, math.pi / 4),
    (0.0, 0.8, 0.0, -1.2, 0.0, 2.0, math.pi / 4),
)
#: joint drives (stiffness, damping) of the arm's joints; their force limit is the
#: URDF's effort (`DEFAULT_LIMITS` where it gives none). The fingers' drive (stiffness,
#: damping, force limit): a gentle squeeze, below the URDF's 20 N per finger.
ARM_DRIVE = (8000.0, 600.0)
FINGER_DRIVE = (1500.0, 80.0, 20.0)
#: (effort N·m, velocity rad/s) of a joint whose URDF gives no limit
DEFAULT_LIMITS = (87.0, 2.0)
#: end-effector link names tried in order (else the last link)
GRASP_LINKS = ("panda_grasptarget", "tcp", "grasptarget", "ee_link")
IK_ITERATIONS = 400


class Arm:
    """One robot arm: its articulation, IK model and drives."""

    def __init__(self, world: Any, robot: Robot, articulation, yaw: float,
                 limits: dict[str, tuple[float, float]] | None = None):
        import numpy as np
        import sapien

        self.robot = robot
        self.id = robot.id
        self.art = articulation
        self.yaw = yaw
        self.base_pose = sapien.Pose(list(robot.base), list(yaw_quat(yaw)))
        self.base_inv = self.base_pose.inv()
        art = articulation
        art.set_root_pose(self.base_pose)
        joints = art.get_active_joints()
        self.fingers = [j for j in joints if "finger" in j.name or "gripper" in j.name]
        self.arm = [j for j in joints if j not in self.fingers]
        names = [ln.name for ln in art.links]
        ee = next((n for n in GRASP_LINKS if n in names), names[-1])
        self.ee_link = art.links[names.index(ee)]
        self.ee_index = names.index(ee)
        self.finger_links = [
            ln for ln in art.links if "finger" in ln.name or "gripper" in ln.name
        ]
        self.finger_names = {ln.entity.name for ln in self.finger_links}
        self.link_names = {ln.entity.name for ln in art.links}
        limits = limits or {}
        #: per arm joint: the URDF's effort (N·m) and velocity (rad/s) limits
        self.effort = [limits.get(j.name, DEFAULT_LIMITS)[0] for j in self.arm]
        self.vmax = [limits.get(j.name, DEFAULT_LIMITS)[1] for j in self.arm]
        for j, f, v in zip(self.arm, self.effort, self.vmax):
            j.set_drive_properties(ARM_DRIVE[0], ARM_DRIVE[1], f)
            j.set_max_velocity(v)
        self.finger_open = [float(j.limit[0][1]) for j in self.fingers]
        for j in self.fingers:
            j.set_drive_properties(*FINGER_DRIVE)
        self.pin = art.create_pinocchio_model()
        self.n_arm = len(self.arm)
        self.mask = [1 if j in self.arm else 0 for j in joints]
        self.arm_idx = [joints.index(j) for j in self.arm]
        self.finger_idx = [joints.index(j) for j in self.fingers]
        home = list(PANDA_HOME[: self.n_arm]) + [0.0] * max(0, self.n_arm - len(PANDA_HOME))
        q = np.zeros(len(joints))
        for k, i in enumerate(self.arm_idx):
            lo, hi = joints[i].limit[0]
            q[i] = min(max(home[k], lo), hi)
        for k, i in enumerate(self.finger_idx):
            q[i] = self.finger_open[k]
        self.home = q
        self.tucked = q.copy()
        if self.n_arm == 7:
            for k, v in enumerate(PANDA_TUCKED):
                if k:
                    self.tucked[self.arm_idx[k]] = v
        self.seed_poses = [tuple(home)] if self.n_arm != 7 else list(PANDA_SEEDS)
        art.set_qpos(q)
        self.target = q.copy()
        self.set_arm_target(q[self.arm_idx], None)
        self.set_gripper(1.0)

    def compensate(self) -> None:
        """The controller's gravity compensation: the joint torques that hold the links
        against gravity (and the Coriolis and centrifugal terms), set before every
        physics step. A held object's weight is not compensated: the drives carry it."""
        self.art.set_qf(self.art.compute_passive_force(True, True))

    # -- state ----------------------------------------------------------------------

    def qpos(self):
        return self.art.get_qpos()

    def arm_qpos(self):
        """The arm joints' positions (no fingers)."""
        return self.art.get_qpos()[self.arm_idx]

    def commanded(self):
        """The arm joints its drives were last told to hold (`set_arm_target`): where the
        arm stands when nothing stops it, and where it will stand after a tracking lag.
        The shared-space model (`osdag.physics.share`) reads the other arms here, not at
        `arm_qpos`, so physics and the kinematic dry run (whose arms stand exactly at
        their targets) take the same decisions from the same state."""
        return self.target[self.arm_idx].copy()

    def ee_position(self):
        return self.ee_link.entity.pose.p

    def finger_gap(self) -> float:
        q = self.art.get_qpos()
        return float(sum(q[i] for i in self.finger_idx))

    def clashes(self, q_full) -> bool:
        """Whether full joint positions `q_full` put the arm in self-collision
        (`selfcollide.SelfModel`: its forearm or hand against its base column)."""
        if getattr(self, "_self_model", None) is None:
            from osdag.physics.selfcollide import SelfModel

            self._self_model = SelfModel(self.art, self.pin)
        return self._self_model.clashes(q_full)

    def seeded(self, posture):
        """Full joint positions: the home posture with the arm joints set to `posture`."""
        h = self.home.copy()
        for k, v in enumerate(posture):
            h[self.arm_idx[k]] = v
        return h

    # -- commands -------------------------------------------------------------------

    def set_arm_target(self, q_arm, qd_arm) -> None:
        for k, j in enumerate(self.arm):
            j.set_drive_target(float(q_arm[k]))
            j.set_drive_velocity_target(0.0 if qd_arm is None else float(qd_arm[k]))
            self.target[self.arm_idx[k]] = q_arm[k]

    def set_gripper(self, fraction: float) -> None:
        """1.0 = open wide, 0.0 = closed (squeezes whatever is between the fingers)."""
        for k, j in enumerate(self.fingers):
            j.set_drive_target(self.finger_open[k] * fraction)

    def limits(self):
        """The arm joints' (lower, upper) limits (read from the articulation once)."""
        if getattr(self, "_lims", None) is None:
            joints = self.art.get_active_joints()
            self._lims = [joints[i].limit[0] for i in self.arm_idx]
        return self._lims

    def ik_step(self, position, yaw: float, seed, tilt: float = 0.0, check: bool = True):
        """One IK solve from `seed` (full joint positions) for the grasp frame at
        `position`, pointing down at `yaw` (no flip, no other seed): the next step of a
        line, whose solution must stay near the last one (`lines.plan_line` with a
        jump limit: a solution from another seed would be a jump, refused anyway). None
        when it does not converge, leaves the joint limits or clashes (`clashes`; not
        checked with `check=False`: the caller checks the steps of a line it needs)."""
        import numpy as np
        import sapien

        target = self.base_inv * sapien.Pose(list(map(float, position)), list(grasp_quat(yaw, tilt)))
        q, ok, _err = self.pin.compute_inverse_kinematics(
            self.ee_index, target, initial_qpos=np.asarray(seed, dtype=float), active_qmask=self.mask,
            max_iterations=IK_ITERATIONS,
        )
        if not ok:
            return None
        q = np.asarray(q)
        if not all(lo - 1e-3 <= q[i] <= hi + 1e-3 for i, (lo, hi) in zip(self.arm_idx, self.limits())):
            return None
        return None if check and self.clashes(q) else q

    def ik(self, position, yaw: float, seed=None, flip: bool = True, tilt: float = 0.0):
        """Joint positions putting the grasp frame at `position`, pointing down; or None.

        The gripper is symmetric, so yaw + pi is tried too (`flip`); of the solutions
        found, the one nearest the current joint positions wins. A solution that puts the
        arm in self-collision (`clashes`) is none.
        """
        import numpy as np
        import sapien

        lims = self.limits()
        cur = self.art.get_qpos()
        seeds = []
        if seed is not None:
            seeds.append(np.asarray(seed, dtype=float))
        seeds.append(cur)
        local = (self.base_inv * sapien.Pose(list(map(float, position)))).p
        q1 = math.atan2(local[1], local[0])
        for extra in self.seed_poses:
            h = self.seeded(extra)
            h[self.arm_idx[0]] = q1
            seeds.append(h)
        best, best_d = None, float("inf")
        for y in ((yaw, yaw + math.pi) if flip else (yaw,)):
            target = self.base_inv * sapien.Pose(list(map(float, position)), list(grasp_quat(y, tilt)))
            for s in seeds:
                q, ok, _err = self.pin.compute_inverse_kinematics(
                    self.ee_index, target, initial_qpos=s, active_qmask=self.mask,
                    max_iterations=IK_ITERATIONS,
                )
                if not ok:
                    continue
                q = np.asarray(q)
                if not all(lo - 1e-3 <= q[i] <= hi + 1e-3 for i, (lo, hi) in zip(self.arm_idx, lims)):
                    continue
                ref = seeds[0]
                d = float(np.max(np.abs((q - ref)[self.arm_idx])))
                if d >= best_d:
                    break  # the first seed that works for this yaw
                if self.clashes(q):  # forearm against its own column: PhysX stalls there
                    continue
                best, best_d = q, d
                break  # the first seed that works for this yaw
            if best is not None and seed is not None:
                break  # a line keeps its yaw
        return best
