"""Evaluation: planners and controls over the instruction benchmark, and the paper's tables.

Every planner ("arm") plans every case of the benchmark (`osdag.llm.bench`) from its
instruction and its goal-free scene; the judge scores each plan strictly against the
case's separate key. Per category and overall: **SR** (strict success rate), **SSE**
(success-weighted step efficiency, as the paper defines it), **RT** (reasoning
seconds: time spent asking the model, all attempts), and the mean attempts.

Arms:

* `model` — the default planner: the instruction reader, the embedded model for what
  the words leave open, the instruction checks;
* `reader` — the reader alone, open questions unanswered (no model);
* `ask` — the model alone, asked per object where it goes, 3 worked examples from the
  dev pool chosen by similarity; `ask-0shot` the same without examples;
* `json` — the model writes the whole MR as one JSON answer (choice decoding under the
  scene's schema), checked and asked again with refined constraints;
* `tasks` — the paper's way: the model writes the whole task list, with the reading as
  a hint and a decoder that tracks hands, handoffs and drawers as it writes;
  `tasks-plain` the same with no reader (no hint, no state tracking, no checks);
* controls, asked the same per-object questions as `ask` and run through the same
  compiler, checks and judge: `random` (uniform, seeded per trial), `first` (always the
  first option) and `overlap` (no model: the option sharing the most words with the
  object's name; "stays" when the instruction does not name it).

`paper_tables(rows)` prints the paper's Table 1 and Table 2 (`data/table1.csv`,
`data/table2.csv`) beside ours for its five tasks (the benchmark's `paper-t1`..`paper-t5`
cases): SR, SSE, RT and MS (the dry-run makespan), and for Table 2 the same plans run
without online scheduling (a fixed per-robot order) and without the graph (one task at a
time, which the step count — SSE — and the makespan show).
"""

from __future__ import annotations

import csv
import re
import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from osdag.llm.bench import Case, judge, reference_steps, sse
from osdag.llm.planner import PlanResult, make_plan

DATA = Path(__file__).parent / "data"

ARMS = {
    "model": "reader + embedded model for open questions + checks",
    "reader": "instruction reader alone, no model",
    "ask": "model alone, per-object questions, 3 similar dev examples",
    "ask-0shot": "model alone, per-object questions, no examples",
    "json": "model writes the whole MR (one JSON), checks + regeneration",
    "tasks": "model writes the whole task list (the paper's way), reading as hint + state-tracking decoder",
    "tasks-plain": "model writes the whole task list, no reader (no hint, no checks)",
    "random": "control: uniform random per-object choice (seeded)",
    "first": "control: always the first option",
    "overlap": "control: no model, option sharing most words with the object",
}
CONTROLS = ("random", "first", "overlap")
DEFAULT_ARMS = ("model",) + CONTROLS


@dataclass
class Trial:
    case: str
    category: str
    arm: str
    trial: int
    success: bool
    sse: float
    rt: float
    attempts: int
    refused: bool
    problems: list[str]
    makespan: float | None = None
    ms_fixed: float | None = None
    ms_flat: float | None = None
    sse_flat: float = 0.0
    split: str = "test"
    expect: str = "plan"  # the case's judge: a plan, or a question
    wrong_plan: bool = False  # wrote a plan (exit 0) that misses the instruction; empty plans too
    asked: bool = False  # raised NeedsAnswer instead of planning
    asked_right: bool = False  # a question case: asked about its phrase, wrote nothing


