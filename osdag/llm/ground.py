"""Grounding: what each robot can do in a scene, read off the reach matrix R and the skills.

The prompt, the answer schemas and the goals compiler all need the same few facts:
which objects a robot reaches, which skills pick (effect `grasp`), put down (effect
`release`) or open/close things, which robots a robot can hand an object to (both reach
the handoff point), and so which objects can come into a robot's hand at all (reached
directly, or handed over along the reach graph). They are computed here once.

>>> from osdag.model import Robot, Scene, SceneObject, Skill, DurationModel
>>> pick = Skill("pick", False, DurationModel(1.0), ("hand_empty",), ("grasp",))
>>> a = Robot("a", "manipulator", (0.0, 0.0, 0.0), 1.0, ("pick",))
>>> s = Scene("s", (a,), (SceneObject("cube", "cube", (0.5, 0.0, 0.0)),
...                       SceneObject("far", "cube", (2.0, 0.0, 0.0))), {"pick": pick})
>>> Grounding(s).reach["a"]
('cube',)
"""

from __future__ import annotations

from collections import deque
from functools import cached_property

from osdag.model import Robot, Scene, distance

#: kinds that hold things (a move may put something into them): the physics simulator
#: builds bowl, box, drawer, basket, tray, plate and bin as open containers
#: (`osdag.shapes.CONTAINERS`); the rest are the usual words for such things. An
#: object with an open/closed state holds things too, whatever its kind.
HOLDER_KINDS = frozenset(
    "bowl box drawer basket bin tray plate shelf table cabinet container crate sink "
    "bag rack pot cup mug jar dish pan".split()
)

#: kinds that stay where they are (furniture, fittings); an object with an open/closed
#: state (a drawer, a cabinet door) stays too. Everything else is small enough to carry.
FIXED_KINDS = frozenset("drawer cabinet shelf table sink rack counter".split())


def _skills_with(scene: Scene, robot: Robot, effect: str, *, destination: bool | None = None):
    out = []
    for name in robot.skills:
        sk = scene.skills.get(name)
        if sk is None or effect not in sk.effects:
            continue
        if destination is not None and sk.needs_destination != destination:
            continue
        out.append(name)
    return tuple(out)


