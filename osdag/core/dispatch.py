"""The dispatcher: the paper's Algorithm 1, event-driven, with no I/O and no clock.

An executor (the SimPy dry run, SAPIEN physics, a person at a terminal) drives it with
four calls:

* `dispatch(now)` — "these robots may be free: what starts now?" It returns the
  `Start`s it decided (task, robot, time, expected duration); the executor begins them.
* `complete(task_id, now)` — the task finished: its effects become true in the world.
* `fail(task_id, now, reason, retry=False)` — the task did not succeed; with `retry` it
  is put back to be dispatched again, else everything that depends on it is cancelled.
* `settled` / `blocked()` — nothing is running and nothing can start: either all work
  is done, or `blocked()` says what waits on what.

Tasks that complete at time t must all be reported before `dispatch(t)` is called, so
that they count for every decision made at t (FORMATS.md).

Which task a free robot gets is the policy's business (`Policy` below, and the
registry `POLICIES`). The dispatcher keeps, per robot, the dependency-ready tasks in a
heap keyed by the policy's priority, and on each completion touches only the finished
task's successors, so a run costs O((tasks + edges) log tasks).

Runtime checks at dispatch: the robot declares the skill, and the skill's
preconditions hold in the world as it is now — among them `object_free`, which the
shipped skills declare, so no two robots handle one object at once (the world's
`handling` map is kept here, as tasks start and end). Who may do a pooled task is
`osdag.pools`' answer; a pooled task also needs its robot to reach the object.
"""

from __future__ import annotations

import heapq
from collections import deque
from typing import Callable, Iterator, NamedTuple

from osdag.core.graph import successors, topological_order
from osdag.model import Plan, Task
from osdag.core.pools import pools, preconditions_for
from osdag.core.world import World, duration_of


class Start(NamedTuple):
    task: Task
    robot: str
    time: float
    duration: float  # expected, from the duration model; an executor may differ


class Blocked(NamedTuple):
    task: Task
    reason: str


class Policy:
    """How a free robot chooses among its tasks.

    `mode` is one of
      * "priority" — the robot starts the eligible task with the smallest `key(task)`
        among all of its dependency-ready tasks (online scheduling);
      * "sequence" — each robot runs the tasks of `sequences()` in that order, waiting
        whenever the next one is not ready (fixed-order scheduling);
      * "serial" — one task at a time in `sequences()[None]` order, whoever does it.
    """

    name = "online"
    mode = "priority"
    description = "a free robot starts its smallest-id ready task (the paper's Algorithm 1)"
    needs: tuple[str, str] | None = None  # (module, extra) a policy cannot run without

    @classmethod
    def available(cls) -> bool:
        import importlib.util

        return cls.needs is None or importlib.util.find_spec(cls.needs[0]) is not None

    def bind(self, d: "Dispatcher") -> None:
        """Called once, before the run; may read the plan and the dispatcher's estimates."""

    def key(self, task: Task):
        return task.id

    def sequences(self, d: "Dispatcher") -> dict[str | None, list[int]]:
        raise NotImplementedError

    def choose(self, d: "Dispatcher", robot: str, now: float, candidates: Iterator[Task]):
        """Pick one task from `candidates` (eligible tasks in `key` order) or None."""
        return next(candidates, None)


class Online(Policy):
    pass


class Fixed(Policy):
    name = "fixed"
    mode = "sequence"
    description = "each robot runs its tasks in the plan's Kahn order (smallest ready id first)"

    def sequences(self, d):
        return {None: topological_order(d.plan.tasks)}


class Sequential(Fixed):
    name = "sequential"
    mode = "serial"
    description = "one task at a time, in the plan's Kahn order"


#: policy name → factory. Other modules add theirs with `register`.
POLICIES: dict[str, Callable[[], Policy]] = {
    "online": Online,
    "fixed": Fixed,
    "sequential": Sequential,
}


def register(name: str, factory: Callable[[], Policy]) -> None:
    POLICIES[name] = factory