@dataclass
class Row:
    arm: str
    category: str
    trials: list[Trial] = field(default_factory=list)
    split: str = "all"  # the split its trials come from (`split_rows`), "all" when mixed

    @property
    def n(self) -> int:
        return len(self.trials)

    @property
    def successes(self) -> int:
        return sum(t.success for t in self.trials)

    @property
    def sr(self) -> float:
        return self.successes / self.n if self.n else 0.0

    def as_dict(self) -> dict:
        rts = [t.rt for t in self.trials]
        f = lambda xs: round(statistics.fmean(xs), 3) if xs else None  # noqa: E731
        qs = [t for t in self.trials if t.expect == "question"]
        return {"arm": self.arm, "category": self.category, "split": self.split, "n": self.n,
                "successes": self.successes,
                "SR": round(self.sr, 3),
                # SSE weighs plans' steps: a question case has no plan to weigh
                "SSE": f([t.sse for t in self.trials if t.expect != "question"]),
                "RT_mean": f(rts), "RT_median": round(statistics.median(rts), 3) if rts else None,
                "RT_max": round(max(rts), 3) if rts else None,
                "attempts": f([t.attempts for t in self.trials]),
                "refused": sum(t.refused for t in self.trials),
                "wrong_plans": sum(t.wrong_plan for t in self.trials),
                "empty_plans": sum("an empty plan was written" in t.problems for t in self.trials),
                "asked": sum(t.asked for t in self.trials),
                "questions_n": len(qs), "questions_right": sum(t.asked_right for t in qs)}


def planner_for(arm: str, make_backend: Callable[[int], object],
                attempts: int = 3) -> Callable[[Case, int], PlanResult]:
    """The planning function of an arm: (case, trial) → PlanResult. `make_backend(trial)`
    gives the model backend (seeded for the trial); controls use none."""
    from osdag.llm.answerer import Answerer
    from osdag.llm.ask import FirstChooser, ModelChooser, OverlapChooser, RandomChooser

    def answerer(trial: int) -> Answerer:
        if arm == "model":
            return Answerer.model(make_backend(trial), attempts=attempts)
        if arm == "reader":
            return Answerer.reader()
        if arm in ("ask", "ask-0shot"):
            be = make_backend(trial)
            return Answerer.choosing(ModelChooser(be, shots=3 if arm == "ask" else 0), be, attempts=attempts)
        if arm == "json":
            return Answerer.json(make_backend(trial), attempts=attempts)
        if arm == "tasks":
            return Answerer.tasks(make_backend(trial), attempts=attempts)
        if arm == "tasks-plain":
            return Answerer.tasks(make_backend(trial), attempts=attempts, checks=())
        return Answerer.choosing({"random": lambda: RandomChooser(trial), "first": FirstChooser,
                                  "overlap": OverlapChooser}[arm]())

    def run(case: Case, trial: int) -> PlanResult:
        return make_plan(case.instruction, case.scene, answerer(trial), name=case.id)

    return run


def _asks(e: BaseException) -> bool:
    """Is this the planner asking (`osdag.errors.NeedsAnswer`: an `OsdagError` that
    carries `questions`), rather than failing?"""
    from osdag.errors import OsdagError

    return isinstance(e, OsdagError) and isinstance(getattr(e, "questions", None), list)


def attempt(plan: Callable[[Case, int], PlanResult], case: Case, trial: int):
    """(PlanResult or None, the questions asked or None): one planning of a case, a
    question caught as the planner's answer (nothing written)."""
    try:
        return plan(case, trial), None
    except Exception as e:  # noqa: BLE001 - only a question is an answer; anything else goes on up
        if not _asks(e):
            raise
        return None, list(e.questions)


def stochastic(arm: str) -> bool:
    return arm == "random"


#: the arms that use no model: with `evaluate(workers=N)` their trials run on N processes
NO_MODEL = ("reader",) + CONTROLS


