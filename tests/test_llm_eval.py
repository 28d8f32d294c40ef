"""The instruction benchmark, its judge, and `osdag eval` (no model: the reader, the
controls, and the model arm replayed from a recording)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from osdag.cli.app import app
from osdag.llm.ask import OverlapChooser, load_pool
from osdag.llm.backends import Backend
from osdag.llm.bench import compile_reference, default_folder, judge, load_cases, reference_steps, sse
from osdag.llm.compile import compile_goal, compile_moves
from osdag.llm.evaluate import check_quality, evaluate, rows
from osdag.model import Plan, Task

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.usefixtures("no_user_llm_settings")


@pytest.fixture(scope="module")
def cases():
    return load_cases(default_folder())


def case(cases, cid):
    return next(c for c in cases if c.id == cid)


def eval_first(split, category, *more):
    """`osdag eval` of the `first` control (always 0, writes and asks nothing: its table
    does not depend on the reader) on a split and category, without the paper's tables."""
    r = CliRunner().invoke(app, ["eval", "--split", split, "--category", category, "-p", "first",
                                 "--no-paper", *more], env={"OSDAG_LLM_CONFIG": ""})
    assert r.exit_code == 0, r.output
    return r


def assert_reachable(cases):
    """The plan compiled from each judge's goal passes that judge: no case asks the impossible."""
    for c in cases:
        if c.expect == "question":  # the right answer is a question: there is no goal
            assert c.phrases and reference_steps(c) is None, c.id
            continue
        comp = compile_goal(c.scene)
        assert comp.problems == [], c.id
        v = judge(Plan(c.id, c.scene, tuple(comp.tasks)), c)
        assert v.goal_met and v.untouched_kept, (c.id, v.problems)
        assert reference_steps(c) >= 1


def test_the_benchmark_is_big_enough_and_split(cases):
    cats = {c.category for c in cases}
    assert len(cases) >= 60 and len(cats) >= 10
    # issue 23: 110 cases in 6 categories written outside the reader's phrasing, 28 of them
    # requests whose right answer is a question (no goal: the judge names the phrase); round 2
    # added 63 dev cases (58 in these six, 5 in three), 13 of them questions; round 3 added
    # 45 dev cases in other constructions: reference 17, sequence 14, revise 14, then 54 more:
    # everyday 8, peer 7, exception 7, drawer 5, nested 5, paper 5, crossed 4, paraphrase 4,
    # question 9, then 34 more: reference 8, sequence 7, revise 7, everyday 6, handoff, subset and
    # three 2 each; then 70 more after the new-user review 31 (robot restrictions, elided
    # destinations, non-ASCII ids, contradictions, "respectively", "the nearest bowl"):
    # reference 27, question 19, sequence 8, renamed 6, handoff 4, crossed 3, nested 3; then 15 more:
    # reference 4, question 4, sequence 3, drawer 2, nested 1, handoff 1
    new = ("everyday", "revise", "sequence", "reference", "peer", "question")
    assert [sum(c.category == k for c in cases) for k in new] == [43, 41, 52, 86, 35, 73]
    widened = ("exception", "drawer", "nested", "paper", "crossed", "paraphrase", "handoff", "subset", "three",
               "renamed")
    assert [sum(c.category == k and c.split == "dev" for c in cases) for k in widened] == [11, 11, 13, 8, 11, 8, 11, 6,
                                                                                           11, 10]
    qs = [c for c in cases if c.expect == "question"]
    assert {c.category for c in qs} == {"question"} and all(c.phrases and not c.goal for c in qs)
    assert (sum(c.split == "dev" for c in cases), sum(c.split == "test" for c in cases)) == (358, 140)
    for cat in cats:
        splits = {c.split for c in cases if c.category == cat}
        assert splits == {"dev", "test"}, cat
    # the worked examples come from the dev split only
    test_instr = {c.instruction for c in cases if c.split == "test"}
    dev_instr = {c.instruction for c in cases if c.split == "dev"}
    pool = load_pool()
    assert pool and all(e["instruction"] in dev_instr for e in pool)
    assert not ({e["case"] for e in pool} & {c.id for c in cases if c.split == "test"})
    assert all(e["instruction"] in dev_instr or e["instruction"] not in test_instr for e in pool)


def test_every_judge_is_reachable(cases):
    assert_reachable(cases)


