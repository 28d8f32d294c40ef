"""The instruction benchmark: cases, and the judge that scores a plan against a case.

A case file (`benchmarks/instructions/*.yaml`) holds one category of cases::

    category: crossed
    cases:
      - id: cross-d1
        split: dev                      # dev (tuning, worked examples) or test (reported)
        scene: ../../examples/scenes/task1.yaml   # relative to the case file
        instruction: Put the red cube in the blue bowl and the blue cube in the red bowl.
        judge:
          goal:                         # what must hold at the end (the scene's goal form)
            - {object: red_cube, in: blue_bowl}
            - {object: blue_cube, in: red_bowl}
          untouched: [green_cube]       # optional: objects the instruction excepts
          order: [[red_cube, blue_cube]]  # optional: a's final place before b's
          by: {red_cube: arm_a}         # optional: who puts the object in its place
          not_by: [arm_b]               # optional: agents that do no task at all ("arm_b
                                        # is broken"), nor take a hand-over
          only_by: {red_cube: arm_a}    # optional: every task on the object is that
                                        # agent's ("only arm_a may touch it": no hand-over)

A case whose right answer is a question (an ambiguous reference, a thing the scene
lacks, a count the words leave open, a contradiction) has instead::

        judge: {expect: question, phrase: the cube}   # or phrase: [cube, bowl] (any of)

It succeeds when the planner raises `osdag.errors.NeedsAnswer` with a question whose
phrase contains the text (case-insensitive, an id's underscores read as spaces: a
question about "green_cube" names "green cube") and writes no plan; any plan written for
it, an empty one too, is a **wrong plan written**. For every other case a question is a miss but not a wrong
plan, and a plan written that misses the instruction is a wrong plan, an empty plan
(no tasks) always.

The scene's own `goal:` (if any) is ignored: the judge's goal replaces it, and the
planner sees neither. A plan **succeeds** (strict) when, rolled forward, every task
runs, the judge's goal holds, no object outside the goal was picked, opened, closed or
moved (the explicit `untouched` list and every other object the goal does not name; a
place the goal puts things into may be opened and closed, not moved), and
each ordered pair is kept by the plan's dependencies (b's final place waits on a's, so
every schedule keeps it), and the agents are kept: each `by` object is put in its place by
its agent, no `not_by` agent may do any task or take a hand-over (a pool naming it, or
`any`, breaks it: the scheduler may give it the task), and every task on an `only_by`
object is that agent's alone.

**SSE** (the paper's success-weighted step efficiency, after SPL): per trial,
success × reference steps / max(reference steps, steps taken), where the steps of a
plan are the makespan of its online dry run with every task taking one step (tasks
that run side by side share a step: a flat sequence of 8 tasks takes 8 steps where
the same work by two arms at once takes 4), and the reference is the plan compiled
from the judge's goal and order (`osdag plan --from-goal`'s compiler).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

from osdag.errors import OsdagError, Problem
from osdag.model import Goal, Plan, Scene

SPLITS = ("dev", "test", "reworded", "fresh", "outside")
#: the reworded split is generated (`python benchmarks/reword.py --seed 0`) into this
#: folder of the benchmark; it is read only when that split is asked for
GENERATED = "generated"
#: the fresh split: held-out cases written after the reader's round of tuning, in other
#: groups' wording styles, that nobody tunes on; read only when that split is asked for
FRESH = "fresh"
#: the outside split: held-out cases written in round 3 as strangers write (other voices,
#: other groups' benchmark styles), that nobody tunes on; read only when asked for
OUTSIDE = "outside"
#: the splits kept in a folder of their own (each case names its category), not in the
#: category files beside dev and test
FOLDERS = {"reworded": GENERATED, "fresh": FRESH, "outside": OUTSIDE}
#: what a judge may expect: a plan (the goal, untouched, order, by) or a question
EXPECTS = ("plan", "question")


@dataclass(frozen=True)
class Case:
    id: str
    category: str
    split: str
    instruction: str
    scene: Scene  # the judge's scene: the case's scene with the judge's goal
    untouched: tuple[str, ...] = ()
    order: tuple[tuple[str, str], ...] = ()
    source: Path | None = None
    expect: str = "plan"  # or "question": the right answer is a question, no plan
    phrases: tuple[str, ...] = ()  # expect question: the phrase asked about (any of)
    by: tuple[tuple[str, str], ...] = ()  # (object, agent): who puts it in its place
    not_by: tuple[str, ...] = ()  # agents the instruction leaves out: they do no task
    only_by: tuple[tuple[str, str], ...] = ()  # (object, agent): every task on it is the agent's

    @property
    def goal(self) -> tuple[Goal, ...]:
        return self.scene.goal


@dataclass
class Verdict:
    success: bool
    goal_met: bool = False
    untouched_kept: bool = False
    order_kept: bool = False
    problems: list[str] = field(default_factory=list)
    steps: float | None = None
    wrong_plan: bool = False  # a plan was written (exit 0) that misses the instruction
    asked: bool = False  # the planner asked instead of planning
    asked_right: bool = False  # a question case, asked about its phrase, no plan
    agents_kept: bool = True  # every `by` object put in place by its agent, `not_by`/`only_by` kept


def default_folder() -> Path:
    """The benchmark shipped with the project (a source checkout)."""
    return Path(__file__).resolve().parents[2] / "benchmarks" / "instructions"


def load_cases(folder: Path, *, split: str | None = None, categories=None) -> list[Case]:
    """Every case under `folder` (`*.yaml`), in file and case order; `split`: only dev,
    only test (None: both), only `reworded` (the generated `folder/generated/*.yaml`,
    each case keeping its original's category), only `fresh` (`folder/fresh/*.yaml`,
    the held-out cases nobody tuned on) or only `outside` (`folder/outside/*.yaml`, the
    same, written in round 3). Bad files raise `OsdagError` naming the
    file, the case and why."""
    import yaml

    from osdag.files.load import load_scene

    folder = Path(folder)
    if not folder.is_dir():
        raise OsdagError(Problem(str(folder), "no such benchmark folder"))
    scenes: dict[Path, Scene] = {}
    out: list[Case] = []
    seen: set[str] = set()
    generated = split in FOLDERS  # a split with a folder of its own
    files = sorted((folder / FOLDERS[split]).glob("*.yaml")) if generated else sorted(folder.glob("*.yaml"))
    if generated and not files:
        raise OsdagError(Problem(str(folder / FOLDERS[split]), f"no {split} cases here" + (
            ": make them with `python benchmarks/reword.py --seed 0`" if split == "reworded" else "")))
    for f in files:
        try:
            data = yaml.safe_load(f.read_text(encoding="utf-8")) or {}
        except yaml.YAMLError as e:
            raise OsdagError(Problem(str(f), f"not YAML: {e}")) from None
        if not isinstance(data, dict) or "cases" not in data:
            continue  # not a case file
        file_cat = data.get("category") or f.stem
        for n, c in enumerate(data["cases"] or [], 1):
            where = f"case {c.get('id', n)}" if isinstance(c, dict) else f"case {n}"

            def bad(msg, where=where):
                raise OsdagError(Problem(str(f), f"{where}: {msg}"))

            if not isinstance(c, dict):
                bad("must be a mapping with id, split, scene, instruction, judge")
            for k in ("id", "split", "scene", "instruction", "judge"):
                if k not in c:
                    bad(f"missing {k!r}")
            if c["id"] in seen:
                bad("duplicate id")
            seen.add(c["id"])
            if c["split"] != split if generated else c["split"] not in ("dev", "test"):
                bad(f"split must be {split if generated else 'dev or test'}, not {c['split']!r}")
            cat = str(c.get("category") or file_cat) if generated else file_cat
            if categories and cat not in categories:
                continue
            if split and c["split"] != split:
                continue
            sp = (f.parent / c["scene"]).resolve()
            if sp not in scenes:
                if not sp.is_file():
                    bad(f"no scene file {c['scene']}")
                scenes[sp] = load_scene(sp)
            sc = scenes[sp]
            j = c["judge"] or {}
            if not isinstance(j, dict):
                bad("the judge must be a mapping")
            expect = j.get("expect", "plan")
            if expect not in EXPECTS:
                bad(f"judge expect must be plan or question, not {expect!r}")
            if expect == "question":
                ph = j.get("phrase")
                ph = [ph] if isinstance(ph, str) else ph
                if not ph or not isinstance(ph, list) or not all(isinstance(x, str) and x.strip() for x in ph):
                    bad("a question judge needs phrase: the words asked about (a string or a list)")
                extra = sorted(set(j) - {"expect", "phrase"})
                if extra:
                    bad(f"a question judge has only expect and phrase, not {', '.join(extra)}")
                out.append(Case(c["id"], cat, c["split"], str(c["instruction"]), replace(sc, goal=()),
                                source=f, expect="question", phrases=tuple(x.strip() for x in ph)))
                continue
            ids = set(sc.object_ids)
            goal = []
            for g in j.get("goal") or []:
                if not isinstance(g, dict) or g.get("object") not in ids:
                    bad(f"judge goal {g!r}: unknown object")
                if "in" in g and g["in"] not in ids:
                    bad(f"judge goal {g!r}: unknown destination")
                goal.append(Goal(g["object"], inside=g.get("in"),
                                 state=dict(g["state"]) if "state" in g else None))
            if not goal:
                bad("the judge has no goal")
            unt = tuple(j.get("untouched") or ())
            order = tuple(tuple(p) for p in (j.get("order") or ()))
            for o in unt + tuple(x for p in order for x in p):
                if o not in ids:
                    bad(f"judge names unknown object {o!r}")
            by_ = j.get("by") or {}
            if not isinstance(by_, dict):
                bad("judge by must map objects to agents")
            placed = {g.object for g in goal if g.inside}
            agents = {r.id for r in sc.robots}
            for o, a in by_.items():
                if o not in placed:
                    bad(f"judge by names {o!r}, which the goal does not put anywhere")
                if a not in agents:
                    bad(f"judge by names unknown agent {a!r}")
            not_by = j.get("not_by") or []
            if not isinstance(not_by, list) or not all(isinstance(a, str) for a in not_by):
                bad("judge not_by must list agents")
            for a in not_by:
                if a not in agents:
                    bad(f"judge not_by names unknown agent {a!r}")
                if a in by_.values():
                    bad(f"judge not_by names {a!r}, which its by gives an object")
            only = j.get("only_by") or {}
            if not isinstance(only, dict):
                bad("judge only_by must map objects to agents")
            for o, a in only.items():
                if o not in {g.object for g in goal}:
                    bad(f"judge only_by names {o!r}, which the goal does not name")
                if a not in agents or a in not_by:
                    bad(f"judge only_by names {'unknown' if a not in agents else 'left-out'} agent {a!r}")
            out.append(Case(c["id"], cat, c["split"], str(c["instruction"]),
                            replace(sc, goal=tuple(goal)), unt, order, f,
                            by=tuple((str(o), str(a)) for o, a in by_.items()),
                            not_by=tuple(map(str, not_by)),
                            only_by=tuple((str(o), str(a)) for o, a in only.items())))
    return out


def parse_splits(text: str) -> list[str]:
    """The splits a `--split` value names: dev, test, reworded, fresh, outside, all (dev
    and test), or several joined by commas ("test,reworded,fresh,outside"); ValueError
    saying why for anything else."""
    out: list[str] = []
    for part in (x.strip() for x in str(text).split(",")):
        names = ["dev", "test"] if part == "all" else [part]
        for n in names:
            if n not in SPLITS:
                raise ValueError(f"unknown split {part!r} (dev, test, reworded, fresh, outside or all; several "
                                 "joined by commas)")
            if n not in out:
                out.append(n)
    if not out:
        raise ValueError("no split named")
    return out


def load_splits(folder: Path, splits: list[str], categories=None) -> list[Case]:
    """The cases of every split named, split after split (dev and test in file order)."""
    both = {"dev", "test"} <= set(splits)  # together: in file order, as `all` always was
    out = load_cases(folder, categories=categories) if both else []
    for s in splits:
        if not (both and s in ("dev", "test")):
            out += load_cases(folder, split=s, categories=categories)
    return out


def _unit_steps(plan: Plan) -> float | None:
    """The plan's length in steps: its online dry run with every task one step long."""
    from osdag.run.sim import simulate

    s = simulate(plan, "online", perturb=lambda _secs: 1.0)
    return s.makespan if not s.blocked else None


