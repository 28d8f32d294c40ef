"""Scheduling policies beyond the paper's earliest-index rule.

Every policy here runs through the same `Dispatcher` (same fixed robot assignment or
capability pool, same runtime preconditions) and so works unchanged in the SimPy dry run,
in physics and with a person at a terminal:

* `critical-path` — a free robot starts the eligible task with the longest remaining
  path to the end of the plan, the task's own duration included (ties: smallest id).
  On a job shop this is the classic *most work remaining* rule.
* `rollout` — one-step lookahead with the simulator itself (Bertsekas' rollout
  algorithm, the "pilot method" of Duin & Voß): a free robot tries each of its best few
  eligible tasks (in critical-path order), simulates the rest of the run from the real
  current state with the critical-path rule, and starts the one whose simulated
  makespan is the smallest. With exact durations it never does worse than
  critical-path's own simulation of the remainder, and it replans at every decision, so
  it adapts when real durations differ from the expected ones.

Both are named in `osdag.policies.registry` (`make_policy("rollout", width=4)`); a
policy sees the run through a read-only `DispatcherView`.
"""

from __future__ import annotations

import heapq
from itertools import islice
from typing import Iterator

from osdag.core.dispatch import DispatcherView, Policy
from osdag.core.graph import tails
from osdag.model import Task
from osdag.policies.bounds import Instance, durations, estimate

__all__ = ["CriticalPath", "Rollout"]


class CriticalPath(Policy):
    """key = (-(longest path from the task to the end, its own duration included), id).

    Durations are the plan's (`duration`, else the skill model measured by a symbolic
    roll-forward; a pooled task at its fastest capable robot), computed once in `bind`.
    """

    name = "critical-path"

    def bind(self, d: DispatcherViewView) -> None:
        self.tail = tails(d.plan.tasks, durations(d.plan))

    def key(self, task: Task):
        return (-self.tail.get(task.id, 0.0), task.id)


