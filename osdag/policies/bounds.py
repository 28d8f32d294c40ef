"""Lower bounds on the makespan of any plan, and the gap of a schedule to them.

No schedule of a plan can finish before

* the **critical path**: the longest dependency chain, every task at its fastest robot;
* the **robot load**: the work only robot r can do, on r alone — and, for a capability
  pool P, the work only robots of P can do, spread evenly over |P| robots;
* **head + load + tail**: for one robot (or pool), the earliest moment any of its tasks
  can start (longest chain before it), plus its load, plus the shortest chain that must
  still run after its last task. For a single robot this is strengthened to the
  one-machine preemptive relaxation (Jackson's preemptive schedule), which is the best
  such bound over every subset of the robot's tasks.

`lower_bounds(plan)` gives all three, `best_bound(plan)` the largest, and
`gap(makespan, plan)` how far a makespan is above it ((makespan - bound) / bound).

Durations are the plan's: a task's `duration` when given, else its skill's model for
the robot, measured in the world as it will be when the task runs (the roll-forward
engine, `estimate`). A pooled task counts at its fastest capable robot.

>>> from osdag.model import Task, toy_plan
>>> p = toy_plan([Task(1, "r1", "work", "a", duration=3.0),
...               Task(2, "r1", "work", "b", duration=2.0),
...               Task(3, "r2", "work", "c", dependencies=(1,), duration=4.0)])
>>> lower_bounds(p)
{'critical_path': 7.0, 'robot_load': 5.0, 'head_load_tail': 7.0}
>>> gap(8.75, p)
(7.0, 0.25)
"""

from __future__ import annotations

import heapq
import math
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Mapping, Sequence

from osdag.core.graph import critical_path, successors, topological_order
from osdag.core.pools import capable, pools, preconditions_for
from osdag.core.rollforward import roll_forward
from osdag.errors import PlanError, Problem
from osdag.files.bulk import paused_gc
from osdag.model import Plan, Task, toy_plan

__all__ = ["Instance", "BoundAboveMakespan", "estimate", "durations", "hold_pairs", "bound_instance", "longest_chain", "lower_bounds",
           "best_bound", "gap",
           "jackson_preemptive", "pooled_moves", "random_job_shop", "toy_plan"]


@dataclass
class Instance:
    """A plan as a scheduling problem: who may do what, for how long, in which order.

    `dur[tid][robot]` is the expected duration of task `tid` on each candidate robot;
    `grasp`/`release` are the tasks whose skill has that effect, `needs_empty`/
    `needs_hold` those whose skill requires an empty hand / the object in hand.
    """

    order: list[int]  # topological (Kahn, smallest id first)
    tasks: dict[int, Task]
    robots: tuple[str, ...]
    cand: dict[int, tuple[str, ...]]
    dur: dict[int, dict[str, float]]
    succ: dict[int, list[int]]
    preds: dict[int, tuple[int, ...]]
    grasp: set[int] = field(default_factory=set)
    release: set[int] = field(default_factory=set)
    needs_empty: set[int] = field(default_factory=set)
    needs_hold: set[int] = field(default_factory=set)

    def min_dur(self) -> dict[int, float]:
        return {t: (min(ds.values()) if ds else 0.0) for t, ds in self.dur.items()}


_REACH = ("object_reachable", "destination_reachable")


