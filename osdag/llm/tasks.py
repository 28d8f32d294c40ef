"""Tasks mode: a model's task list as tasks, and the dependencies a task list implies.

`tasks_from_data` reads the answer's `tasks`; `repair_tasks` adds the dependencies a
task list implies but forgot (a place on the pick of its object, a receiver's pick on
the handoff, a place into an opened container on the open, a close on the places listed
before it into what it closes, a robot's next pick on its previous release; dangling and
self dependencies dropped); `_order_deps` the order the instruction states.
"""

from __future__ import annotations

from osdag.core.world import World, effect_of, has_effect
from osdag.model import Scene, Task
from osdag.llm.reading import Reading


#: a tasks-mode answer holds at most this many tasks per object and robot of the scene
#: (plus 100): a pick and a place per handoff along every robot leaves room to spare
MAX_TASKS_PER_THING = 20


def tasks_from_data(data: dict, scene: Scene, *, flat: bool = False) -> tuple[list[Task], list[str]]:
    """The answer's `tasks` as Task values; problems for fields that are not usable."""
    items = data.get("tasks")
    if not isinstance(items, list) or not items:
        return [], ['the answer must be {"tasks": [...]} with at least one task']
    cap = MAX_TASKS_PER_THING * (len(scene.objects) + len(scene.robots)) + 100
    if len(items) > cap:  # judged, 10,000 tasks take seconds: no plan for this scene needs them
        return [], [f"the answer has {len(items):,} tasks; a plan for this scene needs at most {cap:,} "
                    f"({MAX_TASKS_PER_THING} per object and robot, and 100): write only the tasks the "
                    f"instruction asks for"]
    tasks, problems = [], []
    for n, t in enumerate(items, 1):
        if not isinstance(t, dict):
            problems.append(f"item {n} of tasks is not an object")
            continue
        tid = t.get("id", n if flat else None)
        label = f"task {tid}" if isinstance(tid, int) else f"item {n} of tasks"
        if not isinstance(tid, int) or isinstance(tid, bool) or tid < 1:
            problems.append(f"{label}: id must be a positive integer")
            continue
        bad = [k for k in ("robot", "action", "object") if not isinstance(t.get(k), str) or not t.get(k)]
        if bad:
            problems.append(f"{label}: {', '.join(bad)} missing")
            continue
        dest = t.get("destination")
        if dest is not None and not isinstance(dest, str):
            problems.append(f"{label}: destination must be an id or null")
            continue
        deps = t.get("dependencies", [])
        if deps is None:
            deps = []
        if not isinstance(deps, list) or not all(isinstance(d, int) and not isinstance(d, bool) for d in deps):
            problems.append(f"{label}: dependencies must be a list of task ids")
            continue
        tasks.append(Task(tid, t["robot"], t["action"], t["object"], dest or None, tuple(deps)))
    if flat and tasks:
        tasks = [Task(t.id, t.robot, t.action, t.object, t.destination,
                      (tasks[i - 1].id,) if i else ()) for i, t in enumerate(tasks)]
    return tasks, problems


