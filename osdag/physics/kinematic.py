"""Kinematic durations: each task timed by the motion the executor would run, with no
physics stepping.

The dry run's skill manifests are a per-metre story; physics is the executor's skill
handlers (`osdag.physics.skills`) choosing grasps, IK postures, straight or planned
paths and set-down spots, each motion timed within the URDF's limits, plus the fixed
phases (approach, close, lift, release, retreat). This module runs those very handlers
under the executor's own loop (`execute.PhysicsRun`, same dispatcher and policy) in a
`KinematicWorld`: the SAPIEN scene as `build` makes it, but a control tick moves
nothing by dynamics — each arm stands where its joint drives were told to be
(`Arm.target`), a closing hand stops at what lies between its fingers and carries it
rigidly, an opening one sets it down on what is under it, a hand closed on a drawer's
handle drags the tray (and what lies in it) along the slide. So every choice the
executor makes (grasp, posture, path, spot, zone waits) and every timed phase is the
executor's, by construction. What physics could add on top — the drives' tracking lag
before an arm counts as arrived, fingers closing at their drive's pace — measured
nothing: in physics runs of task1, task3 and task4 every `skills.follow` ended in its
commanded ticks (no settle tick in 96 moves) and every `skills.grip` in its least time,
as they do here. What differs is where physics lets things come to rest (a released
object dragged a few millimetres by the opening fingers), which can tip a later choice
(docs/physics.md, "Kinematic durations").

`kinematic_durations(plan, policy)` gives a `run.sim.Timed` (per task: seconds of work
without zone waits, and the share of them spent over a work zone), cached by what
determines the motion — the plan's scene, tasks and skills, the policy and the
physics code — in memory and on disk (`$OSDAG_CACHE`, else `~/.cache/osdag`), so a
Monte Carlo of 500 dry runs costs one kinematic run. The arm's start pose is where its
previous task left it, as in physics: durations follow the schedule the executor's
loop gives (the same dispatcher), not a per-task constant.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path
from typing import Any

from osdag.model import Plan
from osdag.physics.spread import NOISE_PCT, SPREAD  # noqa: F401 - kinematic.NOISE_PCT, as before
from osdag.physics.world import PhysicsWorld

#: a closing hand takes hold of a body whose centre is this near its grasp frame (m)
HOLD_REACH = 0.06
#: ... or a drawer's handle this near
HANDLE_REACH = 0.04
#: the skills the executor has handlers for (`skills.handler`)
MOVES = ("pick", "place", "handoff", "open", "close")
#: a plan with more tasks than this is timed by its manifests (a kinematic run plans
#: every motion, about 0.2 s of CPU a task)
KINEMATIC_MOST = 200
#: bump when the model changes what it gives for the same inputs (invalidates caches)
MODEL_VERSION = 2

_MEMO: dict[str, Any] = {}
_SHARE: dict[str, dict[int, float]] = {}


class _Zones(dict):
    """The world's work-zone holders (zone → arm id), noting when an arm asks for a zone
    another holds (`skills.acquire` asks `zones.get(zone, arm)` each tick it waits), so
    that a zone wait is never counted as a wait for an arm in the way, whether or not
    the waiting arm also sets `waiting_for`."""

    def __init__(self, held, world):
        super().__init__(held)
        self._world = world

    def get(self, key, default=None):
        v = super().get(key, default)
        if isinstance(default, str) and default in self._world.arms and v != default:
            self._world.zone_refused[default] = self._world.now
        return v


class KinematicWorld(PhysicsWorld):
    """A built `PhysicsWorld` whose ticks move things kinematically (see the module doc).

    Made from a built world by `of` (the class of that very object changes: the scene,
    arms and bodies stay as `build` made them)."""

    @classmethod
    def of(cls, world: PhysicsWorld) -> "KinematicWorld":
        world.__class__ = cls
        world._kin_init()
        return world  # type: ignore[return-value]

    def _kin_init(self) -> None:
        import sapien

        #: arm id → (object id, the object's pose in the grasp frame)
        self.held: dict[str, tuple[str, Any]] = {}
        #: arm id → (drawer id, grasp point, slide position then, riders and their poses)
        self.dragging: dict[str, tuple[str, Any, float, list]] = {}
        #: arm id → the times of the ticks it held still for another arm in its way
        #: (`share`: `waiting_for` is set while it does), not for a work zone
        self.share_ticks: dict[str, list[float]] = {}
        #: arm id → the last time it asked for a work zone and was refused (`_Zones`)
        self.zone_refused: dict[str, float] = {}
        self.zones = _Zones(self.zones, self)
        self._pose = sapien.Pose

    # -- the tick -------------------------------------------------------------------

    def step(self) -> None:
        import numpy as np

        for aid in self.waiting_for:
            if self.zone_refused.get(aid) != self.now:  # held still for an arm, not for a zone
                self.share_ticks.setdefault(aid, []).append(self.now)
        for a in self.arms.values():
            q = np.array(a.art.get_qpos(), dtype=float)
            q[a.arm_idx] = a.target[a.arm_idx]
            want = [float(j.drive_target[0]) if hasattr(j.drive_target, "__len__") else float(j.drive_target)
                    for j in a.fingers]
            gap_now = sum(q[i] for i in a.finger_idx)
            closing = sum(want) < gap_now - 1e-6
            opening = sum(want) > gap_now + 1e-6
            a.art.set_qpos(q)  # the arm where it was told to be, fingers as they were
            if opening:
                self._let_go(a)
                for k, i in enumerate(a.finger_idx):
                    q[i] = want[k]
            elif closing and a.id not in self.held and a.id not in self.dragging:
                width = self._take_hold(a)
                for k, i in enumerate(a.finger_idx):
                    q[i] = max(want[k], min(a.finger_open[k], width / 2)) if width is not None else want[k]
            a.art.set_qpos(q)
            self._carry(a)
        self.steps += self.control_every

    def _take_hold(self, a) -> float | None:
        """What closing fingers meet: the nearest object (held from now on) or drawer
        handle (dragged); the width the fingers stop at, None when they meet nothing."""
        import numpy as np

        ee = np.asarray(a.ee_position(), dtype=float)
        best = None
        for oid, b in self.bodies.items():
            if b.kind == "drawer":
                d = float(np.linalg.norm(self.handle_position(oid) - ee))
                if d <= HANDLE_REACH and (best is None or d < best[0]):
                    best = (d, oid, True)
            elif b.dynamic and oid not in self.parked and not any(h[0] == oid for h in self.held.values()):
                d = float(np.linalg.norm(self.position(oid) - ee))
                if d <= HOLD_REACH and (best is None or d < best[0]):
                    best = (d, oid, False)
        if best is None:
            return None
        _d, oid, handle = best
        if handle:
            riders = [(k, self.bodies[k].entity.pose) for k, ob in self.bodies.items()
                      if ob.dynamic and k not in self.parked and self.is_in(k, oid)]
            self.dragging[a.id] = (oid, ee.copy(), self.drawer_qpos(oid), riders)
            from osdag.shapes import HANDLE_HALF

            return 2 * HANDLE_HALF
        ee_pose = a.ee_link.entity.pose
        self.held[a.id] = (oid, ee_pose.inv() * self.bodies[oid].entity.pose)
        return float(self.bodies[oid].spec.grip)

    def _carry(self, a) -> None:
        """The held object moves with the hand; a dragged tray follows it along its slide."""
        import numpy as np

        if a.id in self.held:
            oid, rel = self.held[a.id]
            self.bodies[oid].entity.set_pose(a.ee_link.entity.pose * rel)
        if a.id in self.dragging:
            oid, p0, q0, riders = self.dragging[a.id]
            b = self.bodies[oid]
            d = np.asarray(a.ee_position(), dtype=float) - p0
            lo, hi = (float(v) for v in b.joint.limit[0])
            q = min(max(q0 + math.cos(b.yaw) * d[0] + math.sin(b.yaw) * d[1], lo), hi)
            b.articulation.set_qpos([q])
            dx, dy = (q - q0) * math.cos(b.yaw), (q - q0) * math.sin(b.yaw)
            for k, pose in riders:
                self.bodies[k].entity.set_pose(self._pose([pose.p[0] + dx, pose.p[1] + dy, pose.p[2]], pose.q))

    def _let_go(self, a) -> None:
        """An opening hand drops what it holds onto what lies under it, and leaves a handle."""
        self.dragging.pop(a.id, None)
        held = self.held.pop(a.id, None)
        if held is None:
            return
        oid = held[0]
        e = self.bodies[oid].entity
        p = e.pose.p
        e.set_pose(self._pose([p[0], p[1], self._support(oid, p) + self.bodies[oid].spec.half[2]], e.pose.q))

    def _support(self, oid: str, p) -> float:
        """The height of what an object let go at `p` comes to rest on: a container's
        floor (or a plain object's top) under it, a handoff stand, else the table."""
        best = 0.0
        low = float(p[2]) - self.bodies[oid].spec.half[2] + 0.005
        for k, b in self.bodies.items():
            if k == oid or k in self.parked:
                continue
            c, yaw, hx, hy, floor, _rim = self.inner(k)
            dx, dy = float(p[0]) - c[0], float(p[1]) - c[1]
            lx = math.cos(yaw) * dx + math.sin(yaw) * dy
            ly = -math.sin(yaw) * dx + math.cos(yaw) * dy
            if abs(lx) <= hx + 0.01 and abs(ly) <= hy + 0.01 and floor <= low:
                best = max(best, float(floor))
        for (x, y, top) in self.stands.values():
            from osdag.shapes import STAND_HALF

            if abs(float(p[0]) - x) <= STAND_HALF and abs(float(p[1]) - y) <= STAND_HALF and top <= low:
                best = max(best, top)
        return best

    # -- what the skills read ---------------------------------------------------------

    def contacts(self, a_names: set[str], b_name: str) -> int:
        for a in self.arms.values():
            if a_names != a.finger_names:
                continue
            held = self.held.get(a.id)
            drag = self.dragging.get(a.id)
            if (held and b_name == f"obj:{held[0]}") or (drag and b_name == f"obj:{drag[0]}"):
                return len(a.finger_names)
        return 0

    def speed(self, oid: str) -> float:
        return 0.0

    def touched_by(self, names: set[str]) -> list[str]:
        return []


#: fields that name or locate things but change no motion (left out of the key)
_NOT_MOTION = frozenset({"source", "line", "manifest_name", "instruction", "provenance", "scene_ref"})


def _motion_data(x):
    """`x` (plan data, `dataclasses.asdict`) without the fields in `_NOT_MOTION`."""
    if isinstance(x, dict):
        return {k: _motion_data(v) for k, v in x.items() if k not in _NOT_MOTION}
    if isinstance(x, (list, tuple)):
        return [_motion_data(v) for v in x]
    return x


def fingerprint(plan: Plan, policy: str) -> str:
    """A key for everything that determines the kinematic run of `plan` under `policy`:
    the scene (robots, their URDFs' bytes, objects, stands), the tasks and skills, the
    policy, the model's version and the physics code's source — not the plan's or the
    scene's name or where their files lie."""
    import dataclasses

    h = hashlib.sha256()
    doc = _motion_data(dataclasses.asdict(plan))
    doc.pop("name", None)
    doc["scene"].pop("name", None)
    h.update(json.dumps(doc, sort_keys=True, default=str).encode())
    h.update(f"|{policy}|{MODEL_VERSION}|".encode())
    for r in plan.scene.robots:
        if r.model is not None and Path(r.model).is_file():
            h.update(Path(r.model).read_bytes())
    here = Path(__file__).resolve().parent
    for folder in (here, here.parent / "core", here.parent / "policies"):  # the motions, the dispatcher
        for f in sorted(folder.glob("*.py")):
            if f.name != "spread.py":  # the noise tables time no motion
                h.update(f.read_bytes())
    try:
        from importlib.metadata import version

        h.update(f"|sapien {version('sapien')}|".encode())
    except Exception:  # noqa: BLE001 - not installed: no kinematic run is made anyway
        pass
    return h.hexdigest()[:32]


def why_not(plan: Plan) -> str | None:
    """Why `plan` cannot be timed kinematically (the reason, for a person), or None.
    Cheap: it imports nothing heavy (sapien is only looked for)."""
    import importlib.util

    if len(plan.tasks) > KINEMATIC_MOST:
        return f"{len(plan.tasks):,} tasks, more than the {KINEMATIC_MOST:,} a kinematic run times"
    for r in plan.scene.robots:
        if r.kind == "human":
            return f"robot {r.id} is a person (kind: human): the executor has no motion to time for a person"
    for t in plan.tasks:
        if t.action not in MOVES:
            return (f"task {t.id}'s skill {t.action} has no motion in physics (the executor moves "
                    f"{', '.join(MOVES)})")
    if all(t.duration is not None for t in plan.tasks):
        return "every task gives its own duration"
    if importlib.util.find_spec("sapien") is None:
        return "the physics extra is not installed (pip install 'osdag[sapien]')"
    return None


def cache_dir() -> Path:
    base = os.environ.get("OSDAG_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "osdag")
    return Path(base) / "kinematic"


def kinematic_run(plan: Plan, policy="online"):
    """The executor's loop over `plan` in a `KinematicWorld`: its `PhysicsResult`."""
    from osdag.physics.build import build
    from osdag.physics.execute import PhysicsRun

    world = KinematicWorld.of(build(plan.scene))
    res = PhysicsRun(plan, policy, world=world).run()
    ticks = world.share_ticks
    res.schedule.extra["share_waited"] = {
        t.id: sum(t.start - 1e-9 <= x < t.end - 1e-9 for x in ticks.get(t.robot, ())) * world.tick
        for t in res.schedule.tasks if t.status == "done"}
    return res


def timed_of(plan: Plan, schedule, *, all_waits: bool = False) -> "Any":
    """The per-task durations and zone shares a kinematic run gave: each task's
    seconds less its waits for a work zone (the dry run's `ZoneBook` makes those
    again); the ticks it held still for another arm in its way (`share`; the run's
    `share_waited`) stay in — the dry run has no model of swept volumes, and the same
    dispatcher gives the same order, so those waits come back where they were. With
    `all_waits` (or a schedule without `share_waited`: physics') every wait is left out."""
    from osdag.run.sim import Timed

    secs, zones = {}, {}
    kept = {} if all_waits else schedule.extra.get("share_waited", {})
    for o in schedule.extra.get("outcomes", []):
        if o.get("status") != "done" or "seconds" not in o:
            continue
        w = max(0.0, float(o.get("waited", 0.0)) - float(kept.get(o["id"], 0.0)))  # the zone waits
        s = float(o["seconds"]) - w
        secs[o["id"]] = s
        z = o.get("zone")
        if z is not None and s > 0:
            # the window physics measured includes the wait before it was granted
            zones[o["id"]] = (max(0.0, (z[0]) / s), min(1.0, (z[1] - w) / s))
    return Timed("kinematic", secs, zones, dict(NOISE_PCT), dict(SPREAD))


def is_cached(plan: Plan, key: str) -> bool:
    """Whether `kinematic_durations(plan, ..., key=key)` would answer from a cache."""
    k = fingerprint(plan, key)
    return k in _MEMO or (cache_dir() / f"{k}.json").is_file()


def kinematic_durations(plan: Plan, policy="online", *, key: str | None = None, use_disk: bool = True):
    """`run.sim.Timed` durations of `plan`'s tasks under `policy` (a name, or a fresh
    `Policy` with `key` naming it and its settings) by the kinematic run, cached (see
    the module doc). An `OsdagError` when the run does not finish every task (the
    executor would not either: its reason is named)."""
    from osdag.errors import OsdagError, Problem
    from osdag.run.sim import Timed

    key = fingerprint(plan, key or (policy if isinstance(policy, str) else policy.name))
    if key in _MEMO:
        return _MEMO[key]
    path = cache_dir() / f"{key}.json"
    if use_disk and path.is_file():
        try:
            doc = json.loads(path.read_text())
            t = Timed(doc["model"], {int(k): float(v) for k, v in doc["seconds"].items()},
                      {int(k): (float(v[0]), float(v[1])) for k, v in doc["zones"].items()}, dict(NOISE_PCT),
                      dict(SPREAD))
            _MEMO[key] = t
            _SHARE[key] = {int(k): float(v) for k, v in doc.get("share_waited", {}).items()}
            return t
        except (OSError, ValueError, KeyError, TypeError, IndexError):
            pass  # a broken cache entry is made again
    res = kinematic_run(plan, policy)
    undone = [o for o in res.outcomes if o.get("status") != "done"]
    if undone:
        o = undone[0]
        why = o.get("reason") or "; ".join(f["reason"] for f in o.get("failures", [])) or o.get("status")
        raise OsdagError([Problem(str(plan.source or plan.name),
                                  f"task {o['id']}: the kinematic run of the executor's motions did not "
                                  f"finish it ({why}); use --durations manifest")])
    t = timed_of(plan, res.schedule)
    _MEMO[key] = t
    _SHARE[key] = dict(res.schedule.extra["share_waited"])
    if use_disk:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(".tmp")
            tmp.write_text(json.dumps({"model": t.model, "seconds": t.seconds,
                                       "zones": {k: list(v) for k, v in t.zones.items()},
                                       "share_waited": _SHARE[key]}))
            os.replace(tmp, path)
        except OSError:
            pass  # no cache where none can be written: the next run times it again
    return t


def share_waits(plan: Plan, policy: str = "online") -> dict[int, float]:
    """Task id → the seconds of its kinematic duration spent holding still for another
    arm in its way (`timed_of`: they stay in the duration)."""
    kinematic_durations(plan, policy)
    return dict(_SHARE.get(fingerprint(plan, policy), {}))


def kinematic_simulate(plan: Plan, policy: str = "online", **kw):
    """The dry run (`run.sim.simulate`) with kinematic durations."""
    from osdag.run.sim import simulate

    return simulate(plan, policy, durations=kinematic_durations(plan, policy), **kw)