def estimate(plan: Plan, *, hands: bool = True, relax: bool = False) -> Instance:
    """The plan as an `Instance`, its durations measured by the roll-forward engine.

    Unless every task has a `duration` and a robot of its own, the plan is rolled forward
    (`osdag.core.rollforward`: the dispatcher, online, with no time passing) and each
    task's duration is measured as it starts, where its object is then (after a
    handoff, at the handoff point), on each robot that may do it, and from wherever
    the robot may start it (at rest, or at the handle of any open/close in the plan:
    the least of those, whatever order the roll-forward took). A pooled task's
    candidates are the robots of its pool that declare the skill and reach the object
    and the destination there; when none does, every robot that declares the skill.
    A task the roll-forward never starts (the plan cannot finish) is measured in the
    world where the roll-forward ended.

    `relax`: durations no allocation can undercut (`osdag.core.world.least_duration`:
    the skill model at the nearest and farthest reachable distance, times the robot's
    speed) for every task without an explicit duration, and every capable robot a
    candidate. Lower bounds use it when pooled tasks move objects, because then where
    an object ends up (and so every later distance) depends on who did it.

    Raises `PlanError` (naming the task) when a duration cannot be measured because the
    plan names a skill or object the scene lacks.
    """
    from osdag.core.world import AT_HANDLE, duration_of, least_duration

    scene = plan.scene
    robots = {r.id: r for r in scene.robots}
    tasks = plan.by_id
    succ = successors(plan.tasks)
    order = topological_order(plan.tasks, succ)
    preds = {t.id: tuple(dict.fromkeys(d for d in t.dependencies if d in tasks)) for t in plan.tasks}
    inst = Instance(order, tasks, tuple(robots), {}, {}, succ, preds)
    skills = scene.skills
    if hands:
        for t in plan.tasks:
            skill = skills.get(t.action)
            if skill is None:
                continue
            eff, pre = skill.effects, skill.preconditions
            if "grasp" in eff:
                inst.grasp.add(t.id)
            if "release" in eff:
                inst.release.add(t.id)
            if "hand_empty" in pre:
                inst.needs_empty.add(t.id)
            if "holding_object" in pre:
                inst.needs_hold.add(t.id)

    pool_of = pools(plan)  # the dispatcher's own candidates for each pooled task

    def static_cands(t: Task) -> tuple[str, ...]:
        if not t.is_pooled:
            return (t.robot,) if t.robot in robots else ()  # type: ignore[return-value]
        return tuple(pool_of.get(t.id) or capable(t, scene))

    # a task's heading depends on where the robot's previous task left its hand (an
    # open/close leaves it at the handle, `World.hand_at`): a bound takes the least over
    # every place it may start from, not the one the roll-forward's order gave
    handles = list(dict.fromkeys(t.object for t in plan.tasks if t.action in skills
                                 and AT_HANDLE & set(skills[t.action].effects)))

    def least_over_starts(t: Task, r: str, world) -> float:
        if not handles:
            return duration_of(t, robots[r], world, scene)
        had = world.hand_at.pop(r, None)  # where it is now is one of these starts too
        try:
            d = duration_of(t, robots[r], world, scene)  # from rest
            for h in handles:
                world.hand_at[r] = world.position(h)
                d = min(d, duration_of(t, robots[r], world, scene))
        finally:
            world.hand_at.pop(r, None)
            if had is not None:
                world.hand_at[r] = had
        return d

    def measure(t: Task, cands, world) -> dict[str, float]:
        try:
            return {r: least_over_starts(t, r, world) for r in cands}
        except KeyError as e:
            src = str(plan.source) if plan.source else None
            raise PlanError(Problem(src, f"{t.action} {t.object}: the scene has no {e.args[0]!r}, "
                                         "so its duration cannot be measured", line=t.line, task=t.id)) from None

    if relax or all(t.duration is not None and not t.is_pooled for t in plan.tasks):
        for t in plan.tasks:
            cands = static_cands(t)
            inst.cand[t.id] = cands
            if t.duration is not None:
                inst.dur[t.id] = {r: float(t.duration) for r in cands}
            else:
                inst.dur[t.id] = {r: least_duration(t, robots[r], scene) for r in cands}
        _same_hand(inst, plan)
        return inst

    def on_start(view, s) -> None:
        t = s.task
        cands = static_cands(t)
        if not t.is_pooled or not cands:
            inst.cand[t.id] = cands
            inst.dur[t.id] = ({r: float(t.duration) for r in cands} if t.duration is not None
                              else measure(t, cands, view.world))
            return
        # a pooled task: each robot of its pool judged (reach, duration) as if it were the
        # one that had done the object's earlier tasks (held it), not only the robot the
        # roll-forward happened to give them — every allocation is the solver's to choose
        reach = [n for n in preconditions_for(t, scene) if n in _REACH]
        world = view.world
        dur: dict[str, float] = {}
        for r in cands:
            with _as_holder(world, r, t.object):
                if world.first_unmet(reach, r, t) is None:
                    dur[r] = float(t.duration) if t.duration is not None else measure(t, (r,), world)[r]
        if not dur:  # nobody reaches it here: every robot of the pool, as the dispatcher says
            for r in cands:
                with _as_holder(world, r, t.object):
                    dur[r] = float(t.duration) if t.duration is not None else measure(t, (r,), world)[r]
        inst.cand[t.id] = tuple(dur)
        inst.dur[t.id] = dur

    rf = roll_forward(plan, on_start=on_start)
    for t in plan.tasks:  # never started: measured where the roll-forward ended
        if t.id not in inst.cand:
            cands = static_cands(t)
            inst.cand[t.id] = cands
            inst.dur[t.id] = ({r: float(t.duration) for r in cands} if t.duration is not None
                              else measure(t, cands, rf.world))
    _same_hand(inst, plan)
    return inst