def order_and_agent_problems(c) -> list:
    """Why a plan case's order or `by` cannot be kept: the plan compiled from its goal with
    its order (each move after the ones the order puts before it) must keep goal, untouched
    and order, and each `by` agent must reach the place it puts its object in; the
    reference is compiled with the case's not_by and only_by, so it keeps them or fails."""
    comp = compile_reference(c)
    if comp.problems:
        return list(comp.problems)
    v = judge(Plan(c.id, c.scene, tuple(comp.tasks)), c)
    out = [] if v.goal_met and v.untouched_kept and v.order_kept else list(v.problems)
    out += [p for p in v.problems if p.startswith("restriction") and p not in out]  # not_by, only_by
    where = {o.id: o.position for o in c.scene.objects}
    robots = {r.id: r for r in c.scene.robots}
    dest = {g.object: g.inside for g in c.goal if g.inside}
    return out + [f"{a} cannot reach {dest[o]}" for o, a in c.by if not robots[a].reaches(where[dest[o]])]


def test_every_order_and_agent_of_a_judge_can_be_kept(cases):
    from dataclasses import replace

    plans = [c for c in cases if c.expect == "plan"]
    assert sum(bool(c.order) for c in plans) >= 40 and sum(bool(c.by) for c in plans) >= 10
    assert {c.id: order_and_agent_problems(c) for c in plans if order_and_agent_problems(c)} == {}
    # and it finds what it looks for: in handoff2 arm_a does not reach the basket (an
    # 0.85 m arm, the basket 1.09 m from its base); order-d1's cup, apple, banana with
    # "banana before cup" added is a cycle, which no plan keeps
    c = case(cases, "handoff-d1")  # the apple into the basket
    assert order_and_agent_problems(replace(c, by=(("apple", "arm_a"),))) == ["arm_a cannot reach basket"]
    c = case(cases, "order-d1")  # cup, apple, banana into the box
    assert order_and_agent_problems(replace(c, order=c.order + (("banana", "cup"),)))
    # the restrictions: the reference is compiled without the agents not_by leaves out and
    # with each only_by object moved by its agent alone, so a case whose job needs what it
    # forbids does not compile; in task2 only arm_a (0.79 m) and arm_c (0.42 m) reach the
    # purple cube, in task1 only arm_b (0.40 m) the green cube
    assert sum(bool(c.not_by) for c in plans) >= 20 and sum(bool(c.only_by) for c in plans) >= 4
    c = case(cases, "handoff-d7")  # the purple cube into its bowl, arm_c offline
    assert order_and_agent_problems(replace(c, not_by=("arm_c", "arm_a")))
    c = case(cases, "reference-d61")  # task1: the green cube into the red bowl by arm_b alone
    assert order_and_agent_problems(c) == []
    assert order_and_agent_problems(replace(c, only_by=(("green_cube", "arm_a"),))) == [
        "the move of green_cube into red_bowl via arm_a: arm_a cannot pick up green_cube where it is "
        "(green_cube is reached by arm_b, which could hand it to arm_a)"]


def test_the_judge_is_strict(cases):
    c = case(cases, "except-d1")  # everything except the banana into the box
    good = compile_moves({"moves": [{"object": "apple", "destination": "box"},
                                    {"object": "cup", "destination": "box"}]}, c.scene)
    assert judge(Plan("p", c.scene, tuple(good.tasks)), c).success
    too_much = compile_moves({"moves": [{"object": o, "destination": "box"} for o in ("apple", "cup", "banana")]},
                             c.scene)
    v = judge(Plan("p", c.scene, tuple(too_much.tasks)), c)
    assert v.goal_met and not v.untouched_kept and not v.success
    assert v.problems == ["touched what should stay: banana"]
    c = case(cases, "order-d1")  # cup, then apple, then banana
    unordered = compile_moves({"moves": [{"object": o, "destination": "box"} for o in ("cup", "apple", "banana")]},
                              c.scene)
    v = judge(Plan("p", c.scene, tuple(unordered.tasks)), c)
    assert v.goal_met and v.untouched_kept and not v.order_kept
    # arm_a carries the cup and then the apple (its hand orders them); arm_b the banana
    assert v.problems == ["order not kept: apple before banana"]
    assert not judge(None, c).success


