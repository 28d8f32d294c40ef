"""Answer schemas made from the scene: feasibility-constrained decoding.

What the model may answer is written as a JSON Schema generated from the scene, so a
backend that decodes under a schema (ollama's `format`, OpenAI's `response_format`,
llama.cpp's grammar) cannot even write an infeasible assignment:

* `--mode tasks`: `{"tasks": [...]}` whose items are `anyOf` one branch per robot and
  skill. In robot `arm_a`'s `pick` branch, `object` is an enum of the objects `arm_a`
  can get into its hand (reached directly, or handed to it along the reach graph); in
  its `place` branch `destination` is an enum of what it reaches; in its `handoff`
  branch, of the robots it can hand over to. A robot never names a skill it lacks.
* `--mode goals`: `{"moves": [{"object", "destination", "after"}]}` with enums of
  object ids (things that move; things they go into).

`to_gbnf(schema)` turns these schemas (a small subset of JSON Schema: objects with
fixed keys, arrays with bounds, enums, consts, integers, anyOf) into a llama.cpp GBNF
grammar that emits the keys in a fixed order and no free text.

>>> g = to_gbnf({"type": "object", "properties": {"a": {"enum": ["x", "y"]}}, "required": ["a"]})
>>> print(g.splitlines()[0])
root ::= "{" ws "\\"a\\"" ws ":" ws v0 ws "}"
"""

from __future__ import annotations

import json
from typing import Any

from osdag.core.world import scene_facts
from osdag.model import Scene
from osdag.llm.ground import Grounding

TASK_KEYS = ("id", "robot", "action", "object", "destination", "dependencies")


def _enum(values) -> dict[str, Any]:
    values = list(dict.fromkeys(values))
    return {"type": "string", "enum": values}


def _movable(g: Grounding, ids) -> list[str]:
    return [o for o in ids if o in g.movables] or list(ids)


def _task_branch(robot, action, objects, destinations, flat: bool, max_id: int) -> dict:
    props: dict[str, Any] = {
        "id": {"type": "integer", "minimum": 1, "maximum": max_id, "x-sequential-id": True},
        "robot": {"const": robot},
        "action": {"const": action},
        "object": _enum(objects),
        "destination": _enum(destinations) if destinations is not None else {"type": "null"},
    }
    if not flat:
        props["dependencies"] = {
            "type": "array",
            "items": {"type": "integer", "minimum": 1, "maximum": max_id},
            "maxItems": 8,
            "uniqueItems": True,
            "x-before-id": True,
        }
    return {
        "type": "object",
        "properties": props,
        "required": list(props),
        "additionalProperties": False,
    }


def tasks_schema(scene: Scene, *, grounded: bool = True, flat: bool = False,
                 must: list[str] | None = None, only: list[str] | None = None,
                 dest_of: dict[str, list[str]] | None = None, hands: dict | None = None) -> dict:
    """The `--mode tasks` answer schema: one branch per (robot, skill); with `must`
    (objects the instruction names, or a rejected answer left out), the list names
    each of them; with `only`, tasks are about those objects alone; with `dest_of`,
    an object is put only where it may go (a decoder annotation, `x-dest-of`)."""
    g = Grounding(scene)
    keep = set(only) if only else None
    n_obj = max(1, len(scene.objects))
    max_tasks = min(64, 4 * n_obj + 4)
    branches = []
    robot_ids = list(scene.robot_ids)
    for r in scene.robots:
        for action in r.skills:
            sk = scene.skills.get(action)
            if sk is None:
                continue
            if not grounded:
                objs = list(scene.object_ids)
                dests = (objs + robot_ids) if sk.needs_destination else None
            elif "grasp" in sk.effects:
                objs, dests = _movable(g, g.obtainable[r.id]), None
            elif sk.needs_destination and action == g.handoff_skill(r.id) and action != g.place_skill(r.id):
                objs, dests = _movable(g, g.obtainable[r.id]), list(g.handoff_edges[r.id])
            elif sk.needs_destination:
                objs = _movable(g, g.obtainable[r.id])
                reach = g.reach[r.id]
                dests = [o for o in reach if o in g.destinations] or list(reach)
            elif "open" in sk.effects or "close" in sk.effects:
                objs = [o for o in g.reach[r.id] if o in g.openable]
                dests = None
            else:
                objs = list(g.reach[r.id])
                dests = (list(g.reach[r.id]) + list(g.handoff_edges[r.id])) if sk.needs_destination else None
            if keep is not None:
                objs = [o for o in objs if o in keep]
            if not objs or (dests is not None and not dests):
                continue  # nothing this robot could do with this skill here
            branches.append(_task_branch(r.id, action, objs, dests, flat, max_tasks))
    item = branches[0] if len(branches) == 1 else {"anyOf": branches}
    arr: dict[str, Any] = {"type": "array", "items": item, "minItems": 1, "maxItems": max_tasks}
    if hands:
        arr["x-hands"] = hands
    if dest_of:
        arr["x-dest-of"] = {o: list(d) for o, d in sorted(dest_of.items())}
        arr["x-robots"] = list(robot_ids)
    if must:
        arr["x-must-cover"] = {"key": "object", "values": sorted(must)}
        arr["allOf"] = [{"contains": {"type": "object", "properties": {"object": {"const": o}},
                                      "required": ["object"]}} for o in sorted(must)]
    return {
        "type": "object",
        "properties": {"tasks": arr},
        "required": ["tasks"],
        "additionalProperties": False,
    }


