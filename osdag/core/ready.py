"""What a policy decides with: the base `Policy` (the online rule) and the ready sets.

A policy names its ready set, where the dispatcher (`osdag.core.dispatch`, which
re-exports every name here) keeps the tasks whose dependencies are done, and which one
a free robot takes:

* `ByPriority` — per robot, a heap keyed by the policy's `key`; a free robot starts the
  first eligible task the policy's `choose` takes (online, critical-path, rollout);
* `PerRobotOrder` — per robot, a fixed order; a robot waits whenever its next task is
  not ready (fixed, optimal);
* `OneAtATime` — one global order, one task running at a time (sequential).

`Start` is one decision (task, robot, time, expected duration); `Blocked` a task that
cannot start, with the reason.
"""

from __future__ import annotations

import heapq
from collections import deque
from typing import TYPE_CHECKING, Iterable, Iterator, Mapping, NamedTuple

from osdag.model import Task

if TYPE_CHECKING:
    from osdag.core.dispatch import Dispatcher, DispatcherView

__all__ = ["Start", "Blocked", "Policy", "ReadySet", "ByPriority", "PerRobotOrder", "OneAtATime"]


class Start(NamedTuple):
    task: Task
    robot: str
    time: float
    duration: float  # expected, from the duration model; an executor may differ


class Blocked(NamedTuple):
    task: Task
    reason: str


# -- policies -------------------------------------------------------------------------


class Policy:
    """How a free robot chooses among its tasks. This base class is the online rule.

    A policy may override:

    * `bind(view)` — called once before the run; may read the plan and the estimates;
    * `ready_set(view)` — where ready tasks wait (default `ByPriority()`);
    * `key(task)` — the priority in `ByPriority` (smaller first; default the id);
    * `choose(view, robot, now, candidates)` — pick one of `candidates` (eligible
      tasks in `key` order) or None to leave the robot idle; default the first.

    `name` is what a schedule reports. Policies are built by name with
    `osdag.policies.make_policy`.
    """

    name = "online"

    def bind(self, view: "DispatcherView") -> None:
        """Called once, before the run."""

    def ready_set(self, view: "DispatcherView") -> "ReadySet":
        return ByPriority()

    def key(self, task: Task):
        return task.id

    def choose(self, view: "DispatcherView", robot: str, now: float, candidates: Iterator[Task]):
        """Pick one task from `candidates` (eligible tasks in `key` order) or None."""
        return next(candidates, None)


# -- ready sets -----------------------------------------------------------------------


class ReadySet:
    """Where a dispatcher keeps its dependency-ready tasks, and which one a robot takes.

    A policy returns a fresh one from `ready_set`; the dispatcher `attach`es it. The
    dispatcher then calls `add` when a task's dependencies are done (or it is to be
    retried), `take` for a free robot it asks, and `started` after a task starts.
    """

    #: why a ready task that no robot started did not start (for `blocked()`)
    idle_reason = "it is not next in its robot's fixed order"
    #: ask every free robot at each dispatch, not only those whose options changed
    asks_everyone = False

    def attach(self, d: "Dispatcher") -> None:
        self.d = d

    def add(self, task: Task) -> None:
        """`task`'s dependencies are done: the robots that may do it look again."""
        self.d._dirty.update(self.d.candidates(task))

    def take(self, robot: str, now: float) -> Start | None:
        raise NotImplementedError

    def started(self, task: Task) -> None:
        pass