def test_sse_weighs_success_by_steps(cases):
    # task 1: each arm sorts its two cubes: 4 steps side by side (pick, place, pick,
    # place); the same eight tasks one after another take 8 steps: SSE 4/8
    c = case(cases, "paper-t1")
    assert reference_steps(c) == 4
    ref = compile_goal(c.scene).tasks
    v = judge(Plan("p", c.scene, tuple(ref)), c)
    assert v.success and v.steps == 4 and sse(v, 4) == 1.0
    chain = tuple(Task(t.id, t.robot, t.action, t.object, t.destination, (t.id - 1,) if t.id > 1 else ())
                  for t in sorted(ref, key=lambda t: t.id))
    v = judge(Plan("p", c.scene, chain), c)
    assert v.success and v.steps == 8 and sse(v, 4) == 0.5
    v.success = False
    assert sse(v, 4) == 0.0


def test_controls_and_the_reader_on_a_few_cases(cases):
    few = [case(cases, i) for i in ("cross-d1", "paper-d1", "except-d1")]
    trs = evaluate(few, ["reader", "first", "overlap", "random"], lambda t: None, trials=2)
    sr = {(r.arm, r.category): (r.successes, r.n) for r in rows(trs)}
    # the reader follows all three; "first" always leaves everything ("stays" is the
    # first option: no moves); overlap sorts by colour, so it gets paper-d1 only
    assert sr[("reader", "all")] == (3, 3)
    assert sr[("first", "all")] == (0, 3)
    assert sr[("overlap", "all")] == (1, 3) and sr[("overlap", "paper")] == (1, 1)
    assert sr[("random", "all")][1] == 6  # two seeds per case
    ov = [t for t in trs if t.arm == "overlap" and t.case == "cross-d1"][0]
    assert not ov.success and ov.refused  # red cube to the red bowl: the checks refuse it


def test_overlap_matches_colours():
    from osdag.llm.ask import STAY, WhereItem
    from osdag.files.load import load_scene

    sc = load_scene(ROOT / "examples" / "scenes" / "task1.yaml")
    ch = OverlapChooser()
    opts = [STAY, "red_bowl", "blue_bowl", "green_bowl", "yellow_bowl"]
    instr = "Put the red cube in the blue bowl."
    assert ch.where(WhereItem(instr, sc, "red_cube", opts, [])) == "red_bowl"
    # "cube" names every cube by its kind: the green one goes by colour too
    assert ch.where(WhereItem(instr, sc, "green_cube", opts, [])) == "green_bowl"
    assert ch.where(WhereItem("Put the apple away.", sc, "green_cube", opts, [])) == STAY  # not named
    assert ch.where(WhereItem(instr, sc, "red_bowl", [STAY, "blue_bowl"], [])) == STAY  # no bowl into a bowl


class FakeScorer(Backend):
    """Scores by a fixed rule of the text (no model), recorded like a real one."""

    name = "fake"

    def _score(self, messages, prefix, options):
        # "An apple is a kind of fruit": high for fruit names, low for the rest
        fruit = ("apple", "banana", "pear")
        return [(-1.0 if any(f in prefix for f in fruit) else -8.0) - 0.01 * len(o) for o in options]


def test_eval_replays_a_recorded_model(tmp_path):
    # "the groceries" is a word the reader does not know (no kind, no category): the
    # model is asked about each candidate of the desk scene, and its answers recorded
    bench = tmp_path / "bench"
    bench.mkdir()
    desk = ROOT / "benchmarks/instructions/scenes/desk.yaml"
    (bench / "subset.yaml").write_text(
        "category: subset\ncases:\n"
        f"  - {{id: g1, split: dev, scene: '{desk}', instruction: Put the groceries into the basket.,\n"
        "     judge: {goal: [{object: apple, in: basket}, {object: banana, in: basket}]}}\n"
        f"  - {{id: g2, split: dev, scene: '{desk}', instruction: Put only the green cube into the basket.,\n"
        "     judge: {goal: [{object: green_cube, in: basket}]}}\n")
    few = load_cases(bench)
    rec = tmp_path / "scores.jsonl"
    be = FakeScorer("fake-1", record=rec)
    trs = evaluate(few, ["model"], lambda t: be)
    assert [t.success for t in trs] == [True, True]
    assert rec.read_text().count('"scores"') == 12  # one question per candidate in desk
    r = CliRunner().invoke(app, ["eval", "--bench", str(bench), "--split", "dev", "-p", "model,reader",
                                 "-b", "replay", "--replay", str(rec), "--no-paper", "--json"],
                           env={"OSDAG_LLM_CONFIG": ""})
    assert r.exit_code == 0, r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)
    out = json.loads(r.output)
    by = {(x["arm"], x["category"]): x for x in out["rows"]}
    # only "the groceries" needs the model; the reader alone asks instead
    assert (by[("model", "subset")]["successes"], by[("model", "subset")]["n"]) == (2, 2)
    assert (by[("reader", "subset")]["successes"], by[("reader", "subset")]["n"]) == (1, 2)
    groceries = [t for t in out["trials"] if t["case"] == "g1" and t["arm"] == "model"][0]
    assert groceries["success"] and groceries["attempts"] == 1


