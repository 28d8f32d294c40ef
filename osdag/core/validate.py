"""Validation V: every reason a plan cannot run, as a list of `Problem`s, in one pass.

Checks: the scene (ids, skill vocabulary, robot models, goal names, declared handoff
points within reach); unique task ids; each task's robot, skill, object and
destination exist and fit together (with "did you mean" hints); dependencies name real
tasks, not the task itself, and form no cycle (the cycle is named). Then the roll-forward
engine (`osdag.core.rollforward`: the dispatcher itself, online, every task taking no
time) runs the plan in the world model. A task it leaves ready but never starts is
reported with the dispatcher's own reason (a place whose robot never holds the object, a
robot whose hand stays full, an object out of reach where it will be). The roll-forward
runs even when other problems were found, over the tasks that have none (a task behind a
bad one is not blamed for it), so one pass reports everything it can. Handoffs are checked on its order: the
next robot to take a handed-over object must be the one it was handed to, and every
handoff needs a declared point unless the scene says `handoff_defaults: true`.
With `goal=True` (the `osdag validate` command) a plan whose rolled-forward end state
misses the scene's goal is a problem too; the LLM planner's own checks leave the goal
out (it is the judge's key). With capability pools this is the dispatcher's allocation
when nobody is ever busy; real durations may allocate otherwise.

Nothing here raises for a bad plan; `validate` returns the problems (empty = valid).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from osdag.core.graph import find_cycle, successors
from osdag.core.pools import listed
from osdag.core.rollforward import RollForward, roll_forward
from osdag.core.world import EFFECTS, PRECONDITIONS, VOCABULARY, distance, too_far
from osdag.errors import Problem, short_id, shown_path
from osdag.files.bulk import paused_gc
from osdag.model import ANY, Plan, Scene, Task

__all__ = ["validate", "roll_forward", "RollForward", "scene_problems", "handoff_problems", "goal_problems"]


def _near(word: str, choices: list[str], cutoff: float, keep: int = 32) -> list[str]:
    """The `keep` choices that may be closest to `word` (difflib's ratio at least
    `cutoff`), in the scene's order, found without a sequence match per choice:
    rapidfuzz's Indel ratio (never below difflib's, so no close choice is missed for a
    far one) where it is installed, else difflib's length and letter bounds (on the
    20,000 likeliest: same first letter, then length, in a scene bigger than that)."""
    import heapq

    longest = max(map(len, choices), default=0)
    if len(word) * cutoff > (2 - cutoff) * longest:  # longer than any close choice could be
        return []
    try:
        from rapidfuzz import fuzz, process
    except ImportError:  # difflib, bounded: a length bound for all, letters for the 20,000 likeliest
        lw, first = len(word), word[:1]
        likely = [(c[:1] == first, 2 * min(lw, len(c)) / (lw + len(c)), -i)
                  for i, c in enumerate(choices) if lw + len(c)]
        import difflib

        sm = difflib.SequenceMatcher(None)
        sm.set_seq2(word)
        scored = []
        for _f, _r, i in heapq.nlargest(20_000, (x for x in likely if x[1] >= cutoff)):
            sm.set_seq1(choices[-i])
            if (q := sm.quick_ratio()) >= cutoff:
                scored.append((q, i))
        return [choices[-i] for _q, i in sorted(heapq.nlargest(keep, scored), key=lambda x: -x[1])]
    hits = process.extract(word, choices, scorer=fuzz.ratio, score_cutoff=cutoff * 100 - 1e-6, limit=keep)
    return [choices[i] for i in sorted(i for _c, _s, i in hits)]


def did_you_mean(word: str, choices, what: str = "") -> str:
    """A fix hint: "did you mean arm_b?" when a choice is close, else "the scene has: …".
    Bounded: a 200,000-object scene or a 1 MB id costs milliseconds (`_near`), and long
    ids are cut in what it says."""
    choices = [str(c) for c in choices]
    word = str(word)
    import difflib

    score = {c: difflib.SequenceMatcher(None, word, c).ratio() for c in _near(word, choices, 0.6)}
    best = max(score.values(), default=0.0)
    if best >= 0.6:  # every choice as close as the closest, in the scene's order (five at most)
        same = [short_id(c) for c in choices if score.get(c) == best]
        return "did you mean " + " or ".join(same[:5]) + (" or …" if len(same) > 5 else "") + "?"
    shown = ", ".join(short_id(c) for c in choices[:15]) + (", …" if len(choices) > 15 else "")
    return f"the scene has{' ' + what if what else ''}: {shown}" if choices else ""


def scene_problems(scene: Scene) -> list[Problem]:
    """What is wrong in a scene alone: ids, the skill vocabulary, models, goal, handoff points."""
    sfile = str(scene.source) if scene.source else None
    out = []
    seen: dict[str, str] = {}
    for kind, ids in (("robot", scene.robot_ids), ("object", scene.object_ids)):
        for i in ids:
            if i in seen:
                out.append(Problem(sfile, f"id {i!r} is used twice ({seen[i]} and {kind})", code="duplicate-id"))
            seen[i] = kind
    for skill in scene.skills.values():
        f = shown_path(str(skill.source)) if skill.source else None  # found by OSDAG: not absolute
        pre, eff = _unknown_names(skill)
        for name in pre:
            out.append(Problem(f, f"skill {skill.name}: unknown precondition {name!r}", code="vocabulary",
                               hint=did_you_mean(name, sorted(PRECONDITIONS)).replace("the scene has", "known")))
        for name in eff:
            out.append(Problem(f, f"skill {skill.name}: unknown effect {name!r}", code="vocabulary",
                               hint=did_you_mean(name, sorted(EFFECTS)).replace("the scene has", "known")))
    for r in scene.robots:
        if r.model is not None and not Path(r.model).is_file():
            out.append(Problem(str(r.source) if r.source else sfile,
                               f"robot {r.id}: model {r.model} not found (the `model:` of its manifest)",
                               code="missing-file"))
    objs = list(scene.object_ids)
    for g in scene.goal:
        if g.object not in objs:
            out.append(Problem(sfile, f"goal names unknown object {g.object!r}", code="unknown-object",
                               hint=did_you_mean(g.object, objs, "objects")))
        if g.inside is not None and g.inside not in objs:
            out.append(Problem(sfile, f"goal: {g.object} in unknown object {g.inside!r}", code="unknown-object",
                               hint=did_you_mean(g.inside, objs, "objects")))
    robots = {r.id: r for r in scene.robots}
    for h in scene.handoffs:
        for rid in (h.giver, h.receiver):
            why = too_far(robots[rid], f"its handoff point {h.giver}→{h.receiver}", h.position) if rid in robots else None
            if why:
                out.append(Problem(sfile, why, code="handoff-point",
                                   hint="move the point within reach of both robots"))
    return out


def _scene_problems(plan: Plan) -> list[Problem]:
    return scene_problems(plan.scene)


def _task_problems(plan: Plan, t: Task, file: str | None, robots: dict, objects: set,
                   duplicated: frozenset = frozenset()) -> list[Problem]:
    """What is wrong with task `t` on its own (names, skill, destination, dependencies)."""
    robot = t.robot
    if type(robot) is str and robot != ANY and (r := robots.get(robot)) is not None and t.action in r.skills \
            and t.object in objects and (skill := plan.scene.skills.get(t.action)) is not None:
        # the usual task, that every check below passes, told in one pass (a plan of
        # 100,000 tasks): a task this does not clear goes through every check
        dest = t.destination
        if (dest != robot if dest in robots else (dest in objects and dest != t.object)) \
                if skill.needs_destination else not dest:
            tid, ids = t.id, plan.by_id
            for d in t.dependencies:
                if d == tid or d not in ids:
                    break
            else:
                return []
    return _each_check(plan, t, file, robots, objects, duplicated)


def _each_check(plan: Plan, t: Task, file: str | None, robots: dict, objects: set,
                duplicated: frozenset) -> list[Problem]:
    scene = plan.scene

    def p(msg: str, hint: str | None = None, code: str | None = None) -> Problem:
        return Problem(file, msg, line=t.line, task=t.id, hint=hint or None, code=code)

    out = []
    pool = listed(t, scene)
    unknown = [r for r in pool if r not in robots]
    for r in unknown:
        out.append(p(f"unknown robot {r!r} (the scene has {', '.join(scene.robot_ids)})",
                     did_you_mean(r, scene.robot_ids) if did_you_mean(r, scene.robot_ids).startswith("did")
                     else None, "unknown-robot"))
    known = [robots[r] for r in pool if r in robots]
    if known and not any(t.action in r.skills for r in known):
        skills = sorted({s for r in known for s in r.skills})
        hint = did_you_mean(t.action, skills)
        if len(known) == 1:
            out.append(p(f"robot {known[0].id} has no skill {t.action!r} "
                         f"(it has {', '.join(known[0].skills)})", hint if hint.startswith("did") else None,
                         "unknown-skill"))
        else:
            out.append(p(f"no robot of the pool has the skill {t.action!r}",
                         hint.replace("the scene has", "the pool has"), "unknown-skill"))
    skill = scene.skills.get(t.action)
    if t.object not in objects:
        if t.object in robots:
            out.append(p(f"unknown object {t.object!r} (that is a robot)", code="unknown-object"))
        else:
            out.append(p(f"unknown object {t.object!r}", did_you_mean(t.object, scene.object_ids, "objects"),
                         "unknown-object"))
    if skill is not None and skill.needs_destination and not t.destination:
        out.append(p(f"{t.action} needs a destination", "add destination: an object id, or a robot id for a handoff",
                     "destination"))
    if skill is not None and not skill.needs_destination and t.destination:
        out.append(p(f"{t.action} takes no destination (got {t.destination!r})", "remove destination:",
                     "destination"))
    if t.destination:
        if t.destination in robots:
            if t.destination in pool and len(pool) == 1:
                out.append(p(f"robot {t.destination} cannot hand {t.object} to itself", code="handoff"))
        elif t.destination not in objects:
            out.append(p(f"unknown destination {t.destination!r}",
                         did_you_mean(t.destination, list(scene.object_ids) + list(scene.robot_ids),
                                      "objects and robots"), "unknown-object"))
        elif t.destination == t.object:
            out.append(p(f"{t.object} cannot go into itself", code="destination"))
    return out + _dependency_problems(plan, t, file, duplicated)


def _dependency_problems(plan: Plan, t: Task, file: str | None, duplicated) -> list[Problem]:
    out = []
    ids = plan.by_id
    for d in t.dependencies:
        if d == t.id:
            if t.id not in duplicated:  # a copied task whose id was not changed: the duplicate says it
                out.append(Problem(file, "depends on itself", line=t.line, task=t.id,
                                   hint="remove its own id from dependencies", code="dependency"))
        elif d not in ids:
            near = did_you_mean(str(d), _near_ids(d, ids))
            out.append(Problem(file, f"depends on task {d}, which the plan does not have", line=t.line,
                               task=t.id, code="dependency",
                               hint=near.replace("did you mean ", "did you mean task ") if near.startswith("did")
                               else None))
    return out


def _near_ids(d: int, ids) -> list[int]:
    """The plan's task ids one digit edit away from `d` (a typo of it), in id order: the
    candidates of a "did you mean", found without a pass over every id.

    >>> _near_ids(21, {1: 0, 2: 0, 12: 0, 210: 0, 33: 0})
    [1, 2, 12, 210]
    """
    s = str(d)
    digits = "0123456789"
    edits = {s[:i] + s[i + 1:] for i in range(len(s))}  # a digit too many
    edits |= {s[:i] + c + s[i:] for i in range(len(s) + 1) for c in digits}  # one too few
    edits |= {s[:i] + c + s[i + 1:] for i in range(len(s)) for c in digits}  # one wrong
    edits |= {s[:i] + s[i + 1] + s[i] + s[i + 2:] for i in range(len(s) - 1)}  # two swapped
    return sorted(int(e) for e in edits if e and not e.startswith("0") and int(e) in ids and int(e) != d)


def handoff_problems(plan: Plan, rf: RollForward) -> list[Problem]:
    """Handoffs: each needs a declared point (unless the scene has `handoff_defaults`),
    and the next robot to take a handed-over object is the one it was handed to."""
    scene = plan.scene
    if not any("release" in k.effects for k in scene.skills.values()):
        return []  # nothing is handed over (nor put down): no task below could be named
    file = str(plan.source) if plan.source else None
    robots = set(scene.robot_ids)
    declared = {(h.giver, h.receiver) for h in scene.handoffs}
    out = []
    handed: dict[str, tuple[int, str]] = {}  # object → (handoff task, receiver)
    for tid in rf.order + list(rf.stuck):  # a stuck pick after a handoff: often the wrong robot
        t = plan.task(tid)
        skill = scene.skills.get(t.action)
        if skill is None:
            continue
        giver = rf.robot_of.get(tid)  # a view the roll-forward builds once (tests/test_scale.py)
        if giver is None and tid in rf.stuck:
            if "grasp" not in skill.effects:
                continue
        elif "release" in skill.effects and t.destination in robots:
            if not scene.handoff_defaults and (giver, t.destination) not in declared:
                a, b = scene.robot(giver).base, scene.robot(t.destination).base
                mid = ", ".join(f"{(x + y) / 2:g}" for x, y in zip(a, b))
                have = ", ".join(f"{g}→{r}" for g, r in sorted(declared)) or "none"
                out.append(Problem(
                    file, f"no handoff point is declared from {giver} to {t.destination} "
                          f"(the scene declares: {have})", line=t.line, task=tid, code="handoff-point",
                    hint=f"add to the scene's handoffs: {{from: {giver}, to: {t.destination}, position: [{mid}]}} "
                         "(or handoff_defaults: true to use the midpoint of the bases)"))
            handed[t.object] = (tid, t.destination)
        if "release" in skill.effects and t.destination not in robots:
            handed.pop(t.object, None)
        if "grasp" in skill.effects and t.object in handed:
            h, receiver = handed.pop(t.object)
            pool = listed(t, scene)
            if receiver not in pool:
                who = pool[0] if len(pool) == 1 else "none of " + ", ".join(pool)
                out.append(Problem(
                    file, f"{who} takes {t.object}, but task {h} hands it to {receiver}",
                    line=t.line, task=tid, code="handoff-receiver",
                    hint=f"did you mean robot: {receiver}?" if len(pool) == 1
                    else f"add {receiver} to the pool"))
    return out


def goal_problems(plan: Plan, rf: RollForward) -> list[Problem]:
    """The scene's goal, in the world the roll-forward ends in: one problem per unmet part."""
    if rf.world is None or not plan.scene.goal:
        return []
    file = str(plan.source) if plan.source else None
    sfile = plan.scene.source
    where = f" (the goal of {sfile.name})" if sfile else ""
    return [Problem(file, f"the plan ends with the goal unmet: {why}{where}", code="goal",
                    hint="add the tasks that reach it, or check the scene's goal")
            for why in rf.world.unmet_goals()]