def make_policy(policy: str | Policy, **options) -> Policy:
    """A policy by name; `options` (e.g. time_limit) go to the factories that take them."""
    if isinstance(policy, Policy):
        return policy
    if policy not in POLICIES:
        from osdag.policies import heuristics  # noqa: F401 — registers critical-path, rollout, optimal
    try:
        factory = POLICIES[policy]
    except KeyError:
        known = ", ".join(sorted(POLICIES))
        raise ValueError(f"unknown policy {policy!r} (known: {known})") from None
    import inspect

    try:
        params = inspect.signature(factory).parameters
    except (TypeError, ValueError):
        params = {}
    return factory(**{k: v for k, v in options.items() if k in params and v is not None})


class Dispatcher:
    """The state of one run: what is done, running, ready; the world σ."""

    def __init__(
        self,
        plan: Plan,
        policy: str | Policy = "online",
        *,
        world: World | None = None,
        check_preconditions: bool = True,
    ):
        self.plan = plan
        self.scene = plan.scene
        self.tasks = plan.by_id
        self.world = world if world is not None else World.initial(plan.scene)
        self.check_preconditions = check_preconditions
        self.policy = make_policy(policy)
        self.robots = {r.id: r for r in plan.scene.robots}
        self._robot_order = {r.id: i for i, r in enumerate(plan.scene.robots)}
        self._pools = pools(plan)
        self._pool_pre = {tid: preconditions_for(self.tasks[tid], self.scene) for tid in self._pools}
        self._succ = successors(plan.tasks)
        self._missing = {
            t.id: sum(1 for d in set(t.dependencies) if d in self.tasks) for t in plan.tasks
        }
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
        self.policy.bind(self)
        self._mode = self.policy.mode
        if self._mode == "priority":
            self._heaps: dict[str, list] = {r: [] for r in self.robots}
            for t in plan.tasks:
                if self._missing[t.id] == 0:
                    self._push_ready(t)
        else:
            seqs = self.policy.sequences(self)
            self._queues: dict[str | None, deque] = {}
            if self._mode == "serial" or None in seqs:
                order = seqs[None]
                if self._mode == "serial":
                    self._queues[None] = deque(order)
                else:  # split one global order into per-robot queues
                    for r in self.robots:
                        self._queues[r] = deque()
                    for tid in order:
                        for r in self.candidates(self.tasks[tid]):
                            self._queues[r].append(tid)
            else:
                for r in self.robots:
                    self._queues[r] = deque(seqs.get(r, ()))

    # -- who may do a task ------------------------------------------------------------

    def candidates(self, task: Task) -> list[str]:
        """Robots that may do `task`: its robot, or the capable robots of its pool."""
        pool = self._pools.get(task.id)
        return [task.robot] if pool is None else pool  # type: ignore[list-item]

    def expected_duration(self, task: Task, robot: str) -> float:
        return duration_of(task, self.robots[robot], self.world, self.scene)

    # -- ready sets -------------------------------------------------------------------

    def _push_ready(self, t: Task) -> None:
        entry = (self.policy.key(t), t.id)
        pool = self._pools.get(t.id)
        if pool is None:
            heapq.heappush(self._heaps[t.robot], entry)  # type: ignore[index]
            self._dirty.add(t.robot)  # type: ignore[arg-type]
            return
        for r in pool:
            heapq.heappush(self._heaps[r], entry)
            self._dirty.add(r)

    def _settled(self, tid: int) -> bool:
        return tid in self.done or tid in self.running or (
            bool(self.failed) and (tid in self.failed or tid in self.cancelled))

    def _why_not(self, task: Task, robot: str) -> str | None:
        """None when `robot` may start `task` right now, else the reason."""
        if task.action not in self.robots[robot].skills:
            return f"robot {robot} has no skill {task.action}"
        if self.check_preconditions:
            pre = self._pool_pre.get(task.id)
            if pre is None:
                skill = self.scene.skills.get(task.action)
                pre = skill.preconditions if skill is not None else ()
            if pre:
                return self.world.first_unmet(pre, robot, task)
        return None

    def _eligible_from_heap(self, robot: str) -> Iterator[Task]:
        heap = self._heaps[robot]
        skipped = []
        try:
            while heap:
                entry = heapq.heappop(heap)
                tid = entry[1]
                if self._settled(tid):
                    continue  # taken by another robot of its pool, or cancelled
                skipped.append(entry)
                task = self.tasks[tid]
                why = self._why_not(task, robot)
                if why is None:
                    yield task
                else:
                    self._why[tid] = why
                    self._world_waiters.add(robot)
        finally:
            for e in skipped:
                if not self._settled(e[1]):
                    heapq.heappush(heap, e)

    def _next_in_queue(self, queue: deque, robot: str) -> Task | None:
        while queue and self._settled(queue[0]):
            queue.popleft()
        if not queue:
            return None
        task = self.tasks[queue[0]]
        if self._missing[task.id] > 0:
            return None
        why = self._why_not(task, robot)
        if why is not None:
            self._why[task.id] = why
            self._world_waiters.add(robot)
            return None
        return task

    # -- the four calls ---------------------------------------------------------------

    def next_for(self, robot: str, now: float) -> Start | None:
        """Robot `robot` is free at `now`: start and return its next task, or None."""
        if robot not in self.free:
            return None
        if self._mode == "priority":
            candidates = self._eligible_from_heap(robot)
            try:
                task = self.policy.choose(self, robot, now, candidates)
                if task is not None:
                    return self._start(task, robot, now)
            finally:
                candidates.close()  # puts back what it looked at and did not start
            if self._heaps[robot]:  # passed over: ask again on a change
                self._world_waiters.add(robot)
            return None
        elif self._mode == "sequence":
            task = self._next_in_queue(self._queues[robot], robot)
        else:
            if self.running:
                return None
            q = self._queues[None]
            while q and self._settled(q[0]):
                q.popleft()
            task = None
            if q and robot in self.candidates(self.tasks[q[0]]):
                task = self._next_in_queue(q, robot)
        if task is None:
            return None
        return self._start(task, robot, now)

    def _start(self, task: Task, robot: str, now: float) -> Start:
        dur = task.duration if task.duration is not None else self.expected_duration(task, robot)
        s = Start(task, robot, now, dur)
        self.running[task.id] = s
        self.free.discard(robot)
        self.world.handling[task.object] = robot
        self.attempts[task.id] = self.attempts.get(task.id, 0) + 1
        if self._why:
            self._why.pop(task.id, None)
        if self._mode == "sequence" and task.id in self._pools:
            # the other robots of the pool see a new head of their queue
            self._dirty.update(self.candidates(task))
        return s

    def dispatch(self, now: float) -> list[Start]:
        """Ask every free robot whose options changed, in scene order; start what fits."""
        if self._mode == "serial":
            asked = sorted(self.free, key=self._robot_order.__getitem__)
        else:
            asked = sorted(self._dirty & self.free, key=self._robot_order.__getitem__)
        self._dirty.clear()
        starts = []
        for r in asked:
            s = self.next_for(r, now)
            if s is not None:
                starts.append(s)
        return starts

    def _release(self, tid: int) -> Start:
        s = self.running.pop(tid)
        self.free.add(s.robot)
        self._dirty.add(s.robot)
        if self.world.handling.get(s.task.object) == s.robot:
            del self.world.handling[s.task.object]
        # the world (or a lock) changed: robots that waited on it may go on now
        self._dirty |= self._world_waiters
        self._world_waiters.clear()
        return s

    def complete(self, tid: int, now: float) -> None:
        s = self._release(tid)
        skill = self.scene.skills.get(s.task.action)
        if skill is not None and skill.effects:
            self.world.apply(skill.effects, s.robot, s.task)
        self.done[tid] = now
        for succ in self._succ[tid]:
            self._missing[succ] -= 1
            if self._missing[succ] == 0:
                t = self.tasks[succ]
                if self._mode == "priority":
                    self._push_ready(t)
                else:
                    self._dirty.update(self.candidates(t))

    def fail(self, tid: int, now: float, reason: str, retry: bool = False) -> None:
        """The task failed at `now`. Its effects do not happen.

        With `retry`, it becomes ready again; else it and what depends on it are dropped.
        """
        s = self._release(tid)
        if retry:
            if self._mode == "priority":
                self._push_ready(s.task)
            else:  # a sequence keeps it at the head of its queue
                self._dirty.update(self.candidates(s.task))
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
        if self._mode != "priority":
            return "it is not next in its robot's fixed order"
        return "no robot of its pool became free"