def test_eval_prints_the_table_and_the_papers(tmp_path):
    r = CliRunner().invoke(app, ["eval", "--split", "test", "--category", "paper", "-p", "reader,overlap"],
                           env={"OSDAG_LLM_CONFIG": ""})
    assert r.exit_code == 0, r.output
    assert "strict SR per category" in r.output and "paper               5/5        3/5" in r.output
    # the paper's Table 1 OSDAG row and ours side by side, and Table 2
    assert "OSDAG                       1 |    100  1.00    9.1   19.1 |    100  1.00   0.00   11.2" in r.output
    assert "w/o Online Schedule         5 |    100  1.00   10.5   41.6 |" in r.output
    bad = CliRunner().invoke(app, ["eval", "-p", "nosuch"], env={"OSDAG_LLM_CONFIG": ""})
    assert bad.exit_code == 2 and "unknown planner(s) nosuch" in bad.output


def test_check_quality_counts(cases):
    q = check_quality([case(cases, "except-d1"), case(cases, "order-d1")])
    # except-d1: apple, cup named (right); banana excepted (right). order-d1: cup, apple,
    # banana named; order cup<apple<banana: closure of 3 pairs
    assert q["named"] == {"claimed": 5, "right": 5, "truth": 5, "found": 5}
    assert q["negated"] == {"claimed": 1, "right": 1, "truth": 1, "found": 1}
    assert q["order"]["claimed"] == 3 and q["order"]["found"] == 3


# -- the question judge, who does what, and wrong plans written ---------------------------


def _bench(tmp_path, text: str) -> Path:
    (tmp_path / "c.yaml").write_text(text.replace("SCENES", str(ROOT / "examples" / "scenes")), encoding="utf-8")
    return tmp_path


Q_CASES = """
category: q
cases:
  - {id: q1, split: test, scene: SCENES/task1.yaml, instruction: Put the cube in the red bowl.,
     judge: {expect: question, phrase: the cube}}
  - {id: q2, split: test, scene: SCENES/task1.yaml, instruction: Put the cube in the bowl.,
     judge: {expect: question, phrase: [cube, bowl]}}
  - id: p1
    split: test
    scene: SCENES/task1.yaml
    instruction: Have arm_b put the red cube in the yellow bowl.
    judge:
      goal: [{object: red_cube, in: yellow_bowl}]
      by: {red_cube: arm_b}
"""


class _Q:  # the fields of osdag.llm.questions.Question the judge reads
    def __init__(self, phrase):
        self.phrase, self.kind, self.candidates, self.text = phrase, "ambiguous", [], ""


def test_a_question_case_passes_only_by_asking_about_its_phrase(tmp_path):
    cs = {c.id: c for c in load_cases(_bench(tmp_path, Q_CASES))}
    q1, q2 = cs["q1"], cs["q2"]
    assert q1.expect == "question" and q1.phrases == ("the cube",) and q1.goal == ()
    assert reference_steps(q1) is None
    v = judge(None, q1, [_Q("The Cube")])  # case-insensitive, contained
    assert v.success and v.asked_right and not v.wrong_plan
    v = judge(None, q1, [_Q("the red bowl")])
    assert not v.success and v.asked and not v.wrong_plan
    assert v.problems == ["asked about 'the red bowl', not 'the cube'"]
    assert judge(None, q1).problems == ["no question asked about 'the cube'"]
    # any phrase of a list will do; the JSON form of a question too
    assert judge(None, q2, [{"phrase": "the bowl", "kind": "ambiguous"}]).success
    # any plan written for a question case is a wrong plan, even one that "works"
    plan = Plan("p", q1.scene, tuple(compile_moves(
        {"moves": [{"object": "red_cube", "destination": "red_bowl"}]}, q1.scene).tasks))
    v = judge(plan, q1, [_Q("the cube")])
    assert not v.success and v.wrong_plan
    assert sse(v, 4) == 0.0