def trial(plan: Callable[[Case, int], PlanResult], arm: str, c: Case, t: int, ref: float) -> Trial:
    """One trial: `arm`'s planner (`planner_for`) plans case `c` (trial `t`), the judge
    scores it; a successful plan's dry-run makespans (online, fixed, sequential).
    `ref`: the case's reference step count (`reference_steps`)."""
    from osdag.model import Plan
    from osdag.run.sim import simulate

    res, questions = attempt(plan, c, t)
    written = res.plan if res is not None else None
    v = judge(written, c, questions)
    refused = res is not None and written is None
    probs = v.problems + (res.problems if refused else [])
    if refused and c.expect == "plan" and not questions:
        probs = res.problems or v.problems  # the planner's own reasons say more
    tr = Trial(c.id, c.category, arm, t, v.success, sse(v, ref),
               res.reasoning_seconds if res else 0.0, len(res.attempts) if res else 0,
               written is None, probs[:4], split=c.split, expect=c.expect,
               wrong_plan=v.wrong_plan, asked=v.asked, asked_right=v.asked_right)
    if v.success and written is not None:
        p = Plan(c.id, c.scene, written.tasks)
        tr.makespan = simulate(p, "online").makespan
        tr.ms_fixed = simulate(p, "fixed").makespan
        tr.ms_flat = simulate(p, "sequential").makespan
        flat_steps = simulate(p, "sequential", perturb=lambda _s: 1.0).makespan
        tr.sse_flat = ref / max(ref, flat_steps)
    return tr


#: what a forked worker of `evaluate(workers=N)` reads: token → (planners, cases, refs)
_SHARED: dict[int, tuple] = {}


def trial_job(context: dict, row: dict) -> Trial:
    """A trial on a pool's worker (`osdag.sweep.backends`): the row names the arm, the
    case (its index) and the trial; the planners and cases were there when it forked."""
    planners, cases, refs = _SHARED[context["token"]]
    c = cases[row["case"]]
    return trial(planners[row["arm"]], row["arm"], c, row["trial"], refs[c.id])


def _pooled(items: list[tuple[str, int, int]], planners, cases, refs, workers: int) -> dict[int, Trial]:
    """The trials of `items` (arm, case index, trial) of the arms that use no model, on
    `workers` local processes (the sweep engine's pool): item number → its Trial. One
    that failed there is left out (it runs again here, where its error is raised)."""
    from osdag.sweep.backends import Pool

    rows = [{"row": k, "arm": arm, "case": i, "trial": t} for k, (arm, i, t) in enumerate(items)
            if arm in NO_MODEL]
    if not rows:
        return {}
    token = id(rows)
    _SHARED[token] = (planners, cases, refs)
    pool = Pool(workers)
    try:
        return {k: o["result"] for k, o in pool.map(trial_job, {"token": token}, rows) if "result" in o}
    finally:
        pool.close()
        _SHARED.pop(token, None)


def evaluate(cases: list[Case], arms: list[str], make_backend, *, trials: int = 1,
             progress: Callable[[str], None] | None = None, model_trials: int = 1,
             attempts: int = 3, workers: int = 1) -> list[Trial]:
    """Every arm on every case: `trials` seeds for the random control, `model_trials`
    for the model arms (1 when they decode greedily: the same answer every time).
    `workers` > 1: the trials of the arms that use no model (`NO_MODEL`) run on that
    many local processes first, through the sweep engine's pool (the same trials, the
    same order); the model arms' run here, on the one model."""
    refs = {c.id: reference_steps(c) for c in cases}
    planners = {arm: planner_for(arm, make_backend, attempts) for arm in arms}
    n_tr = {arm: trials if stochastic(arm) else (1 if arm in ("reader", "first", "overlap") else model_trials)
            for arm in arms}
    items = [(arm, i, t) for arm in arms for i in range(len(cases)) for t in range(n_tr[arm])]
    done = _pooled(items, planners, cases, refs, workers) if workers > 1 else {}
    out: list[Trial] = []
    for k, (arm, i, t) in enumerate(items):
        c = cases[i]
        tr = done.get(k) or trial(planners[arm], arm, c, t, refs[c.id])
        out.append(tr)
        if progress:
            progress(f"{arm} {c.id} trial {t + 1}/{n_tr[arm]}: "
                     f"{'ok' if tr.success else 'failed'} ({tr.rt:.2f} s)"
                     + ("" if tr.success else f": {'; '.join(tr.problems[:2])}"))
    return out


