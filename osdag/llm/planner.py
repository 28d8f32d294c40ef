"""The planning loop: ask, check, ask again with the problems named, keep a valid plan.

    answer text ──parse (JSON only)──▶ data ──schema / fields──▶ tasks (or moves ──compile──▶ tasks)
        ──(optional deterministic repair)──▶ V(plan) ──▶ dry run: every task runs, the goal holds

Any failure becomes a list of sentences, and the next request carries the rejected
answer and those sentences (`prompt.feedback`), up to `attempts` requests. The checks
also name what the answer leaves out: objects the scene's goal needs or the instruction
names that no task/move touches.

The model's text is only ever parsed as JSON; it is never executed or evaluated.

`repair=True` adds the dependencies a task list implies but forgot (a place on the pick
of its object, a receiver's pick on the handoff, a place into an opened container on
the open, a robot's next pick on its previous release; dangling and self dependencies
dropped); every repair is listed in provenance, so nothing changes silently.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from datetime import datetime, timezone
from typing import Any, Callable

from ..model import Plan, Scene, Task
from .backends import Backend, LLMError
from .compile import compile_moves
from .prompt import Prompt, build_prompt, feedback, token_count
from .schema import answer_schema, to_gbnf


@dataclass
class Attempt:
    answer: str
    problems: list[str]
    seconds: float


@dataclass
class PlanResult:
    plan: Plan | None
    attempts: list[Attempt] = field(default_factory=list)
    prompt: Prompt | None = None
    reasoning_seconds: float = 0.0
    repairs: list[str] = field(default_factory=list)
    makespan: float | None = None

    @property
    def ok(self) -> bool:
        return self.plan is not None

    @property
    def problems(self) -> list[str]:
        return self.attempts[-1].problems if self.attempts else []


# -- parsing --------------------------------------------------------------------------

_FENCE = re.compile(r"```(?:json)?\s*(.*?)```", re.S)


def parse_answer(text: str) -> tuple[Any, str | None]:
    """(data, None), or (None, why not): the first JSON object in the text."""
    if not text or not text.strip():
        return None, "the answer was empty"
    s = text.strip()
    m = _FENCE.search(s)
    if m:
        s = m.group(1).strip()
    if not s.startswith("{"):
        i = s.find("{")
        if i < 0:
            return None, "the answer has no JSON object in it"
        s = s[i:]
    try:
        data, _end = json.JSONDecoder().raw_decode(s)
    except json.JSONDecodeError as e:
        return None, f"the answer is not valid JSON ({e.msg} at character {e.pos})"
    if not isinstance(data, dict):
        return None, "the answer must be a JSON object"
    return data, None


# -- tasks mode -----------------------------------------------------------------------


def tasks_from_data(data: dict, scene: Scene, *, flat: bool = False) -> tuple[list[Task], list[str]]:
    """The answer's `tasks` as Task values; problems for fields that are not usable."""
    items = data.get("tasks")
    if not isinstance(items, list) or not items:
        return [], ['the answer must be {"tasks": [...]} with at least one task']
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
    kind = {}
    for t in tasks:
        sk = scene.skills.get(t.action)
        eff = set(sk.effects) if sk else set()
        kind[t.id] = ("grasp" if "grasp" in eff else "release" if "release" in eff
                      else "open" if "open" in eff else "other")
    first_pick: dict[tuple[str, str], int] = {}
    for t in reversed(order):
        if kind[t.id] == "grasp" and isinstance(t.robot, str):
            first_pick[(t.robot, t.object)] = t.id
    last_pick: dict[tuple[str, str], int] = {}  # (robot, object) → pick id
    handed: dict[tuple[str, str], int] = {}  # (receiver, object) → handoff id
    last_release: dict[str, int] = {}  # robot → its last release
    opened: dict[str, int] = {}
    for t in order:
        r = t.robot if isinstance(t.robot, str) else None
        k = kind[t.id]
        if r is None:
            continue
        if k == "grasp":
            if (r, t.object) in handed:
                add(t, handed[(r, t.object)], f"the handoff of {t.object} to {r}")
            if r in last_release and by_id[last_release[r]].object != t.object:
                add(t, last_release[r], f"{r}'s hand must be empty first")
            last_pick[(r, t.object)] = t.id
        elif k == "release":
            if (r, t.object) in last_pick:
                add(t, last_pick[(r, t.object)], f"the pick of {t.object}")
            elif (r, t.object) in first_pick:  # listed after its place: still its pick
                add(t, first_pick[(r, t.object)], f"the pick of {t.object}")
            if t.destination in opened:
                add(t, opened[t.destination], f"{t.destination} must be open")
            if t.destination in robots:
                handed[(t.destination, t.object)] = t.id
            last_release[r] = t.id
        elif k == "open":
            opened[t.object] = t.id
    out = [Task(t.id, t.robot, t.action, t.object, t.destination,
                tuple(sorted(set(deps[t.id]))), t.duration) for t in tasks]
    return out, notes