class Rollout(CriticalPath):
    """One-step rollout over the critical-path rule (see the module docstring).

    `width`: how many of the robot's eligible tasks (best critical-path keys first) are
    tried; `max_tasks`: with more unfinished tasks than this a decision falls back to the
    plain critical-path choice, so huge plans stay fast. A decision costs
    `width` simulations of the unfinished part of the plan, O(width · n log n).
    The simulations model dependencies, expected durations, one task per robot, one task
    per object and the hand (grasp/release, hand_empty/holding_object); reach is not
    re-checked (it is static between handoffs, which dependencies already order).
    """

    name = "rollout"

    def __init__(self, width: int = 6, max_tasks: int = 5000, wait: bool = True):
        self.width = width
        self.wait = wait
        self.max_tasks = max_tasks
        self.decisions = 0
        self.simulations = 0
        self.incumbent: tuple[float, dict] | None = None
        self._inc_next: dict = {}

    def bind(self, d: DispatcherView) -> None:
        self.inst: Instance = estimate(d.plan)
        p = self.inst.min_dur()
        self.tail = tails(d.plan.tasks, p)
        self._key = {t: (-self.tail[t], t) for t in self.tail}
        self._obj = {t.id: t.object for t in d.plan.tasks}
        self._order = list(self.inst.robots)
        self.incumbent = None
        self._inc_next = {}

    def choose(self, d: DispatcherView, robot: str, now: float, candidates: Iterator[Task]):
        cands = list(islice(candidates, self.width))
        if not cands:
            return None
        if len(d.tasks) - len(d.done) > self.max_tasks:
            return cands[0]
        pending = self._pending(d, robot, now, cands) if self.wait else []
        follow = self._incumbent_move(d, robot, now)
        if len(cands) + len(pending) <= 1:
            if follow is not None and follow != (cands[0].id, now):
                self.incumbent = None
            return cands[0]
        self.decisions += 1
        options = [(t.id, now, t) for t in cands] + [(tid, at, None) for at, tid in pending]
        best = best_span = None
        if follow is not None:
            for o in options:
                if o[0] == follow[0] and abs(o[1] - follow[1]) < 1e-9:
                    best, best_span = o, self.incumbent[0]
                    break
            else:
                self.incumbent = None
        for o in options:
            if best is not None and o is best:
                continue
            span, traj = self.simulate_rest(d, now, o[0], robot, o[1], record=True)
            self.simulations += 1
            if best_span is None or span < best_span - 1e-9:
                best, best_span = o, span
                self.incumbent = (span, traj)
        self._index_incumbent()
        # None: wait for a task about to become ready (a robot passed over with ready
        # tasks is asked again at the next completion)
        return best[2]

    # -- the incumbent: the best simulated run so far, followed while reality agrees --

    def _index_incumbent(self) -> None:
        self._inc_next = {}
        if self.incumbent is None:
            return
        per: dict[str, list] = {}
        for tid, (r, st) in self.incumbent[1].items():
            per.setdefault(r, []).append((st, tid))
        for r, xs in per.items():
            xs.sort(reverse=True)  # pop() gives the earliest
        self._inc_next = per

    def _incumbent_move(self, d: DispatcherView, robot: str, now: float):
        """(task, start time) that the incumbent run does next on `robot`, or None when
        there is no incumbent or the real run has left it."""
        if self.incumbent is None:
            return None
        traj = self.incumbent[1]
        for tid, s in d.running.items():
            rec = traj.get(tid)
            if rec is None or rec[0] != s.robot or abs(rec[1] - s.time) > 1e-6:
                self.incumbent = None
                return None
        xs = self._inc_next.get(robot, [])
        while xs and (xs[-1][1] in d.done or xs[-1][1] in d.running):
            xs.pop()
        if not xs:
            return None
        st, tid = xs[-1]
        if st < now - 1e-6:  # it should have started already: reality differs
            self.incumbent = None
            return None
        return tid, st

    def _pending(self, d: DispatcherView, robot: str, now: float, cands: list[Task]):
        """Tasks of `robot` that are not ready yet but whose unfinished dependencies are
        all running, or ready for another free robot, and are expected to end before the
        best ready candidate would (Giffler-Thompson: only those can make waiting pay):
        [(expected ready time, id)], best critical-path keys first."""
        inst = self.inst
        horizon = now + min(inst.dur[t.id][robot] for t in cands)
        ends = {tid: max(s.time + s.duration, now) for tid, s in d.running.items()}
        others = [r for r in d.free if r != robot]
        if others:
            for tid in d.ready():
                ds = [inst.dur[tid][r] for r in others if r in inst.dur[tid]]
                if ds:
                    ends[tid] = now + min(ds)
        seen, out = set(), []
        for tid in ends:
            for x in inst.succ[tid]:
                if x in seen or robot not in inst.cand[x]:
                    continue
                seen.add(x)
                ready = 0.0
                for p in inst.preds[x]:
                    if p in d.done:
                        continue
                    if p not in ends:
                        break
                    ready = max(ready, ends[p])
                else:
                    if ready < horizon - 1e-9:
                        out.append((self._key[x], ready, x))
        out.sort()
        return [(at, x) for _, at, x in out[: self.width]]

    # -- the fast simulator -----------------------------------------------------------

    def simulate_rest(self, d: DispatcherView, now: float, first: int, robot: str, at: float,
                      record: bool = False):
        """Makespan of the run if `robot` starts `first` at time `at` (>= `now`: it waits
        for it) and every later decision follows the critical-path rule, with expected
        durations. With `record`, returns (makespan, {task: (robot, start)}) of every task
        started from `now` on."""
        inst = self.inst
        traj: dict[int, tuple[str, float]] = {}
        succ, cand, dur, key, obj = inst.succ, inst.cand, inst.dur, self._key, self._obj
        needs_empty, needs_hold = inst.needs_empty, inst.needs_hold
        grasp, release = inst.grasp, inst.release
        done = d.done
        running = d.running
        missing = dict(d.unfinished_dependencies)
        hold = dict(d.world.holding)
        heaps: dict[str, list] = {r: [] for r in self._order}
        taken: set[int] = set(done)
        taken.update(running)
        taken.update(d.failed)
        taken.update(d.cancelled)
        for tid, m in missing.items():
            if m == 0 and tid not in taken:
                k = key[tid]
                for r in cand[tid]:
                    heaps[r].append((k, tid))
        for h in heaps.values():
            heapq.heapify(h)
        events = []
        busy = set()
        span = max(done.values(), default=0.0)
        for tid, s in running.items():
            traj[tid] = (s.robot, s.time)
            end = max(s.time + s.duration, now)
            events.append((end, tid, s.robot))
            busy.add(obj[tid])
        free = set(d.free)
        pushev = heapq.heappush

        def start(tid: int, r: str, t: float) -> None:
            taken.add(tid)
            free.discard(r)
            busy.add(obj[tid])
            traj[tid] = (r, t)
            pushev(events, (t + dur[tid][r], tid, r))

        heapq.heapify(events)
        reserved = None
        if at <= now:
            start(first, robot, now)
        else:  # the robot idles until `first` is ready, then starts it
            free.discard(robot)
            taken.add(first)
            reserved = (first, robot)
        dirty = set(free)
        waiting: set[str] = set()
        t = now
        order = self._order
        while True:
            if dirty:
                for r in order:
                    if r not in dirty or r not in free:
                        continue
                    h = heaps[r]
                    skipped = []
                    chosen = None
                    while h:
                        e = heapq.heappop(h)
                        tid = e[1]
                        if tid in taken:
                            continue
                        o = obj[tid]
                        hr = hold.get(r)
                        if (o in busy or (tid in needs_empty and hr is not None)
                                or (tid in needs_hold and hr != o)):
                            skipped.append(e)
                            continue
                        chosen = tid
                        break
                    for e in skipped:
                        heapq.heappush(h, e)
                    if skipped:
                        waiting.add(r)
                    if chosen is not None:
                        start(chosen, r, t)
                dirty.clear()
            if not events:
                break
            t = events[0][0]
            while events and events[0][0] <= t + 1e-9:
                end, tid, r = heapq.heappop(events)
                if end > span:
                    span = end
                free.add(r)
                dirty.add(r)
                o = obj[tid]
                busy.discard(o)
                if tid in grasp:
                    hold[r] = o
                if tid in release and hold.get(r) == o:
                    hold[r] = None
                for s in succ[tid]:
                    missing[s] -= 1
                    if missing[s] == 0:
                        if reserved is not None and s == reserved[0]:
                            pushev(events, (t + dur[s][reserved[1]], s, reserved[1]))
                            traj[s] = (reserved[1], t)
                            busy.add(obj[s])
                            reserved = None
                            continue
                        k = key[s]
                        for rr in cand[s]:
                            heapq.heappush(heaps[rr], (k, s))
                            dirty.add(rr)
            if waiting:
                dirty |= waiting
                waiting = set()
        if len(taken) < len(inst.tasks):
            # something could not start in the simulation: a dead end
            span = float("inf")
        return (span, traj) if record else span