@contextmanager
def _as_holder(world, robot: str, obj: str):
    """`world` as if `robot` held `obj` where another robot holds it (and back after):
    who picked a pooled object up is the allocation's choice, not the roll-forward's."""
    how, holder = world.where.get(obj, (None, None))
    if how != "held" or holder == robot:
        yield world
        return
    saved = (world.holding.get(holder), world.holding.get(robot), world.where[obj])
    world.holding[holder], world.holding[robot], world.where[obj] = None, obj, ("held", robot)
    try:
        yield world
    finally:
        world.holding[holder], world.holding[robot], world.where[obj] = saved


def hold_pairs(inst: Instance, skills: Mapping | None = None) -> list[tuple[int, int | None]]:
    """(grasp task, the next task releasing the same object, or None) in topological
    order of the tasks of each object: which grasp a holding task's hand holds (the one
    rule `optimal`'s hand model and the bounds' `_same_hand` both use). Grasps and
    releases are `inst`'s, or by `skills`' effects where given (an instance built
    without `hands`)."""
    grasp, release = inst.grasp, inst.release
    if skills is not None:
        eff = {t: getattr(skills.get(inst.tasks[t].action), "effects", ()) for t in inst.order}
        grasp = {t for t, e in eff.items() if "grasp" in e}
        release = {t for t, e in eff.items() if "release" in e}
    pos = {t: i for i, t in enumerate(inst.order)}
    by_obj: dict[str, list[int]] = {}
    for t in inst.order:
        by_obj.setdefault(inst.tasks[t].object, []).append(t)
    pairs = []
    for ts in by_obj.values():
        for i, p in enumerate(ts):
            if p not in grasp:
                continue
            q = next((x for x in ts[i + 1:] if x in release and x != p), None)
            pairs.append((p, q))
    pairs.sort(key=lambda pq: pos[pq[0]])
    return pairs


def _same_hand(inst: Instance, plan: Plan) -> None:
    """A task that needs the object in hand, right after (depending on) the grasp whose
    object it holds (`hold_pairs`: the last grasp before it, not any earlier one), is done
    by the robot that grasped it: keep only the robots both may do (when some may)."""
    skills = plan.scene.skills
    for d, t_id in hold_pairs(inst, skills):
        if t_id is None or d not in inst.preds[t_id]:
            continue
        sk = skills.get(inst.tasks[t_id].action)
        if sk is None or "holding_object" not in sk.preconditions:
            continue
        both = [r for r in inst.cand[t_id] if r in inst.cand[d]]
        if both and (len(both) < len(inst.cand[t_id]) or len(both) < len(inst.cand[d])):
            for x in (t_id, d):
                inst.cand[x] = tuple(both)
                inst.dur[x] = {r: inst.dur[x][r] for r in both}


def durations(plan: Plan) -> dict[int, float]:
    """id → expected duration (a pooled task: at its fastest capable robot)."""
    if all(t.duration is not None for t in plan.tasks):
        return {t.id: float(t.duration) for t in plan.tasks}  # type: ignore[arg-type]
    return estimate(plan, hands=False).min_dur()


# -- the bounds -----------------------------------------------------------------------


def _heads_tails(inst: Instance, p: Mapping[int, float]):
    """Each task's head (longest path before it starts) and tail (after it ends)."""
    return _longest(inst.order, inst.preds, p), _longest(reversed(inst.order), inst.succ, p)


