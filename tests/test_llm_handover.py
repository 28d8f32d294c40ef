"""Handoffs the instruction asks for, read without a model (`osdag.llm.handover`), on
examples/scenes/task4.yaml: the apple and the cup lie on arm_a's half, the banana on
arm_b's, the box between the arms; handoff points by default. Worked by hand."""

from __future__ import annotations

from pathlib import Path

import pytest

from osdag.files.load import load_scene
from osdag.llm.instruction import read

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.usefixtures("no_user_llm_settings")


def task(n):
    return load_scene(ROOT / "examples" / "scenes" / f"task{n}.yaml")


def vias(text, n=4):
    r = read(text, task(n))
    assert r.settled, [q.text for q in r.questions]
    return {m.object: (m.destination, m.via) for m in r.meaning().moves}


@pytest.mark.parametrize("text, obj, via", [
    ("Give the apple to the other arm and put it in the box", "apple", ("arm_a", "arm_b")),
    ("Hand the apple to arm_b and put it in the box.", "apple", ("arm_a", "arm_b")),
    ("Hand the apple over to arm_b and put it into the box.", "apple", ("arm_a", "arm_b")),
    ("Give the banana to the other arm and have it put the banana in the box.", "banana", ("arm_b", "arm_a")),
    ("arm_a hands the apple to arm_b, and arm_b puts it in the box.", "apple", ("arm_a", "arm_b")),
    ("arm_b hands the banana to arm_a, then arm_a puts it in the box.", "banana", ("arm_b", "arm_a")),
    # a named robot that cannot reach it: the one robot that does hands it over
    ("Have arm_b put the apple in the box.", "apple", ("arm_a", "arm_b")),
])
def test_an_explicit_handoff_is_planned_never_dropped(text, obj, via):
    assert vias(text) == {obj: ("box", via)}


def test_a_robot_that_reaches_it_puts_it_away_itself():
    assert vias("Have arm_a put the apple in the box.") == {"apple": ("box", ("arm_a",))}


@pytest.mark.parametrize("text, n, phrase", [
    ("Give the apple to arm_c and put it in the box.", 4, "arm_c"),  # no arm_c here
    ("Give the red cube to the other arm and put it in the green bowl.", 2, "the other arm"),  # two others
    ("arm_a hands the apple to arm_b, and arm_a puts it in the box.", 4, "arm_b"),  # who puts it away?
    ("Give the banana to arm_b and put it in the box.", 4, "arm_b"),  # arm_b has it: who gives it?
])
def test_a_handoff_the_scene_does_not_settle_is_asked(text, n, phrase):
    r = read(text, task(n))
    assert [q.phrase for q in r.questions] == [phrase]


def test_without_a_handoff_point_it_is_asked_or_refused_never_dropped():
    from dataclasses import replace

    from osdag.llm.compile import compile_moves

    sc = replace(task(4), handoff_defaults=False)  # task4 declares no handoff point of its own
    r = read("Give the apple to the other arm and put it in the box", sc)
    assert [q.phrase for q in r.questions] == ["the other arm"]
    assert "no handoff point" in r.questions[0].text
    r = read("Have arm_b put the apple in the box.", sc)  # no giver: arm_b alone, refused with the reason
    assert r.settled and r.meaning().moves[0].via == ("arm_b",)
    c = compile_moves(r.meaning().to_data(), sc)
    assert c.problems == ["the move of apple into box via arm_b: arm_b cannot pick up apple where it is "
                          "(apple is reached by arm_a; no handoff point joins it to arm_b)"]