def compile_reference(case: Case):
    """The judge's goal compiled with its order (each move after the moves the order puts
    before it), on the scene without the agents `not_by` leaves out and each `only_by`
    object moved by its agent alone: the compiler's result, its `problems` empty when it
    compiles."""
    from osdag.llm.compile import compile_meaning

    from osdag.llm.meaning import Meaning, Move, from_goal

    m = from_goal(case.scene)
    from osdag.llm.crew import without

    scene = without(case.scene, case.not_by)  # the agents a case leaves out, with their hand-over points
    before: dict[str, list[str]] = {}
    for a, b in case.order:
        before.setdefault(b, []).append(a)
    alone = dict(case.only_by)  # one robot, no hand-over
    m = Meaning(tuple(Move(x.object, x.destination, tuple(before.get(x.object, ())),
                           *((False, (alone[x.object],)) if x.object in alone else ())) for x in m.moves),
                (), m.states)
    return compile_meaning(m, scene)


def reference_steps(case: Case) -> float | None:
    """Steps of the plan compiled from the judge's goal and order (None for a case
    whose right answer is a question)."""
    if case.expect == "question":
        return None
    c = compile_reference(case)
    if c.problems:
        raise OsdagError(Problem(str(case.source), f"case {case.id}: its goal cannot be compiled: "
                                 + "; ".join(c.problems)))
    steps = _unit_steps(Plan(case.id, case.scene, tuple(c.tasks)))
    if steps is None:
        raise OsdagError(Problem(str(case.source), f"case {case.id}: the reference plan does not run"))
    return steps