def test_a_question_for_an_ordinary_case_is_a_miss_and_an_empty_plan_is_wrong(tmp_path):
    c = {c.id: c for c in load_cases(_bench(tmp_path, Q_CASES))}["p1"]
    v = judge(None, c, [_Q("arm_b")])
    assert not v.success and v.asked and not v.wrong_plan
    assert v.problems == ["asked instead of planning: 'arm_b'"]
    v = judge(Plan("p", c.scene, ()), c)
    assert not v.success and v.wrong_plan and v.problems == ["an empty plan was written"]


def test_by_checks_who_puts_the_object_in_its_place(tmp_path):
    c = {c.id: c for c in load_cases(_bench(tmp_path, Q_CASES))}["p1"]
    assert c.by == (("red_cube", "arm_b"),)
    # arm_a reaches both the red cube and the yellow bowl: the goal's own plan is arm_a's
    v = judge(Plan("p", c.scene, tuple(compile_goal(c.scene).tasks)), c)
    assert v.goal_met and v.untouched_kept and not v.agents_kept and not v.success and v.wrong_plan
    assert v.problems == ["red_cube is put in yellow_bowl by arm_a, not arm_b"]
    handed = (Task(1, "arm_a", "pick", "red_cube"), Task(2, "arm_a", "handoff", "red_cube", "arm_b", (1,)),
              Task(3, "arm_b", "pick", "red_cube", None, (2,)),
              Task(4, "arm_b", "place", "red_cube", "yellow_bowl", (3,)))
    v = judge(Plan("p", c.scene, handed), c)
    assert v.success and v.agents_kept, v.problems


R_CASES = """
category: r
cases:
  - id: r1
    split: test
    scene: SCENES/task1.yaml
    instruction: Put the red cube in the green bowl, but arm_b is broken.
    judge:
      goal: [{object: red_cube, in: green_bowl}]
      not_by: [arm_b]
  - id: r2
    split: test
    scene: SCENES/task1.yaml
    instruction: Put the red cube in the green bowl without handing it over.
    judge:
      goal: [{object: red_cube, in: green_bowl}]
      only_by: {red_cube: arm_a}
  - id: r3
    split: test
    scene: SCENES/task2.yaml
    instruction: arm_c is offline. Put the purple cube in the purple bowl.
    judge:
      goal: [{object: purple_cube, in: purple_bowl}]
      not_by: [arm_c]
"""


def test_not_by_and_only_by_keep_the_left_out_agents_out(tmp_path):
    cs = {c.id: c for c in load_cases(_bench(tmp_path, R_CASES))}
    r1, r2, r3 = cs["r1"], cs["r2"], cs["r3"]
    assert r1.not_by == ("arm_b",) and r2.only_by == (("red_cube", "arm_a"),)
    # arm_a reaches the red cube (0.38 m) and the green bowl (0.63 m): its plan keeps both
    alone = (Task(1, "arm_a", "pick", "red_cube"), Task(2, "arm_a", "place", "red_cube", "green_bowl", (1,)))
    for c in (r1, r2):
        v = judge(Plan("p", c.scene, alone), c)
        assert v.success and v.agents_kept, v.problems
    # handed to arm_b, which is nearer the green bowl (0.45 m): the goal holds, the restriction not
    handed = (Task(1, "arm_a", "pick", "red_cube"), Task(2, "arm_a", "handoff", "red_cube", "arm_b", (1,)),
              Task(3, "arm_b", "pick", "red_cube", None, (2,)),
              Task(4, "arm_b", "place", "red_cube", "green_bowl", (3,)))
    v = judge(Plan("p", r1.scene, handed), r1)
    assert v.goal_met and v.untouched_kept and not v.agents_kept and not v.success and v.wrong_plan
    assert v.problems == ["restriction: arm_b is left out, yet may do task(s) 2, 3, 4"]
    v = judge(Plan("p", r2.scene, handed), r2)
    assert v.goal_met and not v.success and v.wrong_plan
    assert v.problems == ["restriction: only arm_a may handle red_cube, yet task(s) 2, 3, 4 are not its alone"]
    # a pool that names the left-out agent, or `any`, lets the scheduler give it the task
    for robot in (("arm_a", "arm_b"), "any"):
        pooled = (Task(1, robot, "pick", "red_cube"), Task(2, robot, "place", "red_cube", "green_bowl", (1,)))
        v = judge(Plan("p", r1.scene, pooled), r1)
        assert not v.success and v.problems[-1] == "restriction: arm_b is left out, yet may do task(s) 1, 2"
    # the reference leaves arm_c out too: arm_a picks the purple cube and hands it to arm_b
    # at their bases' midpoint (pick, hand over, pick, place: 4 steps, not arm_c's 2)
    from dataclasses import replace

    assert reference_steps(r3) == 4 and reference_steps(replace(r3, not_by=())) == 2
    assert {t.robot for t in compile_reference(r3).tasks} == {"arm_a", "arm_b"}
    # and moves an only_by object by its agent alone (kitchen: arm_a is nearer the cup)
    c = case(load_cases(default_folder(), split="dev"), "reference-d57")  # only arm_b may move the cup
    assert [(t.robot, t.action) for t in compile_reference(c).tasks] == [("arm_b", "pick"), ("arm_b", "place")]
    assert [(t.robot, t.action) for t in compile_reference(replace(c, only_by=())).tasks] == [
        ("arm_a", "pick"), ("arm_a", "place")]