def repair_tasks(tasks: list[Task], scene: Scene) -> tuple[list[Task], list[str]]:
    """Add the dependencies a task list implies; drop dangling ones. Deterministic."""
    ids = {t.id for t in tasks}
    robots = set(scene.robot_ids)
    order = sorted(tasks, key=lambda t: t.id)
    notes: list[str] = []
    deps = {t.id: list(t.dependencies) for t in tasks}
    for t in order:
        for d in list(deps[t.id]):
            if d == t.id:
                deps[t.id].remove(d)
                notes.append(f"task {t.id}: dropped its dependency on itself")
            elif d not in ids:
                deps[t.id].remove(d)
                notes.append(f"task {t.id}: dropped dependency on task {d}, which does not exist")

    def add(t: Task, d: int, why: str) -> None:
        if d not in deps[t.id]:
            deps[t.id].append(d)
            notes.append(f"task {t.id}: added dependency on task {d} ({why})")

    by_id = {t.id: t for t in tasks}
    kind = {t.id: effect_of(scene, t) for t in tasks}
    first_pick: dict[tuple[str, str], int] = {}
    for t in reversed(order):
        if kind[t.id] == "grasp" and isinstance(t.robot, str):
            first_pick[(t.robot, t.object)] = t.id
    # σ along the list as written, in id order (`osdag.core.world`): where each object
    # lies (handed over to whom, inside what) and what is open; beside it, which task
    # did each thing last (the ids the added dependencies point to)
    w = World.initial(scene)
    last_pick: dict[tuple[str, str], int] = {}  # (robot, object) → pick id
    last_release: dict[str, int] = {}  # robot → its last release
    put_by: dict[str, int] = {}  # object → the release that put it where it lies
    opened_by: dict[str, int] = {}  # container → the task that opened it
    unrun_into: dict[str, list[int]] = {}  # container → releases into it the world could not run yet
    for t in order:
        r = t.robot if isinstance(t.robot, str) else None
        k = kind[t.id]
        if r is None:
            continue
        if k == "grasp":
            how = w.where.get(t.object, ("",))[0]
            if how == "at" and t.object in put_by and by_id[put_by[t.object]].destination == r:
                # it lies at the handoff point where it was handed to r
                add(t, put_by[t.object], f"the handoff of {t.object} to {r}")
            if r in last_release and by_id[last_release[r]].object != t.object:
                add(t, last_release[r], f"{r}'s hand must be empty first")
            last_pick[(r, t.object)] = t.id
            if r in w.holding and t.object in w.where:
                w.apply(("grasp",), r, t)
        elif k == "release":
            if (r, t.object) in last_pick:
                add(t, last_pick[(r, t.object)], f"the pick of {t.object}")
            elif (r, t.object) in first_pick:  # listed after its place: still its pick
                add(t, first_pick[(r, t.object)], f"the pick of {t.object}")
            if t.destination in opened_by:
                add(t, opened_by[t.destination], f"{t.destination} must be open")
            last_release[r] = t.id
            if r in w.holding and t.object in w.where and w.holding[r] == t.object and (
                    t.destination in robots or (t.destination in w.where and not w.inside(t.destination, t.object))):
                w.apply(("release",), r, t)
                put_by[t.object] = t.id
            elif t.destination not in robots:  # listed before its pick: it still goes in
                unrun_into.setdefault(t.destination, []).append(t.id)
        elif k == "open":
            opened_by[t.object] = t.id
        elif k == "close":
            for p in sorted({put_by[o] for o, (how, arg) in w.where.items() if how == "in" and arg == t.object
                             and o in put_by} | set(unrun_into.get(t.object, ()))):
                add(t, p, f"what goes into {t.object} must be in before it is closed")
    out = [Task(t.id, t.robot, t.action, t.object, t.destination,
                tuple(sorted(set(deps[t.id]))), t.duration) for t in tasks]
    return out, notes


def _order_deps(tasks: list[Task], reading: Reading, scene: Scene) -> tuple[list[Task], list[str]]:
    """Tasks mode: the final place of b depends on the final place of a for each pair
    (a, b) the instruction orders, when the list has a's before b's."""
    robots = set(scene.robot_ids)
    last: dict[str, Task] = {}
    for t in sorted(tasks, key=lambda t: t.id):
        if has_effect(scene, t, "release") and t.destination and t.destination not in robots:
            last[t.object] = t
    add: dict[int, set[int]] = {}
    notes = []
    for a, b in reading.order:
        ta, tb = last.get(a), last.get(b)
        if ta and tb and ta.id < tb.id and ta.id not in tb.dependencies:
            add.setdefault(tb.id, set()).add(ta.id)
            notes.append(f"task {tb.id}: added dependency on task {ta.id} (the instruction puts {a} before {b})")
    out = [Task(t.id, t.robot, t.action, t.object, t.destination,
                tuple(sorted(set(t.dependencies) | add.get(t.id, set()))), t.duration) for t in tasks]
    return out, notes