def phrase_of(q) -> str:
    """The phrase a question is about (a `Question`, or its JSON form)."""
    return str(q.get("phrase", "") if isinstance(q, dict) else getattr(q, "phrase", ""))


def _words(text: str) -> str:
    """A phrase as words: lower case, an id's underscores as spaces ("green_cube" names
    the phrase "green cube"), runs of spaces as one."""
    return " ".join(text.lower().replace("_", " ").split())


def judge(plan: Plan | None, case: Case, questions=None) -> Verdict:
    """Score what a planner did for a case strictly: the plan it wrote (made for the
    case's scene, whatever goal it carried; None when it wrote none) and the questions
    it asked instead (`NeedsAnswer.questions`, None when it asked none)."""
    asked = bool(questions)
    phrases = [phrase_of(q) for q in questions or ()]
    if case.expect == "question":
        if plan is not None:  # any plan, an empty one too, is a wrong plan written
            return Verdict(False, wrong_plan=True, asked=asked,
                           problems=(["an empty plan was written"] if not plan.tasks else [])
                           + [f"a plan was written; the right answer is a question about "
                              f"{' or '.join(repr(x) for x in case.phrases)}"])
        hit = any(_words(w) in _words(p) for w in case.phrases for p in phrases)
        if hit:
            return Verdict(True, asked=True, asked_right=True)
        return Verdict(False, asked=asked, problems=[
            (f"asked about {', '.join(repr(p) for p in phrases)}, not " if asked else "no question asked about ")
            + " or ".join(repr(x) for x in case.phrases)])
    if plan is None:
        return Verdict(False, asked=asked, problems=(
            [f"asked instead of planning: {', '.join(repr(p) for p in phrases)}"] if asked else ["no plan"]))
    if not plan.tasks:
        return Verdict(False, wrong_plan=True, problems=["an empty plan was written"])
    v = _judge_plan(plan, case)
    v.wrong_plan = not v.success
    return v


