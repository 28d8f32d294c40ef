"""The instruction reader and its checks, on sentences worked by hand against the
shipped scenes (no model): what is named, excepted, ordered, where it goes, how drawers
are left; and the open questions left for a model."""

from __future__ import annotations

from pathlib import Path

import pytest

from osdag.llm.instruction import _closure, read
from osdag.llm.meaning import Meaning, Move
from osdag.files.load import load_scene

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.usefixtures("no_user_llm_settings")


def scene(name):
    p = ROOT / "benchmarks" / "instructions" / "scenes" / f"{name}.yaml"
    return load_scene(p if p.exists() else ROOT / "examples" / "scenes" / f"{name}.yaml")


CUBES = ("red_cube", "blue_cube", "green_cube", "yellow_cube")


@pytest.mark.parametrize("text", [
    "Put each cube into the bowl of the same colour.",
    "Sort the cubes into the bowls by colour.",
    "Every cube goes in its matching bowl.",
    "Put each block into the tray of its colour.",  # renamed kinds: synonyms
    "Put all the cubes in their own bowls.",
])
def test_same_colour_sorting_in_other_words(text):
    r = read(text, scene("task1"))
    assert sorted(r.moved) == sorted(CUBES) and r.untouched == () and r.order == []
    assert r.places == {c: c.replace("cube", "bowl") for c in CUBES}
    assert r.settled


def test_crossed_assignments_follow_the_words_not_the_colours():
    r = read("Put the red cube in the blue bowl and the blue cube in the red bowl.", scene("task1"))
    assert r.places == {"red_cube": "blue_bowl", "blue_cube": "red_bowl"}
    assert r.moved == ("red_cube", "blue_cube")


@pytest.mark.parametrize("text, moved, stay", [
    ("Put everything except the banana into the box.", ("apple", "cup"), ("banana",)),
    ("Put everything in the box apart from the cup.", ("apple", "banana"), ("cup",)),
    ("Put the apple and the banana into the box. Do not touch the cup.", ("apple", "banana"), ("cup",)),
    ("Put the apple and the banana into the box, but leave the cup where it is.", ("apple", "banana"), ("cup",)),
])
def test_negations_keep_objects_still(text, moved, stay):
    r = read(text, scene("task4"))
    assert set(r.moved) == set(moved) and r.untouched == stay
    assert all(r.places[o] == "box" for o in moved)


def test_except_the_red_one_and_but_not_the_green_one():
    r = read("Put each cube into the bowl of the same colour, except the red one.", scene("task1"))
    assert r.untouched == ("red_cube",) and set(r.moved) == set(CUBES) - {"red_cube"}
    r = read("Sort all the cubes by colour except the orange and the purple ones.", scene("task2"))
    assert set(r.untouched) == {"orange_cube", "purple_cube"} and len(r.moved) == 4


@pytest.mark.parametrize("text, order", [
    ("First put the cup in the box, then the apple, then the banana.", [("cup", "apple"), ("apple", "banana")]),
    ("Put the banana into the box first, after that the cup, and finally the apple.",
     [("banana", "cup"), ("cup", "apple")]),
    ("Put the cup into the box before the apple.", [("cup", "apple")]),
    ("Before you put the banana in the box, put the apple in the box.", [("apple", "banana")]),
    ("Put the cup in the box after the banana is in the box.", [("banana", "cup")]),
    ("Into the box go the apple, the banana and the cup, one after the other in that order.",
     [("apple", "banana"), ("banana", "cup")]),
])
def test_order_words_become_order(text, order):
    r = read(text, scene("task4"))
    # the same order, whatever pairs it takes to say it ("first" adds the implied ones)
    assert _closure([(b, a) for a, b in r.order]) == _closure([(b, a) for a, b in order])
    assert all(r.places[o] == "box" for o in r.moved)


def test_first_and_last_next_to_a_theme():
    r = read("Pack the box: apple first, then the banana, and the cup last.", scene("task4"))
    # "pack the box": the box is where things go
    assert r.places == {"apple": "box", "banana": "box", "cup": "box"}
    assert {("apple", "banana"), ("banana", "cup")} <= set(r.order)


def test_nested_containers_and_drawer_states():
    sc = scene("kitchen")
    r = read("Put the pear in the bowl, then put the bowl into the drawer and leave the drawer open.", sc)
    assert r.places == {"pear": "bowl", "bowl": "drawer"} and r.order == [("pear", "bowl")]
    assert r.states == {"drawer": True}
    m = r.meaning()
    assert m.moves == (Move("pear", "bowl"), Move("bowl", "drawer", ("pear",))) and m.states == {"drawer": True}
    assert read("Put the pear in the drawer, then shut it.", sc).states == {"drawer": False}
    assert read("Open the drawer.", sc).states == {"drawer": True}
    two = scene("twodrawers")
    r = read("Put the red cube into the top drawer but don't close it.", two)
    assert r.places == {"red_cube": "top_drawer"} and r.states == {"top_drawer": True}
    r = read("Put the cup in the top drawer and close it.", two)
    assert r.states == {"top_drawer": False}


def test_a_word_for_no_kind_of_the_scene_is_an_open_question():
    r = read("Put the groceries into the basket.", scene("desk"))
    assert not r.settled and r.moved == ()
    q = r.questions[0]
    assert (q.kind, q.phrase, q.many) == ("members", "grocery", True)
    assert "apple" in q.options and "basket" not in q.options
    m = r.meaning({q.key: ("apple", "banana")})
    assert {(x.object, x.destination) for x in m.moves} == {("apple", "basket"), ("banana", "basket")}


def test_policy_clauses_about_handing_over_name_nothing():
    r = read("Put each cube into the bowl of the same colour; hand a cube over when its bowl is out of reach.",
             scene("task5"))
    assert len(r.moved) == 6 and r.settled


def test_robot_sides_filter_what_is_named():
    r = read("Only the cubes on arm_b's side need sorting: green, orange and yellow into their bowls.",
             scene("task5"))
    assert set(r.moved) == {"green_cube", "orange_cube", "yellow_cube"}


def test_the_checks_name_each_disagreement():
    r = read("Put everything except the banana into the box, then the cup.", scene("task4"))
    assert set(r.moved) == {"apple", "cup"} and r.order == [("apple", "cup")]
    wrong = Meaning((Move("banana", "box"), Move("cup", "apple")))
    found = r.check(wrong)
    assert found == [
        ("named", "the instruction asks to move apple, and the answer leaves it where it is"),
        ("negated", "the instruction says to leave banana alone, and the answer moves it into box"),
        ("place", "the instruction puts cup into box, not into apple"),
    ]
    right = Meaning((Move("apple", "box"), Move("cup", "box", ("apple",))))
    assert r.check(right) == []
    unordered = Meaning((Move("apple", "box"), Move("cup", "box")))
    assert r.check(unordered) == [
        ("order", 'the instruction puts apple before cup: the move of cup needs "after": ["apple"]')]
    extra = Meaning((Move("apple", "box"), Move("cup", "box", ("apple",)), Move("box", "cup")))
    assert ("extra", "the instruction does not ask to move box") in r.check(extra)