@pytest.mark.parametrize("judge_text, why", [
    ("{goal: [{object: red_cube, in: red_bowl}], not_by: arm_b}", "judge not_by must list agents"),
    ("{goal: [{object: red_cube, in: red_bowl}], not_by: [arm_z]}", "judge not_by names unknown agent 'arm_z'"),
    ("{goal: [{object: red_cube, in: red_bowl}], by: {red_cube: arm_a}, not_by: [arm_a]}",
     "judge not_by names 'arm_a', which its by gives an object"),
    ("{goal: [{object: red_cube, in: red_bowl}], only_by: [arm_a]}", "judge only_by must map objects to agents"),
    ("{goal: [{object: red_cube, in: red_bowl}], only_by: {blue_cube: arm_a}}",
     "judge only_by names 'blue_cube', which the goal does not name"),
    ("{goal: [{object: red_cube, in: red_bowl}], only_by: {red_cube: arm_b}, not_by: [arm_b]}",
     "judge only_by names left-out agent 'arm_b'"),
    ("{expect: question}", "a question judge needs phrase: the words asked about (a string or a list)"),
    ("{expect: question, phrase: cube, goal: [{object: red_cube, in: red_bowl}]}",
     "a question judge has only expect and phrase, not goal"),
    ("{expect: maybe, phrase: cube}", "judge expect must be plan or question, not 'maybe'"),
    ("{goal: [{object: red_cube, in: red_bowl}], by: {red_cube: arm_z}}", "judge by names unknown agent 'arm_z'"),
    ("{goal: [{object: red_cube, in: red_bowl}], by: {blue_cube: arm_a}}",
     "judge by names 'blue_cube', which the goal does not put anywhere"),
])
def test_bad_question_and_by_judges_are_named(tmp_path, judge_text, why):
    from osdag.errors import OsdagError

    folder = _bench(tmp_path, "cases:\n  - {id: x1, split: dev, scene: SCENES/task1.yaml, "
                              f"instruction: Put it there., judge: {judge_text}}}\n")
    with pytest.raises(OsdagError) as e:
        load_cases(folder)
    assert str(e.value) == f"{folder / 'c.yaml'}: case x1: {why}"


def test_evaluate_counts_questions_and_wrong_plans(tmp_path, monkeypatch):
    """A planner that asks (NeedsAnswer: an OsdagError carrying questions) is caught as
    an answer: right for a question case, a miss for an ordinary one; a plan written
    for a question case counts as a wrong plan written."""
    import osdag.llm.evaluate as ev
    from osdag.errors import OsdagError
    from osdag.llm.planner import PlanResult

    class Asks(OsdagError):
        def __init__(self, questions):
            self.questions = questions
            super().__init__("needs an answer")

    cs = load_cases(_bench(tmp_path, Q_CASES))

    def fake(arm, make_backend, attempts=3):
        def run(case, trial):
            if arm == "asker":
                raise Asks([_Q("the cube")])
            if arm == "crash":
                raise OsdagError("a bug, not a question")
            return PlanResult(Plan(case.id, case.scene, tuple(compile_moves(
                {"moves": [{"object": "red_cube", "destination": "red_bowl"}]}, case.scene).tasks)))
        return run

    monkeypatch.setattr(ev, "planner_for", fake)
    trs = ev.evaluate(cs, ["asker", "guesser"], lambda t: None)
    d = {r.arm: r.as_dict() for r in rows(trs) if r.category == "all"}
    # the asker: q1 right ('the cube'), q2 right ('cube' is in 'the cube'), p1 a miss, no plan
    assert (d["asker"]["successes"], d["asker"]["asked"], d["asker"]["wrong_plans"]) == (2, 3, 0)
    assert (d["asker"]["questions_n"], d["asker"]["questions_right"]) == (2, 2)
    # the guesser writes red_cube → red_bowl three times: all three are wrong plans
    assert (d["guesser"]["successes"], d["guesser"]["wrong_plans"], d["guesser"]["questions_right"]) == (0, 3, 0)
    with pytest.raises(OsdagError, match="a bug"):
        ev.evaluate(cs, ["crash"], lambda t: None)