class ByPriority(ReadySet):
    """Per robot, a heap of its ready tasks keyed by the policy's `key` (online scheduling)."""

    idle_reason = "no robot of its pool became free"

    def attach(self, d: "Dispatcher") -> None:
        self.d = d
        self.key = d.policy.key
        self.by_id = type(d.policy).key is Policy.key  # the key is the id: no call
        self.choose = d.policy.choose
        # a policy that takes the first eligible task (online, critical-path) needs no
        # generator of candidates: `take` pops the heap itself (the hot path)
        self.first_fit = type(d.policy).choose is Policy.choose
        if self.first_fit:
            self.take = self._take_first  # type: ignore[method-assign]
        self.heaps: dict[str, list] = {r: [] for r in d.robots}

    def add(self, task: Task) -> None:
        tid = task.id
        entry = tid if self.by_id else (self.key(task), tid)  # an id alone: int comparisons in the heap
        d = self.d
        pool = d._pools.get(tid) if d._pools else None
        if pool is None:
            heapq.heappush(self.heaps[task.robot], entry)  # type: ignore[index]
            d._dirty.add(task.robot)  # type: ignore[arg-type]
            return
        for r in pool:
            heapq.heappush(self.heaps[r], entry)
            d._dirty.add(r)

    def _eligible(self, robot: str) -> Iterator[Task]:
        d = self.d
        heap = self.heaps[robot]
        settled = d._settled
        by_id = self.by_id
        skipped = []
        try:
            while heap:
                entry = heapq.heappop(heap)
                tid = entry if by_id else entry[1]
                if settled(tid):
                    continue  # taken by another robot of its pool, or cancelled
                skipped.append(entry)
                task = d.tasks[tid]
                why = d._why_not(task, robot)
                if why is None:
                    yield task
                else:
                    d._why[tid] = why
                    d._world_waiters.add(robot)
        finally:
            for e in skipped:
                if not settled(e if by_id else e[1]):
                    heapq.heappush(heap, e)

    def take(self, robot: str, now: float) -> Start | None:
        candidates = self._eligible(robot)
        try:
            task = self.choose(self.d.view, robot, now, candidates)
            if task is not None:
                return self.d._start(task, robot, now)
        finally:
            candidates.close()  # puts back what it looked at and did not start
        if self.heaps[robot]:  # passed over: ask again on a change
            self.d._world_waiters.add(robot)
        return None

    def _take_first(self, robot: str, now: float) -> Start | None:
        """`take` for `choose` = the first eligible task: `_eligible` and the default
        `choose`, inlined."""
        d = self.d
        heap = self.heaps[robot]
        done, running, failed = d.done, d.running, d.failed
        skipped = None
        task = None
        skills = d._skills_of[robot]
        by_id = self.by_id
        # no precondition to check for any task of this run's skills that has none: only
        # the skill (`_why_not`'s first test); the rest go through `_why_not`
        checked = d._pre if d.check_preconditions and not d._pool_pre else None
        while heap:
            entry = heapq.heappop(heap)
            tid = entry if by_id else entry[1]
            if tid in done or tid in running or (failed and (tid in failed or tid in d.cancelled)):
                continue  # taken by another robot of its pool, or cancelled
            t = d.tasks[tid]
            if checked is not None and t.action in skills and t.action not in checked:
                task = t
                break
            why = d._why_not(t, robot)
            if why is None:
                task = t
                break
            d._why[tid] = why
            if skipped is None:
                skipped = [entry]
            else:
                skipped.append(entry)
        if skipped is not None:
            for e in skipped:
                heapq.heappush(heap, e)
        if task is not None:
            return d._start(task, robot, now)
        if heap:  # passed over (a precondition): ask again on a change
            d._world_waiters.add(robot)
        return None


class _Queued(ReadySet):
    def _head(self, queue: deque, robot: str) -> Task | None:
        """The head of `queue` when `robot` may start it now, else None."""
        d = self.d
        while queue and d._settled(queue[0]):
            queue.popleft()
        if not queue:
            return None
        task = d.tasks[queue[0]]
        if d._missing[task.id] > 0:
            return None
        why = d._why_not(task, robot)
        if why is not None:
            d._why[task.id] = why
            d._world_waiters.add(robot)
            return None
        return task


class PerRobotOrder(_Queued):
    """Each robot runs its tasks in a fixed order, waiting whenever the next is not ready.

    `orders` maps each robot to its task ids; or give `order`, one order for the whole
    plan, which each robot follows for the tasks it may do (fixed-order scheduling).
    """

    def __init__(self, orders: Mapping[str, Iterable[int]] | None = None, *,
                 order: Iterable[int] | None = None):
        self.orders, self.order = orders, order

    def attach(self, d: "Dispatcher") -> None:
        self.d = d
        self.queues: dict[str, deque] = {r: deque() for r in d.robots}
        if self.order is not None:  # split one global order into per-robot queues
            for tid in self.order:
                for r in d.candidates(d.tasks[tid]):
                    self.queues[r].append(tid)
        else:
            for r, ids in (self.orders or {}).items():
                self.queues[r] = deque(ids)

    def take(self, robot: str, now: float) -> Start | None:
        task = self._head(self.queues[robot], robot)
        return None if task is None else self.d._start(task, robot, now)

    def started(self, task: Task) -> None:
        if task.id in self.d._pools:  # the other robots of the pool see a new head
            self.d._dirty.update(self.d.candidates(task))


class OneAtATime(_Queued):
    """One task at a time, in one order for the whole plan, whoever does it."""

    asks_everyone = True

    def __init__(self, order: Iterable[int]):
        self.order = order

    def attach(self, d: "Dispatcher") -> None:
        self.d = d
        self.queue = deque(self.order)

    def take(self, robot: str, now: float) -> Start | None:
        d = self.d
        if d.running:
            return None
        q = self.queue
        while q and d._settled(q[0]):
            q.popleft()
        if not q or robot not in d.candidates(d.tasks[q[0]]):
            return None
        task = self._head(q, robot)
        return None if task is None else d._start(task, robot, now)