@paused_gc
def validate(plan: Plan, *, goal: bool = False) -> list[Problem]:
    """Every problem found in the plan; an empty list means it is valid.

    `goal=True` also checks that the rolled-forward end state meets the scene's goal
    (what `osdag validate` does); the default leaves the goal out, so a planner's
    feedback never reads the judge's key.
    """
    from osdag.files.load import with_task_lines  # JSON keeps no lines: find them in the text

    return with_task_lines(_validate(plan, goal), plan.source)


def _unknown_names(skill) -> tuple[list[str], list[str]]:
    """The preconditions and the effects of `skill` that are not in the vocabulary."""
    return ([n for n in skill.preconditions if VOCABULARY.get(n, ("",))[0] != "precondition"],
            [n for n in skill.effects if VOCABULARY.get(n, ("",))[0] != "effect"])


def _cycle_problem(plan: Plan, duplicated: set, file) -> tuple[Problem | None, list[int]]:
    """The plan's first dependency cycle as a problem (None: none, or a self-dependency,
    named with the task), and the ids on it."""
    # a self-dependency is said with its task: looked past, so a cycle elsewhere is found too
    cyc = find_cycle([t if t.id not in t.dependencies else
                      dataclasses.replace(t, dependencies=tuple(d for d in t.dependencies if d != t.id))
                      for t in plan.tasks if t.id not in duplicated])
    if not cyc or cyc[0] == cyc[1]:
        return None, []
    first = plan.task(cyc[0])
    shown = cyc if len(cyc) <= 21 else cyc[:10] + ["…"] + cyc[-10:]  # a long one: its ends
    size = f" of {len(cyc) - 1:,} tasks:" if len(cyc) > 21 else ""
    return (Problem(file, f"dependency cycle{size} " + " → ".join(map(str, shown)), line=first.line,
                    task=cyc[0], code="cycle", hint="remove one of these dependencies"), cyc)


