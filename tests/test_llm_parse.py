"""The clause structure the reader puts in plain order (`osdag.llm.parse`): corrections,
retractions, ellipses, relative clauses, nouns as verbs, exception and order words.
Sentences written for these tests (not the benchmark's)."""

from __future__ import annotations

from pathlib import Path

import pytest

from osdag.errors import NeedsAnswer
from osdag.files.load import load_scene
from osdag.llm.meaning import explain
from osdag.llm.planner import make_plan

ROOT = Path(__file__).resolve().parents[1]


def scene_path(scene: str) -> Path:
    shipped = ROOT / f"examples/scenes/{scene}.yaml"
    return shipped if shipped.exists() else ROOT / f"benchmarks/instructions/scenes/{scene}.yaml"


def meaning(instruction: str, scene: str) -> str:
    sc = load_scene(scene_path(scene))
    res = make_plan(instruction, sc, None, method="read", chooser="none")
    assert res.ok, res.problems
    return explain(res.meaning)


@pytest.mark.parametrize("instruction, scene, expected", [
    # corrections: a place, a thing, a place with "one", a whole command
    ("Put the red cube in the green bowl, no wait, the blue bowl.", "task1", "red_cube into blue_bowl"),
    ("Put the yellow cube, sorry, the green cube, into the red bowl.", "task1", "green_cube into red_bowl"),
    ("Put the blue cube in the red bowl, no, in the blue one.", "task1", "blue_cube into blue_bowl"),
    ("Put the apple in the box. Actually no, put the banana in instead.", "task4", "banana into box"),
    # relative clauses
    ("Put the cube that is yellow into the bowl that is green.", "task1", "yellow_cube into green_bowl"),
    # ellipsis: a preposition with nothing after it takes the last place
    ("Put the apple in the box, then put the banana in too.", "task4", "apple into box; banana into box after apple"),
    ("Put the cup into the box. When that's done, put the apple in as well.", "task4",
     "cup into box; apple into box after cup"),
    # a noun as a verb
    ("Box the banana.", "task4", "banana into box"),
    # exception words
    ("Put all but the red cube into their bowls.", "task1",
     "blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl; red_cube untouched"),
    ("Forget the cup; put the apple and the banana in the box.", "task4", "apple into box; banana into box; cup untouched"),
    # order words
    # a clause that names only the holder to fill: everything goes in, in the order said
    ("Fill the box, starting with the cup and finishing with the apple.", "task4",
     "apple into box after cup, banana; cup into box; banana into box after cup"),
    ("Put the apple into the box, then put the cup in the box, and finally put the banana in it.", "task4",
     "apple into box; cup into box after apple; banana into box after cup"),
    # "it" after a verb of moving: the last thing named
    ("Take the cup and put it in the box.", "task4", "cup into box"),
    # the rest, a landmark, a summary, a reciprocal
    ("Put the apple in the cup and everything else in the box.", "task4", "apple into cup; banana into box"),
    ("Put the green cube into the yellow bowl and the others into the red bowl.", "task1",
     "green_cube into yellow_bowl; red_cube into red_bowl; blue_cube into red_bowl; yellow_cube into red_bowl"),
    ("Put three things in the box: the apple, the banana and the cup.", "task4",
     "apple into box; banana into box; cup into box"),
    ("Put the red and green cubes in each other's bowls.", "task1",
     "red_cube into green_bowl; green_cube into red_bowl"),
    # more order, state and correction words
    ("Put the banana in the box prior to the apple.", "task4", "banana into box; apple into box after banana"),
    ("Put the apple, the banana and the cup into the box, in this sequence.", "task4",
     "apple into box; banana into box after apple; cup into box after banana"),
    ("Put the blue cube in the blue bowl once the red cube is in the red bowl.", "task1",
     "red_cube into red_bowl; blue_cube into blue_bowl after red_cube"),
    ("Put the apple in the drawer and leave the drawer ajar.", "task3", "apple into drawer; drawer left open"),
    ("Put the red cube in the blue bowl. Never mind, put it in the green bowl.", "task1", "red_cube into green_bowl"),
    ("Put the red cube in the blue bowl - scratch that - in the yellow bowl.", "task1", "red_cube into yellow_bowl"),
    ("Every cube goes into the bowl that matches its colour.", "task1",
     "red_cube into red_bowl; blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl"),
    ("Put the red cube in the blue bowl... actually, make it the green bowl.", "task1", "red_cube into green_bowl"),
    ("Put the blue cube into the red bowl. Wait, no: the yellow bowl.", "task1", "blue_cube into yellow_bowl"),
    ("Put the red cube in the green bowl. Sorry, I meant the blue bowl.", "task1", "red_cube into blue_bowl"),
    ("Put the apple in the box. On second thought, put the banana in the box instead.", "task4", "banana into box"),
    ("Put the cup in the box, or rather the apple.", "task4", "apple into box"),
    ("Put the banana in the box and, when you have done that, the apple.", "task4",
     "banana into box; apple into box after banana"),
    ("Put the red cube into the blue bowl and the remaining cubes into their own bowls.", "task1",
     "red_cube into blue_bowl; blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl"),
    ("Can you move the yellow cube to the red bowl without touching the other cubes?", "task1",
     "yellow_cube into red_bowl; red_cube, blue_cube, green_cube untouched"),
    ("Put all four cubes into the red bowl.", "task1",
     "red_cube into red_bowl; blue_cube into red_bowl; green_cube into red_bowl; yellow_cube into red_bowl"),
    ("Place each block in the dish whose colour matches it.", "task1",
     "red_cube into red_bowl; blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl"),
    ("Open the drawer, put the cup in, and close it again.", "task3", "cup into drawer; drawer left closed"),
    ("Please put the red cube into the blue bowl and the blue cube into the red one.", "task1",
     "red_cube into blue_bowl; blue_cube into red_bowl"),
    ("Put the red cube in the blue bowl and vice versa.", "task1", "red_cube into blue_bowl; blue_cube into red_bowl"),
    ("Load the cup and the banana into the box.", "task4", "cup into box; banana into box"),
    ("The box should hold the apple and the cup.", "task4", "apple into box; cup into box"),
    ("The banana goes in the box first, the cup second, the apple third.", "task4",
     "banana into box; cup into box after banana; apple into box after cup, banana"),
    ("Put the apple in the box. Next, the banana. Last of all, the cup.", "task4",
     "apple into box; banana into box after apple; cup into box after apple, banana"),
    # green_cube (0.35, 0.3) is 0.25 m from the green bowl (0.2, 0.1); the next, red_cube, 0.47 m
    ("Whichever cube is nearest to the green bowl goes into it.", "task1", "green_cube into green_bowl"),
    ("First open the drawer, then put the banana in it, then close it.", "task3", "banana into drawer; drawer left closed"),
    ("Put the apple into the box. Afterwards, put the cup into the box.", "task4", "apple into box; cup into box after apple"),
    ("Put the red cube in the blue bowl, I mean the green one.", "task1", "red_cube into green_bowl"),
    ("Put the red cube, er, the blue cube, in the red bowl.", "task1", "blue_cube into red_bowl"),
    ("Put the yellow cube in the green bowl. Correction: the red bowl.", "task1", "yellow_cube into red_bowl"),
    ("Put the red cube in the blue bowl. Scratch that, leave the red cube where it is and put the green cube "
     "in the blue bowl.", "task1", "green_cube into blue_bowl; red_cube untouched"),
    ("Put the apple and the banana in the box. Actually, leave the banana.", "task4", "apple into box; banana untouched"),
    ("Put the cup and the apple in the box. Oh, not the cup.", "task4", "apple into box; cup untouched"),
    ("Put the banana in the box. Wait, put the apple in the box too.", "task4", "banana into box; apple into box"),
    ("Put everything in the box, not the cup.", "task4", "apple into box; banana into box; cup untouched"),
    ("The blue bowl gets the red cube.", "task1", "red_cube into blue_bowl"),
    ("Put the apple in the drawer; the drawer must stay open afterwards.", "task3", "apple into drawer; drawer left open"),
    ("Place the cubes in the bowls matching their colours.", "task1",
     "red_cube into red_bowl; blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl"),
    ("Place each of the cubes into its own colour's bowl.", "task1",
     "red_cube into red_bowl; blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl"),
    ("Put the red cube into the blue bowl and make sure the green cube stays where it is.", "task1",
     "red_cube into blue_bowl; green_cube untouched"),
    ("Put the red cube in the blue bowl, thanks a lot!", "task1", "red_cube into blue_bowl"),
    # "the bottom one": the one id whose first word it is
    ("Put the spoon in the top drawer and the apple in the bottom one.", "twodrawers",
     "spoon into top_drawer; apple into bottom_drawer"),
    # opening first is a step, not how to leave the drawer (the compiler closes what it opened)
    ("Put the cup into the drawer, but first open it.", "task3", "cup into drawer; drawer left open"),  # asked opened, never closed (dev sequence-d32)
    # "the red one" with no kind before: the red thing, not the red bowl
    ("Drop the red one in the blue bowl.", "task1", "red_cube into blue_bowl"),
    # blue_cube is 0.25 m from the blue bowl, the next cube (yellow) 0.46 m: clearly nearest
    ("Put the cube next to the blue bowl into the green bowl.", "task1", "blue_cube into green_bowl"),
    # categories of kinds: the fruit (a mass noun: all of it), the toys; colour groups
    ("Put all the fruit into the box.", "task4", "apple into box; banana into box"),
    ("Put the fruits on the plate.", "kitchen", "apple into plate; pear into plate; banana into plate"),
    ("Put the toys in the basket.", "desk", "teddy into basket; toy_car into basket"),
    ("Put the cool-coloured cubes in their own bowls.", "task2",
     "blue_cube into blue_bowl; green_cube into green_bowl; purple_cube into purple_bowl"),
    # exceptions and retractions in other words
    ("Everything goes in the box besides the cup.", "task4", "apple into box; banana into box; cup untouched"),
    ("Put the apple and the cup in the box. Actually, forget the cup.", "task4", "apple into box; cup untouched"),
    ("Put the banana in the box. Cancel that, put the apple in the box.", "task4", "apple into box"),
    ("Put the green cube in the red bowl - correction, in the yellow bowl.", "task1", "green_cube into yellow_bowl"),
    ("Put the red cube in the green bowl; wait, actually the blue bowl.", "task1", "red_cube into blue_bowl"),
    ("Put every cube except the green one into its own bowl, barring the yellow one too.", "task1",
     "red_cube into red_bowl; blue_cube into blue_bowl; green_cube, yellow_cube untouched"),
    ("Sort the cubes into same-coloured bowls, leaving out the red cube.", "task1",
     "blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl; red_cube untouched"),
    # order words: initially / later, once you've, when you're done; sorting after a place
    ("Initially put the cup into the box, and later the banana.", "task4", "cup into box; banana into box after cup"),
    ("Put the cup in the box once you've put the banana in the box.", "task4", "cup into box after banana; banana into box"),
    ("Please put the red cube in the blue bowl, then, when you're done, the green cube in the yellow bowl.", "task1",
     "red_cube into blue_bowl; green_cube into yellow_bowl after red_cube"),
    ("Put the orange cube in the orange bowl first and then sort the others by colour.", "task2",
     "orange_cube into orange_bowl; red_cube into red_bowl after orange_cube; blue_cube into blue_bowl after orange_cube; "
     "green_cube into green_bowl after orange_cube; yellow_cube into yellow_bowl after orange_cube; "
     "purple_cube into purple_bowl after orange_cube"),
    # "do the same with": the last command for other things (a literal place, or a relation)
    ("Put the apple in the box and do the same with the banana.", "task4", "apple into box; banana into box"),
    ("Put the red cube in its own bowl, and do the same for the others.", "task1",
     "red_cube into red_bowl; blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl"),
    # "the red things": the colour said filters the things; "the brown thing": the only one
    ("Put the red things in the basket.", "desk", "red_cube into basket; apple into basket; toy_car into basket"),
    ("Put the brown thing in the basket.", "desk", "teddy into basket"),
    # a correction to a container is a place; "wait" and "I meant" anywhere
    ("Put the teddy in the basket, no, the box.", "desk", "teddy into box"),
    ("Put the red cube in the blue bowl - wait, I meant the green bowl.", "task1", "red_cube into green_bowl"),
    # a condition said first: its own step, then the command
    ("As soon as the cup is in the box, put the banana in it.", "task4", "cup into box; banana into box after cup"),
    ("Before anything else put the apple in the box, then the cup and the banana.", "task4",
     "apple into box; cup into box after apple; banana into box after apple"),
    # what is not to move, said other ways (each of these wrote a wrong plan)
    ("Instead of the banana, put the apple in the box.", "task4", "apple into box; banana untouched"),
    ("Put the apple rather than the banana in the box.", "task4", "apple into box; banana untouched"),
    ("Put neither the cup nor the banana in the box, only the apple.", "task4", "apple into box; cup, banana untouched"),
    ("Put the apple in the box, but not before the banana is in it.", "task4", "banana into box; apple into box after banana"),
    # "the same colour as", "the same bowl", "Oh, except …" after the command
    ("Put the things of the same colour as the apple in the basket.", "desk",
     "red_cube into basket; toy_car into basket; apple untouched"),
    ("Put the red cube in the blue bowl and the green cube in the same bowl.", "task1",
     "red_cube into blue_bowl; green_cube into blue_bowl"),
    ("Put everything in the box. Actually, except the cup.", "task4", "apple into box; banana into box; cup untouched"),
    # corrections said other ways; a dash is a clause break (both wrote wrong plans)
    ("Put the red cube in the blue bowl; change that to the yellow bowl.", "task1", "red_cube into yellow_bowl"),
    ("Put the cup in the box, actually make it the apple.", "task4", "apple into box"),
    ("Put the red cube in the blue bowl. No! The green bowl.", "task1", "red_cube into green_bowl"),
    ("Put the blue cube \u2014 no, the red cube \u2014 in the green bowl.", "task1", "red_cube into green_bowl"),
    ("put all the blocks in their matching colored bowls", "task1",
     "red_cube into red_bowl; blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl"),
    # the rest said other ways
    ("Put the red cube in the blue bowl and the rest of them in the green bowl.", "task1",
     "red_cube into blue_bowl; blue_cube into green_bowl; green_cube into green_bowl; yellow_cube into green_bowl"),
    ("Put the apple in the cup; what's left goes in the box.", "task4", "apple into cup; banana into box"),
    ("Put the apple in the box and then put the banana on top of it.", "task4", "apple into box; banana into box after apple"),
    ("Put the apple in the box; once it's in, put the cup in the box.", "task4", "apple into box; cup into box after apple"),
    # a size that picks nothing out among one: "the little car" is the only car
    ("Put the little car in the box.", "desk", "toy_car into box"),
    ("Pop the pear and the apple onto the plate.", "kitchen", "pear into plate; apple into plate"),
    # the former / the latter: the first / second of the last two things named; a landmark "it"
    ("Put the apple and the banana in the box, the latter first.", "task4", "apple into box after banana; banana into box"),
    ("Put the apple and the banana in the box, the former first.", "task4", "apple into box; banana into box after apple"),
    # green_cube (.35, .3) is .25 m from green_bowl (.2, .1), .49 m from red_bowl (.15, -.15)
    ("Place the green block in the bowl closest to it.", "task1", "green_cube into green_bowl"),
    # corrections: fillers, "forget it", "undo that", "or no", an addition after a marker
    ("Put the cup in the box. Hmm, no, put the apple there instead.", "task4", "apple into box"),
    ("Put the apple, um, the banana in the box.", "task4", "banana into box"),
    ("Put the banana in the box. Forget it, put the cup in the box.", "task4", "cup into box"),
    ("Put the apple in the box. Undo that. Put the banana in the box.", "task4", "banana into box"),
    ("Put the red cube into the green bowl, or no, the yellow one.", "task1", "red_cube into yellow_bowl"),
    ("Put the banana in the box. Oh, and the apple as well.", "task4", "banana into box; apple into box"),
    ("Put the red cube in the blue bowl, and never the green cube.", "task1", "red_cube into blue_bowl; green_cube untouched"),
    # a phrase restricted by a robot: what it reaches (task1: arm_a the y < 0 half); all four were moved
    ("Put arm_a's cubes in the green bowl.", "task1", "red_cube into green_bowl; blue_cube into green_bowl"),
    ("Put the cubes that arm_b can reach into the red bowl.", "task1", "green_cube into red_bowl; yellow_cube into red_bowl"),
    ("Put the cubes closest to arm_a into the yellow bowl.", "task1", "red_cube into yellow_bowl; blue_cube into yellow_bowl"),
    # a list said, then "all" and the place: the list goes there (a cycle of "after" lists before)
    ("Start with the banana, then the apple, then the cup, all into the box.", "task4",
     "banana into box; apple into box after banana; cup into box after apple, banana"),
    # drawers said other ways: pulled open / pushed closed, upper / lower, "ends up closed"
    ("Pull the drawer open, put the banana inside and push it closed.", "task3", "banana into drawer; drawer left closed"),
    ("Put the spoon in the upper drawer.", "twodrawers", "spoon into top_drawer"),
    ("Put everything in the drawer and make sure the drawer ends up closed.", "task3",
     "red_cube into drawer; cup into drawer; apple into drawer; banana into drawer; drawer left closed"),
    # typos of the everyday words the readings turn on ("leavng out" moved the red cube)
    ("Sort the cubes by colour, leavng out the red one.", "task1",
     "blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl; red_cube untouched"),
    ("Put evreything in the box.", "task4", "apple into box; cup into box; banana into box"),
    # a thing's holder by possessive or "of" (its colour's holder), colour relatives
    ("Put the red cube into the blue cube's bowl.", "task1", "red_cube into blue_bowl"),
    ("Move the red cube to the bowl of the blue cube.", "task1", "red_cube into blue_bowl"),
    ("Put the cube whose colour is green in the bowl whose colour is red.", "task1", "green_cube into red_bowl"),
    # "the other red things": the colour said filters the rest too (8 objects were moved)
    ("Put the red cube in the basket and the other red things in the box.", "desk",
     "red_cube into basket; apple into box; toy_car into box"),
    # politeness that conditions nothing
    ("I'd like you to place each block in the dish of its colour, if you can.", "task1",
     "red_cube into red_bowl; blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube into yellow_bowl"),
])
def test_each_construct_is_read_in_plain_order(instruction, scene, expected):
    assert meaning(instruction, scene) == expected


