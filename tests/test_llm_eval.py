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
from osdag.llm.bench import default_folder, judge, load_cases, reference_steps, sse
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


def test_the_benchmark_is_big_enough_and_split(cases):
    cats = {c.category for c in cases}
    assert len(cases) >= 60 and len(cats) >= 10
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
    # the plan compiled from each judge's goal passes that judge: no case asks the impossible
    for c in cases:
        comp = compile_goal(c.scene)
        assert comp.problems == [], c.id
        v = judge(Plan(c.id, c.scene, tuple(comp.tasks)), c)
        assert v.goal_met and v.untouched_kept, (c.id, v.problems)
        assert reference_steps(c) >= 1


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


def test_eval_replays_a_recorded_model(tmp_path, cases):
    rec = tmp_path / "scores.jsonl"
    few = [case(cases, i) for i in ("subset-d3", "subset-d1")]  # "the fruit" asks the model
    be = FakeScorer("fake-1", record=rec)
    trs = evaluate(few, ["model"], lambda t: be)
    assert [t.success for t in trs] == [True, True]
    assert rec.read_text().count('"scores"') == 12  # one question per candidate in desk
    r = CliRunner().invoke(app, ["eval", "--split", "dev", "--category", "subset", "-p", "model,reader",
                                 "-b", "replay", "--replay", str(rec), "--no-paper", "--json"],
                           env={"OSDAG_LLM_CONFIG": ""})
    assert r.exit_code == 0, r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)
    out = json.loads(r.output)
    by = {(x["arm"], x["category"]): x for x in out["rows"]}
    # subset dev: 4 cases; only "the fruit" needs the model; the reader alone misses it
    assert (by[("model", "subset")]["successes"], by[("model", "subset")]["n"]) == (4, 4)
    assert (by[("reader", "subset")]["successes"], by[("reader", "subset")]["n"]) == (3, 4)
    fruit = [t for t in out["trials"] if t["case"] == "subset-d3" and t["arm"] == "model"][0]
    assert fruit["success"] and fruit["attempts"] == 1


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
