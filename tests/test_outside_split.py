"""The outside held-out split (issue 23, round 3): its cases, counted per category by hand
from benchmarks/instructions/outside/, every key reachable on its scene, and the split
name beside the others (`osdag eval --split test,reworded,fresh,outside`)."""

from __future__ import annotations

from collections import Counter
from dataclasses import replace

import pytest
from test_llm_eval import assert_reachable, eval_first

from osdag.core.world import reach_matrix
from osdag.llm.bench import default_folder, judge, load_cases, load_splits, parse_splits
from osdag.llm.compile import compile_meaning
from osdag.llm.meaning import Meaning, Move, from_goal
from osdag.model import Plan

#: counted by hand in the case files (one file per category)
PER_CATEGORY = {"question": 21, "peer": 9, "everyday": 7, "exception": 6, "reference": 6, "revise": 6,
                "drawer": 5, "order": 5, "paper": 5, "sequence": 5, "subset": 5, "crossed": 4,
                "distractor": 4, "handoff": 4, "nested": 4, "paraphrase": 4, "renamed": 4, "three": 4}


@pytest.fixture(scope="module")
def outside():
    return load_cases(default_folder(), split="outside")


def test_the_outside_split_has_its_cases_in_every_category(outside):
    assert len(outside) == 108 == sum(PER_CATEGORY.values())
    assert all(c.split == "outside" and c.id.split("-")[1].startswith("o") for c in outside)
    assert Counter(c.category for c in outside) == PER_CATEGORY
    others = (load_cases(default_folder()) + load_cases(default_folder(), split="reworded")
              + load_cases(default_folder(), split="fresh"))
    assert set(PER_CATEGORY) == {c.category for c in others}  # the same 18 categories
    qs = [c for c in outside if c.expect == "question"]
    assert len(qs) == 21 and {c.category for c in qs} == {"question"} and all(c.phrases for c in qs)
    seen = {c.instruction.lower().strip(" .") for c in others}  # no instruction repeats another split's
    assert not [c.id for c in outside if c.instruction.lower().strip(" .") in seen]
    assert not [c.id for c in others if c.split == "outside"]  # and none leaks into them


def test_every_outside_key_is_reachable_with_its_order_and_its_agents(outside):
    assert_reachable(outside)  # the goal and what stays, as for the other splits
    ordered = by = 0
    for c in (c for c in outside if c.expect == "plan"):
        before: dict[str, list[str]] = {}
        for a, b in c.order:
            before.setdefault(b, []).append(a)
        m = from_goal(c.scene)
        m = Meaning(tuple(Move(x.object, x.destination, tuple(before.get(x.object, ()))) for x in m.moves),
                    (), m.states)
        comp = compile_meaning(m, c.scene)
        tasks = list(comp.tasks)
        reach = reach_matrix(c.scene)
        for o, agent in c.by:  # the agent named reaches the thing and its place: give it the work
            dest = next(g.inside for g in c.goal if g.object == o)
            assert reach[(agent, o)][1] and reach[(agent, dest)][1], (c.id, o, agent)
            tasks = [replace(t, robot=agent) if t.object == o else t for t in tasks]
        v = judge(Plan(c.id, c.scene, tuple(tasks)), c)
        assert comp.problems == [] and v.success, (c.id, v.problems)
        ordered += bool(c.order)
        by += bool(c.by)
    assert (ordered, by) == (16, 4)  # nested 4, order 5, sequence 5, paper-o3, reference-o4; 4 with by


def test_outside_is_a_split_name_beside_the_others():
    assert parse_splits("test,reworded,fresh,outside") == ["test", "reworded", "fresh", "outside"]
    assert parse_splits("all") == ["dev", "test"]  # all is still dev and test only
    cs = load_splits(default_folder(), ["test", "fresh", "outside"], categories=["nested"])
    assert [c.split for c in cs] == ["test"] * 5 + ["fresh"] * 3 + ["outside"] * 4
    r = eval_first("test,reworded,fresh,outside", "question")
    # four columns side by side; "first" writes nothing and asks nothing
    assert "question         0/21 w0     0/21 w0     0/18 w0     0/21 w0" in r.output
    assert "first     outside     21   0.0%           0     0            0/21                  0" in r.output
    # held to the held-out target in the done-when table
    assert "first     outside     21   0.0%    95%    0 ( 0.0%)     0            0/21   no" in r.output


def test_an_outside_case_file_with_another_split_is_refused_by_name(tmp_path):
    from osdag.errors import OsdagError

    (tmp_path / "outside").mkdir()
    (tmp_path / "outside" / "x.yaml").write_text(
        "category: order\ncases:\n  - {id: a, split: fresh, scene: s.yaml, instruction: x, judge: {}}\n")
    with pytest.raises(OsdagError, match=r"x.yaml: case a: split must be outside, not 'fresh'"):
        load_cases(tmp_path, split="outside")
    with pytest.raises(OsdagError, match="no outside cases here"):
        load_cases(tmp_path / "outside", split="outside")