def rows(trials: list[Trial]) -> list[Row]:
    """Per arm: one row per category (in first-seen order) and an `all` row."""
    out: dict[tuple[str, str], Row] = {}
    for t in trials:
        out.setdefault((t.arm, t.category), Row(t.arm, t.category)).trials.append(t)
        out.setdefault((t.arm, "all"), Row(t.arm, "all")).trials.append(t)
    return list(out.values())


def split_rows(trials: list[Trial]) -> list[Row]:
    """Per arm and split: one row per category (in first-seen order) and an `all` row."""
    out: dict[tuple[str, str, str], Row] = {}
    for t in trials:
        for cat in (t.category, "all"):
            out.setdefault((t.arm, t.split, cat), Row(t.arm, cat, split=t.split)).trials.append(t)
    return list(out.values())


def category_grid(rws: list[Row], title: str, cell: Callable[[Row], str], missing: str, cw: int) -> list[str]:
    """The lines of a table of `split_rows`: a row per category (and `all`), a column per
    arm and split, each cell `cell(row)` (`missing` where the arm has no such cases)."""
    arms = list(dict.fromkeys(r.arm for r in rws))
    splits = list(dict.fromkeys(r.split for r in rws))
    cats = list(dict.fromkeys(r.category for r in rws if r.category != "all")) + ["all"]
    by = {(r.arm, r.split, r.category): r for r in rws}
    head2 = f"{'category':<12}" + "".join(f"{sp:>{cw}}" for _ in arms for sp in splits)
    lines = [title, f"{'':<12}" + "".join(f"{a:^{cw * len(splits)}}" for a in arms), head2, "-" * len(head2)]
    for c in cats:
        cells = [by.get((a, sp, c)) for a in arms for sp in splits]
        lines.append(f"{c:<12}" + "".join(f"{(cell(r) if r else missing):>{cw}}" for r in cells))
    return lines


def side_by_side(trials: list[Trial]) -> str:
    """Per category and arm, each split's strict successes/trials and wrong plans
    written (`w`: exit 0 with a plan that misses the instruction, empty plans included;
    for a question case any plan); then per arm and split: SR, wrong plans, empty plans,
    questions asked correctly, and questions asked where a plan was wanted."""
    rws = split_rows(trials)
    arms = list(dict.fromkeys(r.arm for r in rws))
    splits = list(dict.fromkeys(r.split for r in rws))
    by = {(r.arm, r.split, r.category): r for r in rws}
    lines = category_grid(rws, "strict successes/trials per category, split beside split (w: wrong plans "
                          "written)", lambda r: f"{r.successes}/{r.n} w{sum(t.wrong_plan for t in r.trials)}",
                          "—", 12)
    lines.append("")
    h = (f"{'arm':<9} {'split':<9} {'n':>4} {'SR':>6} {'wrong plans':>11} {'empty':>5} "
         f"{'questions right':>15} {'asked, plan wanted':>18}")
    lines += [h, "-" * len(h)]
    for a in arms:
        for sp in splits:
            r = by.get((a, sp, "all"))
            if not r:
                continue
            d = r.as_dict()
            qs = f"{d['questions_right']}/{d['questions_n']}" if d["questions_n"] else "—"
            asked_plan = sum(t.asked for t in r.trials if t.expect == "plan")
            lines.append(f"{a:<9} {sp:<9} {d['n']:>4} {d['SR'] * 100:>5.1f}% {d['wrong_plans']:>11} "
                         f"{d['empty_plans']:>5} {qs:>15} {asked_plan:>18}")
    return "\n".join(lines)


def _f(x, fmt="{:.2f}") -> str:
    return "—" if x is None else fmt.format(x)


