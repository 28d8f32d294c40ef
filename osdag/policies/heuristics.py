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

from itertools import islice
from typing import Iterator

from osdag.core.dispatch import DispatcherView, Policy
from osdag.core.graph import tails
from osdag.core.rollforward import drive
from osdag.model import Task
from osdag.policies.bounds import Instance, durations, estimate

__all__ = ["CriticalPath", "Rollout"]


class CriticalPath(Policy):
    """key = (-(longest path from the task to the end, its own duration included), id).

    Durations are the plan's (`duration`, else the skill model measured by a symbolic
    roll-forward; a pooled task at its fastest capable robot), computed once in `bind`.
    """

    name = "critical-path"

    def bind(self, d: DispatcherView) -> None:
        self.tail = tails(d.plan.tasks, durations(d.plan))

    def key(self, task: Task):
        return (-self.tail.get(task.id, 0.0), task.id)


class Rollout(CriticalPath):
    """One-step rollout over the critical-path rule (see the module docstring).

    `width`: how many of the robot's eligible tasks (best critical-path keys first) are
    tried; `max_tasks`: with more unfinished tasks than this a decision falls back to the
    plain critical-path choice, so huge plans stay fast. A decision costs
    `width` simulations of the unfinished part of the plan, O(width · n log n). A
    simulation is the dispatcher itself, forked from the real run and rolled forward
    with expected durations, so it obeys every runtime check the real run does.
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
        # (a robot the estimate did not count on for a task: that task's least time)
        horizon = now + min(inst.dur[t.id].get(robot, min(inst.dur[t.id].values(), default=0.0))
                            for t in cands)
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

    # -- the simulations: the dispatcher itself, forked and driven without a clock ---

    def simulate_rest(self, d: DispatcherView, now: float, first: int, robot: str, at: float,
                      record: bool = False):
        """Makespan of the run if `robot` starts `first` at time `at` (>= `now`: it
        waits for it) and every later decision follows the critical-path rule, with
        expected durations: the real run forked (`DispatcherView.fork`) and rolled
        forward (`osdag.core.rollforward.drive`). With `record`, returns (makespan,
        {task: (robot, start)}) of every task running or started from `now` on."""
        if at <= now + 1e-9:
            f = d.fork(_ByKey(self._key))
            f.start(first, robot, now)
        else:  # the robot idles until `first` is ready, then starts it
            f = d.fork(_Reserved(self._key, first, robot))
        rf = drive(f, timed=True, now=now)
        if f.all_done:
            span = max(max(f.done.values(), default=0.0), rf.makespan)
        else:
            span = float("inf")  # something could not start in the simulation: a dead end
        if not record:
            return span
        return span, {s.task.id: (s.robot, s.time) for s, _ in rf.starts}


class _ByKey(Policy):
    """The critical-path rule with given keys (a rollout's simulations)."""

    name = "critical-path"

    def __init__(self, keys: dict):
        self.keys = keys

    def key(self, task: Task):
        return self.keys[task.id]


class _Reserved(_ByKey):
    """`_ByKey`, with `robot` kept for task `first` until it starts (and nobody else
    taking `first`)."""

    def __init__(self, keys: dict, first: int, robot: str):
        super().__init__(keys)
        self.first, self.robot = first, robot

    def choose(self, view, robot, now, candidates):
        first = self.first
        if first is None:
            return next(candidates, None)
        for t in candidates:
            if (t.id == first) == (robot == self.robot):
                if t.id == first:
                    self.first = None
                return t
        return None
