"""The symbolic world state σ and the skill vocabulary.

The paper's feasibility test R(N_i, T_j, t) = R_hold ∧ R_reach is answered here: who
holds what, where each object is, which drawer is open, and whether a robot can reach a
point. Skills name their preconditions and effects from one vocabulary (`VOCABULARY`);
this module is the only place that knows what those names mean, so the validator's
roll-forward, the dispatcher's runtime checks and the LLM planner's feedback all agree.

A `World` is mutable and cheap to copy; everything else here is a pure function.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, NamedTuple

from osdag.model import Handoff, Robot, Scene, SceneObject, Task, Vec3, distance
from osdag.shapes import depth_of

#: name → (kind, meaning). FORMATS.md fixes the first seven; the project adds the rest.
VOCABULARY: dict[str, tuple[str, str]] = {
    "hand_empty": ("precondition", "the robot holds nothing"),
    "holding_object": ("precondition", "the robot holds the task's object"),
    "object_reachable": (
        "precondition",
        "the object is within the robot's reach (R_reach) and no other robot holds it",
    ),
    "destination_reachable": (
        "precondition",
        "the destination is within reach (a robot destination: the handoff point)",
    ),
    "destination_open": (
        "precondition",
        "a destination that can be open or closed (a drawer) is open",
    ),
    "object_free": (
        "precondition",
        "no other robot is handling the object right now (one task per object at a time)",
    ),
    "grasp": ("effect", "the robot now holds the object"),
    "release": (
        "effect",
        "the robot holds nothing; the object is now at/in the destination "
        "(for a handoff, at the handoff point, where the receiving robot can pick it)",
    ),
    "open": ("effect", "the object's state.open becomes true"),
    "close": ("effect", "the object's state.open becomes false"),
}

#: the effects whose task ends with the hand at the object's handle (`World.hand_at`)
AT_HANDLE = frozenset({"open", "close"})

PRECONDITIONS = frozenset(k for k, (kind, _) in VOCABULARY.items() if kind == "precondition")
EFFECTS = frozenset(k for k, (kind, _) in VOCABULARY.items() if kind == "effect")


def reach_matrix(scene: Scene) -> dict[tuple[str, str], tuple[float, bool]]:
    """R_reach as a table: (robot id, object id) → (distance in m, reachable).

    Handoff points are included as `handoff:GIVER->RECEIVER` for both robots involved.
    """
    out: dict[tuple[str, str], tuple[float, bool]] = {}
    for r in scene.robots:
        for o in scene.objects:
            d = distance(r.base, o.position)
            out[(r.id, o.id)] = (d, r.reaches(o.position))
    for g in scene.robots:
        for rcv in scene.robots:
            if g.id == rcv.id:
                continue
            p = scene.handoff_point(g.id, rcv.id)
            key = f"handoff:{g.id}->{rcv.id}"
            for r in (g, rcv):
                d = distance(r.base, p)
                out[(r.id, key)] = (d, r.reaches(p))
    return out


def too_far(robot: Robot, what: str, point: Vec3) -> str | None:
    """None when `robot` reaches `point`, else the sentence saying by how much it doesn't."""
    d = distance(robot.base, point)
    if robot.reaches(point):
        return None
    digits = 2  # as many as it takes to show the distance beyond the reach (0.851 m > 0.850 m)
    while digits < 6 and round(d, digits) <= round(robot.reach, digits):
        digits += 1
    return f"robot {robot.id} cannot reach {what} ({d:.{digits}f} m > {robot.reach:.{digits}f} m)"