# -- checks ---------------------------------------------------------------------------


def _mentions(instruction: str, scene: Scene) -> list[str]:
    return [o for o, _neg in _named(instruction, scene)]


#: words that start a negated stretch of a clause: what follows them, up to the end of
#: the clause, is not to be moved ("do not touch the cup", "everything except the cup")
_NEGATION = re.compile(
    r"\b(?:not|don\W?t|doesn\W?t|never|leave|leaving|except|excluding|without|"
    r"other than|apart from|but not)\b")
#: what ends a clause for the negation's scope: punctuation, or "then" / "but"
_CLAUSE_END = re.compile(r"[,.;:!?]|\bthen\b|\bbut\b")


def _named(instruction: str, scene: Scene) -> list[tuple[str, bool]]:
    """(object id, negated) for each scene object the instruction names, in scene
    order; negated when it is named only after a negation word in the same clause."""
    low = instruction.lower()
    clauses, start = [], 0
    for m in _CLAUSE_END.finditer(low):
        clauses.append(low[start:m.start()])
        start = m.end()
    clauses.append(low[start:])
    found: dict[str, bool] = {}
    for cl in clauses:
        neg = _NEGATION.search(cl)
        cut = neg.start() if neg else None
        for oid, at in _positions(cl, scene):
            negated = cut is not None and at >= _norm_pos(cl, cut)
            found[oid] = found.get(oid, True) and negated
    return [(o.id, found[o.id]) for o in scene.objects if o.id in found]


def _norm_pos(text: str, i: int) -> int:
    """The position in `_positions`' normalised text of character `i` of `text`."""
    return len(" " + re.sub(r"[^a-z0-9]+", " ", text[:i]))


def _positions(text: str, scene: Scene, ids=None) -> list[tuple[str, int]]:
    """(object id, where) for the objects named in `text` (lower case), by id or by the
    id's words ("red_cube" as "red cube"); `where` in the normalised text."""
    norm = " " + re.sub(r"[^a-z0-9]+", " ", text) + " "
    out = []
    for o in scene.objects:
        if ids is not None and o.id not in ids:
            continue
        words = " " + o.id.lower().replace("_", " ").replace("-", " ") + " "
        i = norm.find(words)
        if i < 0:
            i = norm.find(f" {o.id.lower()} ")
        if i >= 0:
            out.append((o.id, i))
    return out


def order_pairs(instruction: str, scene: Scene) -> list[tuple[str, str]]:
    """(a, b) pairs the instruction orders, following its clauses around "then": the
    movable objects named before a "then" come before those named after it, group by
    group ("A and B, then C" gives (A, C), (B, C); "A, then B, then C" gives (A, B),
    (B, C)). Without "then", "in that order" orders the objects as they are named.
    Objects in a negated stretch ("not the cup") are left out.

    >>> from osdag.model import Scene, SceneObject
    >>> s = Scene("s", (), tuple(SceneObject(i, k, (0.0, 0.0, 0.0)) for i, k in
    ...     [("box", "box"), ("apple", "apple"), ("cup", "cup"), ("banana", "banana")]), {})
    >>> order_pairs("Put the apple, then the banana, then the cup into the box.", s)
    [('apple', 'banana'), ('banana', 'cup')]
    >>> order_pairs("Put the cup and the banana into the box, then the apple.", s)
    [('cup', 'apple'), ('banana', 'apple')]
    """
    low = instruction.lower()
    has_then = re.search(r"\bthen\b", low) is not None
    if not has_then and not re.search(r"in (?:that|this|the given) order", low):
        return []
    from .ground import Grounding

    movable = set(Grounding(scene).movables)
    negated = {o for o, neg in _named(instruction, scene) if neg}
    ids = movable - negated
    if has_then:
        parts = re.split(r"\bthen\b", low)
    else:  # "A, B and C, in that order": each object its own group
        parts = [low]
    groups: list[list[str]] = []
    for part in parts:
        named = [o for o, _ in sorted(_positions(part, scene, ids), key=lambda x: x[1])]
        if not has_then:
            groups += [[o] for o in named]
        elif named:
            groups.append(named)
    pairs: list[tuple[str, str]] = []
    for before, after in zip(groups, groups[1:]):
        for b in after:
            for a in before:
                if a != b and (a, b) not in pairs:
                    pairs.append((a, b))
    return pairs


