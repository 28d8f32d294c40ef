"""The roll-forward: the dispatcher driven with no clock library, to see how a plan runs.

One engine serves every place that needs to know how a plan would go without running
it for real: validation (which tasks can never run, and why), the duration estimates
behind the bounds and the critical-path policies, and the goals compiler's check of a
candidate plan. It is the real `Dispatcher` — same policies, same preconditions, same
pools — driven by a short event loop:

* `roll_forward(plan)` — every task takes no time: each round, every free robot
  starts what it may, then all of it completes (in id order). Durations are still
  measured, as the dispatcher expects them when each task starts, in the world as it
  is then (after a handoff, from the handoff point).
* `roll_forward(plan, timed=True)` — every task takes its expected duration, plus any
  wait for a work zone (`core.zones`): the dry run's schedule without SimPy (no noise,
  no failures). A `drive` from the middle of a run (a fork) knows no zone windows
  booked before it.

The result says the order, who did what, each duration, when each task started and
ended, and for a run that could not finish, which ready tasks could never start (with
the dispatcher's reason) and which waited on those. Raises `PlanError` when the plan
names something the scene lacks (`osdag.core.validate` reports those first).

>>> from osdag.model import toy_plan, Task
>>> p = toy_plan([Task(1, "r1", "work", "a", duration=2.0),
...               Task(2, "r2", "work", "b", dependencies=(1,), duration=3.0)])
>>> rf = roll_forward(p)
>>> rf.order, rf.durations, rf.finished
([1, 2], {1: 2.0, 2: 3.0}, True)
>>> roll_forward(p, timed=True).end
{1: 2.0, 2: 5.0}
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass, field
from typing import Callable

from osdag.core.dispatch import Dispatcher, DispatcherView, Policy, Start
from osdag.core.world import World
from osdag.core.zones import ZoneBook
from osdag.model import Plan

__all__ = ["RollForward", "roll_forward", "drive"]

# End times are kept on this grid, as in the dry run, so that one instant reached by
# different sums of floats stays one instant.
_GRID = 9


@dataclass
class RollForward:
    """One run of the plan by the roll-forward engine.

    `starts` holds every start with its end time, in the order they happened; `order`,
    `robot_of`, `durations` (as expected at the start), `start` and `end` are views of it.
    """

    starts: list[tuple[Start, float]] = field(default_factory=list)
    stuck: dict[int, str] = field(default_factory=dict)  # ready task → why it never started
    waiting: list[int] = field(default_factory=list)  # tasks behind the stuck ones
    world: World | None = None  # σ at the end

    @property
    def finished(self) -> bool:
        return not self.stuck and not self.waiting

    _views: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def _view(self, name: str, make: Callable[[], object]):
        """A view of `starts`, built once per length of it: looked up per task (as
        validation and the reach check do), it costs O(1), not a pass over every start."""
        got = self._views.get(name)
        if got is None or got[0] != len(self.starts):
            got = self._views[name] = (len(self.starts), make())
        return got[1]

    @property
    def order(self) -> list[int]:
        return self._view("order", lambda: [s.task.id for s, _ in self.starts])

    @property
    def robot_of(self) -> dict[int, str]:
        return self._view("robot_of", lambda: {s.task.id: s.robot for s, _ in self.starts})

    @property
    def durations(self) -> dict[int, float]:
        return self._view("durations", lambda: {s.task.id: s.duration for s, _ in self.starts})

    @property
    def start(self) -> dict[int, float]:
        return self._view("start", lambda: {s.task.id: s.time for s, _ in self.starts})

    @property
    def end(self) -> dict[int, float]:
        return self._view("end", lambda: {s.task.id: e for s, e in self.starts})

    @property
    def makespan(self) -> float:
        return max((e for _, e in self.starts), default=0.0)


def drive(d: Dispatcher, *, timed: bool = False, now: float = 0.0,
          on_start: Callable[[DispatcherView, Start], None] | None = None) -> RollForward:
    """Run `d` from time `now` until nothing runs and nothing can start; return what
    happened (tasks already running when it is called are in `starts` too, ending at
    their expected end, or at `now` if that has passed).

    `on_start(view, start)` is told of each start before anything else happens at
    that instant (the world is as the task finds it).
    """
    out = RollForward(world=d.world)
    record = out.starts.append
    events: list[tuple[float, int]] = []
    for tid, s in d.running.items():
        e = max(round(s.time + s.duration, _GRID), now) if timed else now
        record((s, e))
        events.append((e, tid))
    heapq.heapify(events)
    zones = ZoneBook(d.plan) if timed else None
    view = d.view
    complete = d.complete
    starts = d.dispatch(now)
    while starts or events:
        ids = []
        for s in starts:
            if on_start is not None:
                on_start(view, s)
            if timed:
                e = round(now + zones.wait(s.task, s.robot, d.world, now, s.duration) + s.duration, _GRID)
                record((s, e))
                heapq.heappush(events, (e, s.task.id))
            else:
                record((s, now))
                ids.append(s.task.id)
        if timed:
            if not events:
                break
            now = events[0][0]
            while events and events[0][0] <= now:
                complete(heapq.heappop(events)[1], now)
        else:  # no time passes: all of this round ends at once, in id order
            if events:
                ids += [tid for _, tid in events]
                events.clear()
            for tid in sorted(ids):
                complete(tid, now)
        starts = d.dispatch(now)
    if d.all_done:
        return out
    for b in d.blocked():
        if d.view.unfinished_dependencies[b.task.id] > 0:
            out.waiting.append(b.task.id)
        else:
            out.stuck[b.task.id] = b.reason
    return out


def roll_forward(plan: Plan, policy: Policy | None = None, *, timed: bool = False,
                 on_start: Callable[[DispatcherView, Start], None] | None = None) -> RollForward:
    """Roll `plan` forward under `policy` (default: the online rule); see the module doc.

    This is the function to call for "how would this plan go?" — validation, estimates
    and plan checks all use it, so they agree with the dispatcher by construction.
    """
    return drive(Dispatcher(plan, policy), timed=timed, on_start=on_start)