def _longest(order, nbrs: Mapping[int, Sequence[int]], p: Mapping[int, float]) -> dict[int, float]:
    """For each task in `order`, the longest sum of `p` along its `nbrs` (done before it
    in `order`). A task with one neighbour takes its sum directly (most tasks of a big
    plan: no max call)."""
    out: dict[int, float] = {}
    for tid in order:
        ns = nbrs[tid]
        if not ns:
            out[tid] = 0.0
        elif len(ns) == 1:
            n = ns[0]
            out[tid] = out[n] + p[n]
        else:
            out[tid] = max([out[n] + p[n] for n in ns])
    return out


def jackson_preemptive(jobs: list[tuple[float, float, float]]) -> float:
    """Optimal makespan of one machine with heads r, processing p, tails q, preemption
    allowed: a lower bound for the same jobs without preemption.

    >>> jackson_preemptive([(0, 2, 5), (1, 3, 0), (0, 1, 1)])
    7
    """
    jobs = sorted(jobs)
    heap: list = []
    t, best, i, n = 0, 0, 0, len(jobs)
    while i < n or heap:
        if not heap:
            t = max(t, jobs[i][0])
        while i < n and jobs[i][0] <= t:
            r, pp, q = jobs[i]
            heapq.heappush(heap, (-q, i, pp))
            i += 1
        negq, k, rem = heapq.heappop(heap)
        nxt = jobs[i][0] if i < n else float("inf")
        run = min(rem, nxt - t)
        t += run
        rem -= run
        if rem > 1e-12:
            heapq.heappush(heap, (negq, k, rem))
        else:
            best = max(best, t - negq)
    return best


def pooled_moves(plan: Plan) -> bool:
    """True when a pooled task puts an object down where the robot that does it decides:
    a release with no destination (at the robot's base) or to a robot (at the handoff
    point of the pair). Then where the object is later, and so every later duration,
    depends on the allocation, and bounds relax the durations (`estimate(relax=True)`).
    A pooled place into a scene object leaves it in the same place whoever does it."""
    skills = plan.scene.skills
    robots = set(plan.scene.robot_ids)
    return any(
        t.is_pooled and "release" in getattr(skills.get(t.action), "effects", ())
        and (not t.destination or t.destination in robots)
        for t in plan.tasks
    )


def bound_instance(plan: Plan) -> Instance:
    """The instance every bound of a plan is worked out on: each task on each robot that
    may do it in some allocation, at the least it can take there (relaxed where pooled
    tasks decide where objects go: `pooled_moves`). Never one schedule's durations."""
    return estimate(plan, hands=False, relax=pooled_moves(plan))


def longest_chain(plan: Plan, inst: Instance | None = None) -> tuple[list[int], float]:
    """(ids, seconds) of the longest dependency chain, every task at its fastest robot:
    the `critical_path` bound (before rounding), the same whichever policy runs.

    >>> p = toy_plan([Task(1, "r1", "work", "a", duration=3.0),
    ...               Task(2, "r2", "work", "b", dependencies=(1,), duration=4.0),
    ...               Task(3, "r1", "work", "c", duration=5.0)])
    >>> longest_chain(p)
    ([1, 2], 7.0)
    """
    if not plan.tasks:
        return [], 0.0
    p = (inst or bound_instance(plan)).min_dur()
    ids = critical_path(plan.tasks, p)
    return ids, sum(p[i] for i in ids)


def lower_bounds(plan: Plan, inst: Instance | None = None) -> dict[str, float]:
    """The three bounds of this module's docstring, in seconds (on `bound_instance`)."""
    if not plan.tasks:
        return {"critical_path": 0.0, "robot_load": 0.0, "head_load_tail": 0.0}
    inst = inst or bound_instance(plan)
    p = inst.min_dur()
    head, tail = _heads_tails(inst, p)
    cp = max((head[t] + p[t] + tail[t] for t in inst.order), default=0.0)
    # tasks grouped by the set of robots that may do them
    groups: dict[frozenset, list[int]] = {}
    for tid, c in inst.cand.items():
        if c:
            groups.setdefault(frozenset(c), []).append(tid)
    load = hlt = 0.0
    for P in groups:
        # the tasks only robots of P may do: for one robot, its own group (a pass over
        # every group per robot is quadratic in a scene of thousands of robots)
        members = groups[P] if len(P) == 1 else [t for g, ts in groups.items() if g <= P for t in ts]
        if not members:
            continue
        m = len(P)
        w = sum(p[t] for t in members)
        load = max(load, w / m)
        if m == 1:
            jobs = [(head[t], p[t], tail[t]) for t in members if t in head]
            hlt = max(hlt, jackson_preemptive(jobs) if jobs else 0.0)
        else:
            h = min(head.get(t, 0.0) for t in members)
            q = min(tail.get(t, 0.0) for t in members)
            hlt = max(hlt, h + w / m + q)
    out = {"critical_path": cp, "robot_load": load, "head_load_tail": max(hlt, load)}
    if all(float(v).is_integer() for ds in inst.dur.values() for v in ds.values()):
        # integral durations give integral makespans: round the bounds up
        out = {k: float(math.ceil(v - 1e-9)) for k, v in out.items()}
    return out


