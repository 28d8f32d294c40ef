"""The tasks decoder's view of a task list as it is written (`x-hands`): who holds what.

The choice decoder (`osdag.llm.decode`) asks `Hands` which tasks are feasible where the
list stands — a full hand only puts down, an empty one only picks what it reaches or
was handed, opens what something must go into, closes once everything is in — so that
every task it lets the model write can run. (A copy of the world kept while decoding,
one of the two left in llm/: `tests/test_llm_world.py`.)
"""

from __future__ import annotations

from typing import Any


class Hands:
    """The symbolic state of a task list as it is written (`x-hands` on the array):
    who holds what, what was handed to whom, what is placed, what is open. It keeps a
    tasks answer feasible step by step: a robot with a full hand only puts down (a
    place where it reaches the object's place, else a handoff), an empty one only picks
    what it reaches (or was handed), or opens / closes; nothing goes into a closed
    place; a container is carried only once what goes into it is in; an object waits
    for the ones the instruction puts first; the list ends once every object is placed,
    every hand is empty and what must be closed is closed."""

    def __init__(self, spec: dict):
        self.grasp = set(spec.get("grasp", ()))
        self.place = set(spec.get("place", ()))
        self.handoff = set(spec.get("handoff", ()))
        self.opens = set(spec.get("open", ()))
        self.closes = set(spec.get("close", ()))
        self.place_of = dict(spec.get("place_of", {}))
        self.reach = {r: set(v) for r, v in spec.get("reach", {}).items()}
        self.order = [tuple(p) for p in spec.get("order", ())]
        self.closed = set(spec.get("closed", ()))
        self.close_at_end = set(spec.get("close_at_end", ()))
        self.hold = {r: None for r in spec.get("robots", ())}
        self.handed: dict[str, str] = {}
        self.carried: dict[str, set[str]] = {}
        self.placed: set[str] = set()

    def pending(self) -> list[str]:
        return [o for o in self.place_of if o not in self.placed]

    def _held(self, o: str) -> bool:
        return o in self.hold.values()

    def can_grasp(self, r: str, o: str) -> bool:
        if o in self.placed or self._held(o) or o not in self.place_of:
            return False
        if o in self.handed:
            if self.handed[o] != r:
                return False
        elif o not in self.reach.get(r, ()):
            return False
        if self.place_of[o] in self.closed:
            return False
        if any(self.place_of.get(x) == o for x in self.pending()):  # what goes into it first
            return False
        return all(a in self.placed for a, b in self.order if b == o)

    def needs_open(self, c: str) -> bool:
        return c in self.closed and any(self.place_of[o] == c for o in self.pending())

    def closable(self, r: str) -> list[str]:
        return [c for c in self.close_at_end if c not in self.closed and c in self.reach.get(r, ())
                and not any(self.place_of[o] == c for o in self.pending())]

    def can_act(self, r: str) -> bool:
        if self.hold.get(r) is not None:
            return True
        return (any(self.can_grasp(r, o) for o in self.pending())
                or any(self.needs_open(c) and c in self.reach.get(r, ()) for c in self.closed)
                or bool(self.closable(r)))

    def done(self) -> bool:
        return not self.pending() and all(v is None for v in self.hold.values()) and \
            not any(c not in self.closed for c in self.close_at_end)

    def allowed(self, key: str, vals: dict, v: Any) -> bool:
        r, a, o = vals.get("robot"), vals.get("action"), vals.get("object")
        if key == "robot":
            return v in self.hold and self.can_act(v)
        if key == "action":
            held = self.hold.get(r)
            if held is not None:  # put it in its place when in reach, else hand it on
                dest = self.place_of.get(held)
                near = dest is not None and dest in self.reach.get(r, ())
                if v in self.place:
                    return near and dest not in self.closed
                return v in self.handoff and not near
            if v in self.grasp:
                return any(self.can_grasp(r, x) for x in self.pending())
            if v in self.opens:
                return any(self.needs_open(c) and c in self.reach.get(r, ()) for c in self.closed)
            if v in self.closes:
                return bool(self.closable(r))
            return False
        if key == "object":
            if a in self.place or a in self.handoff:
                return v == self.hold.get(r)
            if a in self.grasp:
                return self.can_grasp(r, v)
            if a in self.opens:
                return self.needs_open(v) and v in self.reach.get(r, ())
            if a in self.closes:
                return v in self.closable(r)
            return False
        if key == "destination":
            if a in self.handoff:  # never back to a robot that already carried it
                return v in self.hold and v != r and v not in self.carried.get(o, ())
            if a in self.place:
                return v == self.place_of.get(o)
        return True

    def apply(self, t: dict) -> None:
        r, a, o, d = t.get("robot"), t.get("action"), t.get("object"), t.get("destination")
        if a in self.grasp:
            self.hold[r] = o
            self.handed.pop(o, None)
            self.carried.setdefault(o, set()).add(r)
        elif a in self.handoff:
            self.hold[r] = None
            self.handed[o] = d
        elif a in self.place:
            self.hold[r] = None
            self.placed.add(o)
        elif a in self.opens:
            self.closed.discard(o)
        elif a in self.closes:
            self.closed.add(o)
            self.close_at_end.discard(o)
