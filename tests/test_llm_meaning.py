"""The meaning representation and the goals compiler on hand-worked cases: nested
containers, drawers left open or closed, untouched objects, hand-overs asked for or
forbidden, chains of three robots. Expected task lists are worked out by hand from the
scenes' coordinates (reach 0.85 m) and the compiler's rules in its docstring."""

from __future__ import annotations

import dataclasses

from pathlib import Path

import pytest

from osdag.llm.compile import compile_goal, compile_meaning, compile_moves
from osdag.llm.meaning import Meaning, Move, explain, from_goal, parse
from osdag.files.load import load_scene
from osdag.model import Goal, Plan
from osdag.run.sim import simulate
from osdag.core.validate import validate

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "benchmarks" / "instructions" / "scenes"

pytestmark = pytest.mark.usefixtures("no_user_llm_settings")


def scene(name):
    p = BENCH / f"{name}.yaml"
    return load_scene(p if p.exists() else ROOT / "examples" / "scenes" / f"{name}.yaml")


def rows(c):
    return [(t.id, t.robot, t.action, t.object, t.destination, t.dependencies) for t in c.tasks]


def runs(sc, c):
    plan = Plan("p", sc, tuple(c.tasks))
    assert validate(plan) == []
    s = simulate(plan)
    assert s.complete, s.blocked
    return s


NESTED = {"moves": [{"object": "apple", "destination": "cup", "after": []},
                    {"object": "cup", "destination": "drawer", "after": ["apple"]}]}


def test_nested_containers_and_the_drawer_closed_again_when_nothing_is_said():
    sc = scene("kitchen")
    c = compile_moves(NESTED, sc)
    assert c.problems == []
    # apple: only arm_a reaches it; cup and drawer: both. arm_b is idle, so it carries
    # the cup; it opened the drawer, so it closes it again (nothing said about it)
    assert rows(c) == [
        (1, "arm_a", "pick", "apple", None, ()),
        (2, "arm_a", "place", "apple", "cup", (1,)),
        (3, "arm_b", "open", "drawer", None, ()),
        (4, "arm_b", "pick", "cup", None, (2, 3)),
        (5, "arm_b", "place", "cup", "drawer", (2, 3, 4)),
        (6, "arm_b", "close", "drawer", None, (3, 5)),
    ]
    runs(sc, c)
    assert c.routes == {"apple": ["arm_a"], "cup": ["arm_b"]}


def test_leave_the_drawer_open():
    sc = scene("kitchen")
    c = compile_moves(dict(NESTED, states=[{"object": "drawer", "open": True}]), sc)
    assert c.problems == [] and [r[2] for r in rows(c)] == ["pick", "place", "open", "pick", "place"]
    s = runs(sc, c)
    assert s.tasks  # and the world at the end: apple in the cup, the cup in the open drawer
    from osdag.core.validate import roll_forward
    w = roll_forward(Plan("p", sc, tuple(c.tasks))).world
    assert w.where["apple"] == ("in", "cup") and w.where["cup"] == ("in", "drawer")
    assert w.state["drawer"]["open"] is True


def test_a_drawer_that_was_open_is_closed_only_when_asked():
    sc = scene("twodrawers")  # bottom_drawer starts open; the spoon is arm_b's
    put = {"moves": [{"object": "spoon", "destination": "bottom_drawer", "after": []}]}
    c = compile_moves(put, sc)
    assert rows(c) == [(1, "arm_b", "pick", "spoon", None, ()),
                       (2, "arm_b", "place", "spoon", "bottom_drawer", (1,))]
    c = compile_moves(dict(put, states=[{"object": "bottom_drawer", "open": False}]), sc)
    # the idle arm_a closes it once the spoon is in
    assert rows(c)[2] == (3, "arm_a", "close", "bottom_drawer", None, (2,))
    runs(sc, c)


def test_a_state_alone_is_a_plan():
    sc = scene("kitchen")
    c = compile_moves({"moves": [], "states": [{"object": "drawer", "open": True}]}, sc)
    assert c.problems == [] and len(c.tasks) == 1
    assert (c.tasks[0].action, c.tasks[0].object, c.tasks[0].dependencies) == ("open", "drawer", ())
    assert compile_moves({"moves": []}, sc).problems == ["the answer has no moves"]


def test_a_chain_of_three_robots():
    sc = scene("chain3")
    c = compile_moves({"moves": [{"object": "blue_cube", "destination": "basket", "after": []}]}, sc)
    assert rows(c) == [
        (1, "arm_a", "pick", "blue_cube", None, ()),
        (2, "arm_a", "handoff", "blue_cube", "arm_b", (1,)),
        (3, "arm_b", "pick", "blue_cube", None, (2,)),
        (4, "arm_b", "handoff", "blue_cube", "arm_c", (3,)),
        (5, "arm_c", "pick", "blue_cube", None, (4,)),
        (6, "arm_c", "place", "blue_cube", "basket", (5,)),
    ]
    assert c.routes["blue_cube"] == ["arm_a", "arm_b", "arm_c"]
    runs(sc, c)


