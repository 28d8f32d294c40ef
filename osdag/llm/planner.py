"""The planning loop: read, ask, check, ask again with the problems named, keep a valid plan.

The planner sees the instruction and the scene, never the scene's `goal` (stripped at
`make_plan`'s entry: nothing below can read it). In goals mode there are three ways to
get the meaning representation (MR, `osdag.llm.meaning`) that the compiler turns into
tasks:

* `read` (the default): the instruction reader (`osdag.llm.instruction`) settles what
  the words say; a model answers only what they leave open (`osdag.llm.ask`: which
  objects "the fruit" means, where a thing goes when no place is named);
* `ask`: no reader; a chooser (the model, or a control) answers, for every object in
  turn, where it goes or that it stays (an ablation, and the controls' way);
* `json`: the model writes the whole MR as one JSON answer (`{"moves": [...]}`,
  constrained by the scene's answer schema), as external backends do.

`--mode tasks` (the paper's way) asks for the whole task list instead.

    answer ──parse (JSON only)──▶ MR / tasks ──compile / repair──▶ V(plan) ──▶ dry run ──▶ instruction checks

Any failure becomes a list of sentences; the next request carries them
(`prompt.feedback`), and, in goals mode, constraints refined from them (an object the
instruction names must move, one it excepts may not, a wrong place is not offered
again, an order it states is kept), up to `attempts`. What the reading settles about
order and final states is repaired deterministically when an answer leaves it out;
each repair is listed in provenance. After the last attempt, a plan that still fails
the instruction checks is refused, its problems named.

The model's text is only ever parsed as JSON; it is never executed or evaluated.

`repair=True` (tasks mode) adds the dependencies a task list implies but forgot (a place
on the pick of its object, a receiver's pick on the handoff, a place into an opened
container on the open, a close on the places listed before it into what it closes, a
robot's next pick on its previous release; dangling and self dependencies dropped).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field, replace
from datetime import datetime, timezone
from typing import Any, Callable

from osdag.model import Plan, Scene, Task
from osdag.llm.answerer import CHECKS, Answerer
from osdag.llm.backends import Backend
from osdag.llm.compile import compile_meaning
from osdag.llm.instruction import Reading, read
from osdag.llm.reading import Finding
from osdag.llm.meaning import Meaning, Move, explain, of_plan, parse, shape_problems, shortfalls
from osdag.llm.prompt import Prompt, build_prompt, feedback, token_count
from osdag.llm.read_plan import _ask_user_first, _read_plan
from osdag.llm.tasks import MAX_TASKS_PER_THING, _order_deps, repair_tasks, tasks_from_data  # noqa: F401  (re-exported)
from osdag.llm.schema import answer_schema, to_gbnf
from osdag.llm.structured import schema_problems


@dataclass
class Attempt:
    answer: str
    problems: list[str]
    seconds: float
    failed_checks: list[str] = field(default_factory=list)
    #: the instruction checks' findings, typed (`osdag.llm.reading.Finding`)
    findings: list = field(default_factory=list)


@dataclass
class PlanResult:
    plan: Plan | None
    attempts: list[Attempt] = field(default_factory=list)
    prompt: Prompt | None = None
    reasoning_seconds: float = 0.0
    repairs: list[str] = field(default_factory=list)
    makespan: float | None = None
    meaning: Meaning | None = None
    reading: Reading | None = None
    asked: list = field(default_factory=list)
    method: str = "read"
    #: the questions the planner asked the user instead of planning (`NeedsAnswer`)
    questions: list | None = None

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
    except (RecursionError, ValueError):  # nested past Python's limit, or a 5,000-digit number
        return None, "the answer nests too deeply or holds a number too long to read"
    if not isinstance(data, dict):
        return None, "the answer must be a JSON object"
    from osdag.files.document import depth_exceeds
    from osdag.files.limits import MAX_DEPTH

    if depth_exceeds(data, MAX_DEPTH):  # later checks and the prompt would recurse into it
        return None, f"the answer nests lists and objects more than {MAX_DEPTH} levels deep"
    return data, None


# -- tasks mode -----------------------------------------------------------------------


# -- checks ---------------------------------------------------------------------------


# -- checks ---------------------------------------------------------------------------


def check_plan(plan: Plan, reading: Reading | None, meaning: Meaning | None = None,
               checks=CHECKS, findings: list | None = None) -> tuple[list[str], list[str], Any]:
    """(problems, failed check names, dry-run schedule) for a candidate plan: the
    validator's problems, tasks that never run in the dry run, then the instruction
    checks on what the plan does (`meaning`, else read off its tasks); a plan compiled
    from `meaning` is read back (`of_plan`, the roll-forward) and must do it (check
    "meaning": where each object ends, the order, the states)."""
    from osdag.run.sim import simulate
    from osdag.core.validate import validate

    problems = [_sentence(p) for p in validate(plan)]
    if problems:
        return problems, [], None
    sched = simulate(plan, "online")
    for b in sched.blocked:
        problems.append(f"task {b['id']} never runs in the dry run: {b['reason']}")
    failed: list[str] = []
    if meaning is not None:  # the compiled plan does what the MR says (`of_plan`: the roll-forward)
        for text, obj, want, got in shortfalls(meaning, of_plan(plan)):
            problems.append(text)
            failed.append("meaning")
            if findings is not None:
                findings.append(Finding("meaning", text, obj, want, got))
    if reading is not None and checks:
        m = meaning if meaning is not None else of_plan(plan)
        for f in reading.check(m, checks=checks):
            problems.append(f.text)
            failed.append(f.check)
            if findings is not None:
                findings.append(f)
    return problems, failed, sched


def _sentence(p) -> str:
    task = f"task {p.task}: " if p.task is not None else ""
    return task + p.message


def _touched(tasks: list[Task]) -> set[str]:
    return {t.object for t in tasks} | {t.destination for t in tasks if t.destination}


def without_goal(scene: Scene) -> Scene:
    """The scene as the planner sees it: everything but its `goal` (the judge's key)."""
    return replace(scene, goal=())


# -- the loop -------------------------------------------------------------------------


def make_plan(instruction: str, scene: Scene, answerer: "Answerer | Backend | None" = None, *,
              name: str | None = None, on_attempt: Callable[[int, Attempt], None] | None = None,
              answers: dict[str, list[str]] | None = None, **options) -> PlanResult:
    """Plan `instruction` in `scene` until a plan holds up or the answerer's attempts
    are used.

    `answerer` (`osdag.llm.answerer.Answerer`) says who answers what the words leave
    open and how; a backend (or None) with `options` is the keyword form of
    `Answerer.of(backend, mode=..., method=..., attempts=..., chooser=..., checks=...,
    repair=..., grounded=..., flat=..., constrained=..., refine=...)`. `answers`: the
    user's answers to earlier questions (question text or phrase → ids); `name`: the
    plan's; `on_attempt(n, attempt)` is told of each attempt.

    Raises `osdag.errors.NeedsAnswer` (read, json and tasks methods) when a phrase of the
    instruction cannot be resolved to the scene — ambiguous, missing, a count without
    which, nothing to do — and nothing is planned.

    Raises `LLMError` when the backend cannot be asked at all (server down, timeout,
    unknown model); returns a `PlanResult` whose `plan` is None when every answer was
    rejected (its `attempts` say why)."""
    if not isinstance(answerer, Answerer):
        answerer = Answerer.of(answerer, **options)
    elif options:
        raise TypeError(f"make_plan: {', '.join(sorted(options))} belong to the Answerer given")
    a, backend = answerer, answerer.backend
    mode, method, checks, chooser = a.mode, a.method, a.checks, a.chooser
    given, scene = scene, without_goal(scene)  # the one place: nothing below sees a goal
    reading = read(instruction, scene) if checks or method == "read" else None
    name = name or _slug(scene.name + "-llm")
    if reading is not None and method not in ("read", "ask"):
        reading = _ask_user_first(reading, answers, backend, scene, ask_model=mode == "tasks")
    if method == "read":
        res = _read_plan(instruction, scene, backend, reading, chooser, a.attempts, checks, name, on_attempt,
                         answers)
    elif method == "ask":
        res = _ask_plan(instruction, scene, backend, reading, chooser, checks, name, on_attempt)
    else:
        res = _answer_loop(instruction, scene, backend, reading, mode=mode, attempts=a.attempts,
                           repair=a.repair, grounded=a.grounded, flat=a.flat, constrained=a.constrained,
                           refine=a.refine, checks=checks, name=name, on_attempt=on_attempt)
    if res.reading is None:
        res.reading = reading
    if res.plan is not None:
        prov = dict(res.plan.provenance)
        prov["checks"] = list(checks)
        if answers and "answers" not in prov:  # what the user said, as asked
            prov["answers"] = [{"question": k, "answer": [v] if isinstance(v, str) else list(v)}
                               for k, v in answers.items()]
        if res.meaning is not None:
            prov["meaning"] = explain(res.meaning)
        # the plan is for the scene the caller gave (its goal, if any, judges it)
        res.plan = Plan(res.plan.name, given, res.plan.tasks, instruction=instruction, provenance=prov)
    return res


def _provenance(backend, mode: str, method: str, n: int, seconds: float, repairs, **extra) -> dict:
    prov = {
        "backend": backend.name if backend is not None else "none",
        "model": backend.model if backend is not None else "none",
        "mode": mode,
        "method": method,
        "created": datetime.now(timezone.utc).replace(microsecond=0).isoformat().replace("+00:00", "Z"),
        "attempts": n,
        "reasoning_seconds": round(seconds, 3),
    }
    prov.update(extra)
    prov["repairs"] = list(repairs)
    if backend is not None and getattr(backend, "model_sha256", None):  # the file actually loaded
        prov["model_sha256"] = backend.model_sha256
    if backend is not None and backend.temperature:
        prov["temperature"] = backend.temperature
        prov["seed"] = backend.seed
    return prov


def _finish(res: PlanResult, mr: Meaning, scene: Scene, reading, checks, name, answer: str,
            seconds: float, n: int, on_attempt, extra_problems=()) -> tuple[Plan | None, Any]:
    """Compile `mr`, check the plan; record the attempt. (plan, schedule) when it holds."""
    c = compile_meaning(mr, scene)
    problems, failed, sched, plan = list(extra_problems) + list(c.problems), [], None, None
    findings: list = []
    if not problems:
        plan = Plan(name, scene, tuple(c.tasks))
        problems, failed, sched = check_plan(plan, reading, mr, checks, findings)
    att = Attempt(answer, problems, seconds, failed, findings)
    res.attempts.append(att)
    res.repairs += [r for r in c.repairs if r not in res.repairs]
    if on_attempt:
        on_attempt(n, att)
    return (plan, sched) if not problems else (None, None)


def _ask_plan(instruction, scene, backend, reading, chooser, checks, name, on_attempt):
    """For every object in turn, the chooser says where it goes (or that it stays)."""
    from osdag.llm.ask import STAY, ModelChooser, WhereItem
    from osdag.llm.ground import Grounding

    g = Grounding(scene)
    ch = chooser if chooser is not None else ModelChooser(backend)
    res = PlanResult(None, method="ask")
    s0 = ch.seconds
    done: list[tuple[str, str]] = []
    for o in g.movables:
        opts = [STAY] + [h for h in g.holders if h != o]
        done.append((o, ch.where(WhereItem(instruction, scene, o, opts, list(done)))))
    secs = ch.seconds - s0
    res.reasoning_seconds = secs
    mr = Meaning(tuple(Move(o, d) for o, d in done if d != STAY))
    res.meaning = mr
    plan, sched = _finish(res, mr, scene, reading, checks, name, json.dumps(mr.to_data()), secs, 1,
                          on_attempt, () if not mr.is_empty else ["the answer has no moves"])
    res.asked = list(ch.log)
    if plan is not None:
        res.makespan = sched.makespan
        be = backend if getattr(ch, "name", "") == "model" else None
        prov = _provenance(be, "goals", "ask", 1, secs, res.repairs, chooser=ch.name)
        res.plan = Plan(name, scene, plan.tasks, provenance=prov)
    return res


def _answer_loop(instruction, scene, backend, reading, *, mode, attempts, repair, grounded, flat,
                 constrained, refine, checks, name, on_attempt) -> PlanResult:
    """The model writes the whole answer (an MR, or the task list); checked, asked again."""
    # tasks mode: what the reader settled goes in as a hint and as constraints (tasks
    # only about the objects it names, each put only where it says, every one covered)
    hint, only, dest_of, hands = None, None, None, None
    if mode == "goals" and reading is not None and reading.settled and reading.moved and grounded:
        # goals mode: the answer is about the objects the words say to move (a small
        # model offered every movable thing moves the bowls too)
        only = sorted(reading.moved)
    if mode == "tasks" and reading is not None and reading.settled and reading.moved and grounded:
        from osdag.llm.ground import Grounding
        from osdag.llm.schema import hands_spec

        g = Grounding(scene)
        hint = explain(reading.meaning())
        places = set(reading.places.values())
        only = sorted(set(reading.moved) | {o for o in g.openable if o in places or o in reading.states})
        dest_of = {o: [p] for o, p in reading.places.items()}
        hands = hands_spec(scene, reading.places, reading.order, reading.states)
    prompt = build_prompt(instruction, scene, mode, grounded=grounded, flat=flat, hint=hint)
    res = PlanResult(None, prompt=prompt, method="json" if mode == "goals" else "tasks")
    extra = None
    p_tokens = c_tokens = 0
    must: set[str] = set()
    forbid: set[tuple[str, str]] = set()
    order: set[tuple[str, str]] = set()
    for n in range(1, attempts + 1):
        schema = answer_schema(scene, mode, grounded=grounded, flat=flat,
                               must=sorted(must), forbid=sorted(forbid),
                               order=sorted(order), only=only, dest_of=dest_of,
                               hands=hands) if constrained else None
        grammar = to_gbnf(schema) if schema is not None else None
        reply = backend.complete(prompt.messages(extra), schema, grammar, key=prompt.sha256)
        res.reasoning_seconds += reply.seconds
        p_tokens += reply.prompt_tokens if reply.prompt_tokens is not None else token_count(
            "".join(m["content"] for m in prompt.messages(extra)))
        c_tokens += reply.completion_tokens if reply.completion_tokens is not None else token_count(reply.text)
        findings: list = []
        if reply.error:
            problems, failed, plan, repairs, sched, mr = [reply.error], [], None, [], None, None
        else:
            problems, failed, plan, repairs, sched, mr = _judge(
                reply.text, reading, scene, mode, repair, flat, name, checks, schema, findings)
        att = Attempt(reply.text, problems, reply.seconds, failed, findings)
        res.attempts.append(att)
        if on_attempt:
            on_attempt(n, att)
        if not problems and plan is not None:
            res.repairs = repairs
            res.makespan = sched.makespan if sched is not None else None
            res.meaning = mr
            prov = _provenance(backend, mode, res.method, n, res.reasoning_seconds, repairs,
                               prompt_sha256=prompt.sha256, prompt_tokens=p_tokens,
                               completion_tokens=c_tokens)
            if schema is not None and getattr(backend, "structured_output", None):
                prov["structured_output"] = backend.structured_output  # how the server was asked
            if not grounded:
                prov["grounded"] = False
            if flat:
                prov["flat"] = True
            res.plan = Plan(plan.name, scene, plan.tasks, provenance=prov)
            return res
        extra = feedback(problems, reply.text, echo=(mode == "tasks"))
        if refine and mode == "goals" and reading is not None:
            m2, f2, o2 = _refinements(reading, reply.text, failed, scene)
            must |= m2
            forbid |= f2
            order |= o2
    return res


def _refinements(reading: Reading, text: str, failed: list[str], scene: Scene):
    """Constraints for the next goals answer, from the instruction checks that failed:
    named objects must move; excepted ones (and ones the instruction does not ask to
    move) are offered nowhere; a wrong place is not offered again; stated order kept."""
    from osdag.llm.ground import Grounding

    g = Grounding(scene)
    must: set[str] = set()
    forbid: set[tuple[str, str]] = set()
    order: set[tuple[str, str]] = set()
    if not failed:
        return must, forbid, order
    data, _ = parse_answer(text)
    dest = {}
    if data is not None and not shape_problems(data):
        dest = {m["object"]: m["destination"] for m in data["moves"]}
    if "named" in failed:
        must |= {o for o in reading.moved if o not in dest and o in g.movables}
    stay = set(reading.untouched) if "negated" in failed else set()
    if "extra" in failed:
        stay |= {o for o in dest if o not in reading.moved}
    for o in stay:
        forbid |= {(o, h) for h in g.holders if h != o}
    if "place" in failed:
        forbid |= {(o, d) for o, d in dest.items() if o in reading.places and reading.places[o] != d}
    if "order" in failed:
        order |= set(reading.order)
    return must, forbid, order


def _judge(text, reading, scene, mode, repair, flat, name, checks, schema=None, findings=None):
    """(problems, failed checks, plan or None, repairs, schedule or None, MR or None);
    the typed findings of the plan's checks go into `findings` when given.

    An answer the full answer `schema` does not allow (once repaired) is rejected,
    whatever the backend enforced (`structured.schema_problems`); checked last, so that a
    problem the plan checks explain (a robot as a destination, an unreachable object)
    is said their way."""
    data, why = parse_answer(text)
    if why:
        return [why], [], None, [], None, None
    repairs: list[str] = []
    mr = None
    if mode == "goals":
        mr, problems, repairs = parse(data, scene)
        if problems:
            return problems, [], None, repairs, None, None
        if repair and reading is not None:
            mr, more = _repair_meaning(mr, reading)
            repairs += more
        c = compile_meaning(mr, scene)
        repairs += c.repairs
        if c.problems:
            # the instruction checks still say what the answer gets wrong (and refine)
            found = reading.check(mr, checks=checks) if reading is not None and checks else []
            if findings is not None:
                findings += found
            return (c.problems + [x for _, x in found], [k for k, _ in found], None, repairs,
                    None, None)
        tasks = c.tasks
    else:
        tasks, problems = tasks_from_data(data, scene, flat=flat)
        if problems or not tasks:
            return problems or ["the answer has no tasks"], [], None, [], None, None
        if repair and not flat:  # a flat list is already a chain
            tasks, repairs = repair_tasks(tasks, scene)
            if reading is not None and reading.order:
                tasks, more = _order_deps(tasks, reading, scene)
                repairs += more
    plan = Plan(name, scene, tuple(tasks))
    problems, failed, sched = check_plan(plan, reading, mr if mode == "goals" else None, checks, findings)
    if not problems and schema is not None:  # what the checks above do not say
        problems = schema_problems(_repaired(mr, tasks, mode, flat), schema)
    return problems, failed, plan, repairs, sched, mr


def _repaired(mr: Meaning | None, tasks: list[Task], mode: str, flat: bool) -> dict:
    """The answer as the plan was made from it, after the repairs listed in provenance
    (a duplicate move or a dangling dependency dropped, implied dependencies added)."""
    if mode == "goals":
        return {"moves": [{"object": m.object, "destination": m.destination, "after": list(m.after)}
                          for m in mr.moves]}
    rows = []
    for t in tasks:
        row = {"id": t.id, "robot": t.robot, "action": t.action, "object": t.object,
               "destination": t.destination}
        if not flat:
            row["dependencies"] = list(t.dependencies)
        rows.append(row)
    return {"tasks": rows}


def _repair_meaning(mr: Meaning, reading: Reading) -> tuple[Meaning, list[str]]:
    """What the words settle about order and final states, added where the answer
    leaves it out (each addition a repair in provenance)."""
    notes = []
    moved = {m.object for m in mr.moves}
    before: dict[str, list[str]] = {}
    for a, b in reading.order:
        if a in moved and b in moved:
            before.setdefault(b, []).append(a)
    moves = []
    for m in mr.moves:
        add = [a for a in before.get(m.object, []) if a not in m.after]
        if add:
            notes.append(f"{m.object}: added \"after\" {', '.join(add)} (the instruction's order)")
            m = Move(m.object, m.destination, m.after + tuple(add), m.handoff, m.via)
        moves.append(m)
    states = dict(mr.states)
    for o, v in reading.states.items():
        if o not in states:
            states[o] = v
            notes.append(f"{o}: left {'open' if v else 'closed'} (the instruction says so)")
    return Meaning(tuple(moves), mr.untouched, states), notes


def _slug(s: str) -> str:
    s = re.sub(r"[^a-z0-9]+", "-", s.lower()).strip("-")
    return s or "plan"