def table(rws: list[Row], per_category: bool = True) -> str:
    """Per category: each arm's strict SR (successes/trials), then per arm SR, SSE, RT
    and attempts over all categories (only those with `per_category` false: the side-by-
    side table gives the categories split by split)."""
    arms = list(dict.fromkeys(r.arm for r in rws))
    cats = list(dict.fromkeys(r.category for r in rws if r.category != "all")) + ["all"]
    by = {(r.arm, r.category): r for r in rws}
    w = max(8, max(len(a) for a in arms) + 1)
    head = f"{'category':<12}" + "".join(f"{a:>{w + 3}}" for a in arms)
    lines = []
    if per_category:
        lines += ["strict SR per category (successes/trials)", head, "-" * len(head)]
        for c in cats:
            cells = []
            for a in arms:
                r = by.get((a, c))
                cells.append(f"{(f'{r.successes}/{r.n}' if r else '—'):>{w + 3}}")
            lines.append(f"{c:<12}" + "".join(cells))
        lines.append("")
    head2 = f"{'arm':<{w}} {'SR':>6} {'SSE':>5} {'RT mean':>8} {'RT med':>7} {'RT max':>7} {'att':>4} {'refused':>7}  what"
    lines += [head2, "-" * len(head2)]
    for a in arms:
        d = by[(a, "all")].as_dict()
        lines.append(f"{a:<{w}} {d['SR'] * 100:>5.1f}% {_f(d['SSE']):>5} {_f(d['RT_mean'], '{:.2f}'):>8} "
                     f"{_f(d['RT_median'], '{:.2f}'):>7} {_f(d['RT_max'], '{:.2f}'):>7} "
                     f"{_f(d['attempts'], '{:.1f}'):>4} {d['refused']:>7}  {ARMS.get(a, '')}")
    return "\n".join(lines)


def read_paper(which: int) -> list[dict]:
    """The paper's Table 1 or 2 as rows of strings ('' for its '--')."""
    with (DATA / f"table{which}.csv").open(encoding="utf-8") as f:
        return list(csv.DictReader(f))


def paper_tables(trials: list[Trial], arm: str = "model") -> str:
    """The paper's Table 1 and Table 2 beside ours (the `paper-tN` cases, arm `arm`)."""
    mine: dict[int, list[Trial]] = {}
    for t in trials:  # the cases as written (a reworded paper-t1-rw is not the paper's task)
        m = re.fullmatch(r"paper-t(\d+)", t.case)
        if t.arm == arm and m:
            mine.setdefault(int(m.group(1)), []).append(t)

    def ours(task: int, ms_key: str = "makespan", sse_key: str = "sse") -> str:
        ts = mine.get(task) or []
        if not ts:
            return f"{'—':>6} {'—':>5} {'—':>6} {'—':>6}"
        sr = 100 * sum(t.success for t in ts) / len(ts)
        ssev = statistics.fmean(getattr(t, sse_key) for t in ts)
        rt = statistics.fmean(t.rt for t in ts)
        ms = [getattr(t, ms_key) for t in ts if getattr(t, ms_key) is not None]
        return f"{sr:>6.0f} {ssev:>5.2f} {rt:>6.2f} {(statistics.fmean(ms) if ms else float('nan')):>6.1f}"

    def theirs(r: dict) -> str:
        g = lambda k, fmt: (fmt.format(float(r[k])) if r.get(k) not in (None, "") else "—")  # noqa: E731
        return f"{g('SR', '{:.0f}'):>6} {g('SSE', '{:.2f}'):>5} {g('RT', '{:.1f}'):>6} {g('MS', '{:.1f}'):>6}"

    hdr = f"{'':<24} {'task':>4} | {'SR':>6} {'SSE':>5} {'RT s':>6} {'MS s':>6} | {'ours SR':>7} {'SSE':>5} {'RT s':>6} {'MS s':>6}"
    out = [f"Paper Table 1 (Gemini Flash, PyBullet) beside ours (arm {arm}, the benchmark's paper-t1..t5; "
           "MS: online dry-run makespan)", hdr, "-" * len(hdr)]
    for r in read_paper(1):
        task = int(r["task"])
        mine_s = ours(task) if r["method"] == "OSDAG" else " " * 27
        out.append(f"{r['method']:<24} {task:>4} | {theirs(r)} | {mine_s}")
    out += ["", "Paper Table 2 (ablations) beside ours: the same plans without online scheduling "
            "(fixed per-robot order) and without the graph (one task at a time)", hdr, "-" * len(hdr)]
    keys = {"w/o Online Schedule": ("ms_fixed", "sse"), "w/o Graph": ("ms_flat", "sse_flat"),
            "Full (OSDAG)": ("makespan", "sse")}
    for r in read_paper(2):
        task = int(r["task"])
        k = keys.get(r["variant"])
        mine_s = ours(task, *k) if k else f"{'(see the json / ask arms)':>27}"
        out.append(f"{r['variant']:<24} {task:>4} | {theirs(r)} | {mine_s}")
    return "\n".join(out)