@dataclass
class World:
    """σ: the mutable symbolic state of one run.

    `where[obj]` is ("at", position), ("in", container id) or ("held", robot id);
    `handling[obj]` names the robot whose running task works on it (the dispatcher keeps it);
    `picked[obj]` is where a held object was picked up (what a carry's duration measures).
    """

    scene: Scene
    holding: dict[str, str | None] = field(default_factory=dict)
    where: dict[str, tuple[str, Any]] = field(default_factory=dict)
    state: dict[str, dict[str, Any]] = field(default_factory=dict)
    handling: dict[str, str] = field(default_factory=dict)
    picked: dict[str, Vec3] = field(default_factory=dict)
    #: robot → where its last open/close left its hand (those end at the handle, not
    #: back at rest); no entry: the arm starts its next task from rest
    hand_at: dict[str, Vec3] = field(default_factory=dict)
    #: robot → its rest heading (`facing_yaw`), worked out once; shared by copies
    facings: dict[str, float] = field(default_factory=dict, compare=False, repr=False)

    @classmethod
    def initial(cls, scene: Scene) -> "World":
        return cls(
            scene=scene,
            holding={r.id: None for r in scene.robots},
            where={o.id: ("at", o.position) for o in scene.objects},
            state={o.id: dict(o.state) for o in scene.objects},
        )

    @classmethod
    def from_facts(cls, facts: dict) -> "World":
        """The initial σ of the scene `scene_facts` wrote down (in a process that was
        given data, not the `Scene`: the embedded model's decoder)."""
        vec = lambda v: tuple(float(x) for x in v)  # noqa: E731
        scene = Scene(
            name=facts["name"],
            robots=tuple(Robot(i, k, vec(b), float(reach), tuple(sk)) for i, k, b, reach, sk in facts["robots"]),
            objects=tuple(SceneObject(i, k, vec(p), None, dict(st)) for i, k, p, st in facts["objects"]),
            skills={},
            handoffs=tuple(Handoff(g, r, vec(p)) for g, r, p in facts["handoffs"]),
            handoff_defaults=bool(facts["handoff_defaults"]),
        )
        return cls.initial(scene)

    def copy(self) -> "World":
        return World(
            scene=self.scene,
            holding=dict(self.holding),
            where=dict(self.where),
            state={k: dict(v) for k, v in self.state.items()},
            handling=dict(self.handling),
            picked=dict(self.picked),
            hand_at=dict(self.hand_at),
            facings=self.facings,
        )

    # -- where things are -------------------------------------------------------------

    def position(self, obj: str) -> Vec3:
        """Where an object is now (a held object is at its holder's base)."""
        how, arg = self.where[obj]
        if how == "at":
            return arg
        if how == "in":
            return self.position(arg)
        return self.scene.robot(arg).base

    def inside(self, obj: str, container: str) -> bool:
        """Whether `obj` is `container` or lies (transitively) inside it.

        >>> from osdag.model import Scene, SceneObject
        >>> s = Scene("s", (), (SceneObject("apple", "apple", (0.0, 0.0, 0.0)),
        ...                     SceneObject("cup", "cup", (0.5, 0.0, 0.0))), {})
        >>> w = World.initial(s)
        >>> w.where["apple"] = ("in", "cup")
        >>> w.inside("apple", "cup"), w.inside("cup", "apple"), w.inside("cup", "cup")
        (True, False, True)
        """
        x, seen = obj, set()
        while x != container:
            how, arg = self.where.get(x, (None, None))
            if how != "in" or x in seen:
                return False
            seen.add(x)
            x = arg
        return True

    def is_open(self, obj: str) -> bool | None:
        """The object's open state now; None for one that has no open/closed state."""
        return self.state.get(obj, {}).get("open")

    def destination_point(self, robot: str, dest: str) -> Vec3:
        """The point a place/handoff by `robot` goes to: an object, or a handoff point."""
        if dest in self.holding:  # a robot: hand over at the handoff point
            return self.scene.handoff_point(robot, dest)
        return self.position(dest)

    def target_point(self, robot: str, task: Task, needs_destination: bool) -> Vec3:
        """The point a task's motion goes to, which its duration model measures."""
        if needs_destination and task.destination:
            return self.destination_point(robot, task.destination)
        return self.position(task.object)

    # -- the vocabulary ---------------------------------------------------------------

    def unmet(self, name: str, robot: str, task: Task) -> str | None:
        """None when precondition `name` holds for `robot` doing `task`, else why not."""
        held = self.holding[robot]
        if name == "hand_empty":
            return None if held is None else f"robot {robot} still holds {held}"
        if name == "holding_object":
            if held == task.object:
                return None
            return f"robot {robot} does not hold {task.object}" + (
                f" (it holds {held})" if held else ""
            )
        if name == "object_reachable":
            how, arg = self.where[task.object]
            if how == "held" and arg != robot:
                return f"{task.object} is held by robot {arg}"
            if how == "held":
                return None
            return too_far(self.scene.robot(robot), task.object, self.position(task.object))
        if name == "destination_reachable":
            if not task.destination:
                return "the task has no destination"
            p = self.destination_point(robot, task.destination)
            what = (
                f"the handoff point to {task.destination}"
                if task.destination in self.holding
                else task.destination
            )
            return too_far(self.scene.robot(robot), what, p)
        if name == "object_free":
            other = self.handling.get(task.object)
            if other is not None and other != robot:
                return f"{task.object} is being handled by robot {other}"
            return None
        if name == "destination_open":
            dest = task.destination
            if dest and self.state.get(dest, {}).get("open", True) is False:
                return f"{dest} is closed"
            return None
        raise ValueError(f"unknown precondition {name!r}")

    def first_unmet(self, preconditions, robot: str, task: Task) -> str | None:
        for name in preconditions:
            why = self.unmet(name, robot, task)
            if why:
                return why
        return None

    def apply(self, effects, robot: str, task: Task) -> None:
        """Make the task's effects true (called when the task completes)."""
        for name in effects:
            if name in AT_HANDLE:
                self.hand_at[robot] = self.position(task.object)
            else:
                self.hand_at.pop(robot, None)
            if name == "grasp":
                self.picked[task.object] = self.position(task.object)
                self.holding[robot] = task.object
                self.where[task.object] = ("held", robot)
            elif name == "release":
                if self.holding.get(robot) == task.object:
                    self.holding[robot] = None
                dest = task.destination
                if dest is None:
                    self.where[task.object] = ("at", self.scene.robot(robot).base)
                elif dest in self.holding:
                    self.where[task.object] = ("at", self.scene.handoff_point(robot, dest))
                else:
                    self.where[task.object] = ("in", dest)
            elif name == "open":
                self.state.setdefault(task.object, {})["open"] = True
            elif name == "close":
                self.state.setdefault(task.object, {})["open"] = False
            else:
                raise ValueError(f"unknown effect {name!r}")

    def dropped(self, obj: str, position: Vec3) -> None:
        """An executor saw `obj` lying at `position`, held by no one (e.g. after a failed
        carry): make the symbolic state say so, so that preconditions judge the truth."""
        for r, held in self.holding.items():
            if held == obj:
                self.holding[r] = None
        self.where[obj] = ("at", tuple(float(v) for v in position))

    # -- goals ------------------------------------------------------------------------

    def unmet_goals(self) -> list[str]:
        """Sentences for each goal of the scene that does not hold in this world."""
        out = []
        for g in self.scene.goal:
            if g.inside is not None:
                how, arg = self.where.get(g.object, (None, None))
                if not (how == "in" and arg == g.inside):
                    out.append(f"{g.object} is not in {g.inside}")
            for k, v in (g.state or {}).items():
                have = self.state.get(g.object, {}).get(k)
                if have != v:
                    out.append(f"{g.object}: {k} is {have!r}, goal {v!r}")
        return out