def _order_problems(plan: Plan, pairs, mode: str) -> list[str]:
    """Sentences for the ordered pairs whose places the plan does not order."""
    if not pairs:
        return []
    robots = set(plan.scene.robot_ids)
    by = plan.by_id
    last_place: dict[str, int] = {}
    for t in sorted(plan.tasks, key=lambda t: t.id):
        sk = plan.scene.skills.get(t.action)
        if sk and "release" in sk.effects and t.destination and t.destination not in robots:
            last_place[t.object] = t.id
    out = []
    for a, b in pairs:
        if a not in last_place or b not in last_place:
            continue
        seen, stack, found = set(), [last_place[b]], False
        while stack and not found:
            x = stack.pop()
            for d in by[x].dependencies if x in by else ():
                if d == last_place[a]:
                    found = True
                    break
                if d not in seen:
                    seen.add(d)
                    stack.append(d)
        if not found:
            if mode == "goals":
                out.append(f'the instruction puts {a} before {b}: the move of {b} needs "after": ["{a}"]')
            else:
                out.append(f"the instruction puts {a} before {b}: the place of {b} must depend on the place of {a}")
    return out


def check_plan(plan: Plan, instruction: str, touched: set[str], mode: str = "tasks") -> tuple[list[str], Any]:
    """Sentences for everything wrong with a candidate plan; and its dry-run schedule."""
    from ..sim import simulate
    from ..validate import validate

    problems = [_sentence(p) for p in validate(plan)]
    missing = _left_out(plan.scene, instruction, touched)
    if problems:
        return problems + missing, None
    sched = simulate(plan, "online")
    for b in sched.blocked:
        problems.append(f"task {b['id']} never runs in the dry run: {b['reason']}")
    problems += missing
    problems += _order_problems(plan, order_pairs(instruction, plan.scene), mode)
    return problems, sched


def _left_out(scene: Scene, instruction: str, touched: set) -> list[str]:
    """Sentences for the objects the instruction names that the answer does not touch."""
    missing = []
    for oid, negated in _named(instruction, scene):
        if negated:  # "do not touch the cup", "everything except the cup"
            continue
        if oid not in touched:
            missing.append(f"the answer leaves out {oid}, which the instruction names")
    return missing


def _sentence(p) -> str:
    task = f"task {p.task}: " if p.task is not None else ""
    return task + p.message


def _touched(tasks: list[Task]) -> set[str]:
    return {t.object for t in tasks} | {t.destination for t in tasks if t.destination}


# -- the loop -------------------------------------------------------------------------


