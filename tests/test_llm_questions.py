"""The planner asks instead of guessing: a phrase that could mean several things, that
names nothing in the scene, or a count without which, is a question (`NeedsAnswer`,
exit 5, nothing written); in a terminal the person answers and the plan records it."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from osdag.cli.app import app
from osdag.errors import NeedsAnswer, OsdagError
from osdag.files.load import load_plan, load_scene
from osdag.llm.meaning import explain
from osdag.llm.planner import make_plan
from osdag.llm.questions import Question

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.usefixtures("no_user_llm_settings")

CUBES = "red_cube, blue_cube, green_cube or yellow_cube"


def plan_cli(workspace, instruction, *more, scene="task1", input=None):
    rec = workspace / "none.jsonl"
    rec.write_text("")
    out = workspace / "p.yaml"
    r = CliRunner().invoke(app, ["plan", instruction, "-s", str(workspace / f"examples/scenes/{scene}.yaml"),
                                 "-b", "replay", "--replay", str(rec), "--method", "read", "-o", str(out),
                                 *more], env={"OSDAG_LLM_CONFIG": ""}, input=input)
    return r, out


def asked(instruction, scene="task1", **kw) -> list[Question]:
    shipped = ROOT / f"examples/scenes/{scene}.yaml"
    sc = load_scene(shipped if shipped.exists() else ROOT / f"benchmarks/instructions/scenes/{scene}.yaml")
    with pytest.raises(NeedsAnswer) as e:
        make_plan(instruction, sc, None, method="read", chooser="none", **kw)
    assert isinstance(e.value, OsdagError)
    return e.value.questions


def test_a_singular_phrase_four_objects_fit_is_asked_about():
    (q,) = asked("Put the cube into the red bowl.")
    assert (q.phrase, q.kind) == ("the cube", "ambiguous")
    assert q.candidates == ["red_cube", "blue_cube", "green_cube", "yellow_cube"]
    assert q.text == f"'the cube' could be {CUBES}: which?"


def test_a_colour_the_scene_lacks_is_missing_with_the_objects_of_that_kind():
    (q,) = asked("Put the purple cube in the red bowl.")
    assert (q.phrase, q.kind) == ("the purple cube", "missing")
    assert q.text.startswith("there is no purple cube here (the cubes are red_cube, blue_cube, green_cube and yellow_cube)")


def test_a_place_the_scene_lacks_names_the_places_and_nothing_else():
    (q,) = asked("Put the cup on the shelf.", scene="task4")
    assert (q.phrase, q.kind) == ("the shelf", "missing")
    assert q.candidates == ["box", "cup"]  # what holds things in task4
    assert q.text.startswith("there is no shelf here; the places are")


@pytest.mark.parametrize("instruction, phrase", [
    ("Sort two of the cubes by colour.", "two of the cubes"),
    ("Put two cubes in the red bowl.", "two cubes"),
    ("Move three of the cubes into the yellow bowl.", "three of the cubes"),
])
def test_a_count_without_which_is_a_count_question(instruction, phrase):
    (q,) = asked(instruction)
    assert (q.phrase, q.kind) == (phrase, "count")
    assert len(q.candidates) == 4 and f"'{phrase}': which" in q.text


def test_an_answer_resolves_the_question_and_is_kept_in_provenance():
    sc = load_scene(ROOT / "examples/scenes/task1.yaml")
    (q,) = asked("Put the cube into the red bowl.")
    res = make_plan("Put the cube into the red bowl.", sc, None, method="read", chooser="none",
                    answers={q.text: ["blue_cube"]})
    assert explain(res.meaning) == "blue_cube into red_bowl"
    assert res.plan.provenance["answers"] == [{"question": q.text, "answer": ["blue_cube"]}]


def test_a_count_answered_with_two_moves_those_two():
    sc = load_scene(ROOT / "examples/scenes/task1.yaml")
    res = make_plan("Sort two of the cubes by colour.", sc, None, method="read", chooser="none",
                    answers={"two of the cubes": ["green_cube", "red_cube"]})
    assert sorted(res.meaning.moved) == ["green_cube", "red_cube"]
    assert {m.object: m.destination for m in res.meaning.moves} == {"red_cube": "red_bowl", "green_cube": "green_bowl"}


def test_without_a_terminal_the_cli_exits_5_prints_the_question_and_writes_nothing(workspace):
    r, out = plan_cli(workspace, "Put the cube into the red bowl.")
    assert r.exit_code == 5, r.output
    assert f"question: 'the cube' could be {CUBES}: which?" in r.output
    assert "nothing written" in r.output and not out.exists() and "Traceback" not in r.output


def test_json_gives_the_questions_as_data(workspace):
    r, out = plan_cli(workspace, "Put the purple cube in the red bowl.", "--json")
    assert r.exit_code == 5
    data = json.loads(r.stdout)
    assert [(q["phrase"], q["kind"]) for q in data["questions"]] == [("the purple cube", "missing")]
    assert set(data["questions"][0]) == {"phrase", "kind", "candidates", "text"}
    assert not out.exists()


def test_in_a_terminal_the_question_is_asked_and_the_answer_planned(workspace, monkeypatch):
    import osdag.cli.llm as cli

    monkeypatch.setattr(cli, "_stdin_is_terminal", lambda: True)
    # a wrong answer first (not a choice), then the number of blue_cube
    r, out = plan_cli(workspace, "Put the cube into the red bowl.", input="purple_cube\n2\n")
    assert r.exit_code == 0, r.output
    assert "not one of the choices (purple_cube); the choices are 1-4, " + CUBES.replace(" or", ",") + " or 'none'" \
        in r.output
    plan = load_plan(out)
    assert [(t.action, t.object, t.destination) for t in sorted(plan.tasks, key=lambda t: t.id)] == \
        [("pick", "blue_cube", None), ("place", "blue_cube", "red_bowl")]
    assert plan.provenance["answers"] == [{"question": f"'the cube' could be {CUBES}: which?",
                                           "answer": ["blue_cube"]}]


def test_an_answer_to_a_question_without_choices_must_be_none(workspace, monkeypatch):
    import osdag.cli.llm as cli

    monkeypatch.setattr(cli, "_stdin_is_terminal", lambda: True)
    # nothing here plans taking things out: only 'none' (plan without it) is an answer;
    # 'apple' used to be taken as none silently
    r, out = plan_cli(workspace, "Put the apple in the box and then take it out again.", scene="task4",
                      input="apple\nnone\n")
    assert r.exit_code == 0, r.output
    assert "'apple' is no answer this question can use: type 'none' to plan without 'take it out again'" in r.output
    plan = load_plan(out)
    assert [(t.action, t.object) for t in sorted(plan.tasks, key=lambda t: t.id)] == [("pick", "apple"), ("place", "apple")]


def test_an_answer_outside_the_choices_is_asked_again_with_the_reason():
    sc = load_scene(ROOT / "examples/scenes/task1.yaml")
    with pytest.raises(NeedsAnswer) as e:
        make_plan("Put the cube into the red bowl.", sc, None, method="read", chooser="none",
                  answers={"the cube": ["purple_cube"]})
    (q,) = e.value.questions
    assert q.phrase == "the cube" and q.candidates == ["red_cube", "blue_cube", "green_cube", "yellow_cube"]
    assert q.text == ("'purple_cube' is not one of the choices (red_cube, blue_cube, green_cube, yellow_cube, "
                      f"or none): 'the cube' could be {CUBES}: which?")
    ok = make_plan("Put the cube into the red bowl.", sc, None, method="read", chooser="none",
                   answers={"the cube": ["green_cube"]})
    assert ok.ok and explain(ok.meaning) == "green_cube into red_bowl"


def test_a_count_of_the_others_is_checked_and_its_answer_planned():
    # task1: the others of the green cube are red, blue and yellow (three); "two of them"
    # moved all three before
    sc = load_scene(ROOT / "examples/scenes/task1.yaml")
    ins = "Put the green cube in the red bowl and two of the others in the blue bowl."
    with pytest.raises(NeedsAnswer) as e:
        make_plan(ins, sc, None, method="read", chooser="none")
    (q,) = e.value.questions
    assert (q.phrase, q.kind, q.candidates) == ("two of the others", "count", ["red_cube", "blue_cube", "yellow_cube"])
    res = make_plan(ins, sc, None, method="read", chooser="none", answers={"two of the others": ["red_cube", "blue_cube"]})
    assert explain(res.meaning) == "green_cube into red_bowl; red_cube into blue_bowl; blue_cube into blue_bowl"
    all3 = make_plan(ins.replace("two", "three"), sc, None, method="read", chooser="none")
    assert explain(all3.meaning).endswith("yellow_cube into blue_bowl")


def test_backend_none_plans_with_the_reader_alone(workspace):
    out = workspace / "none.yaml"
    r = CliRunner().invoke(app, ["plan", "Put the red cube in the blue bowl.", "-s",
                                 str(workspace / "examples/scenes/task1.yaml"), "--backend", "none", "-o", str(out)],
                           env={"OSDAG_LLM_CONFIG": ""})
    assert r.exit_code == 0, r.output
    plan = load_plan(out)
    assert [(t.action, t.object, t.destination) for t in sorted(plan.tasks, key=lambda t: t.id)] == \
        [("pick", "red_cube", None), ("place", "red_cube", "blue_bowl")]
    assert plan.provenance["backend"] == "none" and plan.provenance["method"] == "read"
    # what the words leave open is asked (no model to answer "the groceries"): exit 5
    asked = CliRunner().invoke(app, ["plan", "Put the groceries in the box.", "-s",
                                     str(workspace / "examples/scenes/task4.yaml"), "-b", "none", "--no-input"],
                               env={"OSDAG_LLM_CONFIG": ""})
    assert asked.exit_code == 5 and "groceries" in asked.output
    bad = CliRunner().invoke(app, ["plan", "Put the red cube in the blue bowl.", "-s",
                                   str(workspace / "examples/scenes/task1.yaml"), "-b", "none", "--mode", "tasks"],
                             env={"OSDAG_LLM_CONFIG": ""})
    assert bad.exit_code == 2 and "--backend none is the instruction reader alone" in bad.output


def test_no_input_refuses_even_in_a_terminal(workspace, monkeypatch):
    import osdag.cli.llm as cli

    monkeypatch.setattr(cli, "_stdin_is_terminal", lambda: True)
    r, out = plan_cli(workspace, "Put the cube into the red bowl.", "--no-input", input="2\n")
    assert r.exit_code == 5 and not out.exists()


def test_an_empty_plan_is_never_written(workspace):
    # nothing this reader can tie to a move: a question, exit 5, no file
    r, out = plan_cli(workspace, "Hurry up, please.")
    assert r.exit_code == 5, r.output
    assert "I cannot tell what should move" in r.output and not out.exists()


def test_leave_x_and_put_y_moves_y():
    # the old reader let "leave" negate to the end of the clause (a condition `or True`)
    sc = load_scene(ROOT / "examples/scenes/task4.yaml")
    res = make_plan("Leave the cup and put the apple into the box.", sc, None, method="read", chooser="none")
    assert explain(res.meaning) == "apple into box; cup untouched"


class Fruit:
    """A chooser that knows which objects are fruit (as the model's scores say)."""

    name = "fruit"
    seconds = 0.0

    def __init__(self):
        self.log = []

    def members(self, scene, phrase, options, many):
        return tuple(o for o in options if o in ("apple", "banana"))


def test_everything_except_the_fruit_is_checked_against_the_answered_reading():
    # the checks used to run against the reading before the answer: "named" failed for
    # the fruit the answer had correctly kept still
    sc = load_scene(ROOT / "examples/scenes/task4.yaml")
    res = make_plan("Put everything except the fruit into the box.", sc, None, method="read", chooser=Fruit())
    assert res.ok, res.problems
    assert explain(res.meaning) == "cup into box; apple, banana untouched"


def test_an_unsure_model_hands_the_question_to_the_user():
    sc = load_scene(ROOT / "examples/scenes/task4.yaml")

    class Unsure(Fruit):
        def members(self, scene, phrase, options, many):
            return None

    with pytest.raises(NeedsAnswer) as e:
        make_plan("Put the groceries into the box.", sc, None, method="read", chooser=Unsure())
    (q,) = e.value.questions
    assert q.phrase == "grocery" and "none of these" in q.text


def test_a_model_answer_naming_half_the_candidates_or_more_is_asked_of_the_user():
    sc = load_scene(ROOT / "examples/scenes/task4.yaml")

    class Greedy(Fruit):  # apple and banana of apple, banana, cup, box: half of four
        pass

    with pytest.raises(NeedsAnswer) as e:
        make_plan("Put the groceries into the box.", sc, None, method="read", chooser=Greedy())
    assert [q.phrase for q in e.value.questions] == ["grocery"]


def test_the_model_chooser_says_none_or_unsure_by_its_scores():
    from osdag.llm.ask import MARGIN, NONE_BELOW, ModelChooser

    sc = load_scene(ROOT / "examples/scenes/task4.yaml")

    class Scores:
        def __init__(self, table):
            self.table = table

        def score(self, messages, prefix, options):
            return [self.table[prefix.split(" is a")[0].split(" ", 1)[1]]]

    clear = ModelChooser(Scores({"apple": -0.7, "banana": -0.8, "cup": -6.6}), pool=[])
    assert clear.members(sc, "fruit", ["apple", "banana", "cup"], True) == ("apple", "banana")
    close = ModelChooser(Scores({"apple": -0.7, "banana": -0.8, "cup": -0.8 - MARGIN / 2}), pool=[])
    assert close.members(sc, "fruit", ["apple", "banana", "cup"], True) is None
    none = ModelChooser(Scores({"apple": NONE_BELOW - 1, "banana": NONE_BELOW - 2, "cup": NONE_BELOW - 6}), pool=[])
    assert none.members(sc, "but", ["apple", "banana", "cup"], True) == ()


@pytest.mark.parametrize("instruction, meaning, matched", [
    ("Put teh red cube in the yelow bowl.", "red_cube into yellow_bowl", [("teh", "the"), ("yelow", "yellow")]),
    ("Put the gren blcok into the bleu bowl.", "green_cube into blue_bowl",
     [("gren", "green"), ("blcok", "block"), ("bleu", "blue")]),
])
def test_typos_are_read_as_the_near_word_of_the_lexicon_and_named(instruction, meaning, matched):
    sc = load_scene(ROOT / "examples/scenes/task1.yaml")
    res = make_plan(instruction, sc, None, method="read", chooser="none")
    assert explain(res.meaning) == meaning
    assert res.plan.provenance["matched"] == [{"word": w, "as": m} for w, m in matched]


def test_a_word_near_two_words_or_none_is_not_guessed():
    from osdag.llm.lexicon import Lexicon

    lex = Lexicon(load_scene(ROOT / "examples/scenes/task4.yaml"))
    assert lex.correct("fruit") is None  # no word of the lexicon within one edit
    assert lex.correct("warm") is None  # a word people write (not 'arm')
    assert lex.correct("aple") == "apple" and lex.correct("bananna") == "banana"
    assert lex.correct("bx") == "box" and lex.correct("ot") is None  # two letters: scene words only


def test_unknown_words_before_a_kind_are_asked_with_the_whole_phrase():
    (q,) = asked("Put the shiny cubes in their own bowls.", scene="task2")
    assert (q.phrase, q.kind) == ("the shiny cubes", "unknown")
    assert len(q.candidates) == 6  # the six cubes of task2


def test_an_unknown_place_is_named_whole():
    (q,) = asked("Set the cup on the top shelf.", scene="task4")
    assert (q.phrase, q.kind) == ("the top shelf", "missing")


def test_a_thing_to_move_and_to_leave_is_asked_about_and_the_answer_decides():
    (q,) = asked("Put the apple in the box and leave the apple where it is.", scene="task4")
    assert (q.phrase, q.kind, q.candidates) == ("the apple", "ambiguous", ["apple"])
    sc = load_scene(ROOT / "examples/scenes/task4.yaml")
    res = make_plan("Put the apple in the box and leave the apple where it is.", sc, None, method="read",
                    chooser="none", answers={q.text: ["apple"]})
    assert explain(res.meaning) == "apple into box"


@pytest.mark.parametrize("instruction, scene, phrase, kind", [
    ("Put the red cube in the red bowl or the blue bowl.", "task1", "the blue bowl", "ambiguous"),
    ("Put the big cubes in the red bowl.", "task1", "the big cubes", "unknown"),
    ("Put the drawer into the box.", "task4", "the drawer", "missing"),  # task4 has no drawer
    ("Put the cup and the drawer in the drawer.", "task3", "the drawer", "missing"),
    ("Put the cup into the apple.", "task4", "the apple", "missing"),  # an apple holds nothing
    ("Put some cubes in the red bowl.", "task1", "some cubes", "count"),
    ("Put most of the cubes in the red bowl.", "task1", "most of the cubes", "count"),
    ("Put the red cube in the blue bowl, unless it is full.", "task1", "unless it is full", "unknown"),
    ("Put the red cube in the blue bowl or the green cube in the yellow bowl.", "task1",
     "the red cube in the blue bowl or the green cube", "ambiguous"),
    ("Put the red cube in the blue bowl and in the green bowl.", "task1", "the green bowl", "ambiguous"),
    ("Sort the cubes by size.", "task1", "by size", "unknown"),
    ("Put half of the things in the box.", "task4", "half of the things", "count"),
    ("Put the green apple in the box.", "task4", "the green apple", "missing"),  # the apple is red
    ("Put the apple in the box and then take it out again.", "task4", "take it out again", "unknown"),
    ("Put the red cube in the blue bowl and the red cube in the green bowl.", "task1", "the red cube", "ambiguous"),
    ("Put the red cube in the red bowl then the same for the others.", "task2", "the same for the others", "unknown"),
    ("Put the red thing in the drawer.", "task3", "the red thing", "ambiguous"),  # red_cube or apple
    # a word no lexicon here knows, where a command starts, with no place: not skipped
    ("Put the apple in the box and juggle the cup.", "task4", "juggle the cup", "unknown"),
    # a sentence that only names a thing: also, or instead? (the green bowl was moved)
    ("Put the red cube in the blue bowl. The green bowl.", "task1", "The green bowl", "unknown"),
    # a place nothing was read into: words were skipped ("the other three" is not read)
    ("Put the green cube in the red bowl; the other three go into the blue bowl.", "task1", "the blue bowl", "unknown"),
    # more than once, a count left out, where things are now, a verb with nothing read after
    # it, "take" after a place (each wrote a plan the words did not ask for)
    ("Put the red cube in the blue bowl twice.", "task1", "twice", "unknown"),
    ("Put every cube except one in the red bowl.", "task1", "except one in the red bowl", "unknown"),
    ("Put all the cubes in the blue bowl except for the ones that are already sorted.", "task1", "already sorted", "unknown"),
    ("Put the red cube in the blue bowl and swap the other two.", "task1", "swap the other two", "unknown"),
    ("Put the apple in the box, then take the banana.", "task4", "the banana", None),
    # places no plan makes, named as said: a person, the table, away, on each other
    ("Bring me the apple.", "task4", "me the apple", "unknown"),
    ("Give the worker the red cube.", "task1", "the worker the red cube", "unknown"),
    ("Put the apple on the table.", "task4", "the table", "unknown"),
    ("Throw away the banana.", "task4", "away the banana", "unknown"),
    ("Stack the cubes.", "task1", "Stack the cubes", "unknown"),
    # a restriction after a plural that was not read: asked, never all of them
    ("Put the cubes lying by the window in the red bowl.", "task1", "the cubes lying by the window", "unknown"),
    # review findings: a word in two synonym groups is asked ("the tray": bowl or plate in
    # kitchen — it went to the bowl), a condition after "if you can" is no politeness, a
    # relation after an adverb is still a relation ("right next to": it went into the box)
    ("Put the apple on the tray.", "kitchen", "the tray", "ambiguous"),
    ("Put the cup in the box if you can't reach the bowl.", "kitchen", "if you can't reach the bowl", None),
    ("Put the apple right next to the box.", "task4", "next to the box", "missing"),
    # one thing or the other: which? (both were moved)
    ("Put the red cube or the green cube into the yellow bowl.", "task1", "the red cube or the green cube", "ambiguous"),
    ("Put the red or the green cube into the yellow bowl.", "task1", "the red or the green cube", "ambiguous"),
    # a place no plan makes: asked with the words said
    ("Put the apple next to the box.", "task4", "next to the box", "missing"),
    ("Put the apple under the box.", "task4", "under the box", "missing"),
    # order words and no order read: asked, not planned in any order
    ("Put the apple and the banana in the box, the banana preceding the apple.", "task4", "preceding", "unknown"),
    ("Put the apple and the banana into the box in alphabetical order.", "task4", "order", "unknown"),
    # the question quotes the user's word ("later"), not the reading's ("then")
    ("Put the apple and the banana in the box and the cup later, preceding nothing.", "task4", "later", "unknown"),
])
def test_what_the_scene_cannot_settle_is_asked(instruction, scene, phrase, kind):
    qs = asked(instruction, scene=scene)
    assert any(q.phrase == phrase and (kind is None or q.kind == kind) for q in qs), qs


def test_findings_are_typed_values():
    from osdag.llm.instruction import read
    from osdag.llm.meaning import Meaning, Move

    r = read("Put the apple into the box.", load_scene(ROOT / "examples/scenes/task4.yaml"))
    (f,) = r.check(Meaning((Move("apple", "cup"),)), checks=["place"])
    assert (f.check, f.object, f.expected, f.got) == ("place", "apple", "box", "cup")
    assert f == ("place", "the instruction puts apple into box, not into cup")


def test_one_or_the_other_answered_moves_only_the_chosen():
    sc = load_scene(ROOT / "examples/scenes/task1.yaml")
    ins = "Put the red cube in the blue bowl or the green cube in the yellow bowl."
    (q,) = asked(ins)
    res = make_plan(ins, sc, None, method="read", chooser="none", answers={q.text: ["green_cube"]})
    assert explain(res.meaning) == "green_cube into yellow_bowl"


def test_where_a_thing_was_is_asked_and_the_answer_is_its_place():
    sc = load_scene(ROOT / "examples/scenes/task1.yaml")
    ins = "Put the red cube in the blue bowl and the blue cube where the red cube was."
    qs = asked(ins)
    q = next(q for q in qs if q.phrase == "where the red cube was")
    assert q.kind == "unknown"
    res = make_plan(ins, sc, None, method="read", chooser="none", answers={q.text: ["green_bowl"]})
    assert explain(res.meaning) == "red_cube into blue_bowl; blue_cube into green_bowl"


@pytest.mark.parametrize("instruction, expected", [
    ("red cube -> blue bowl", "red_cube into blue_bowl"),
    ("Green cube: yellow bowl. Yellow cube: green bowl.", "green_cube into yellow_bowl; yellow_cube into green_bowl"),
])
def test_terse_notations(instruction, expected):
    sc = load_scene(ROOT / "examples/scenes/task1.yaml")
    assert explain(make_plan(instruction, sc, None, method="read", chooser="none").meaning) == expected


@pytest.mark.parametrize("instruction,phrase", [
    ("Have arm_c put the red cube in the blue bowl.", "arm_c"),
    ("Have the robot arm_c put the red cube in the blue bowl.", "the robot arm_c"),
    ("Robot3 should put the red cube in the blue bowl.", "Robot3"),
])
def test_a_robot_id_the_scene_lacks_is_asked_about_never_dropped(instruction, phrase):
    # task1 has arm_a and arm_b: writing the plan for arm_a would do what nobody asked
    (q,) = asked(instruction)
    assert (q.phrase, q.kind) == (phrase, "missing")
    assert q.candidates == ["arm_a", "arm_b"]
    assert q.text == f"there is no one here that '{phrase}' can mean; the robots are arm_a and arm_b: which?"


def test_a_robot_id_the_scene_has_picks_that_robot():
    sc = load_scene(ROOT / "examples/scenes/task1.yaml")
    res = make_plan("Have the robot arm_a put the red cube in the blue bowl.", sc, None, method="read",
                    chooser="none")
    assert {t.robot for t in res.plan.tasks} == {"arm_a"} and len(res.plan.tasks) == 2