def goals_schema(scene: Scene, *, grounded: bool = True, must: list[str] | None = None,
                 forbid: list[tuple[str, str]] | None = None,
                 order: list[tuple[str, str]] | None = None, only: list[str] | None = None) -> dict:
    """The `--mode goals` answer schema: `{"moves": [{"object", "destination", "after"}]}`.

    The choice decoder (embedded backend) also reads its `x-` annotations: it goes
    through every movable object in the order the model picks, letting the model send it
    to a destination or leave it (null, dropped from the answer); objects in `must`
    (named by an earlier rejection as left out) cannot be left, and `forbid` pairs are
    not offered again; an `order` pair (a, b) lists a before b, with a in b's `after`.
    With `only` (what the instruction reader found to move), moves are about those
    objects alone."""
    g = Grounding(scene)
    movables = list(g.movables) if grounded else list(scene.object_ids)
    if only:
        keep = set(only)
        movables = [o for o in movables if o in keep]
    dests = list(g.destinations) if grounded else list(scene.object_ids)
    n = len(movables)
    moves: dict[str, Any] = {}
    if must:  # standard JSON Schema for the same refinements, for backends taking schemas
        moves["allOf"] = [{"contains": {"type": "object", "properties": {"object": {"const": o}},
                                        "required": ["object"]}} for o in sorted(must)]
    item_not = None
    if forbid:
        item_not = {"anyOf": [{"type": "object", "properties": {"object": {"const": o}, "destination": {"const": d}},
                               "required": ["object", "destination"]} for o, d in sorted(forbid)]}
    out = {
        "type": "object",
        "properties": {
            "moves": {
                "type": "array",
                "minItems": 1,
                "maxItems": max(1, n),
                "x-distinct": "object",
                "x-cover-all": "object",
                "x-drop-null": "destination",
                "x-must": sorted(must or []),
                "x-forbid": sorted([list(p) for p in (forbid or [])]),
                "x-order": sorted([list(p) for p in (order or [])]),
                "items": {
                    "type": "object",
                    "properties": {
                        "object": _enum(movables),
                        "destination": dict(_enum(dests), **{"x-or-null": True, "x-not-sibling": "object"}),
                        "after": {"type": "array", "items": _enum(movables),
                                  "maxItems": max(0, n - 1), "uniqueItems": True,
                                  "x-exclude-sibling": "object", "x-from-earlier": "object"},
                    },
                    "required": ["object", "destination", "after"],
                    "additionalProperties": False,
                },
            }
        },
        "required": ["moves"],
        "additionalProperties": False,
    }
    out["properties"]["moves"].update(moves)
    if item_not:
        out["properties"]["moves"]["items"]["not"] = item_not
    return out