def test_the_rewrites_are_listed_on_the_reading():
    from osdag.llm.instruction import read

    r = read("Put the red cube in the green bowl, no wait, the blue bowl.", load_scene(ROOT / "examples/scenes/task1.yaml"))
    assert r.rewrites == ["'in the blue bowl' replaces 'in the green bowl'"]


def test_no_as_a_determiner_is_no_correction():
    # "no other cube": not a marker; the words keep their order
    from osdag.llm.lexicon import Lexicon
    from osdag.llm.parse import restructure

    lex = Lexicon(load_scene(ROOT / "examples/scenes/task1.yaml"))
    words = "put the red cube in the red bowl , no other cube moves .".split()
    assert restructure(words, lex)[0] == words


def plan_of(instruction: str, scene: str):
    sc = load_scene(ROOT / f"examples/scenes/{scene}.yaml")
    res = make_plan(instruction, sc, None, method="read", chooser="none")
    assert res.ok, res.problems
    return res


def test_who_does_what_fixes_the_robot_that_carries_each_thing():
    res = plan_of("Have the worker put the yellow cube in the yellow bowl, and arm_a can do the red one "
                  "in the red bowl.", "human-robot")
    assert explain(res.meaning) == "yellow_cube into yellow_bowl via worker; red_cube into red_bowl via arm_a"
    by = {t.object: t.robot for t in res.plan.tasks if t.action == "place"}
    assert by == {"yellow_cube": "worker", "red_cube": "arm_a"}