def test_eval_puts_the_reworded_split_beside_the_test_split():
    r = CliRunner().invoke(app, ["eval", "--split", "test,reworded", "--category", "paper,question",
                                 "-p", "first", "--no-paper"], env={"OSDAG_LLM_CONFIG": ""})
    assert r.exit_code == 0, r.output
    assert "strict successes/trials per category, split beside split" in r.output
    # "first" always leaves everything: nothing succeeds, no plan is written, no question asked
    assert "paper             0/5 w0      0/5 w0" in r.output
    assert "question         0/21 w0     0/21 w0" in r.output
    assert "first     reworded    26   0.0%           0     0            0/21                  0" in r.output
    r = CliRunner().invoke(app, ["eval", "--split", "reworded", "--category", "paper", "-p", "first",
                                 "--no-paper", "--json"], env={"OSDAG_LLM_CONFIG": ""})
    out = json.loads(r.output)
    assert {(x["split"], x["category"], x["n"]) for x in out["split_rows"]} == \
        {("reworded", "paper", 5), ("reworded", "all", 5)}
    assert {t["case"] for t in out["trials"]} == {f"paper-t{i}-rw" for i in range(1, 6)}
    bad = CliRunner().invoke(app, ["eval", "--split", "tset"], env={"OSDAG_LLM_CONFIG": ""})
    assert bad.exit_code == 2 and "unknown split 'tset'" in bad.output


def test_splits_are_parsed_and_loaded_in_order():
    from osdag.llm.bench import load_splits, parse_splits

    assert parse_splits("all") == ["dev", "test"]
    assert parse_splits("test, reworded,test") == ["test", "reworded"]
    with pytest.raises(ValueError, match="unknown split 'held-out'"):
        parse_splits("held-out")
    cs = load_splits(default_folder(), ["test", "reworded"], categories=["order"])
    assert [c.split for c in cs] == ["test"] * 5 + ["reworded"] * 5
    assert [c.id for c in cs][5:] == [f"order-t{i}-rw" for i in range(1, 6)]


def test_the_fresh_split_is_held_out_new_and_asks_at_least_15_questions():
    # issue 23, round 2: 84 cases in every category of the benchmark, in their own folder,
    # loaded only when --split fresh is asked for; none repeats a dev, test or reworded case
    fresh = load_cases(default_folder(), split="fresh")
    assert len(fresh) == 84 and all(c.split == "fresh" for c in fresh)
    others = load_cases(default_folder()) + load_cases(default_folder(), split="reworded")
    assert {c.category for c in fresh} == {c.category for c in others}  # all 18
    qs = [c for c in fresh if c.expect == "question"]
    assert len(qs) == 18 and {c.category for c in qs} == {"question"} and all(c.phrases for c in qs)
    seen = {c.instruction.lower().strip(" .") for c in others}
    assert not [c.id for c in fresh if c.instruction.lower().strip(" .") in seen]
    assert not [c for c in others if c.split == "fresh"]
    assert_reachable(fresh)  # as for the other splits


def test_fresh_is_a_split_name_beside_the_others():
    from osdag.llm.bench import SPLITS, load_splits, parse_splits

    assert SPLITS[:3] == ("dev", "test", "reworded") and "fresh" in SPLITS
    assert parse_splits("test,reworded,fresh") == ["test", "reworded", "fresh"]
    assert parse_splits("all") == ["dev", "test"]  # all is still dev and test only
    cs = load_splits(default_folder(), ["test", "fresh"], categories=["nested"])
    assert [c.split for c in cs] == ["test"] * 5 + ["fresh"] * 3
    r = eval_first("test,reworded,fresh", "question")
    # three columns side by side; "first" writes nothing and asks nothing
    assert "question         0/21 w0     0/21 w0     0/18 w0" in r.output
    assert "first     fresh       18   0.0%           0     0            0/18                  0" in r.output