def hands_spec(scene: Scene, places: dict[str, str], order, states: dict[str, bool]) -> dict:
    """The `x-hands` annotation for a tasks answer that must carry each object of
    `places` to its place, in `order`, leaving openable things as `states` says (what
    is opened to put things in and `states` says nothing of is closed again)."""
    g = Grounding(scene)
    skills = {"grasp": set(), "place": set(), "handoff": set(), "open": set(), "close": set()}
    for r in scene.robots:
        for k, f in (("grasp", g.pick_skill), ("place", g.place_skill), ("handoff", g.handoff_skill),
                     ("open", g.open_skill), ("close", g.close_skill)):
            name = f(r.id)
            if name:
                skills[k].add(name)
    into = set(places.values())
    close_at_end = [o for o in g.openable
                    if states.get(o) is False or (states.get(o) is None and o in g.closed and o in into)]
    spec = {k: sorted(v) for k, v in skills.items()}
    spec.update({"place_of": dict(places), "reach": {r: list(v) for r, v in g.reach.items()},
                 "order": [list(p) for p in order], "close_at_end": close_at_end,
                 "world": scene_facts(scene)})  # σ itself: `Hands` makes a core World of it
    return spec


def answer_schema(scene: Scene, mode: str, *, grounded: bool = True, flat: bool = False,
                  must=None, forbid=None, order=None, only=None, dest_of=None, hands=None) -> dict:
    if mode == "tasks":
        return tasks_schema(scene, grounded=grounded, flat=flat, must=must, only=only,
                            dest_of=dest_of, hands=hands)
    if mode == "goals":
        return goals_schema(scene, grounded=grounded, must=must, forbid=forbid, order=order, only=only)
    raise ValueError(f"unknown mode {mode!r} (tasks or goals)")


# -- GBNF -----------------------------------------------------------------------------


def _lit(s: str) -> str:
    """A GBNF string literal for the exact text `s`."""
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


class _Gbnf:
    def __init__(self):
        self.rules: dict[str, str] = {}
        self._memo: dict[str, str] = {}

    def rule(self, body: str) -> str:
        if body in self._memo:
            return self._memo[body]
        name = f"v{len(self.rules)}"
        self.rules[name] = body
        self._memo[body] = name
        return name

    def value(self, s: dict) -> str:
        if "anyOf" in s or "oneOf" in s:
            alts = [self.value(b) for b in s.get("anyOf") or s.get("oneOf")]
            return self.rule(" | ".join(alts))
        if "const" in s:
            return self.rule(_lit(json.dumps(s["const"])))
        if "enum" in s:
            return self.rule(" | ".join(_lit(json.dumps(v)) for v in s["enum"]))
        t = s.get("type")
        if t == "object":
            props = s.get("properties", {})
            keys = [k for k in props if k in set(s.get("required", props))]
            parts = ['"{"', "ws"]
            for i, k in enumerate(keys):
                if i:
                    parts += ['","', "ws"]
                parts += [_lit(json.dumps(k)), "ws", '":"', "ws", self.value(props[k])]
            parts += ["ws", '"}"']
            return self.rule(" ".join(parts))
        if t == "array":
            item = self.value(s.get("items", {"type": "string"}))
            lo, hi = int(s.get("minItems", 0)), s.get("maxItems")
            more = f'("," ws {item})'
            if hi is None:
                rep = more + "*"
            else:
                rep = more + "{" + f"{max(0, lo - 1)},{max(0, int(hi) - 1)}" + "}"
            body = f"{item} {rep}" if lo >= 1 else f"({item} {rep})?"
            return self.rule(f'"[" ws {body} ws "]"')
        if t == "integer":
            return self.rule('"-"? [0-9] [0-9]{0,3}' if s.get("minimum", 0) < 0 else "[1-9] [0-9]{0,3} | \"0\"")
        if t == "null":
            return self.rule('"null"')
        if t == "boolean":
            return self.rule('"true" | "false"')
        if t == "number":
            return self.rule('"-"? [0-9]+ ("." [0-9]+)?')
        if t == "string":
            return self.rule(r'"\"" [a-zA-Z0-9_ .,:;()-]{0,80} "\""')
        raise ValueError(f"schema not supported by the GBNF writer: {s}")


def to_gbnf(schema: dict) -> str:
    """A llama.cpp GBNF grammar accepting exactly the JSON the schema describes
    (for the subset the answer schemas use; keys in the schema's order, compact)."""
    g = _Gbnf()
    top = g.value(schema)
    lines = [f"root ::= {g.rules.pop(top)}"]
    lines += [f"{k} ::= {v}" for k, v in g.rules.items()]
    lines.append('ws ::= " "?')
    return "\n".join(lines) + "\n"