def best_bound(plan: Plan, inst: Instance | None = None) -> float:
    return max(lower_bounds(plan, inst).values())


def gap(makespan: float, plan: Plan | None, bound: float | None = None) -> tuple[float, float]:
    """(best lower bound, relative gap of `makespan` above it; 0.0 when both are 0).

    A makespan within float rounding of the bound (the same seconds summed in another
    order) has gap 0.0, never a negative epsilon: `-0.0%` is printed nowhere.

    >>> gap(14.48, None, 14.480000000000002)
    (14.480000000000002, 0.0)
    """
    lb = best_bound(plan) if bound is None else bound
    if lb <= 0 or abs(makespan - lb) <= 1e-9 * max(1.0, lb):
        return lb, 0.0
    return lb, (makespan - lb) / lb


class BoundAboveMakespan(RuntimeWarning):
    """A lower bound above a makespan that a valid schedule reached (beyond float
    rounding): the bound is wrong. The tests turn it into an error (pyproject.toml)."""


@paused_gc
def attach_gap(sched, plan: Plan, inst: Instance | None = None, *, policy_bound: bool = True) -> None:
    """Put into a finished schedule's `extra` the best lower bound on `plan` (or the one
    the policy proved, when higher: `optimal`'s) as `lower_bound`, and the makespan's
    relative `gap` above it, as `osdag simulate --json` reports them.

    `policy_bound=False`: the run was timed by other durations than the ones the policy
    planned with (`--durations kinematic`), so its proven bound is no bound here: only
    `plan`'s own counts, and `optimal` holds only where the makespan meets it."""
    own = best_bound(plan, inst)
    lb, g = gap(sched.makespan, plan, max(own, sched.extra.get("lower_bound", 0.0)) if policy_bound else own)
    sched.extra["lower_bound"] = round(lb, 9)
    if g < -1e-9:  # a bound above a makespan a schedule reached: a bug, never hidden as 0
        import warnings

        warnings.warn(BoundAboveMakespan(
            f"{plan.name}: lower bound {lb:.9g} s is above the makespan {sched.makespan:.9g} s a "
            "schedule reached: the bound is wrong (please report this plan)"), stacklevel=2)
    sched.extra["gap"] = round(g, 6) + 0.0 if abs(g) > 1e-9 else 0.0
    if not policy_bound and "optimal" in sched.extra:
        sched.extra["optimal"] = bool(sched.complete and sched.makespan <= lb + 1e-6)


# -- building pure scheduling plans in code -------------------------------------------


def random_job_shop(jobs: int, machines: int, seed: int, max_duration: int = 99,
                    name: str | None = None) -> Plan:
    """A random job shop as a plan: each job visits every machine once, in a random
    order, for a uniform 1..max_duration seconds (robot `m{k}`, object `job{j}`).

    >>> p = random_job_shop(2, 3, seed=1)
    >>> len(p.tasks), sorted({t.robot for t in p.tasks})
    (6, ['m0', 'm1', 'm2'])
    """
    import random

    rng = random.Random(seed)
    tasks = []
    for j in range(jobs):
        order = list(range(machines))
        rng.shuffle(order)
        for k, mach in enumerate(order):
            tid = j * machines + k + 1
            tasks.append(Task(tid, f"m{mach}", "work", f"job{j}", None, (tid - 1,) if k else (),
                              float(rng.randint(1, max_duration))))
    return toy_plan(tasks, tuple(f"m{k}" for k in range(machines)),
                    name or f"rand-{jobs}x{machines}-{seed}")