def _duplicate_problems(plan: Plan, file: str | None) -> tuple[list[Problem], set[int]]:
    out = []
    seen: dict[int, int | None] = {}
    duplicated = set()
    unused = max(plan.by_id, default=0) + 1
    ids = {t.id for t in plan.tasks}
    # an id that another task waits on and no task has is likely the one meant
    wanted = {d: t.id for t in plan.tasks for d in t.dependencies if d not in ids and d != t.id}
    for t in plan.tasks:
        if t.id in seen:
            where = f" (first on line {seen[t.id]})" if seen[t.id] else ""
            meant = sorted((d, by) for d, by in wanted.items() if d not in t.dependencies and by != t.id)
            fresh = next(i for i in range(unused, unused + len(t.dependencies) + 2) if i not in t.dependencies)
            hint = (f"give it an unused id: {meant[0][0]}? (task {meant[0][1]} depends on {meant[0][0]}, which no task has)"
                    if meant
                    else f"give it an unused id, e.g. {fresh}")
            out.append(Problem(file, f"duplicate task id {t.id}{where}", line=t.line, task=t.id,
                               code="duplicate-id", hint=hint))
            duplicated.add(t.id)
        else:
            seen[t.id] = t.line
    return out, duplicated


def graph_problems(plan: Plan) -> list[Problem]:
    """The problems that need no scene: duplicate ids, dependencies on tasks the plan does
    not have (or on the task itself), a cycle. For a plan whose scene cannot be read;
    `plan.scene` is not looked at."""
    file = str(plan.source) if plan.source else None
    out, duplicated = _duplicate_problems(plan, file)
    for t in plan.tasks:
        out.extend(_dependency_problems(plan, t, file, duplicated))
    cycle, _ids = _cycle_problem(plan, duplicated, file)
    return out + ([cycle] if cycle else [])


