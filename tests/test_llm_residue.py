"""Every content word is read by a pass or asked about (`osdag.llm.residue`): a
restriction, a side, a relation, a condition the reader does not consume becomes a
question naming those words, never a plan that drops them; words that change nothing
("carefully", "thanks", a typo of "please") do not stop a plan. Sentences written for
these tests over examples/scenes/task1.yaml (arm_a at y = -0.5 reaches red_cube and
blue_cube, arm_b at y = +0.5 reaches green_cube and yellow_cube)."""

from __future__ import annotations

from pathlib import Path

import pytest

from osdag.errors import NeedsAnswer
from osdag.files.load import load_scene
from osdag.llm.meaning import explain
from osdag.llm.planner import make_plan

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.usefixtures("no_user_llm_settings")


def _scene(name="task1"):
    return load_scene(ROOT / f"examples/scenes/{name}.yaml")


def _asked(instruction, scene="task1"):
    with pytest.raises(NeedsAnswer) as e:
        make_plan(instruction, _scene(scene), None, method="read", chooser="none")
    return [q.phrase for q in e.value.questions]


@pytest.mark.parametrize("instruction, phrase", [
    ("Put the cubes on the left side in the blue bowl.", "on the left side"),
    ("Put the cubes on the right into the green bowl.", "on the right"),
    ("Put the cubes that arm_b cannot reach in the red bowl.", "that arm_b cannot reach"),
    ("Put the cubes that arm_b can't reach into the yellow bowl.", "that arm_b can't reach"),
    ("Put the red cube in the blue bowl, but only after lunch.", "lunch"),
    ("Put the red cube in the blue bowl upside down.", "upside"),
    ("Wash the red cube in the blue bowl.", "Wash"),
    ("Put the cubes which are far from the bowls into the red bowl.", "far from"),
    ("On the left side, put the red cube in the blue bowl.", "On the left side"),  # its own clause, but a side
    ("Put the red cube in the blue bowl, but only after lunch.", "lunch"),  # a clause of when, never an aside
])
def test_words_no_pass_read_are_asked_by_name_and_nothing_is_planned(instruction, phrase):
    phrases = _asked(instruction)
    assert any(phrase.lower() in p.lower() for p in phrases), phrases


def test_a_robots_reach_said_as_a_relative_clause_is_read_not_asked():
    res = make_plan("Put the cubes that arm_b can reach in the red bowl.", _scene(), None,
                    method="read", chooser="none")
    assert sorted(res.meaning.moved) == ["green_cube", "yellow_cube"]  # arm_b's half, y > 0


@pytest.mark.parametrize("instruction", [
    "Carefully put the red cube in the blue bowl, thanks.",
    "Put the red cube in the blue bowl as fast as you can.",
    "Plase put the red cube in the blue bowl, thnaks.",  # typos of "please" and "thanks"
    "Put the red cube right into the blue bowl.",
    "Put the red cube into the blue bowl without spilling anything.",
    # asides: a clause about no thing, a wrapper before the command
    "Put the red cube in the blue bowl, that would be great.",
    "When you have a moment, put the red cube in the blue bowl.",
    "Quick task for you: put the red cube in the blue bowl. Thank you so much!",
    "Do me a favour and put the red cube in the blue bowl.",
    "Be a dear and put the red cube in the blue bowl.",
    "I would really appreciate it if you put the red cube in the blue bowl.",
])
def test_words_that_change_nothing_do_not_stop_a_plan(instruction):
    res = make_plan(instruction, _scene(), None, method="read", chooser="none")
    assert explain(res.meaning) == "red_cube into blue_bowl"


def test_answering_none_plans_without_the_words():
    (phrase,) = _asked("Put the red cube in the blue bowl upside down.")
    res = make_plan("Put the red cube in the blue bowl upside down.", _scene(), None, method="read",
                    chooser="none", answers={phrase: []})
    assert explain(res.meaning) == "red_cube into blue_bowl"


@pytest.mark.parametrize("instruction, scene, phrase", [
    # who may do the work, said and not read: asked, never planned with everyone
    ("The person has gone home, so put the apple in the box.", "task4", "The person has gone home"),  # no person here
    ("Put the cubes in the red bowl, robots only.", "human-robot", "robots only"),
    # contradictions: closed and left open; moved and not to be moved
    ("Close the drawer and leave it open.", "task3", "the drawer"),
    ("Put the banana in the box, but the banana must not be moved.", "task4", "the banana"),
])
def test_what_the_words_forbid_or_contradict_is_asked(instruction, scene, phrase):
    assert any(phrase.lower() in p.lower() for p in _asked(instruction, scene))


@pytest.mark.parametrize("instruction, scene, expected", [
    # gapping: a thing with no verb and no place before a new command goes where the one before put things
    ("Put the apple in the cup, then the banana, then put the cup in the box.", "task4",
     "apple into cup; banana into cup after apple; cup into box after banana"),
    ("Put the red cube in the blue bowl. Then the blue cube. Then the green cube in the yellow bowl.", "task1",
     "red_cube into blue_bowl; blue_cube into blue_bowl after red_cube; green_cube into yellow_bowl after blue_cube"),
])
def test_a_thing_said_alone_before_a_new_command_keeps_the_place_before(instruction, scene, expected):
    res = make_plan(instruction, _scene(scene), None, method="read", chooser="none")
    assert explain(res.meaning) == expected


@pytest.mark.parametrize("instruction, phrase", [
    # a command with no place on a thing a move before it already places: the compiled plan
    # has no move for it, so it was dropped (the plan put the cube in the bowl and stopped)
    ("Move the yellow cube into the green bowl, and afterwards return it.", "return it"),
    ("Put the blue cube in the red bowl, then bring it back.", "bring it back"),
    ("Place the green cube in the yellow bowl and then take it back.", "take it back"),
])
def test_a_command_to_no_place_after_a_move_is_asked_not_dropped(instruction, phrase):
    phrases = _asked(instruction)
    assert any(phrase.lower() in p.lower() for p in phrases), phrases


def test_a_later_command_on_it_with_its_own_place_is_still_planned():
    res = make_plan("Pick up the yellow cube and put it in the green bowl.", _scene(), None, method="read",
                    chooser="none")
    assert explain(res.meaning) == "yellow_cube into green_bowl"
