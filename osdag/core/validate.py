"""Validation V: every reason a plan cannot run, as a list of `Problem`s.

Checks, in order: unique ids; each task's robot, skill, object and destination exist and
fit together; dependencies name real tasks, not the task itself, and form no cycle
(the cycle is named); the skill manifests use only the documented vocabulary; the
scene's goal names real things. Then a symbolic roll-forward (`roll_forward`) executes
the plan in the world model, one task at a time, always taking the smallest-id task
whose dependencies are done and whose preconditions hold. If that gets stuck, no order
can finish the plan either for the tasks it names (a place whose robot can never hold
the object, a robot whose hand stays full, an object out of reach where it will be):
each such task is reported with the precondition that can never hold. With capability
pools this is one allocation (the first capable robot, as `osdag.pools` binds them);
the dispatcher allocates by who is free, so it may still find a run blocked.

Nothing here raises for a bad plan; `validate` returns the problems (empty = valid).
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass, field
from pathlib import Path

from osdag.errors import Problem
from osdag.core.graph import find_cycle, successors
from osdag.model import Plan, Task
from osdag.core.pools import listed, pools, preconditions_for
from osdag.core.world import PRECONDITIONS, VOCABULARY, World, duration_of


@dataclass
class RollForward:
    """One symbolic execution of a plan: the order, who did what, estimated durations."""

    order: list[int] = field(default_factory=list)
    robot_of: dict[int, str] = field(default_factory=dict)
    durations: dict[int, float] = field(default_factory=dict)
    stuck: dict[int, str] = field(default_factory=dict)  # ready task → why it can never run
    waiting: list[int] = field(default_factory=list)  # tasks behind the stuck ones
    world: World | None = None

    @property
    def finished(self) -> bool:
        return not self.stuck and not self.waiting


def roll_forward(plan: Plan) -> RollForward:
    """Execute the plan symbolically, serially, smallest ready id first."""
    scene = plan.scene
    robots = {r.id: r for r in scene.robots}
    tasks = plan.by_id
    world = World.initial(scene)
    succ = successors(plan.tasks)
    missing = {t.id: sum(1 for d in set(t.dependencies) if d in tasks) for t in plan.tasks}
    pooled = pools(plan)
    ready = [tid for tid, n in missing.items() if n == 0]
    heapq.heapify(ready)
    out = RollForward(world=world)
    blocked: dict[int, str] = {}  # ready, but a precondition does not hold
    waiting_again: list[int] = []  # blocked since the world last changed
    while ready:
        tid = heapq.heappop(ready)
        t = tasks[tid]
        skill = scene.skills.get(t.action)
        chosen, why = None, f"no robot of its pool may do it ({t.action} {t.object})"
        pre = preconditions_for(t, scene)
        for rid in pooled[tid] if tid in pooled else [t.robot]:
            r = robots.get(rid)
            if r is None or skill is None or t.action not in r.skills:
                continue
            why = world.first_unmet(pre, rid, t)
            if why is None:
                chosen = rid
                break
        if chosen is None:
            blocked[tid] = why
            waiting_again.append(tid)
            continue
        blocked.pop(tid, None)
        out.durations[tid] = duration_of(t, robots[chosen], world, scene)
        world.apply(skill.effects, chosen, t)
        out.order.append(tid)
        out.robot_of[tid] = chosen
        for s in succ[tid]:
            missing[s] -= 1
            if missing[s] == 0:
                heapq.heappush(ready, s)
        if skill.effects:  # the world changed: what was blocked may run now
            for w in waiting_again:
                heapq.heappush(ready, w)
            waiting_again = []
    out.stuck = dict(sorted(blocked.items()))
    done = set(out.order)
    out.waiting = sorted(t for t in tasks if t not in done and t not in out.stuck)
    return out


def _scene_problems(plan: Plan) -> list[Problem]:
    scene = plan.scene
    sfile = str(scene.source) if scene.source else None
    out = []
    seen: dict[str, str] = {}
    for kind, ids in (("robot", scene.robot_ids), ("object", scene.object_ids)):
        for i in ids:
            if i in seen:
                out.append(Problem(sfile, f"id {i!r} is used twice ({seen[i]} and {kind})"))
            seen[i] = kind
    for skill in scene.skills.values():
        f = str(skill.source) if skill.source else None
        for name in skill.preconditions:
            if VOCABULARY.get(name, ("",))[0] != "precondition":
                out.append(Problem(f, f"skill {skill.name}: unknown precondition {name!r} "
                                      f"(known: {', '.join(sorted(PRECONDITIONS))})"))
        for name in skill.effects:
            if VOCABULARY.get(name, ("",))[0] != "effect":
                out.append(Problem(f, f"skill {skill.name}: unknown effect {name!r}"))
    for r in scene.robots:
        if r.model is not None and not Path(r.model).is_file():
            out.append(Problem(str(r.source) if r.source else sfile,
                               f"robot {r.id}: model {r.model} not found (the `model:` of its manifest)"))
    objs = set(scene.object_ids)
    for g in scene.goal:
        if g.object not in objs:
            out.append(Problem(sfile, f"goal names unknown object {g.object!r}"))
        if g.inside is not None and g.inside not in objs:
            out.append(Problem(sfile, f"goal: {g.object} in unknown object {g.inside!r}"))
    return out


def _task_problems(plan: Plan, t: Task, file: str | None, robots: dict, objects: set) -> list[Problem]:
    scene = plan.scene

    def p(msg: str) -> Problem:
        return Problem(file, msg, line=t.line, task=t.id)

    out = []
    pool = listed(t, scene)
    unknown = [r for r in pool if r not in robots]
    for r in unknown:
        out.append(p(f"unknown robot {r!r} (the scene has {', '.join(scene.robot_ids)})"))
    known = [robots[r] for r in pool if r in robots]
    if known and not any(t.action in r.skills for r in known):
        if len(known) == 1:
            out.append(p(f"robot {known[0].id} has no skill {t.action!r} "
                         f"(it has {', '.join(known[0].skills)})"))
        else:
            out.append(p(f"no robot of the pool has the skill {t.action!r}"))
    skill = scene.skills.get(t.action)
    if skill is None and not any(t.action in r.skills for r in known):
        pass  # reported above as a missing skill
    if t.object not in objects:
        hint = " (that is a robot)" if t.object in robots else ""
        out.append(p(f"unknown object {t.object!r}{hint}"))
    if skill is not None and skill.needs_destination and not t.destination:
        out.append(p(f"{t.action} needs a destination"))
    if skill is not None and not skill.needs_destination and t.destination:
        out.append(p(f"{t.action} takes no destination (got {t.destination!r})"))
    if t.destination:
        if t.destination in robots:
            if t.destination in pool and len(pool) == 1:
                out.append(p(f"robot {t.destination} cannot hand {t.object} to itself"))
        elif t.destination not in objects:
            out.append(p(f"unknown destination {t.destination!r}"))
        elif t.destination == t.object:
            out.append(p(f"{t.object} cannot go into itself"))
    ids = plan.by_id
    for d in t.dependencies:
        if d == t.id:
            out.append(p("depends on itself"))
        elif d not in ids:
            out.append(p(f"depends on task {d}, which the plan does not have"))
    return out


def validate(plan: Plan) -> list[Problem]:
    """Every problem found in the plan; an empty list means it is valid."""
    from osdag.files.load import with_task_lines  # JSON keeps no lines: find them in the text

    return with_task_lines(_validate(plan), plan.source)


def _validate(plan: Plan) -> list[Problem]:
    file = str(plan.source) if plan.source else None
    out = _scene_problems(plan)
    seen: dict[int, int | None] = {}
    for t in plan.tasks:
        if t.id in seen:
            where = f" (first on line {seen[t.id]})" if seen[t.id] else ""
            out.append(Problem(file, f"duplicate task id {t.id}{where}", line=t.line, task=t.id))
        else:
            seen[t.id] = t.line
    robots = {r.id: r for r in plan.scene.robots}
    objects = set(plan.scene.object_ids)
    for t in plan.tasks:
        out.extend(_task_problems(plan, t, file, robots, objects))
    if out:
        return out  # the roll-forward would only restate these
    rf = roll_forward(plan)
    if not rf.finished:  # tasks left over: a cycle is the first thing to name
        cyc = find_cycle(plan.tasks)
        if cyc:
            first = plan.task(cyc[0])
            shown = cyc if len(cyc) <= 21 else cyc[:10] + ["…"] + cyc[-10:]  # a long one: its ends
            size = f" of {len(cyc) - 1:,} tasks:" if len(cyc) > 21 else ""
            out.append(Problem(file, f"dependency cycle{size} " + " → ".join(map(str, shown)),
                               line=first.line, task=cyc[0]))
            return out
    for tid, why in rf.stuck.items():
        t = plan.task(tid)
        out.append(Problem(file, f"can never run: {why}", line=t.line, task=tid))
    if rf.waiting:
        shown = ", ".join(map(str, rf.waiting[:20])) + (" …" if len(rf.waiting) > 20 else "")
        out.append(Problem(file, f"{len(rf.waiting)} more task(s) can never start because they "
                                 f"wait on those: {shown}"))
    return out