def test_a_person_in_a_scene_without_one_is_a_question():
    from osdag.errors import NeedsAnswer

    sc = load_scene(ROOT / "examples/scenes/task1.yaml")
    with pytest.raises(NeedsAnswer) as e:
        make_plan("The person puts the red cube in the red bowl.", sc, None, method="read", chooser="none")
    (q,) = e.value.questions
    assert (q.phrase, q.kind, q.candidates) == ("The person", "missing", ["arm_a", "arm_b"])


def test_the_robot_among_two_arms_leaves_it_to_reach():
    res = plan_of("The robot puts the red cube in the red bowl.", "task1")
    assert explain(res.meaning) == "red_cube into red_bowl"


@pytest.mark.parametrize("instruction, scene, expected", [
    # a clause of order that points back ("before you do that"): the main clause after it first
    ("Put the green cube in the yellow bowl, but before you do that, put the red cube in the blue bowl.", "task1",
     "green_cube into yellow_bowl after red_cube; red_cube into blue_bowl"),
    # a verb of taking back with what it takes back: "forget what I said", "on second thought"
    ("Put the banana in the box. Forget what I said, put the cup in the box.", "task4", "cup into box"),
    ("Put the cup in the box. On second thought, put the apple in instead.", "task4", "apple into box"),
    # "not X, Y" after a marker: Y replaces X ("one" is X's head)
    ("Put the green cube in the red bowl. No, not the red bowl, the blue one.", "task1", "green_cube into blue_bowl"),
    # "the ones" with a restriction: the kind said last, then the restriction (arm_a reaches y < 0)
    ("Put the cubes in the red bowl, except the ones arm_a can reach.", "task1",
     "green_cube into red_bowl; yellow_cube into red_bowl; red_cube, blue_cube untouched"),
    ("Put the red cube in the blue bowl and the other ones in the green bowl.", "task1",
     "red_cube into blue_bowl; blue_cube into green_bowl; green_cube into green_bowl; yellow_cube into green_bowl"),
    # a holder "that has the same colour as X": X's colour
    ("Move the yellow cube into the bowl that has the same colour as the green cube.", "task1",
     "yellow_cube into green_bowl; green_cube untouched"),
    # "leave X for last": an order, not an exception
    ("Leave the cup for last; put the apple and the cup in the box.", "task4", "cup into box after apple; apple into box"),
    # a robot as the landmark of a superlative: arm_a's base (0, -0.5); green_cube 0.87 m away,
    # blue 0.40, red 0.38 — clearly the furthest
    ("put the cube that is furthest from arm_a into the blue bowl", "desk", "green_cube into blue_bowl"),
    # "the tray nearest to it", each thing its own (each block's tray is 0.28 m or nearer, the next >= 0.45)
    ("Move each block onto the tray nearest to it.", "blocks",
     "red_block into red_tray; blue_block into blue_tray; green_block into green_tray; yellow_block into yellow_tray"),
    # a state picks the thing: twodrawers' bottom drawer is open, the top one closed
    ("Put the cup in whichever drawer is open.", "twodrawers", "cup into bottom_drawer"),
    ("The closed drawer: put the apple in it.", "twodrawers", "apple into top_drawer"),
    # a part of the sentence before taken back
    ("Put the apple in the box and the banana in the box. Scratch the second part.", "task4", "apple into box"),
    ("Put the apple in the box, then the banana in the box. Actually, only do the first part.", "task4",
     "apple into box"),
    # "There is a cube …. Put that cube …": the cube said first (task1: blue_cube 0.25 m from the
    # blue bowl, the next 0.46 m)
    ("There is a cube next to the blue bowl. Put that cube into the red bowl.", "task1", "blue_cube into red_bowl"),
    # "respectively": the n-th thing into the n-th place
    ("Put the red and blue cubes in the blue and red bowls respectively.", "task1",
     "red_cube into blue_bowl; blue_cube into red_bowl"),
])
def test_round_3_constructs_are_read(instruction, scene, expected):
    assert meaning(instruction, scene) == expected


