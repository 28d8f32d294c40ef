"""The data model: what a plan, a scene and the manifests say, as frozen dataclasses.

Everything in OSDAG is a function of these values. They are built by `osdag.files.load`
(from YAML/JSON files) or directly in code, and never change once built; the
mutable state of a run (who holds what, which task is done) lives in
`osdag.core.world.World` and in the dispatcher.

Positions are metres in one world frame; durations are seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Mapping

Vec3 = tuple[float, float, float]

#: `robot: any` in a plan: the scheduler picks any capable robot at dispatch time.
ANY = "any"


def distance(a: Vec3, b: Vec3) -> float:
    """Euclidean distance between two points.

    >>> distance((0.0, 0.0, 0.0), (3.0, 4.0, 0.0))
    5.0
    """
    return math.dist(a, b)


@dataclass(frozen=True)
class DurationModel:
    """A skill's seconds, before the robot's speed factor: `base + per_metre * distance`
    (robot base to the task's target), plus, for a carry (place, handoff),
    `per_carry_metre * carry` (from where the object was picked to the target) and
    `per_radian * turn` (the angle the arm turns about its base on the way), plus
    `per_lift_metre * lift` (the target's height above the floor), plus
    `per_heading_radian * heading` (the angle about the robot's base between its rest
    heading, facing the middle of its work, and the target: an arm turns out from
    rest to pick and back to rest after a place; after the robot's open or close, from
    that handle), plus `per_fold_metre` times how much
    nearer the base than `fold_within` the target is (an arm folds to reach close in,
    and is slower there), plus, for a skill with a destination object (a place),
    `per_depth_metre * depth` (how far the
    destination's floor lies below its rim, `osdag.shapes.depth_of`: a box's line
    down is longer than a bowl's). The terms beyond
    `per_metre` are 0 unless a manifest (e.g. `osdag calibrate`'s) gives them.
    `noise_pct` is the spread (σ, % of the duration) physics shows around the model,
    for `osdag simulate --noise calibrated`; None when unmeasured. `zone`: a task of
    the skill works over its target's zone one robot at a time (`core.zones`)
    from share `zone[0]` of its duration to share `zone[1]`, and the dry run makes it
    wait while another robot's task is there, as physics does; None: no zone.
    """

    base: float
    per_metre: float = 0.0
    per_carry_metre: float = 0.0
    per_radian: float = 0.0
    per_lift_metre: float = 0.0
    per_heading_radian: float = 0.0
    noise_pct: float | None = None
    zone: tuple[float, float] | None = None
    per_fold_metre: float = 0.0
    fold_within: float = 0.0
    per_depth_metre: float = 0.0

    def seconds(self, metres: float, carry: float = 0.0, turn: float = 0.0, lift: float = 0.0,
                heading: float = 0.0, depth: float = 0.0) -> float:
        """
        >>> DurationModel(2.0, 1.0, per_radian=0.5).seconds(0.5, turn=2.0)
        3.5
        """
        return (self.base + self.per_metre * metres + self.per_carry_metre * carry
                + self.per_radian * turn + self.per_lift_metre * lift
                + self.per_heading_radian * heading + self.per_depth_metre * depth
                + self.per_fold_metre * max(0.0, self.fold_within - metres))


@dataclass(frozen=True)
class Skill:
    """A skill manifest (`skills/NAME.yaml`)."""

    name: str
    needs_destination: bool
    duration: DurationModel
    preconditions: tuple[str, ...] = ()
    effects: tuple[str, ...] = ()
    source: Path | None = None


@dataclass(frozen=True)
class Robot:
    """A robot of a scene: its placement plus its capability manifest."""

    id: str
    kind: str  # manipulator, human, mobile, ...
    base: Vec3
    reach: float
    skills: tuple[str, ...]
    speed: float = 1.0
    manifest_name: str = ""
    model: Path | None = None  # URDF for the physics backend
    source: Path | None = None  # the manifest file

    def reaches(self, point: Vec3) -> bool:
        # A tiny tolerance keeps "exactly at the edge" from depending on rounding.
        return distance(self.base, point) <= self.reach + 1e-9


@dataclass(frozen=True)
class SceneObject:
    id: str
    kind: str
    position: Vec3
    color: str | None = None
    state: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Handoff:
    """Where robot `giver` hands an object to robot `receiver`."""

    giver: str
    receiver: str
    position: Vec3


@dataclass(frozen=True)
class Goal:
    """One thing that must hold when the work is done.

    `inside`: the object must be in/at that destination; `state`: the object's state
    entries must have these values.
    """

    object: str
    inside: str | None = None
    state: Mapping[str, Any] | None = None


@dataclass(frozen=True)
class Scene:
    name: str
    robots: tuple[Robot, ...]
    objects: tuple[SceneObject, ...]
    skills: Mapping[str, Skill]  # every skill any robot declares, by name
    handoffs: tuple[Handoff, ...] = ()
    goal: tuple[Goal, ...] = ()
    source: Path | None = None
    # True: a handoff between robots with no declared point uses the midpoint of their
    # bases; False (the default): `validate` requires every handoff point declared
    handoff_defaults: bool = False

    @cached_property
    def _robot_index(self) -> dict[str, Robot]:
        return {r.id: r for r in self.robots}

    @cached_property
    def _object_index(self) -> dict[str, SceneObject]:
        return {o.id: o for o in self.objects}

    def robot(self, rid: str) -> Robot:
        return self._robot_index[rid]

    def object(self, oid: str) -> SceneObject:
        return self._object_index[oid]

    def find_object(self, oid: str) -> SceneObject | None:
        """The object named `oid`, or None (e.g. a robot's id, a handoff's destination)."""
        return self._object_index.get(oid)

    @property
    def robot_ids(self) -> tuple[str, ...]:
        return tuple(r.id for r in self.robots)

    @property
    def object_ids(self) -> tuple[str, ...]:
        return tuple(o.id for o in self.objects)

    def handoff_point(self, giver: str, receiver: str) -> Vec3:
        """The declared handoff point, else the midpoint of the two bases."""
        for h in self.handoffs:
            if h.giver == giver and h.receiver == receiver:
                return h.position
        a, b = self.robot(giver).base, self.robot(receiver).base
        return tuple((x + y) / 2 for x, y in zip(a, b))  # type: ignore[return-value]


@dataclass(frozen=True, slots=True)
class Task:
    """One subtask T_i = (robot, action, object, destination, dependencies).

    `robot` is one robot id, a tuple of ids (a pool), or `ANY`.
    """

    id: int
    robot: str | tuple[str, ...]
    action: str
    object: str
    destination: str | None = None
    dependencies: tuple[int, ...] = ()
    duration: float | None = None
    line: int | None = None  # line in the plan file, for messages

    @property
    def is_pooled(self) -> bool:
        return not isinstance(self.robot, str) or self.robot == ANY

    def label(self) -> str:
        dest = f" → {self.destination}" if self.destination else ""
        return f"{self.action} {self.object}{dest}"


@dataclass(frozen=True)
class Plan:
    name: str
    scene: Scene
    tasks: tuple[Task, ...]
    instruction: str | None = None
    provenance: Mapping[str, Any] | None = None
    source: Path | None = None
    scene_ref: str | None = None  # the `scene:` string as written in the file

    def task(self, tid: int) -> Task:
        return self.by_id[tid]

    @cached_property
    def by_id(self) -> dict[int, Task]:
        """id → task (with duplicate ids, the last one; `validate` reports them)."""
        return {t.id: t for t in self.tasks}


def toy_plan(tasks, robots: int | tuple[str, ...] | None = None, name: str = "toy") -> Plan:
    """A plan of tasks with explicit durations on robots that can all reach everything
    and have every skill the tasks name (no preconditions, no effects): pure scheduling
    problems, for tests, benchmarks and the importers.

    `robots` names the robots (default: those the tasks mention, sorted; an int n:
    r1..rn). Every task's object is added to the scene.

    >>> p = toy_plan([Task(1, "r2", "work", "a", duration=1.0)], robots=2)
    >>> p.scene.robot_ids, p.scene.object_ids
    (('r1', 'r2'), ('a',))
    """
    tasks = tuple(tasks)
    if robots is None:
        ids = sorted({t.robot for t in tasks if isinstance(t.robot, str) and t.robot != ANY}
                     | {r for t in tasks if not isinstance(t.robot, str) for r in t.robot})
    elif isinstance(robots, int):
        ids = [f"r{i}" for i in range(1, robots + 1)]
    else:
        ids = list(robots)
    actions = sorted({t.action for t in tasks}) or ["work"]
    rs = tuple(Robot(r, "manipulator", (float(i), 0.0, 0.0), 1e6, tuple(actions), manifest_name="worker")
               for i, r in enumerate(ids))
    objs = tuple(SceneObject(o, "station", (0.0, 1.0, 0.0)) for o in dict.fromkeys(t.object for t in tasks))
    skills = {a: Skill(a, False, DurationModel(1.0)) for a in actions}
    return Plan(name, Scene(name, rs, objs, skills), tasks)