def test_a_fresh_case_file_with_another_split_is_refused_by_name(tmp_path):
    from osdag.errors import OsdagError

    (tmp_path / "fresh").mkdir()
    (tmp_path / "fresh" / "x.yaml").write_text(
        "category: order\ncases:\n  - {id: a, split: test, scene: s.yaml, instruction: x, judge: {}}\n")
    with pytest.raises(OsdagError, match=r"x.yaml: case a: split must be fresh, not 'test'"):
        load_cases(tmp_path, split="fresh")
    with pytest.raises(OsdagError, match="no fresh cases here"):
        load_cases(tmp_path / "fresh", split="fresh")


def test_a_question_case_reads_an_id_as_its_words_and_counts_an_empty_plan_as_empty(tmp_path):
    q1 = {c.id: c for c in load_cases(_bench(tmp_path, Q_CASES))}["q1"]  # phrase: the cube
    assert judge(None, q1, [_Q("THE_CUBE")]).asked_right  # an id's underscores are spaces
    assert not judge(None, q1, [_Q("cube")]).success  # a part of the phrase is not the phrase
    v = judge(Plan("p", q1.scene, ()), q1)  # an empty plan for a question case: wrong and empty
    assert not v.success and v.wrong_plan and not v.asked
    assert v.problems == ["an empty plan was written",
                          "a plan was written; the right answer is a question about 'the cube'"]


def _trial(cat, ok, *, split="test", arm="reader", wrong=False, expect="plan", asked_right=False,
           empty=False):
    from osdag.llm.evaluate import Trial

    return Trial(f"{cat}-{id(object())}", cat, arm, 0, ok, 1.0 if ok else 0.0, 0.0, 1, not ok,
                 ["an empty plan was written"] if empty else [], split=split, expect=expect,
                 wrong_plan=wrong, asked=asked_right, asked_right=asked_right)


def test_the_done_when_table_has_every_measure_worked_out_by_hand():
    from osdag.llm.targets import done_rows, done_when

    # test: order 10/10; question 9/10 (9 asked right, 1 plan written: wrong); revise 7/10
    # (2 wrong plans, 1 of them empty) -> 26/30 = 86.7 % < 95 %, revise 70 % under the
    # floor, 3 wrong plans = 10.0 % of 30, 1 empty, questions 9/10: not met
    trs = [_trial("order", True) for _ in range(10)]
    trs += [_trial("question", True, expect="question", asked_right=True) for _ in range(9)]
    trs += [_trial("question", False, expect="question", wrong=True)]
    trs += [_trial("revise", True) for _ in range(7)]
    trs += [_trial("revise", False, wrong=True), _trial("revise", False, wrong=True, empty=True),
            _trial("revise", False)]
    # reworded: 99/100 in one category, the miss a wrong plan: 1 % <= 1 %, SR 99 % >= 85 %: met
    trs += [_trial("order", True, split="reworded") for _ in range(99)]
    trs += [_trial("order", False, split="reworded", wrong=True)]
    # dev: no target
    trs += [_trial("order", False, split="dev")]
    d = {r["split"]: r for r in done_rows(trs)}
    t = d["test"]
    assert (t["n"], t["successes"], t["SR"], t["target"]) == (30, 26, 0.867, 0.95)
    assert t["categories_under"] == [{"category": "revise", "successes": 7, "n": 10, "SR": 0.7}]
    assert (t["wrong_plans"], t["wrong_share"], t["empty_plans"]) == (3, 0.1, 1)
    assert (t["questions_right"], t["questions_n"], t["met"]) == (9, 10, False)
    r = d["reworded"]
    assert (r["SR"], r["wrong_plans"], r["wrong_share"], r["categories_under"], r["met"]) == \
        (0.99, 1, 0.01, [], True)
    assert d["dev"]["target"] is None and d["dev"]["met"] is None
    text = done_when(trs)
    assert "revise           70%*" in text and "order           100%      99%       0%*" in text
    assert "reader    test        30  86.7%    95%    3 (10.0%)     1            9/10   no  revise 70%" in text
    assert "reader    reworded   100  99.0%    85%    1 ( 1.0%)     0               —  yes  none" in text
    assert "reader    dev          1   0.0%      —    0 ( 0.0%)     0               —    —  order 0%" in text


def test_eval_prints_the_done_when_table_and_its_json():
    r = eval_first("test,fresh", "question")
    assert "done when (issue 23)" in r.output
    assert "first     fresh       18   0.0%    95%    0 ( 0.0%)     0            0/18   no  question 0%" in r.output
    (row,) = json.loads(eval_first("fresh", "question", "--json").output)["done_when"]
    assert (row["split"], row["n"], row["questions_n"], row["questions_right"], row["met"]) == \
        ("fresh", 18, 18, 0, False)
