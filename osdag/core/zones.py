"""Work zones: where one robot at a time may work, as physics has it, for the dry run.

In physics an arm takes a zone before it works over it and lets it go after
(`physics.skills.acquire`): a place's destination container, a handoff's stand, a pick
of an object lying on a stand; stands closer than `STAND_CLUSTER` make one zone (two
arms working over two stands 40 cm apart meet in between). Another arm that comes to a
taken zone waits there, inside its task.

A skill whose duration model has `zone` = (from, to) works over its task's zone
(`zone_of`) from share `from` of its duration to share `to`. `ZoneBook` keeps, per
zone, the windows already booked; a task that starts books the first window, at or
after the moment it comes to the zone, that overlaps no other robot's, and waits until
then (`ZoneBook.wait`): the dry run (`run.sim`) and the timed roll-forward
(`core.rollforward`) add that wait to the task. A window booked once stays booked: a
task that asks for a zone before a window booked earlier begins, and would be done
with it in time, goes first; one that would not, waits for it (physics' first come,
first served, as far as the dry run can know it when each task starts).
"""

from __future__ import annotations

import math

from osdag.core.world import World
from osdag.model import Plan, Scene, Task

#: handoff points closer than this (m) make one work zone
STAND_CLUSTER = 0.5
#: an object within this (m, in x-y) of a stand lies on it (physics: `zones_near`)
ON_STAND = 0.20


def zone_names(pts) -> dict[tuple[float, float], str]:
    """Points (x, y) → the name of their work zone: one per group of points closer than
    `STAND_CLUSTER` to one another (transitively), named by the group's least point
    (a union-find over a grid of `STAND_CLUSTER` cells: linear in the points).

    >>> zone_names({(0.2, 0.0), (-0.2, 0.0), (2.0, 0.0)})[(0.2, 0.0)]
    'stand@-0.200,0.000'
    """
    pts = sorted(set(pts))
    parent = list(range(len(pts)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    cells: dict[tuple[int, int], list[int]] = {}
    for i, (x, y) in enumerate(pts):
        cx, cy = math.floor(x / STAND_CLUSTER), math.floor(y / STAND_CLUSTER)
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for j in cells.get((cx + dx, cy + dy), ()):
                    if math.hypot(x - pts[j][0], y - pts[j][1]) < STAND_CLUSTER:
                        a, b = find(i), find(j)
                        if a != b:
                            parent[max(a, b)] = min(a, b)  # the root: the least point
        cells.setdefault((cx, cy), []).append(i)
    return {p: "stand@{:.3f},{:.3f}".format(*pts[find(i)]) for i, p in enumerate(pts)}


def stand_groups(scene: Scene) -> dict[tuple[float, float], str]:
    """Each handoff point's (x, y), rounded to the mm, of the scene → the name of its
    work zone (`zone_names`). The points are where physics builds stands: the declared
    ones, and the handoff point of every pair whose giver has the handoff skill."""
    pts = {(round(h.position[0], 3), round(h.position[1], 3)) for h in scene.handoffs}
    for a in scene.robots:
        if "handoff" not in a.skills:
            continue
        for b in scene.robots:
            if a.id != b.id:
                p = scene.handoff_point(a.id, b.id)
                pts.add((round(p[0], 3), round(p[1], 3)))
    return zone_names(pts)


def zone_of(task: Task, robot: str, world: World, stands: dict[tuple[float, float], str] | None = None) -> str | None:
    """The work zone `task` by `robot` works over in `world` (as it is when the task
    starts): a place's destination container, a handoff's stand, a pick of an object
    lying within `ON_STAND` of a stand; None for anything else. `stands`:
    `stand_groups` of the scene (worked out when not given).

    >>> from osdag.model import Robot, SceneObject
    >>> a = Robot("a", "manipulator", (0.0, 0.0, 0.0), 1.0, ("pick", "place", "handoff"))
    >>> b = Robot("b", "manipulator", (1.0, 0.0, 0.0), 1.0, ("pick", "place", "handoff"))
    >>> w = World.initial(Scene("s", (a, b), (SceneObject("c", "cube", (0.3, 0.4, 0.02)),
    ...                                       SceneObject("d", "cube", (0.4, 0.1, 0.02)),
    ...                                       SceneObject("bowl", "bowl", (0.5, 0.3, 0.03))), {}))
    >>> zone_of(Task(1, "a", "place", "c", "bowl"), "a", w)
    'bowl'
    >>> zone_of(Task(2, "a", "handoff", "c", "b"), "a", w)
    'stand@0.500,0.000'
    >>> zone_of(Task(3, "a", "pick", "c"), "a", w) is None  # 45 cm from the stand
    True
    >>> zone_of(Task(4, "a", "pick", "d"), "a", w)  # 14 cm from it: on it
    'stand@0.500,0.000'
    """
    if stands is None:
        stands = stand_groups(world.scene)
    dest = task.destination
    if dest is not None:
        if dest in world.holding:  # a robot: the handoff point between the two
            p = world.scene.handoff_point(robot, dest)
            return stands.get((round(p[0], 3), round(p[1], 3)))
        return dest
    how, where = world.where.get(task.object, (None, None))
    if how == "at" and stands:
        x, y = where[0], where[1]
        best = min(stands, key=lambda q: math.hypot(q[0] - x, q[1] - y))
        if math.hypot(best[0] - x, best[1] - y) <= ON_STAND:
            return stands[best]
    return None


class ZoneBook:
    """The work zones of one run: which skills take one, and the windows booked."""

    def __init__(self, plan: Plan, per_task: dict[int, tuple[float, float]] | None = None):
        self.windows = {k: sk.duration.zone for k, sk in plan.scene.skills.items()
                        if sk.duration.zone is not None}
        #: task id → its own window, where a duration source measured them (kinematic:
        #: the executor's motions), in place of the skills' (a task not in it takes none)
        self.per_task = None if per_task is None else dict(per_task)
        self.stands = stand_groups(plan.scene) if self.windows or self.per_task else {}
        self.booked: dict[str, list[tuple[str, float, float]]] = {}

    def wait(self, task: Task, robot: str, world: World, now: float, duration: float) -> float:
        """`task`, started by `robot` at `now` for `duration` s of work in `world`, books
        its zone's window; the seconds it waits for it (0 when its skill takes no zone,
        or the zone is free when it comes)."""
        win = self.windows.get(task.action) if self.per_task is None else self.per_task.get(task.id)
        if win is None:
            return 0.0
        z = zone_of(task, robot, world, self.stands)
        if z is None:
            return 0.0
        ask, hold = now + win[0] * duration, (win[1] - win[0]) * duration
        if hold <= 0.0:
            return 0.0
        # windows that ended before now can no longer be in anybody's way
        mine = [w for w in self.booked.get(z, ()) if w[2] > now]
        start = ask
        moved = True
        while moved:
            moved = False
            for who, a, b in mine:
                if who != robot and a < start + hold and start < b:
                    start, moved = b, True
        mine.append((robot, start, start + hold))
        self.booked[z] = mine
        return start - ask
