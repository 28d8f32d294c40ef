"""The `optimal` policy: an exact schedule from OR-Tools CP-SAT, replayed online.

The model (`solve`):

* one interval per task, from its start to its end, sized by its expected duration;
  a pooled task (`robot` a list or `any`) gets one *optional* interval per capable robot
  and exactly one of them is present — the robot it is allocated to;
* precedence: a task starts after each of its dependencies ends;
* no overlap of the intervals of one robot, and of the tasks of one object (the
  dispatcher never runs two tasks on one object at once);
* the hand: a grasp task (skill effect `grasp`, e.g. pick) and the next releasing task
  of the same object (`release`: place, handoff) are done by the same robot, and the
  *hold* interval from the grasp's start to the release's end does not overlap the
  robot's other holds nor its tasks that need an empty hand — so a robot never picks
  with a full hand;
* minimise the makespan, within `time_limit` seconds.

Durations are integers in the model: scaled by the smallest power of ten (up to 10^3)
that makes them all integral, else scaled by 10^8 and rounded *down*, so the solver's
bound is still a valid lower bound on the real plan (but then `optimal` can only be
claimed when the replayed makespan meets that bound).

The policy (`Optimal`) solves in `bind`, hinted with the critical-path schedule (the
roll-forward engine, timed), and hands the dispatcher each robot's task order
(`PerRobotOrder`); the dispatcher replays it, so the run obeys the same runtime checks
as every other policy and absorbs duration noise by waiting. `policy.extra` holds
`lower_bound` (max of the solver's bound and `osdag.policies.bounds`), `optimal`
(proven), `solver_status` and `solve_seconds`; the dry run calls `finish(schedule)`,
which puts them into the Schedule.

ortools is imported only when a plan is solved.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field

from osdag.core.dispatch import DispatcherView, PerRobotOrder, Policy
from osdag.errors import SchedulingError
from osdag.model import Plan
from osdag.policies.bounds import Instance, best_bound, estimate, hold_pairs, pooled_moves

__all__ = ["Optimal", "Solution", "solve", "hold_pairs", "finish_extra"]


@dataclass
class Solution:
    orders: dict[str, list[int]]  # robot → its tasks in start order
    assign: dict[int, str]
    starts: dict[int, float]
    makespan: float  # of the solver's schedule, in seconds (scaled back)
    lower_bound: float
    optimal: bool
    status: str
    seconds: float
    extra: dict = field(default_factory=dict)


#: the scale of durations no power of ten up to 10^3 makes integral (the manifests'
#: formula gives irrational seconds): rounded down to 10 ns, a 100-task chain is at most
#: 1 µs short, so the bound meets the replayed makespan where the schedule is optimal
#: (at 10^3 it stayed 1–2 ms below: "OPTIMAL" but never `optimal`)
FINE = 10**8


#: the largest integer a scaled horizon may reach: well inside CP-SAT's int64 bounds
#: (its sums of starts, ends and sizes stay exact, as in a double)
MAX_SCALED = 2**53


def _scale(values) -> tuple[int, bool]:
    """(scale, exact): the first power of ten up to 10^3 that makes every duration
    integral, else FINE — lowered by powers of ten while the horizon (the sum of the
    durations) times the scale would pass MAX_SCALED (four tasks of 9e8 s: 10^6)."""
    values = list(values)
    total = sum(values) + 1.0
    for s in (1, 10, 100, 1000):
        if all(abs(v * s - round(v * s)) < 1e-9 for v in values):
            if total * s < MAX_SCALED:
                return s, True
            break
    s = FINE
    while s > 1 and total * s >= MAX_SCALED:
        s //= 10
    return s, False


def solve(plan: Plan, time_limit: float = 10.0, *, inst: Instance | None = None,
          workers: int | None = None, hint: dict[int, tuple[str, float]] | None = None,
          deterministic: bool = False) -> Solution:
    """Solve the plan with CP-SAT (see the module docstring). `deterministic`: one
    search worker and `time_limit` in CP-SAT's deterministic time (work done, about
    seconds on a quiet machine) instead of wall seconds, so the same plan gives the same
    schedule however loaded the machine is (`osdag sweep`: a row is a pure function;
    several search threads racing each other, or a wall-clock limit, pick one of several
    optimal schedules by timing)."""
    try:
        from ortools.sat.python import cp_model
    except ImportError:
        raise SchedulingError("the optimal policy needs OR-Tools: pip install 'osdag[opt]'") from None

    t0 = time.perf_counter()
    inst = inst or estimate(plan)
    ids = [t for t in inst.order]
    all_d = [v for t in ids for v in inst.dur[t].values()]
    scale, exact = _scale(all_d)
    dur = {t: {r: int(math.floor(v * scale + 1e-9)) for r, v in inst.dur[t].items()} for t in ids}
    horizon = sum(max(ds.values(), default=0) for ds in dur.values()) + 1

    m = cp_model.CpModel()
    start, end, iv = {}, {}, {}
    per_robot: dict[str, list] = {r: [] for r in inst.robots}
    robot_iv: dict[tuple[int, str], object] = {}
    present: dict[tuple[int, str], object] = {}
    for t in ids:
        ds = dur[t]
        if not ds:
            raise SchedulingError(f"task {t}: no robot can do it", plan.source)
        s = m.NewIntVar(0, horizon, f"s{t}")
        e = m.NewIntVar(0, horizon, f"e{t}")
        lo, hi = min(ds.values()), max(ds.values())
        size = m.NewIntVar(lo, hi, f"d{t}") if lo != hi else lo
        start[t], end[t] = s, e
        iv[t] = m.NewIntervalVar(s, size, e, f"i{t}")
        if len(ds) == 1:
            (r,) = ds
            per_robot[r].append(iv[t])
            robot_iv[(t, r)] = iv[t]
            present[(t, r)] = True
        else:
            lits = []
            for r, dr in ds.items():
                x = m.NewBoolVar(f"x{t}_{r}")
                lits.append(x)
                present[(t, r)] = x
                oi = m.NewOptionalIntervalVar(s, dr, e, x, f"i{t}_{r}")
                robot_iv[(t, r)] = oi
                per_robot[r].append(oi)
            m.AddExactlyOne(lits)
    for t in ids:
        for p in inst.preds[t]:
            m.Add(start[t] >= end[p])
    for r, ivs in per_robot.items():
        if len(ivs) > 1:
            m.AddNoOverlap(ivs)
    by_obj: dict[str, list[int]] = {}
    for t in ids:
        by_obj.setdefault(inst.tasks[t].object, []).append(t)
    for ts in by_obj.values():
        if len(ts) > 1:
            m.AddNoOverlap([iv[t] for t in ts])
    mk = m.NewIntVar(0, horizon, "makespan")
    for t in ids:
        m.Add(mk >= end[t])

    # the hand
    pairs = hold_pairs(inst)
    if pairs:
        in_pair = {p for p, _ in pairs} | {q for _, q in pairs if q is not None}
        hand_ivs: dict[str, list] = {r: [] for r in inst.robots}
        for p, q in pairs:
            stop = end[q] if q is not None else mk
            common = [r for r in dur[p] if q is None or r in dur[q]]
            if not common:
                continue
            if q is not None:
                for r in set(dur[p]) | set(dur[q]):
                    a, b = present.get((p, r), False), present.get((q, r), False)
                    if r not in common:  # the release cannot be on another robot
                        for lit in (a, b):
                            if lit is not True and lit is not False:
                                m.Add(lit == 0)
                    elif a is not True or b is not True:
                        if a is True or b is True:
                            m.Add((b if a is True else a) == 1)
                        else:
                            m.Add(a == b)
            for r in common:
                size = m.NewIntVar(0, horizon, f"h{p}_{r}")
                lit = present[(p, r)]
                if lit is True:
                    h = m.NewIntervalVar(start[p], size, stop, f"hold{p}_{r}")
                else:
                    h = m.NewOptionalIntervalVar(start[p], size, stop, lit, f"hold{p}_{r}")
                hand_ivs[r].append(h)
        for t in ids:
            if t in inst.needs_empty and t not in in_pair:
                for r in dur[t]:
                    hand_ivs[r].append(robot_iv[(t, r)])
        for r, ivs in hand_ivs.items():
            if len(ivs) > 1:
                m.AddNoOverlap(ivs)

    if hint:
        for t, (r, st) in hint.items():
            if t in start:
                m.AddHint(start[t], int(round(st * scale)))
                x = present.get((t, r))
                if x is not None and x is not True:
                    m.AddHint(x, 1)
    m.Minimize(mk)
    solver = cp_model.CpSolver()
    if deterministic:
        solver.parameters.num_workers = 1
        solver.parameters.random_seed = 0
        solver.parameters.max_deterministic_time = float(time_limit)
    else:
        solver.parameters.max_time_in_seconds = float(time_limit)
        solver.parameters.num_workers = workers or max(8, os.cpu_count() or 1)
    status = solver.Solve(m)
    name = solver.StatusName(status)
    secs = time.perf_counter() - t0
    if status == cp_model.MODEL_INVALID:
        raise SchedulingError(f"CP-SAT refused the model (MODEL_INVALID: {m.Validate() or 'no reason given'}); "
                              f"the plan's durations add up to {horizon / scale:g} s at scale {scale}: "
                              "please report this plan")
    if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        raise SchedulingError(f"CP-SAT found no schedule within {time_limit:g} s ({name}); "
                         "give it more time with --time-limit")
    assign = {}
    for t in ids:
        for r in dur[t]:
            lit = present[(t, r)]
            if lit is True or solver.BooleanValue(lit):
                assign[t] = r
                break
    pos = {t: i for i, t in enumerate(ids)}
    starts = {t: solver.Value(start[t]) / scale for t in ids}
    orders: dict[str, list[int]] = {r: [] for r in inst.robots}
    for t in sorted(ids, key=lambda t: (solver.Value(start[t]), solver.Value(end[t]), pos[t])):
        orders[assign[t]].append(t)
    ms = solver.Value(mk) / scale
    if pooled_moves(plan):
        # where a pooled task leaves an object depends on who does it, so the model's
        # durations are one allocation's: its bound is no bound; the plan's relaxed one is
        lb, proven = best_bound(plan), False
    else:
        lb = max(solver.BestObjectiveBound() / scale, best_bound(plan, inst))
        proven = status == cp_model.OPTIMAL and exact
    return Solution(orders, assign, starts, ms, lb, proven, name, secs)


class Optimal(Policy):
    """CP-SAT's schedule as per-robot orders, replayed by the dispatcher."""

    name = "optimal"

    def __init__(self, time_limit: float = 10.0, workers: int | None = None, hint: bool = True,
                 deterministic: bool = False):
        self.time_limit = time_limit
        self.workers = workers
        self.hint = hint
        self.deterministic = deterministic
        self.solution: Solution | None = None
        self.extra: dict = {}

    def bind(self, d: DispatcherView) -> None:
        inst = estimate(d.plan)
        hint = None
        if self.hint:
            from osdag.core.rollforward import roll_forward
            from osdag.policies.heuristics import CriticalPath

            rf = roll_forward(d.plan, CriticalPath(), timed=True)
            if rf.finished:
                hint = {s.task.id: (s.robot, s.time) for s, _ in rf.starts}
        self.solution = sol = solve(d.plan, self.time_limit, inst=inst, workers=self.workers, hint=hint,
                                    deterministic=self.deterministic)
        self.extra = {
            "lower_bound": round(sol.lower_bound, 9),
            "optimal": sol.optimal,
            "solver_status": sol.status,
            "solve_seconds": round(sol.seconds, 3),
        }

    def finish(self, sched) -> None:
        """Add `lower_bound`, `optimal`, … to a finished Schedule (see `finish_extra`)."""
        finish_extra(sched, self)

    def ready_set(self, d: DispatcherView):
        assert self.solution is not None
        return PerRobotOrder({r: list(ts) for r, ts in self.solution.orders.items()})


def finish_extra(sched, pol: Optimal) -> None:
    """Put the solver's `lower_bound` and `optimal` into `sched.extra`; `optimal` is
    true only when the replayed makespan meets the proven bound."""
    extra = dict(pol.extra)
    if extra:
        lb = extra["lower_bound"]
        extra["optimal"] = bool(sched.complete and sched.makespan <= lb + 1e-6)
    sched.extra.update(extra)