# -- the instruction checks' own precision and recall ------------------------------------


def check_quality(cases: list[Case]) -> dict[str, dict[str, int]]:
    """How right the instruction reader's claims are (no model: open questions count
    as not claimed), against each case's judge. Per check: claims made (`claimed`),
    claims the judge confirms (`right`), and the judge's facts (`truth`):

    * named — objects the reading says must move / the judge's goal objects that move;
    * negated — objects it says must stay / the judge's explicit `untouched`
      (precision counts a claim right when the judge keeps the object still at all);
    * place — (object, place) pairs / the goal's (object, in) pairs;
    * order — ordered pairs, transitively closed on both sides;
    * state — (object, open) final states / the goal's states."""
    from osdag.llm.planner import without_goal
    from osdag.llm.instruction import _closure, read

    out = {k: {"claimed": 0, "right": 0, "truth": 0, "found": 0}
           for k in ("named", "negated", "place", "order", "state")}

    def add(k, claimed: set, truth: set, right_pool: set | None = None):
        pool = truth if right_pool is None else right_pool
        out[k]["claimed"] += len(claimed)
        out[k]["right"] += len(claimed & pool)
        out[k]["truth"] += len(truth)
        out[k]["found"] += len(claimed & truth)

    for c in cases:
        r = read(c.instruction, without_goal(c.scene))
        goal_moves = {(g.object, g.inside) for g in c.goal if g.inside}
        moved = {o for o, _ in goal_moves}
        stay = set(c.scene.object_ids) - moved
        add("named", set(r.moved), moved)
        add("negated", set(r.untouched), set(c.untouched), stay)
        add("place", set(r.places.items()), goal_moves)
        # the reading says a before b; closure over "b after a" pairs
        mine = {(b, a) for a, b in r.order}
        theirs = {(b, a) for a, b in c.order}
        add("order", _closure(sorted(mine)), _closure(sorted(theirs)))
        add("state", set(r.states.items()),
            {(g.object, bool(g.state["open"])) for g in c.goal if g.state and "open" in g.state})
    return out


def check_quality_table(q: dict[str, dict[str, int]]) -> str:
    head = f"{'check':<9} {'claimed':>7} {'right':>6} {'precision':>9} {'truth':>6} {'found':>6} {'recall':>7}"
    lines = [head, "-" * len(head)]
    for k, d in q.items():
        p = d["right"] / d["claimed"] if d["claimed"] else float("nan")
        r = d["found"] / d["truth"] if d["truth"] else float("nan")
        lines.append(f"{k:<9} {d['claimed']:>7} {d['right']:>6} {p:>9.3f} {d['truth']:>6} {d['found']:>6} {r:>7.3f}")
    return "\n".join(lines)