def test_handoff_asked_for_forbidden_or_routed_by_name():
    sc = scene("kitchen")  # both arms reach the cup and the box
    c = compile_moves({"moves": [{"object": "cup", "destination": "box", "handoff": True}]}, sc)
    assert c.problems == [] and len(c.routes["cup"]) == 2
    assert [t.action for t in c.tasks].count("handoff") == 1
    runs(sc, c)
    c = compile_moves({"moves": [{"object": "cup", "destination": "box", "via": ["arm_b"]}]}, sc)
    assert c.routes["cup"] == ["arm_b"] and {t.robot for t in c.tasks} == {"arm_b"}
    sc5 = scene("task5")  # red_cube is arm_a's, red_bowl arm_b's
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "red_bowl", "handoff": False}]}, sc5)
    assert c.problems == ["no one robot reaches both red_cube and red_bowl: it needs a handoff"]
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "red_bowl", "via": ["arm_b"]}]}, sc5)
    assert c.problems == ["the move of red_cube into red_bowl via arm_b: arm_b cannot pick up red_cube where it is "
                          "(red_cube is reached by arm_a, which could hand it to arm_b)"]
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "red_bowl",
                                  "via": ["arm_a", "arm_b"]}]}, sc5)
    assert c.problems == [] and [t.action for t in c.tasks] == ["pick", "handoff", "pick", "place"]


def test_untouched_objects_and_states_are_checked():
    sc = scene("task4")
    m, problems, _ = parse({"moves": [{"object": "banana", "destination": "box"}], "untouched": ["banana"]}, sc)
    assert problems == ["move 1: banana must stay untouched, yet the answer moves it into box"]
    c = compile_meaning(Meaning((Move("banana", "box"),), ("banana",)), sc)
    assert c.problems == ["banana must stay untouched, yet it is moved into box"]
    _, problems, _ = parse({"moves": [{"object": "apple", "destination": "box"}],
                            "states": [{"object": "box", "open": False}]}, sc)
    assert problems == ["state: box (box) has no open/closed state"]
    _, problems, _ = parse({"moves": [], "states": [{"object": "box", "open": "yes"}]}, sc)
    assert problems == ['state 1: must be {"object": id, "open": true or false}']
    _, problems, _ = parse({"moves": [{"object": "apple", "destination": "box", "handoff": "yes"}]}, sc)
    assert problems == ['move 1: "handoff" must be true or false']


def test_the_mr_round_trips_and_reads_in_words():
    sc = scene("kitchen")
    data = {"moves": [{"object": "apple", "destination": "cup", "after": []},
                      {"object": "cup", "destination": "drawer", "after": ["apple"], "handoff": False}],
            "untouched": ["banana"], "states": [{"object": "drawer", "open": True}]}
    m, problems, repairs = parse(data, sc)
    assert problems == [] and repairs == [] and m.to_data() == data
    assert explain(m) == "apple into cup; cup into drawer after apple; banana untouched; drawer left open"


def test_from_goal_reads_the_goal_states():
    sc = scene("kitchen")
    sc = dataclasses.replace(sc, goal=(Goal("pear", "bowl"), Goal("bowl", "drawer"),
                                       Goal("drawer", None, {"open": True})))
    m = from_goal(sc)
    assert [(x.object, x.destination) for x in m.moves] == [("pear", "bowl"), ("bowl", "drawer")]
    assert m.states == {"drawer": True}
    c = compile_goal(sc)
    assert c.problems == [] and "close" not in [t.action for t in c.tasks]
    s = runs(sc, c)
    assert s.unmet_goals == []


def test_of_plan_reads_the_roll_forward_not_the_task_ids():
    # task ids out of dependency order: the cube goes into the blue bowl first (tasks 5,
    # 6) and then into the red bowl (tasks 1, 2, which wait on 6). The roll-forward ends
    # with it in the red bowl; the last release by id (6) would say the blue one.
    from pathlib import Path

    from osdag.files.load import load_scene
    from osdag.llm.meaning import of_plan
    from osdag.model import Plan, Task

    sc = load_scene(Path(__file__).resolve().parents[1] / "examples/scenes/task1.yaml")
    tasks = (Task(5, "arm_a", "pick", "red_cube", None, ()),
             Task(6, "arm_a", "place", "red_cube", "blue_bowl", (5,)),
             Task(1, "arm_a", "pick", "red_cube", None, (6,)),
             Task(2, "arm_a", "place", "red_cube", "red_bowl", (1,)))
    m = of_plan(Plan("p", sc, tasks))
    assert [(mv.object, mv.destination) for mv in m.moves] == [("red_cube", "red_bowl")]