def _validate(plan: Plan, goal: bool = False) -> list[Problem]:
    file = str(plan.source) if plan.source else None
    out = _scene_problems(plan)
    dups, duplicated = _duplicate_problems(plan, file)
    out.extend(dups)
    robots = {r.id: r for r in plan.scene.robots}
    objects = set(plan.scene.object_ids)
    bad: set[int] = set(duplicated)
    dup = frozenset(duplicated)
    for t in plan.tasks:
        found = _task_problems(plan, t, file, robots, objects, dup)
        out.extend(found)
        if found:
            bad.add(t.id)
    unjudged = {s.name for s in plan.scene.skills.values() if any(_unknown_names(s))}
    if any(t.action in unjudged for t in plan.tasks):
        # a task's skill names a check or effect nobody knows: the roll-forward cannot
        # judge it, so what can still be said is a cycle
        cycle, _ids = _cycle_problem(plan, duplicated, file)
        return out + ([cycle] if cycle else [])
    if not (goal and plan.scene.goal) and _nothing_to_roll(plan, duplicated):
        return out  # (the goal is judged on the rolled-forward end state: not without it)
    rf, sub, tainted = _roll_forward_around(plan, bad)
    if not rf.finished:  # tasks left over: a cycle is the first thing to name
        cycle, cyc = _cycle_problem(plan, duplicated, file)  # a self-dependency is named above
        if cycle is not None:
            out.append(cycle)
            tainted |= set(cyc) | _behind(plan, set(cyc))
    for tid, why in rf.stuck.items():
        if tid in tainted:
            continue
        t = plan.task(tid)
        out.append(Problem(file, f"can never run: {why}", line=t.line, task=tid, code="never-runs",
                           hint=_who_reaches(plan, rf, t, why)))
    waiting = [w for w in rf.waiting if w not in tainted]
    if waiting:
        shown = ", ".join(map(str, waiting[:20])) + (" …" if len(waiting) > 20 else "")
        out.append(Problem(file, f"{len(waiting)} more task(s) can never start because they "
                                 f"wait on those: {shown}", code="never-runs"))
    out.extend(handoff_problems(sub, rf))
    if goal and not out and rf.finished:
        out.extend(goal_problems(plan, rf))
    return out