def test_a_superlative_from_a_robot_that_is_not_clear_is_asked():
    # task1, arm_b's base (0, 0.5): yellow_cube 0.34 m, green_cube 0.40 m — not clearly nearer
    sc = load_scene(scene_path("task1"))
    with pytest.raises(NeedsAnswer) as e:
        make_plan("Put the cube closest to arm_b in the red bowl.", sc, None, method="read", chooser="none")
    (q,) = e.value.questions
    assert set(q.candidates) == {"yellow_cube", "green_cube"}


def test_a_landmark_it_with_two_things_before_it_is_asked():
    # "it" could be the red cube or the blue bowl: the cube next to which?
    sc = load_scene(scene_path("task1"))
    with pytest.raises(NeedsAnswer) as e:
        make_plan("Put the red cube in the blue bowl, and the cube next to it in the red bowl.", sc, None,
                  method="read", chooser="none")
    assert any("next to it" in q.phrase for q in e.value.questions)


@pytest.mark.parametrize("instruction, scene, expected", [
    # 'but' after a universal quantifier in its clause takes things out (it was read as a
    # grammar word: the pear, the red cube moved — wrong plans written with exit 0)
    ("Put all the fruit but the pear in the box.", "kitchen", "apple into box; banana into box; pear untouched"),
    ("Put every cube but the blue one in the red bowl.", "task1",
     "red_cube into red_bowl; green_cube into red_bowl; yellow_cube into red_bowl; blue_cube untouched"),
    ("Put each cube but the yellow one in the bowl of its colour", "task1",
     "red_cube into red_bowl; blue_cube into blue_bowl; green_cube into green_bowl; yellow_cube untouched"),
])
def test_but_after_all_every_each_is_an_exception(instruction, scene, expected):
    assert meaning(instruction, scene) == expected


