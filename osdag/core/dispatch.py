"""The dispatcher: the paper's Algorithm 1, event-driven, with no I/O and no clock.

An executor (the SimPy dry run, SAPIEN physics, a person at a terminal, the zero-time
roll-forward) drives it with four calls:

* `dispatch(now)` — "these robots may be free: what starts now?" It returns the
  `Start`s it decided (task, robot, time, expected duration); the executor begins them.
* `complete(task_id, now)` — the task finished: its effects become true in the world.
* `fail(task_id, now, reason, retry=False)` — the task did not succeed; with `retry` it
  is put back to be dispatched again, else everything that depends on it is cancelled.
* `settled` / `blocked()` — nothing is running and nothing can start: either all work
  is done, or `blocked()` says what waits on what.

Tasks that complete at time t must all be reported before `dispatch(t)` is called, so
that they count for every decision made at t (FORMATS.md).

Which task a free robot gets is the `Policy`'s business. A policy names its *ready
set* — where the dispatcher keeps the tasks whose dependencies are done:

* `ByPriority` — per robot, a heap keyed by the policy's `key`; a free robot starts the
  first eligible task the policy's `choose` takes (online, critical-path, rollout);
* `PerRobotOrder` — per robot, a fixed order; a robot waits whenever its next task is
  not ready (fixed, optimal);
* `OneAtATime` — one global order, one task running at a time (sequential).

On each completion only the finished task's successors are touched, so a run costs
O((tasks + edges) log tasks). Policies see the run through a `DispatcherView`, which
can be read and not changed. The policies themselves, and the registry of their names,
are in `osdag.policies`; the base `Policy` is the online rule (it and the ready sets are
`osdag.core.ready`, re-exported here).

Runtime checks at dispatch: the robot declares the skill, and the skill's
preconditions hold in the world as it is now — among them `object_free`, which the
shipped skills declare, so no two robots handle one object at once (the world's
`handling` map is kept here, as tasks start and end). Who may do a pooled task is
`osdag.core.pools`' answer; a pooled task also needs its robot to reach the object.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Iterator, Mapping

from osdag.core.graph import successors
from osdag.core.pools import pools, preconditions_for
from osdag.core.ready import (  # noqa: F401  (re-exported: policies import them from here)
    Blocked,
    ByPriority,
    OneAtATime,
    PerRobotOrder,
    Policy,
    ReadySet,
    Start,
)
from osdag.core.world import World, duration_of
from osdag.errors import PlanError, Problem
from osdag.model import Plan, Task

_new_tuple = tuple.__new__  # a NamedTuple's own __new__ is a Python function: the hot path skips it

__all__ = [
    "Start", "Blocked", "Policy", "ReadySet", "ByPriority", "PerRobotOrder", "OneAtATime",
    "DispatcherView", "Dispatcher",
]


# -- what a policy may see ------------------------------------------------------------


class DispatcherView:
    """A read-only window on a running dispatcher, for policies.

    The mappings are live (they follow the run) and cannot be changed through the
    view; `world` is the dispatcher's own σ — read it, never change it.
    """

    __slots__ = ("_d", "plan", "scene", "tasks", "done", "running", "failed", "cancelled",
                 "unfinished_dependencies")

    def __init__(self, d: "Dispatcher"):
        self._d = d
        self.plan = d.plan
        self.scene = d.scene
        self.tasks: Mapping[int, Task] = MappingProxyType(d.tasks)
        self.done: Mapping[int, float] = MappingProxyType(d.done)
        self.running: Mapping[int, Start] = MappingProxyType(d.running)
        self.failed: Mapping[int, str] = MappingProxyType(d.failed)
        self.cancelled: Mapping[int, int] = MappingProxyType(d.cancelled)
        #: id → how many of its dependencies have not completed yet
        self.unfinished_dependencies: Mapping[int, int] = MappingProxyType(d._missing)

    @property
    def world(self) -> World:
        return self._d.world

    @property
    def free(self) -> frozenset[str]:
        return frozenset(self._d.free)

    def settled(self, tid: int) -> bool:
        """The task is done, running, failed or cancelled: nobody may start it now."""
        return self._d._settled(tid)

    def ready(self) -> Iterator[int]:
        """Ids of the tasks whose dependencies are done and that nobody has started."""
        settled = self._d._settled
        return (t for t, m in self._d._missing.items() if m == 0 and not settled(t))

    def candidates(self, task: Task) -> list[str]:
        return list(self._d.candidates(task))

    def expected_duration(self, task: Task, robot: str) -> float:
        return self._d.expected_duration(task, robot)

    def fork(self, policy: Policy) -> "Dispatcher":
        """An independent copy of the run as it stands, to drive on under `policy`
        (a what-if: `Rollout` simulates the rest of the run on one). The original
        does not change."""
        return self._d.fork(policy)


# -- the dispatcher -------------------------------------------------------------------


class Dispatcher:
    """The state of one run: what is done, running, ready; the world σ.

    `policy` is a `Policy` (build one by name with `osdag.policies.make_policy`);
    None is the online rule. Raises `PlanError` for a task whose robot the scene lacks.
    """

    def __init__(
        self,
        plan: Plan,
        policy: Policy | None = None,
        *,
        world: World | None = None,
        check_preconditions: bool = True,
    ):
        if policy is None:
            policy = Policy()
        elif not isinstance(policy, Policy):
            raise TypeError(f"Dispatcher takes a Policy, not {type(policy).__name__} "
                            f"(build one by name with osdag.policies.make_policy({policy!r}))")
        self.plan = plan
        self.scene = plan.scene
        self.tasks = plan.by_id
        self.world = world if world is not None else World.initial(plan.scene)
        self.check_preconditions = check_preconditions
        self.policy = policy
        self.robots = {r.id: r for r in plan.scene.robots}
        self._robot_order = {r.id: i for i, r in enumerate(plan.scene.robots)}
        self._pools = pools(plan)
        self._pool_pre = {tid: preconditions_for(self.tasks[tid], self.scene) for tid in self._pools}
        self._succ = successors(plan.tasks)
        skills = plan.scene.skills
        self._pre = {a: k.preconditions for a, k in skills.items() if k.preconditions}
        self._effects = {a: k.effects for a, k in skills.items() if k.effects}
        self._skills_of = {r.id: frozenset(r.skills) for r in plan.scene.robots}
        self._missing = self._count_dependencies()
        self.done: dict[int, float] = {}  # id → completion time
        self.failed: dict[int, str] = {}  # id → reason
        self.cancelled: dict[int, int] = {}  # id → the failed task it depended on
        self.running: dict[int, Start] = {}
        self.attempts: dict[int, int] = {}
        self.free = set(self.robots)
        self._why: dict[int, str] = {}  # last reason a ready task could not start
        # robots whose options may have changed since they were last asked
        self._dirty: set[str] = set(self.robots)
        self._world_waiters: set[str] = set()
        self._take_up(policy)

    def _take_up(self, policy: Policy) -> None:
        """Bind `policy`, build its ready set and fill it with the ready tasks."""
        self.policy = policy
        self.view = DispatcherView(self)
        policy.bind(self.view)
        self.ready = policy.ready_set(self.view)
        self.ready.attach(self)
        self._add = add = self.ready.add
        # None: the ready set does nothing when a task starts (saves a call per task)
        self._started = None if type(self.ready).started is ReadySet.started else self.ready.started
        tasks = self.tasks
        if self.done or self.running or self.failed:  # a fork: skip what has begun
            settled = self._settled
            for tid, m in self._missing.items():
                if m == 0 and not settled(tid):
                    add(tasks[tid])
        else:
            for tid, m in self._missing.items():
                if m == 0:
                    add(tasks[tid])

    def fork(self, policy: Policy) -> "Dispatcher":
        """An independent copy of this run as it stands, driven on under `policy`.

        The plan and what follows from it are shared; the world, what is done,
        running, free and ready are copied. Every free robot will be asked at the next
        `dispatch`."""
        f = object.__new__(Dispatcher)
        f.__dict__.update(self.__dict__)  # the static parts: plan, pools, successors, …
        f.world = self.world.copy()
        f.done, f.failed, f.cancelled = dict(self.done), dict(self.failed), dict(self.cancelled)
        f.running, f.attempts = dict(self.running), dict(self.attempts)
        f.free = set(self.free)
        f._missing = dict(self._missing)
        f._why = dict(self._why)
        f._dirty = set(self.free)
        f._world_waiters = set()
        f._take_up(policy)
        return f

    def _count_dependencies(self) -> dict[int, int]:
        """id → how many distinct tasks of the plan it depends on; checks each robot."""
        tasks, robots, pooled = self.tasks, self.robots, self._pools
        out = {}
        for t in self.plan.tasks:
            if t.robot not in robots and t.id not in pooled:
                src = self.plan.source
                raise PlanError(Problem(str(src) if src else None,
                                        f"unknown robot {t.robot!r} (the scene has "
                                        f"{', '.join(robots) or 'no robots'})",
                                        line=t.line, task=t.id))
            deps = t.dependencies
            if not deps:
                out[t.id] = 0
            elif len(deps) == 1:
                out[t.id] = 1 if deps[0] in tasks else 0
            else:
                out[t.id] = len({d for d in deps if d in tasks})
        return out

    # -- who may do a task ------------------------------------------------------------

    def candidates(self, task: Task) -> list[str]:
        """Robots that may do `task`: its robot, or the capable robots of its pool."""
        pool = self._pools.get(task.id)
        return [task.robot] if pool is None else pool  # type: ignore[list-item]

    def expected_duration(self, task: Task, robot: str) -> float:
        try:
            return duration_of(task, self.robots[robot], self.world, self.scene)
        except KeyError as e:
            raise self._unknown(task, e) from None

    def _unknown(self, task: Task, e: KeyError) -> PlanError:
        """A name the scene does not have, met while running `task` (validate names them all)."""
        src = self.plan.source
        return PlanError(Problem(str(src) if src else None,
                                 f"{task.action} {task.object}: the scene has no {e.args[0]!r} "
                                 "(osdag validate names every such problem)", line=task.line, task=task.id))

    # -- the checks -------------------------------------------------------------------

    def _settled(self, tid: int) -> bool:
        return tid in self.done or tid in self.running or (
            bool(self.failed) and (tid in self.failed or tid in self.cancelled))

    def _why_not(self, task: Task, robot: str) -> str | None:
        """None when `robot` may start `task` right now, else the reason."""
        if task.action not in self._skills_of[robot]:
            return f"robot {robot} has no skill {task.action}"
        if self.check_preconditions:
            pre = self._pool_pre.get(task.id) if self._pool_pre else None
            if pre is None:
                pre = self._pre.get(task.action)
            if pre:
                try:
                    return self.world.first_unmet(pre, robot, task)
                except KeyError as e:
                    raise self._unknown(task, e) from None
        return None

    # -- the four calls ---------------------------------------------------------------

    def start(self, tid: int, robot: str, now: float) -> Start:
        """Start task `tid` on `robot` at `now`, as if the policy had chosen it (a
        what-if on a `fork`). Raises `ValueError` when it may not start now."""
        task = self.tasks[tid]
        if robot not in self.free or self._settled(tid) or self._missing[tid] > 0:
            raise ValueError(f"task {tid} cannot start now on robot {robot}")
        if robot not in self.candidates(task):
            raise ValueError(f"robot {robot} may not do task {tid}")
        why = self._why_not(task, robot)
        if why is not None:
            raise ValueError(f"task {tid} cannot start now: {why}")
        return self._start(task, robot, now)

    def next_for(self, robot: str, now: float) -> Start | None:
        """Robot `robot` is free at `now`: start and return its next task, or None."""
        if robot not in self.free:
            return None
        return self.ready.take(robot, now)

    def _start(self, task: Task, robot: str, now: float) -> Start:
        dur = task.duration if task.duration is not None else self.expected_duration(task, robot)
        s = _new_tuple(Start, (task, robot, now, dur))  # Start(task, robot, now, dur), at C speed
        self.running[task.id] = s
        self.free.discard(robot)
        self.world.handling[task.object] = robot
        self.attempts[task.id] = self.attempts.get(task.id, 0) + 1
        if self._why:
            self._why.pop(task.id, None)
        if self._started is not None:
            self._started(task)
        return s

    def dispatch(self, now: float) -> list[Start]:
        """Ask every free robot whose options changed, in scene order; start what fits."""
        if self.ready.asks_everyone:
            asked = sorted(self.free, key=self._robot_order.__getitem__)
        else:
            asked = self._dirty & self.free
            if len(asked) > 1:  # one robot (most instants of a big plan): no sort
                asked = sorted(asked, key=self._robot_order.__getitem__)
        self._dirty.clear()
        starts = []
        take = self.ready.take
        free = self.free
        for r in asked:
            if r in free:
                s = take(r, now)
                if s is not None:
                    starts.append(s)
        return starts

    def _release(self, tid: int) -> Start:
        s = self.running.pop(tid)
        self.free.add(s.robot)
        self._dirty.add(s.robot)
        handling = self.world.handling
        if handling.get(s.task.object) == s.robot:
            del handling[s.task.object]
        # the world (or a lock) changed: robots that waited on it may go on now
        if self._world_waiters:
            self._dirty |= self._world_waiters
            self._world_waiters.clear()
        return s

    def complete(self, tid: int, now: float) -> None:
        s = self.running.pop(tid)  # _release, inlined: this is the hot path
        robot, task, world = s.robot, s.task, self.world
        self.free.add(robot)
        self._dirty.add(robot)
        handling = world.handling
        if handling.get(task.object) == robot:
            del handling[task.object]
        if self._world_waiters:
            self._dirty |= self._world_waiters
            self._world_waiters.clear()
        effects = self._effects.get(task.action)
        if effects:
            world.apply(effects, robot, task)
        else:  # a task with no effects ends where it worked, not at an open/close's handle
            world.hand_at.pop(robot, None)
        self.done[tid] = now
        missing = self._missing
        for succ in self._succ[tid]:
            m = missing[succ] - 1
            missing[succ] = m
            if m == 0:
                self._add(self.tasks[succ])

    def fail(self, tid: int, now: float, reason: str, retry: bool = False) -> None:
        """The task failed at `now`. Its effects do not happen.

        With `retry`, it becomes ready again; else it and what depends on it are dropped.
        """
        s = self._release(tid)
        self.world.hand_at.pop(s.robot, None)  # the arm is where the failure left it, not at a handle
        if retry:  # a fixed order keeps it at the head of its queue
            self.ready.add(s.task)
            return
        self.failed[tid] = reason
        stack = list(self._succ[tid])
        while stack:
            x = stack.pop()
            if x not in self.cancelled and x not in self.failed:
                self.cancelled[x] = tid
                stack.extend(self._succ[x])
        self._dirty |= set(self.robots)

    # -- the end ----------------------------------------------------------------------

    @property
    def all_done(self) -> bool:
        return len(self.done) == len(self.tasks)

    @property
    def settled(self) -> bool:
        """Nothing runs; call after `dispatch` returned nothing to know the run is over."""
        return not self.running

    def blocked(self) -> list[Blocked]:
        """For each task that neither finished nor failed: what it waits on."""
        out = []
        for t in sorted(self.plan.tasks, key=lambda t: t.id):
            if t.id in self.done or t.id in self.failed or t.id in self.running:
                continue
            if t.id in self.cancelled:
                reason = f"depends on failed task {self.cancelled[t.id]}"
            elif self._missing[t.id] > 0:
                waits = [d for d in t.dependencies if d in self.tasks and d not in self.done]
                reason = "waits on task" + ("s " if len(waits) > 1 else " ") + ", ".join(
                    map(str, waits)
                )
            elif t.id in self._why:
                reason = self._why[t.id]
            else:
                reason = self._why_not_any(t)
            out.append(Blocked(t, reason))
        return out

    def _why_not_any(self, t: Task) -> str:
        cands = self.candidates(t)
        if not cands:
            return f"no robot of its pool has the skill {t.action}"
        reasons = [self._why_not(t, r) for r in cands]
        real = [r for r in reasons if r]
        if real:
            return real[0]
        return self.ready.idle_reason
