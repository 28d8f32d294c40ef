"""The tasks decoder's view of a task list as it is written (`x-hands`): what may come next.

The choice decoder (`osdag.llm.decode`) asks `Hands` which tasks are feasible where the
list stands — a full hand only puts down, an empty one only picks what it reaches or
was handed, opens what something must go into, closes once everything is in — so that
every task it lets the model write can run. Who holds what, where each object is and
what is open are the core's world (`osdag.core.world.World`, rebuilt from the scene's
facts in the spec, each written task's effects applied to it); `Hands` adds only what
the list must do (each object's place, the order, what to close at the end) and the
list as written so far.
"""

from __future__ import annotations

from typing import Any

from osdag.core.world import World
from osdag.model import Task


class Hands:
    """A tasks answer kept feasible step by step (`x-hands` on the array): a robot with
    a full hand only puts down (a place where it reaches the object's place, else a
    handoff), an empty one only picks what it reaches (or was handed), or opens /
    closes; nothing goes into a closed place; a container is carried only once what
    goes into it is in; an object waits for the ones the instruction puts first; the
    list ends once every object is placed, every hand is empty and what must be closed
    is closed."""

    def __init__(self, spec: dict):
        self.grasp = set(spec.get("grasp", ()))
        self.place = set(spec.get("place", ()))
        self.handoff = set(spec.get("handoff", ()))
        self.opens = set(spec.get("open", ()))
        self.closes = set(spec.get("close", ()))
        self.place_of = dict(spec.get("place_of", {}))
        self.reach = {r: set(v) for r, v in spec.get("reach", {}).items()}
        self.order = [tuple(p) for p in spec.get("order", ())]
        self.close_at_end = set(spec.get("close_at_end", ()))
        self.world = World.from_facts(spec["world"])
        self.written: list[dict] = []  # the tasks of the list so far

    # -- what the world and the list say ------------------------------------------------

    def placed(self, o: str) -> bool:
        return self.world.where.get(o) == ("in", self.place_of.get(o))

    def closed(self, c: str) -> bool:
        return self.world.is_open(c) is False

    def handed_to(self, o: str) -> str | None:
        """The robot the last task on `o` handed it to (None: not lying at a handoff)."""
        for t in reversed(self.written):
            if t.get("object") == o:
                return t.get("destination") if t.get("action") in self.handoff else None
        return None

    def carried(self, o: str) -> set[str]:
        """The robots that have had `o` in their hand."""
        return {t.get("robot") for t in self.written if t.get("object") == o and t.get("action") in self.grasp}

    def pending(self) -> list[str]:
        return [o for o in self.place_of if not self.placed(o)]

    def can_grasp(self, r: str, o: str) -> bool:
        if self.placed(o) or o not in self.place_of or self.world.where.get(o, ("",))[0] == "held":
            return False
        to = self.handed_to(o)
        if to is not None:
            if to != r:
                return False
        elif o not in self.reach.get(r, ()):
            return False
        if self.closed(self.place_of[o]):
            return False
        if any(self.place_of.get(x) == o for x in self.pending()):  # what goes into it first
            return False
        return all(self.placed(a) for a, b in self.order if b == o)

    def needs_open(self, c: str) -> bool:
        return self.closed(c) and any(self.place_of[o] == c for o in self.pending())

    def _closed_now(self) -> list[str]:
        return [c for c, st in self.world.state.items() if st.get("open") is False]

    def closable(self, r: str) -> list[str]:
        return [c for c in self.close_at_end if not self.closed(c) and c in self.reach.get(r, ())
                and not any(self.place_of[o] == c for o in self.pending())]

    def can_act(self, r: str) -> bool:
        if self.world.holding.get(r) is not None:
            return True
        return (any(self.can_grasp(r, o) for o in self.pending())
                or any(self.needs_open(c) and c in self.reach.get(r, ()) for c in self._closed_now())
                or bool(self.closable(r)))

    def done(self) -> bool:
        return not self.pending() and all(v is None for v in self.world.holding.values()) and \
            all(self.closed(c) for c in self.close_at_end)

    def allowed(self, key: str, vals: dict, v: Any) -> bool:
        r, a, o = vals.get("robot"), vals.get("action"), vals.get("object")
        hold = self.world.holding
        if key == "robot":
            return v in hold and self.can_act(v)
        if key == "action":
            held = hold.get(r)
            if held is not None:  # put it in its place when in reach, else hand it on
                dest = self.place_of.get(held)
                near = dest is not None and dest in self.reach.get(r, ())
                if v in self.place:
                    return near and not self.closed(dest)
                return v in self.handoff and not near
            if v in self.grasp:
                return any(self.can_grasp(r, x) for x in self.pending())
            if v in self.opens:
                return any(self.needs_open(c) and c in self.reach.get(r, ()) for c in self._closed_now())
            if v in self.closes:
                return bool(self.closable(r))
            return False
        if key == "object":
            if a in self.place or a in self.handoff:
                return v == hold.get(r)
            if a in self.grasp:
                return self.can_grasp(r, v)
            if a in self.opens:
                return self.needs_open(v) and v in self.reach.get(r, ())
            if a in self.closes:
                return v in self.closable(r)
            return False
        if key == "destination":
            if a in self.handoff:  # never back to a robot that already carried it
                return v in hold and v != r and v not in self.carried(o)
            if a in self.place:
                return v == self.place_of.get(o)
        return True

    def apply(self, t: dict) -> None:
        """The world as task `t` (robot, action, object, destination) leaves it."""
        r, a, o, d = t.get("robot"), t.get("action"), t.get("object"), t.get("destination")
        effect = ("grasp",) if a in self.grasp else ("release",) if a in self.handoff or a in self.place \
            else ("open",) if a in self.opens else ("close",) if a in self.closes else ()
        task = Task(0, r, a, o, d)
        # a task the world could not run changes nothing (the decoder writes one only when
        # nothing here was allowed): a grasp wants an empty hand and a free object, a
        # release the object in the hand and a destination that is not inside it
        if effect == ("grasp",) and (r not in self.world.holding or self.world.unmet("hand_empty", r, task)
                                     or self.world.where.get(o, ("held",))[0] == "held"):
            effect = ()
        if effect == ("release",) and (r not in self.world.holding or self.world.unmet("holding_object", r, task)
                                       or (d not in self.world.holding and (d not in self.world.where
                                                                           or self.world.inside(d, o)))):
            effect = ()
        if effect in (("open",), ("close",)) and (r not in self.world.holding or o not in self.world.where):
            effect = ()
        if effect:
            self.world.apply(effect, r, task)
        self.written.append(dict(t))