def effect_of(scene: Scene, task: Task) -> str | None:
    """What `task` does to σ, by its skill's effects: "grasp", "release", "open" or
    "close" (the first a skill lists of these, in that order); None for a skill with
    none of them or one the scene lacks."""
    sk = scene.skills.get(task.action)
    eff = set(sk.effects) if sk else set()
    return next((e for e in ("grasp", "release", "open", "close") if e in eff), None)


def has_effect(scene: Scene, task: Task, effect: str) -> bool:
    """Whether `task`'s skill lists `effect` among its effects (a skill may list
    several: `effect_of` names only the first of grasp, release, open, close)."""
    sk = scene.skills.get(task.action)
    return bool(sk) and effect in sk.effects


def scene_facts(scene: Scene) -> dict:
    """What a `World` reads of `scene`, as plain JSON data: the robots (bases, reach,
    skills), the objects (where they lie, their states) and the handoff points.
    `World.from_facts` makes the world from it again.

    >>> from osdag.model import Scene, SceneObject
    >>> r = Robot("a", "manipulator", (0.0, 0.0, 0.0), 1.0, ("pick", "place"))
    >>> s = Scene("s", (r,), (SceneObject("d", "drawer", (0.5, 0.0, 0.2), state={"open": False}),), {})
    >>> w = World.from_facts(scene_facts(s))
    >>> w.is_open("d"), w.holding, w.position("d"), w.scene.robot("a").reaches((0.9, 0.0, 0.0))
    (False, {'a': None}, (0.5, 0.0, 0.2), True)
    """
    return {
        "name": scene.name,
        "robots": [[r.id, r.kind, list(r.base), r.reach, list(r.skills)] for r in scene.robots],
        "objects": [[o.id, o.kind, list(o.position), dict(o.state)] for o in scene.objects],
        "handoffs": [[h.giver, h.receiver, list(h.position)] for h in scene.handoffs],
        "handoff_defaults": scene.handoff_defaults,
    }


