"""The meaning representation (MR): what an instruction asks for, before any robot is chosen.

The planner (a model, the instruction reader, or `--from-goal`) says *what* must be
true; the goals compiler (`osdag.llm.compile`) works out *who* does it and in which
order. An MR is plain JSON, the goals-mode answer (`{"moves": [...]}`, FORMATS.md) with
optional fields added::

    {"moves": [{"object": "apple", "destination": "cup", "after": []},
               {"object": "cup", "destination": "drawer", "after": ["apple"]},
               {"object": "red_cube", "destination": "red_bowl", "after": [],
                "handoff": true}],
     "untouched": ["banana"],
     "states": [{"object": "drawer", "open": true}]}

* `moves` — each object ends up in its destination (something that holds things),
  after the final places of the objects its `after` names. A container can be moved
  too, with what was put into it before (apple → cup, then cup → drawer). Optional per
  move: `handoff` — true: it must be handed over between robots (the layout demands
  it, or the instruction says so); false: one robot carries it; absent: as reach
  decides. `via` — the robots that carry it, in order, when the instruction says who.
* `untouched` — objects that must not move at all ("leave the cup", "except the
  banana"). A move of one of them is a problem, not a silent drop.
* `states` — the open/closed state an object with one must be left in ("leave the
  drawer open", "then close it"). About an object it says nothing of, the compiler
  decides: what OSDAG opened to put things in, it closes again (the scene is left as
  it was found); what it did not open, it leaves alone.

`parse(data, scene)` checks an answer and returns the `Meaning` with every problem in
words (an unknown object, a robot as destination, a drawer that cannot be carried) and
the small repairs it made (a duplicate move dropped). `from_goal(scene)` reads the
scene's formal goal as an MR — only for `osdag plan --from-goal` and the judge; a
planner never calls it.

>>> from osdag.model import Scene, SceneObject
>>> s = Scene("s", (), (SceneObject("apple", "apple", (0.0, 0.0, 0.0)),
...                     SceneObject("box", "box", (0.5, 0.0, 0.0))), {})
>>> m, problems, repairs = parse({"moves": [{"object": "apple", "destination": "box"}]}, s)
>>> m.moves[0].destination, problems, repairs
('box', [], [])
>>> explain(m)
'apple into box'
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from osdag.model import Scene
from osdag.llm.ground import Grounding


@dataclass(frozen=True)
class Move:
    object: str
    destination: str
    after: tuple[str, ...] = ()
    handoff: bool | None = None
    via: tuple[str, ...] | None = None

    def to_data(self) -> dict:
        d: dict[str, Any] = {"object": self.object, "destination": self.destination,
                             "after": list(self.after)}
        if self.handoff is not None:
            d["handoff"] = self.handoff
        if self.via is not None:
            d["via"] = list(self.via)
        return d


@dataclass(frozen=True)
class Meaning:
    moves: tuple[Move, ...] = ()
    untouched: tuple[str, ...] = ()
    states: dict[str, bool] = field(default_factory=dict)  # object → open at the end

    def to_data(self) -> dict:
        d: dict[str, Any] = {"moves": [m.to_data() for m in self.moves]}
        if self.untouched:
            d["untouched"] = list(self.untouched)
        if self.states:
            d["states"] = [{"object": o, "open": v} for o, v in self.states.items()]
        return d

    @property
    def moved(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(m.object for m in self.moves))

    @property
    def is_empty(self) -> bool:
        return not self.moves and not self.states


def explain(m: Meaning) -> str:
    """The MR in words, one clause per part."""
    parts = []
    for mv in m.moves:
        s = f"{mv.object} into {mv.destination}"
        if mv.after:
            s += f" after {', '.join(mv.after)}"
        if mv.via:
            s += f" via {' -> '.join(mv.via)}"
        elif mv.handoff:
            s += " (handed over)"
        parts.append(s)
    if m.untouched:
        parts.append(f"{', '.join(m.untouched)} untouched")
    for o, v in m.states.items():
        parts.append(f"{o} left {'open' if v else 'closed'}")
    return "; ".join(parts) or "nothing"


def shape_problems(data: Any) -> list[str]:
    """Sentences for an answer whose fields have the wrong JSON types (checked before
    anything uses them)."""
    if not isinstance(data, dict) or not isinstance(data.get("moves"), list):
        return ['the answer must be a JSON object {"moves": [...]}']
    out = []
    for i, m in enumerate(data["moves"], 1):
        if not isinstance(m, dict):
            out.append(f"move {i} is not an object with object, destination, after")
            continue
        for k in ("object", "destination"):
            if not isinstance(m.get(k), str):
                out.append(f"move {i}: \"{k}\" must be an object id (a string), not {_json_kind(m.get(k))}")
        after = m.get("after")
        if after is not None and (not isinstance(after, list) or not all(isinstance(a, str) for a in after)):
            out.append(f"move {i}: \"after\" must be a list of object ids (strings)")
        h = m.get("handoff")
        if h is not None and not isinstance(h, bool):
            out.append(f"move {i}: \"handoff\" must be true or false")
        via = m.get("via")
        if via is not None and (not isinstance(via, list) or not via or not all(isinstance(r, str) for r in via)):
            out.append(f"move {i}: \"via\" must be a list of robot ids")
    unt = data.get("untouched")
    if unt is not None and (not isinstance(unt, list) or not all(isinstance(o, str) for o in unt)):
        out.append('"untouched" must be a list of object ids')
    st = data.get("states")
    if st is not None:
        if not isinstance(st, list):
            out.append('"states" must be a list of {"object": id, "open": true or false}')
        else:
            for i, s in enumerate(st, 1):
                if not isinstance(s, dict) or not isinstance(s.get("object"), str) \
                        or not isinstance(s.get("open"), bool):
                    out.append(f'state {i}: must be {{"object": id, "open": true or false}}')
    return out


def _json_kind(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, (int, float)):
        return "a number"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, dict):
        return "an object"
    return "a string"


def parse(data: Any, scene: Scene) -> tuple[Meaning, list[str], list[str]]:
    """(the MR, problems, repairs) for an answer. Problems are sentences a model can act
    on; moves with a problem are left out of the MR."""
    problems = shape_problems(data)
    repairs: list[str] = []
    if problems:
        return Meaning(), problems, repairs
    objs = set(scene.object_ids)
    robots = set(scene.robot_ids)
    g = Grounding(scene)
    movable, holders = set(g.movables), set(g.holders)
    kind = {o.id: o.kind for o in scene.objects}
    untouched: list[str] = []
    for o in data.get("untouched") or []:
        if o not in objs:
            problems.append(f'"untouched" names {o!r}, not an object of the scene')
        elif o not in untouched:
            untouched.append(o)
    moves: list[Move] = []
    seen: set[tuple[str, str]] = set()
    for i, m in enumerate(data["moves"], 1):
        o, d, after = m["object"], m["destination"], m.get("after") or []
        if o not in objs:
            problems.append(f"move {i}: {o!r} is not an object of the scene")
            continue
        if d in robots:
            problems.append(f"move {i} ({o}): destination {d} is a robot; a move names the "
                            f"container {o} ends up in (handoffs are added by OSDAG)")
            continue
        if d not in objs:
            problems.append(f"move {i} ({o}): destination {d!r} is not an object of the scene")
            continue
        if o not in movable:
            problems.append(f"move {i}: {o} ({kind[o]}) is not something that moves; "
                            f"it stays where it is")
            continue
        if d == o:
            problems.append(f"move {i}: {o} cannot go into itself")
            continue
        if d not in holders:
            problems.append(f"move {i} ({o}): {d} ({kind[d]}) cannot hold things; "
                            f"the destination must be a container")
            continue
        if o in untouched:
            problems.append(f"move {i}: {o} must stay untouched, yet the answer moves it into {d}")
            continue
        via = m.get("via")
        if via is not None:
            bad = [r for r in via if r not in robots]
            if bad:
                problems.append(f"move {i} ({o}): \"via\" names {', '.join(map(repr, bad))}, not a robot of the scene")
                continue
            via = tuple(via)
        if (o, d) in seen:
            repairs.append(f"dropped a second move of {o} into {d}")
            continue
        seen.add((o, d))
        clean: list[str] = []
        for a in after:
            if a == o:
                repairs.append(f"dropped {o} from its own \"after\" list")
            elif a not in objs:
                problems.append(f"move {i} ({o}): \"after\" names {a!r}, not an object of the scene")
            elif a not in clean:
                clean.append(a)
        moves.append(Move(o, d, tuple(clean), m.get("handoff"), via))
    moved = {m.object for m in moves}
    for j, m in enumerate(moves):
        gone = [a for a in m.after if a not in moved]
        for a in gone:
            repairs.append(f"{m.object}: dropped \"after\" {a}, which no move moves")
        if gone:
            moves[j] = Move(m.object, m.destination, tuple(a for a in m.after if a in moved),
                            m.handoff, m.via)
    states: dict[str, bool] = {}
    openable = set(g.openable)
    for s in data.get("states") or []:
        o = s["object"]
        if o not in objs:
            problems.append(f"state: {o!r} is not an object of the scene")
        elif o not in openable:
            problems.append(f"state: {o} ({kind[o]}) has no open/closed state")
        elif o in states and states[o] != s["open"]:
            problems.append(f"state: {o} cannot be left both open and closed")
        else:
            states[o] = s["open"]
    mr = Meaning(tuple(moves), tuple(untouched), states)
    if not problems and mr.is_empty:
        problems.append("the answer has no moves")
    return mr, problems, repairs


def from_goal(scene: Scene) -> Meaning:
    """The scene's formal goal as an MR: each `in` a move, each `state.open` a final
    state. The judge's key, read on purpose (`--from-goal`, the benchmark's reference
    plans); the LLM planner never calls this."""
    moves = tuple(Move(g.object, g.inside) for g in scene.goal if g.inside is not None)
    states = {g.object: bool(g.state["open"]) for g in scene.goal
              if g.state and "open" in g.state}
    return Meaning(moves, (), states)


def shortfalls(asked: Meaning, done: Meaning) -> list[tuple[str, str, Any, Any]]:
    """Where a plan (`done`, read off it by `of_plan`) does not do the MR it was compiled
    from (`asked`): (sentence, object, expected, got) for each object it leaves
    somewhere else than the last move of it says, each order it does not keep, each state it leaves otherwise, each
    untouched object it moves and each object it moves unasked.

    >>> asked = Meaning((Move("apple", "box"), Move("cup", "box", ("apple",))), ("pear",))
    >>> shortfalls(asked, Meaning((Move("apple", "box"), Move("cup", "box", ("apple",)))))
    []
    >>> [s[0] for s in shortfalls(asked, Meaning((Move("cup", "bowl"), Move("pear", "box"))))]
    ['the plan leaves apple where it is; the meaning puts it into box', 'the plan puts cup into bowl; the meaning puts it into box', 'the plan moves pear, which the meaning leaves untouched']
    """
    out: list[tuple[str, str, Any, Any]] = []
    dest = {m.object: m.destination for m in done.moves}
    after = {m.object: set(m.after) for m in done.moves}
    final = {m.object: m for m in asked.moves}  # an object moved twice ends where the last move puts it
    for m in final.values():
        got = dest.get(m.object)
        if got != m.destination:
            where = f"puts {m.object} into {got}" if got else f"leaves {m.object} where it is"
            out.append((f"the plan {where}; the meaning puts it into {m.destination}", m.object, m.destination, got))
            continue
        for a in m.after:
            if a in dest and a not in after.get(m.object, ()):
                out.append((f"the plan does not put {a} in before {m.object}", m.object, a, None))
    asked_moved = {m.object for m in asked.moves}
    for o, d in dest.items():
        if o in asked.untouched:
            out.append((f"the plan moves {o}, which the meaning leaves untouched", o, None, d))
        elif o not in asked_moved:
            out.append((f"the plan moves {o} into {d}, which the meaning does not move", o, None, d))
    for o, v in asked.states.items():
        if done.states.get(o) != v:
            out.append((f"the plan leaves {o} {'open' if done.states.get(o) else 'closed'}; the meaning "
                        f"leaves it {'open' if v else 'closed'}", o, v, done.states.get(o)))
    return out


def of_plan(plan) -> Meaning:
    """What a task list does, as an MR, read off the roll-forward (`osdag.core.rollforward`,
    the world model the dispatcher runs): each moved object's final place (where the
    world has it at the end, inside something), in the order its dependencies force (an
    object's `after` lists those whose final place its own final place waits on,
    transitively), and the open/closed state each object with one ends in. Tasks the
    roll-forward could not run count in id order after those it ran (their problem is
    the dry run's to name). Used to check tasks-mode answers against the instruction, and
    by the judge."""
    from osdag.core.rollforward import roll_forward
    from osdag.core.world import World, effect_of, has_effect

    robots = set(plan.scene.robot_ids)
    by = {t.id: t for t in plan.tasks}
    try:
        rf = roll_forward(plan)
        ran, world = rf.order, rf.world
    except Exception:  # noqa: BLE001 - a plan the validator refuses: read the list as written
        ran, world = [], None
    ran_set = set(ran)
    order = list(ran) + sorted(t for t in by if t not in ran_set)
    last: dict[str, int] = {}
    for tid in order:
        t = by[tid]
        if has_effect(plan.scene, t, "release") and t.destination and t.destination not in robots:
            last[t.object] = tid
    if world is not None and not (set(by) - ran_set):  # it all ran: the world says where things are
        last = {o: tid for o, tid in last.items()
                if world.where.get(o, ("", None))[0] == "in" and world.where[o][1] == by[tid].destination}
    # which last tasks each task follows, transitively: a bit per object's last task, one
    # pass in dependency order with an explicit stack (a model's answer may chain 10,000
    # tasks: no recursion, and no set of every ancestor of every task)
    bit = {tid: 1 << k for k, tid in enumerate(last.values())}
    mask: dict[int, int] = {}

    def follows(tid: int) -> int:
        stack = [(tid, False)]
        while stack:
            t, ready = stack.pop()
            if ready:
                m = 0
                for d in by[t].dependencies if t in by else ():
                    if d in by:
                        m |= bit.get(d, 0) | mask.get(d, 0)
                mask[t] = m
            elif t not in mask:
                mask[t] = 0  # visiting (a cycle stops here; it is the validator's business)
                stack.append((t, True))
                stack.extend((d, False) for d in (by[t].dependencies if t in by else ())
                             if d in by and d not in mask)
        return mask[tid]

    objs = list(last)
    moves = []
    for k, (o, tid) in enumerate(last.items()):
        a, after = follows(tid) & ~(1 << k), []
        while a:  # the objects whose bits are set, in the order of `last`
            low = a & -a
            after.append(objs[low.bit_length() - 1])
            a ^= low
        moves.append(Move(o, by[tid].destination, tuple(after)))
    end = world if world is not None and not (set(by) - ran_set) else None
    if end is None:  # roll the states along the list as written
        end = World.initial(plan.scene)
        for tid in order:
            t = by[tid]
            e = effect_of(plan.scene, t)
            if e in ("open", "close") and t.object in end.where:  # (an unknown one: the validator names it)
                end.apply((e,), t.robot, t)
    states = {o: bool(st["open"]) for o, st in end.state.items() if "open" in st}
    return Meaning(tuple(moves), (), states)