class Grounding:
    """Facts about one scene that the LLM layer uses (pure, computed lazily)."""

    def __init__(self, scene: Scene):
        self.scene = scene

    # -- skills by what they do --------------------------------------------------------

    def pick_skill(self, rid: str) -> str | None:
        """The robot's grasping skill (`pick` when declared), else None."""
        names = _skills_with(self.scene, self.scene.robot(rid), "grasp")
        return "pick" if "pick" in names else (names[0] if names else None)

    def place_skill(self, rid: str) -> str | None:
        names = _skills_with(self.scene, self.scene.robot(rid), "release", destination=True)
        names = tuple(n for n in names if n != "handoff")
        return "place" if "place" in names else (names[0] if names else None)

    def handoff_skill(self, rid: str) -> str | None:
        names = _skills_with(self.scene, self.scene.robot(rid), "release", destination=True)
        if "handoff" in names:
            return "handoff"
        return names[0] if names else None

    def open_skill(self, rid: str) -> str | None:
        names = _skills_with(self.scene, self.scene.robot(rid), "open")
        return names[0] if names else None

    def close_skill(self, rid: str) -> str | None:
        names = _skills_with(self.scene, self.scene.robot(rid), "close")
        return names[0] if names else None

    # -- reach -------------------------------------------------------------------------

    @cached_property
    def reach(self) -> dict[str, tuple[str, ...]]:
        """robot id → the object ids it reaches where they lie now (scene order)."""
        return {
            r.id: tuple(o.id for o in self.scene.objects if r.reaches(o.position))
            for r in self.scene.robots
        }

    def reaches_object(self, rid: str, oid: str) -> bool:
        return oid in self.reach[rid]

    @cached_property
    def handoff_edges(self) -> dict[str, tuple[str, ...]]:
        """giver → receivers: the giver can hand over (a release skill with a robot
        destination) and grasp, the receiver can grasp, the scene declares a handoff
        point from the giver to the receiver (or allows the default midpoint with
        `handoff_defaults: true`), and both reach the point."""
        out: dict[str, tuple[str, ...]] = {}
        declared = {(h.giver, h.receiver) for h in self.scene.handoffs}
        for g in self.scene.robots:
            rcv = []
            if self.handoff_skill(g.id) and self.pick_skill(g.id):
                for r in self.scene.robots:
                    if r.id == g.id or not self.pick_skill(r.id):
                        continue
                    if not self.scene.handoff_defaults and (g.id, r.id) not in declared:
                        continue
                    p = self.scene.handoff_point(g.id, r.id)
                    if g.reaches(p) and r.reaches(p):
                        rcv.append(r.id)
            out[g.id] = tuple(rcv)
        return out

    @cached_property
    def obtainable(self) -> dict[str, tuple[str, ...]]:
        """robot id → objects that can come into its hand: reached directly, or handed
        to it along a chain of handoffs from a robot that reaches them."""
        out = {}
        for r in self.scene.robots:
            # robots from which r can receive, transitively
            sources = {r.id}
            frontier = deque([r.id])
            while frontier:
                x = frontier.popleft()
                for g, rcvs in self.handoff_edges.items():
                    if x in rcvs and g not in sources:
                        sources.add(g)
                        frontier.append(g)
            objs = {o for s in sources if self.pick_skill(s) for o in self.reach[s]}
            out[r.id] = tuple(o.id for o in self.scene.objects if o.id in objs)
        return out

    def route(self, source: str, target: str) -> list[list[str]]:
        """Every shortest chain of robots [r0, …, rk] that carries an object from where
        `source` lies to where `target` lies: r0 reaches the object and grasps, each
        r_i hands to r_{i+1}, rk reaches the target and places. Empty when none."""
        starts = [
            r.id
            for r in self.scene.robots
            if self.pick_skill(r.id) and r.reaches(self.point(source))
        ]
        tp = self.point(target)
        ends = {
            r.id for r in self.scene.robots if self.place_skill(r.id) and r.reaches(tp)
        }
        best: list[list[str]] = []
        frontier = [[s] for s in starts]
        seen: set[str] = set()
        while frontier and not best:
            best = [p for p in frontier if p[-1] in ends]
            if best:
                break
            seen.update(p[-1] for p in frontier)
            nxt = []
            for p in frontier:
                for r in self.handoff_edges.get(p[-1], ()):
                    if r not in seen and r not in p:
                        nxt.append(p + [r])
            frontier = nxt
        return best

    def point(self, oid: str):
        return self.scene.object(oid).position

    # -- objects by role ---------------------------------------------------------------

    @cached_property
    def openable(self) -> tuple[str, ...]:
        """Objects that have an open/closed state."""
        return tuple(o.id for o in self.scene.objects if "open" in (o.state or {}))

    @cached_property
    def closed(self) -> tuple[str, ...]:
        return tuple(o.id for o in self.scene.objects if (o.state or {}).get("open") is False)

    @cached_property
    def movables(self) -> tuple[str, ...]:
        """Objects that can be carried: not furniture (`FIXED_KINDS`) and without an
        open/closed state. Read off the scene's objects only (never its goal)."""
        return tuple(o.id for o in self.scene.objects
                     if o.kind not in FIXED_KINDS and o.id not in self.openable)

    @cached_property
    def holders(self) -> tuple[str, ...]:
        """Objects a move may put things into: a kind that holds things (`HOLDER_KINDS`)
        or an object with an open/closed state."""
        return tuple(o.id for o in self.scene.objects
                     if o.kind in HOLDER_KINDS or o.id in self.openable)

    @property
    def destinations(self) -> tuple[str, ...]:
        """The places offered as destinations: the holders."""
        return self.holders

    def distance(self, rid: str, oid: str) -> float:
        return distance(self.scene.robot(rid).base, self.point(oid))