def test_but_after_a_comma_is_a_clause_of_its_own_not_an_exception():
    """'Put all the cubes in the yellow bowl, but the red one goes in the red bowl': the red
    cube is not left out; the two places said for it are asked about, never guessed."""
    sc = load_scene(scene_path("task1"))
    with pytest.raises(NeedsAnswer) as e:
        make_plan("Put all the cubes in the yellow bowl, but the red one goes in the red bowl.", sc, None,
                  method="read", chooser="none")
    assert any("red_cube" in q.text for q in e.value.questions)


@pytest.mark.parametrize("instruction, expected", [
    # three parts joined by commas and "and", or by "then": the first part is the first move
    ("Put the yellow cube in the green bowl, the green cube in the red bowl and the red cube in the blue bowl. "
     "Only do the first part.", "yellow_cube into green_bowl"),
    ("Put the yellow cube in the green bowl, then the green cube in the red bowl, then the red cube in the blue "
     "bowl. Just do the first part.", "yellow_cube into green_bowl"),
    # "the last part" of three: the first two stay (the second depends on the first: "then")
    ("Put the yellow cube in the green bowl, then the green cube in the red bowl, then the red cube in the blue "
     "bowl. Scratch the last part.", "yellow_cube into green_bowl; green_cube into red_bowl after yellow_cube"),
    # a bare retraction at the end takes back the command before it (the sentence's last)
    ("Put the yellow cube in the green bowl. Put the green cube in the red bowl. Forget it.",
     "yellow_cube into green_bowl"),
    ("Put the red cube in the blue bowl. Move the blue cube into the yellow bowl. Never mind.",
     "red_cube into blue_bowl"),
])
def test_a_part_or_the_last_command_taken_back(instruction, expected):
    assert meaning(instruction, "task1") == expected


@pytest.mark.parametrize("instruction", [
    # "the second part" of three: which is it? asked, never the wrong one taken back
    "Put the yellow cube in the green bowl, the green cube in the red bowl and the red cube in the blue bowl. "
    "Scratch the second part.",
    # a bare retraction of the only command: nothing left to plan, asked
    "Put the yellow cube in the green bowl. Scratch that.",
])
def test_an_unclear_or_total_retraction_is_asked(instruction):
    with pytest.raises(NeedsAnswer):
        make_plan(instruction, load_scene(scene_path("task1")), None, method="read", chooser="none")


@pytest.mark.parametrize("instruction, expected", [
    # a place said once at the end of a list joined by ", then the" serves every thing, in order
    # (before, "pack the banana, …" read the banana as the holder to pack and asked)
    ("Pack the banana, then the cup, then the apple into the box.",
     "banana into box; cup into box after banana; apple into box after cup"),
    ("Load the cup, then the apple into the box.", "cup into box; apple into box after cup"),
])
def test_a_place_at_the_end_of_a_then_list_serves_all_of_it(instruction, expected):
    assert meaning(instruction, "task4") == expected