def make_plan(
    instruction: str,
    scene: Scene,
    backend: Backend,
    *,
    mode: str = "goals",
    attempts: int = 3,
    repair: bool = True,
    grounded: bool = True,
    flat: bool = False,
    constrained: bool = True,
    refine: bool = True,
    name: str | None = None,
    on_attempt: Callable[[int, Attempt], None] | None = None,
) -> PlanResult:
    """Ask `backend` for a plan until one holds up or `attempts` are used.

    Raises `LLMError` when the backend cannot be asked at all (server down, timeout,
    unknown model); returns a `PlanResult` whose `plan` is None when every answer was
    rejected (its `attempts` say why)."""
    if attempts < 1:
        raise LLMError("attempts must be at least 1")
    given, scene = scene, without_goal(scene)  # the one place: nothing below sees a goal
    prompt = build_prompt(instruction, scene, mode, grounded=grounded, flat=flat)
    res = PlanResult(None, prompt=prompt)
    extra = None
    p_tokens = c_tokens = 0
    must: set[str] = set()
    forbid: set[tuple[str, str]] = set()
    order: set[tuple[str, str]] = set()
    for n in range(1, attempts + 1):
        # refined constraints: what earlier rejections showed (left-out objects must
        # move; a move the goal contradicts is not offered again)
        schema = answer_schema(scene, mode, grounded=grounded, flat=flat,
                               must=sorted(must), forbid=sorted(forbid),
                               order=sorted(order)) if constrained else None
        grammar = to_gbnf(schema) if schema is not None else None
        reply = backend.complete(prompt.messages(extra), schema, grammar, key=prompt.sha256)
        res.reasoning_seconds += reply.seconds
        p_tokens += reply.prompt_tokens if reply.prompt_tokens is not None else token_count(
            "".join(m["content"] for m in prompt.messages(extra)))
        c_tokens += reply.completion_tokens if reply.completion_tokens is not None else token_count(reply.text)
        if reply.error:
            problems, plan, repairs, sched = [reply.error], None, [], None
        else:
            problems, plan, repairs, sched = _judge(reply.text, instruction, scene, mode, repair, flat, name)
        att = Attempt(reply.text, problems, reply.seconds)
        res.attempts.append(att)
        if on_attempt:
            on_attempt(n, att)
        if not problems and plan is not None:
            res.repairs = repairs
            res.makespan = sched.makespan if sched is not None else None
            prov = {
                "backend": backend.name,
                "model": backend.model,
                "mode": mode,
                "created": datetime.now(timezone.utc).replace(microsecond=0).isoformat().replace("+00:00", "Z"),
                "attempts": n,
                "reasoning_seconds": round(res.reasoning_seconds, 3),
                "prompt_sha256": prompt.sha256,
                "prompt_tokens": p_tokens,
                "completion_tokens": c_tokens,
                "repairs": list(repairs),
            }
            if getattr(backend, "model_sha256", None):  # the file actually loaded
                prov["model_sha256"] = backend.model_sha256
            if not grounded:
                prov["grounded"] = False
            if flat:
                prov["flat"] = True
            if backend.temperature:
                prov["temperature"] = backend.temperature
                prov["seed"] = backend.seed
            # the plan is for the scene the caller gave (its goal, if any, judges it)
            res.plan = Plan(plan.name, given, plan.tasks, instruction=instruction, provenance=prov)
            return res
        extra = feedback(problems, reply.text, echo=(mode == "tasks"))
        if refine and mode == "goals":
            # (tasks mode: forcing the left-out objects into the list made the 270M
            # model loop until the token limit; the problems in words remain)
            must |= _refinements(problems, scene)
            for p in problems:
                m = re.match(r"the instruction puts (\S+) before (\S+):", p)
                if m:
                    order.add((m.group(1), m.group(2)))
    return res


def _refinements(problems: list[str], scene: Scene) -> set[str]:
    """From a rejected goals answer: the movable objects named as left out (a container
    the instruction names is never required to move: that could not be satisfied)."""
    from .ground import Grounding

    movable = set(Grounding(scene).movables)
    must = set()
    for p in problems:
        m = re.match(r"the answer leaves out (\S+?),", p)
        if m and m.group(1) in movable:
            must.add(m.group(1))
    return must


def without_goal(scene: Scene) -> Scene:
    """The scene as the planner sees it: everything but its `goal` (the judge's key)."""
    from dataclasses import replace

    return replace(scene, goal=())


def goals_shape_problems(data: Any) -> list[str]:
    """Sentences for a goals answer whose fields have the wrong JSON types (checked
    before anything uses them): `{"moves": [{"object": str, "destination": str,
    "after": [str, ...]}, ...]}` (`after` may be null or absent)."""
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


def _judge(text, instruction, scene, mode, repair, flat, name):
    """(problems, plan or None, repairs, schedule or None) for one answer."""
    data, why = parse_answer(text)
    if why:
        return [why], None, [], None
    repairs: list[str] = []
    if mode == "goals":
        shape = goals_shape_problems(data)
        if shape:
            return shape, None, [], None
        c = compile_moves(data, scene)
        repairs = list(c.repairs)
        if c.problems:
            moved = set()
            for m in data["moves"]:
                moved |= {m["object"], m["destination"]}
            return c.problems + _left_out(scene, instruction, moved), None, repairs, None
        tasks = c.tasks
        touched = _touched(tasks)
    else:
        tasks, problems = tasks_from_data(data, scene, flat=flat)
        if problems or not tasks:
            return problems or ["the answer has no tasks"], None, [], None
        if repair and not flat:  # a flat list is already a chain
            tasks, repairs = repair_tasks(tasks, scene)
        touched = _touched(tasks)
    plan = Plan(name or _slug(scene.name + "-llm"), scene, tuple(tasks), instruction=instruction)
    problems, sched = check_plan(plan, instruction, touched, mode)
    return problems, plan, repairs, sched


def _slug(s: str) -> str:
    s = re.sub(r"[^a-z0-9]+", "-", s.lower()).strip("-")
    return s or "plan"