def facing_yaw(base, points) -> float:
    """The yaw that turns an arm's back into the widest empty angle between `points`:
    its rest heading, facing the middle of its work.

    >>> round(facing_yaw((0, 0, 0), [(1, 0, 0)]), 6)
    0.0
    >>> round(facing_yaw((0, 0, 0), [(1, 0, 0), (0, 1, 0)]), 4)  # between the two
    0.7854
    """
    angs = sorted(
        math.atan2(p[1] - base[1], p[0] - base[0])
        for p in points
        if math.hypot(p[0] - base[0], p[1] - base[1]) > 1e-6
    )
    if not angs:
        return 0.0
    if len(angs) == 1:
        return angs[0]
    best, back = -1.0, 0.0
    for i, a in enumerate(angs):
        b = angs[(i + 1) % len(angs)] + (2 * math.pi if i == len(angs) - 1 else 0.0)
        if b - a > best:
            best, back = b - a, (a + b) / 2
    y = back + math.pi
    return math.atan2(math.sin(y), math.cos(y))


def work_points(scene: Scene, robot: Robot) -> list:
    """The objects and handoff points `robot` reaches: what its arm faces."""
    pts = [o.position for o in scene.objects if robot.reaches(o.position)]
    for other in scene.robots:
        if other.id != robot.id:
            for a, b in ((robot.id, other.id), (other.id, robot.id)):
                p = scene.handoff_point(a, b)
                if robot.reaches(p):
                    pts.append(p)
    return pts


class Motion(NamedTuple):
    """What a task's duration model measures (metres, radians)."""

    metres: float  # robot base → the task's target point
    carry: float  # a carry: where the object was picked → the target; else 0
    turn: float  # a carry: the angle about the robot's base between the two; else 0
    lift: float  # the target point's height above the floor
    #: the angle about the base the arm turns to the target: from its rest heading, or
    #: from where its last open/close left the hand; a carry: from the target back to rest
    heading: float = 0.0
    #: a place into (or onto) a scene object: how far its floor lies below its rim
    #: (`osdag.shapes.depth_of`); else 0
    depth: float = 0.0