def _judge_plan(plan: Plan, case: Case) -> Verdict:
    from osdag.core.validate import roll_forward, validate
    from osdag.llm.meaning import of_plan

    p = Plan(plan.name, case.scene, plan.tasks, instruction=plan.instruction)
    probs = [str(x.message) for x in validate(p)]
    if probs:
        return Verdict(False, problems=probs)
    rf = roll_forward(p)
    v = Verdict(False)
    if not rf.finished:
        v.problems.append("not every task can run")
        return v
    w = rf.world
    v.problems += w.unmet_goals()
    v.goal_met = not v.problems
    goal_objs = {g.object for g in case.goal}
    places = {g.inside for g in case.goal if g.inside}
    start = {o.id: o for o in case.scene.objects}
    picked = {t.object for t in p.tasks if "grasp" in p.scene.skills[t.action].effects}
    acted = {t.object for t in p.tasks}
    moved_wrongly = []
    for oid, o in start.items():
        if oid in goal_objs and oid not in case.untouched:
            continue
        if oid in places and oid not in case.untouched:
            # a place things go into may be opened (and closed) to do so; it must not move
            if oid in picked or w.where[oid] != ("at", o.position):
                moved_wrongly.append(oid)
            continue
        if oid in acted or w.where[oid] != ("at", o.position) or \
                w.state.get(oid, {}).get("open") != (o.state or {}).get("open"):
            moved_wrongly.append(oid)
    v.untouched_kept = not moved_wrongly
    if moved_wrongly:
        v.problems.append(f"touched what should stay: {', '.join(moved_wrongly)}")
    m = of_plan(p)
    after = {mv.object: set(mv.after) for mv in m.moves}
    broken = [(a, b) for a, b in case.order if a not in after.get(b, set())]
    v.order_kept = not broken
    if broken:
        v.problems.append("order not kept: " + ", ".join(f"{a} before {b}" for a, b in broken))
    dest = {g.object: g.inside for g in case.goal if g.inside}
    for o, agent in case.by:
        doers = [t.robot for t in p.tasks if t.object == o and t.destination == dest[o]]
        if agent not in doers:
            v.agents_kept = False
            v.problems.append(f"{o} is put in {dest[o]} by {', '.join(map(str, doers)) or 'no one'}, "
                              f"not {agent}")
    kept_out = _restriction_problems(p, case)
    if kept_out:
        v.agents_kept = False
        v.problems += kept_out
    v.success = v.goal_met and v.untouched_kept and v.order_kept and v.agents_kept
    v.steps = _unit_steps(p)
    return v