#: False: always roll forward (tests compare both ways)
QUICK = True


def _nothing_to_roll(plan: Plan, duplicated: set) -> bool:
    """True when the roll-forward can find no problem: no skill of the scene has a
    precondition or an effect (nothing in the world can stop a task, nor change),
    no task is left to the scheduler to place, no id is written twice, and every
    dependency is on a task of smaller id or the dependencies make no cycle. Every task
    then runs once those it depends on have, whatever the order, so the roll-forward of
    such a plan (a dispatcher run: ~0.5 s at 100,000 tasks) is not made; what it would
    report (a cycle, what is stuck behind one) is reported by the full path, which any
    doubt takes. `tests/test_validate_fast.py` compares the answers of both paths."""
    if not QUICK or duplicated or any(k.preconditions or k.effects for k in plan.scene.skills.values()):
        return False
    tasks = plan.tasks
    if any(t.is_pooled for t in tasks):
        return False
    if all(d < t.id for t in tasks for d in t.dependencies):
        return True  # no cycle can run through ids that only go down
    return find_cycle(tasks) is None


def _who_reaches(plan: Plan, rf: RollForward, t: Task, why: str) -> str | None:
    """For a task stuck because its robot cannot reach its object or destination: which
    robots with its skill do reach it, where it lies when the task is due."""
    import re

    m = re.match(r"robot (\S+) cannot reach (\S+) \(", why)
    if m is None or rf.world is None or m.group(2) not in (t.object, t.destination):
        return None
    target = m.group(2)
    try:
        point = rf.world.position(target)
    except KeyError:
        return None
    able = [r for r in plan.scene.robots if r.id != m.group(1) and t.action in r.skills and r.reaches(point)]
    if not able:
        return f"no robot with the skill {t.action} reaches {target} where it is"
    near = ", ".join(f"{r.id} ({distance(r.base, point):.2f} m)" for r in able)
    return f"{near} reach{'es' if len(able) == 1 else ''} {target}: write robot: {able[0].id}"


def _behind(plan: Plan, ids: set[int]) -> set[int]:
    """The tasks that wait, directly or not, on any of `ids`."""
    succ = successors(plan.tasks)
    out: set[int] = set()
    stack = list(ids)
    while stack:
        for s in succ.get(stack.pop(), ()):
            if s not in out:
                out.add(s)
                stack.append(s)
    return out


def _roll_forward_around(plan: Plan, bad: set[int]) -> tuple[RollForward, Plan, set[int]]:
    """Roll forward the tasks that have no problem of their own (the first of each id),
    their dependencies on the others dropped; return it, the plan it rolled forward, and
    the tasks that wait, directly or not, on a bad one (whose own troubles may be only that)."""
    if not bad:
        return roll_forward(plan), plan, set()
    keep: dict[int, Task] = {}
    for t in plan.tasks:
        if t.id not in bad and t.id not in keep:
            keep[t.id] = t
    tainted = _behind(plan, bad)
    tasks = tuple(dataclasses.replace(t, dependencies=tuple(d for d in t.dependencies if d in keep))
                  for t in keep.values())
    sub = dataclasses.replace(plan, tasks=tasks)
    return roll_forward(sub), sub, tainted