def motion_of(task: Task, robot: Robot, world: World, needs_destination: bool) -> Motion:
    """The geometry of `task` by `robot` in `world`, as its duration model sees it.

    >>> from osdag.model import Scene, SceneObject
    >>> r = Robot("a", "manipulator", (0.0, 0.0, 0.0), 1.0, ("pick", "place"))
    >>> s = Scene("s", (r,), (SceneObject("c", "cube", (0.5, 0.0, 0.02)),
    ...                       SceneObject("b", "bowl", (0.0, 0.5, 0.03))), {})
    >>> w = World.initial(s)
    >>> w.apply(("grasp",), "a", Task(1, "a", "pick", "c"))
    >>> m = motion_of(Task(2, "a", "place", "c", "b"), r, w, True)
    >>> round(m.metres, 4), round(m.carry, 4), round(m.turn, 4), m.lift, round(m.depth, 3)
    (0.5009, 0.7072, 1.5708, 0.03, 0.05)
    >>> m.heading == abs(math.atan2(0.5, 0.0) - w.facings["a"])  # the way back to rest
    True

    An open or close leaves the hand at the handle: the next pick turns from there.

    >>> s2 = Scene("s", (r,), (SceneObject("c", "cube", (0.5, 0.0, 0.02)),
    ...                        SceneObject("d", "drawer", (0.0, 0.5, 0.2))), {})
    >>> w2 = World.initial(s2)
    >>> w2.apply(("open",), "a", Task(1, "a", "open", "d"))
    >>> round(motion_of(Task(2, "a", "pick", "c"), r, w2, False).heading, 4)  # 90° round
    1.5708
    """
    p = world.target_point(robot.id, task, needs_destination)
    carry = turn = 0.0
    src = world.picked.get(task.object) if needs_destination and task.destination else None
    if src is not None and world.holding.get(robot.id) == task.object:
        carry = distance(src, p)
        b = robot.base
        a = math.atan2(p[1] - b[1], p[0] - b[0]) - math.atan2(src[1] - b[1], src[0] - b[0])
        turn = abs(math.atan2(math.sin(a), math.cos(a)))
    rest = world.facings.get(robot.id)
    if rest is None:
        rest = world.facings[robot.id] = facing_yaw(robot.base, work_points(world.scene, robot))
    turns_from = rest
    start = world.hand_at.get(robot.id) if src is None else None
    if start is not None and math.hypot(start[0] - robot.base[0], start[1] - robot.base[1]) > 1e-9:
        turns_from = math.atan2(start[1] - robot.base[1], start[0] - robot.base[0])
    h = math.atan2(p[1] - robot.base[1], p[0] - robot.base[0]) - turns_from
    heading = abs(math.atan2(math.sin(h), math.cos(h))) if math.hypot(p[0] - robot.base[0], p[1] - robot.base[1]) > 1e-9 else 0.0
    return Motion(distance(robot.base, p), carry, turn, max(0.0, float(p[2])), heading,
                  destination_depth(task, world.scene, needs_destination))


def destination_depth(task: Task, scene: Scene, needs_destination: bool) -> float:
    """How far the floor of the scene object a task places into lies below its rim
    (`osdag.shapes.depth_of`); 0 for a task with no destination or one that is a robot."""
    dest = scene.find_object(task.destination) if needs_destination and task.destination else None
    return depth_of(dest.kind) if dest is not None else 0.0


def duration_of(task: Task, robot: Robot, world: World, scene: Scene) -> float:
    """A task's simulated duration: its `duration`, else the skill model × robot speed.

    The distance is from the robot's base to the object where it is now (pick, open,
    close) or to the destination (place, handoff: the handoff point); a model's carry,
    turn and lift terms measure `motion_of`. This is the one duration formula of
    FORMATS.md: the dispatcher, the roll-forward and the bounds all call it.
    """
    if task.duration is not None:
        return float(task.duration)
    skill = scene.skills[task.action]
    m = motion_of(task, robot, world, skill.needs_destination)
    return skill.duration.seconds(**m._asdict()) * robot.speed


def least_duration(task: Task, robot: Robot, scene: Scene) -> float:
    """The least `duration_of` can be for `task` on `robot`, wherever things are: its
    `duration`, else the least of the skill model at distance 0, at the robot's reach
    and at its fold radius (the model is piecewise linear in the distance: a negative
    `per_metre` is fastest far away, a fold term near its radius), with the depth of
    its destination (fixed by the scene), × speed, never below 0. A relaxation for
    lower bounds.
    """
    if task.duration is not None:
        return float(task.duration)
    sk = scene.skills[task.action]
    m, depth = sk.duration, destination_depth(task, scene, sk.needs_destination)
    return max(0.0, min(m.seconds(r, depth=depth) for r in (0.0, robot.reach, m.fold_within)) * robot.speed)