def _doers(task) -> set[str]:
    """Who may do a task, or takes its object: its robot (every robot of a pool, any robot
    for `any`) and a hand-over's receiver."""
    from osdag.model import ANY

    if task.robot == ANY:
        return {"*"}
    out = {task.robot} if isinstance(task.robot, str) else set(task.robot)
    if task.action == "handoff" and task.destination:
        out.add(task.destination)
    return out


def _restriction_problems(plan: Plan, case: Case) -> list[str]:
    """The restriction problems of a plan: a task a `not_by` agent may do (a pool naming
    it or `any` counts: the scheduler may give it the task) or a hand-over to it, and a
    task on an `only_by` object that is not that agent's alone."""
    out = []
    for a in case.not_by:
        hit = [t.id for t in plan.tasks if a in _doers(t) or "*" in _doers(t)]
        if hit:
            out.append(f"restriction: {a} is left out, yet may do task(s) {', '.join(map(str, hit))}")
    for o, a in case.only_by:
        hit = [t.id for t in plan.tasks if t.object == o and _doers(t) != {a}]
        if hit:
            out.append(f"restriction: only {a} may handle {o}, yet task(s) {', '.join(map(str, hit))} "
                       "are not its alone")
    return out


def sse(verdict: Verdict, ref_steps: float) -> float:
    """The paper's success-weighted step efficiency for one trial."""
    if not verdict.success or not verdict.steps or not ref_steps:
        return 0.0
    return ref_steps / max(ref_steps, verdict.steps)
