"""`make_plan` takes one answerer: the five kinds, the CLI's options mapped to them, and
the keyword form giving the same plan as the object."""

from __future__ import annotations

from pathlib import Path

import pytest

from osdag.files.load import load_scene
from osdag.llm.answerer import CHECKS, Answerer
from osdag.llm.ask import FirstChooser, OverlapChooser
from osdag.llm.backends import LLMError
from osdag.llm.planner import make_plan

ROOT = Path(__file__).resolve().parents[1]
TASK1 = ROOT / "examples" / "scenes" / "task1.yaml"
INSTR = "Put each cube into the bowl of the same colour."

pytestmark = pytest.mark.usefixtures("no_user_llm_settings")


class Named:
    """A backend stand-in: only its name matters to the choice of method."""

    def __init__(self, name):
        self.name = name


@pytest.mark.parametrize("backend,mode,method,want", [
    (None, "goals", None, "read"),              # no model: the reader
    (Named("llamacpp"), "goals", None, "read"),  # the small embedded model: word questions only
    (Named("ollama"), "goals", None, "json"),    # a model that writes the whole meaning
    (Named("openai"), "goals", "ask", "ask"),
    (Named("ollama"), "tasks", "read", "tasks"),  # --mode tasks: the model writes the task list
])
def test_the_plan_commands_options_choose_the_answerer(backend, mode, method, want):
    a = Answerer.of(backend, mode=mode, method=method)
    assert (a.method, a.mode, a.backend, a.attempts, a.checks) == (want, mode, backend, 3, CHECKS)


def test_bad_answerers_are_refused_with_the_reason():
    with pytest.raises(LLMError, match="unknown mode 'plan'"):
        Answerer.of(None, mode="plan")
    with pytest.raises(LLMError, match="unknown method 'guess'"):
        Answerer.of(None, method="guess")
    with pytest.raises(LLMError, match="attempts must be at least 1"):
        Answerer.reader(attempts=0)
    with pytest.raises(LLMError, match="needs a chooser or a model"):
        Answerer("ask")
    with pytest.raises(TypeError, match="attempts belong to the Answerer"):
        make_plan(INSTR, load_scene(TASK1), Answerer.reader(), attempts=2)


def _rows(res):
    return [(t.id, t.robot, t.action, t.object, t.destination, t.dependencies) for t in res.plan.tasks]


def test_the_keyword_form_and_the_object_plan_the_same():
    # the reader: four cubes, each into its bowl (task1 puts two arms on two sides:
    # 8 tasks, a pick and a place per cube), by either form
    sc = load_scene(TASK1)
    a = make_plan(INSTR, sc, Answerer.reader(), name="p")
    b = make_plan(INSTR, sc, None, method="read", chooser="none", name="p")
    assert _rows(a) == _rows(b) and len(_rows(a)) == 8
    assert a.plan.provenance["method"] == "read" and a.plan.provenance["backend"] == "none"


def test_a_chooser_answers_object_by_object():
    # the controls, asked about each of the 8 objects (bowls can be carried too): `first`
    # always says "stays" (the first option), so nothing moves and no plan is written;
    # `overlap` sends each cube to the bowl sharing its colour word, the bowls stay
    sc = load_scene(TASK1)
    first = make_plan(INSTR, sc, Answerer.choosing(FirstChooser()))
    assert first.plan is None and first.problems == ["the answer has no moves"]
    assert all(x.answer == "stays" for x in first.asked)
    over = make_plan(INSTR, sc, Answerer.choosing(OverlapChooser()))
    assert [(x.question.split()[2], x.answer) for x in over.asked] == [
        (f"{c}_{k}", f"{c}_bowl" if k == "cube" else "stays")
        for c in ("red", "blue", "green", "yellow") for k in ("cube", "bowl")]
    assert over.ok and len(over.plan.tasks) == 8


def test_a_compiled_plan_that_does_not_do_its_meaning_is_refused(monkeypatch):
    # goals mode checks the compiled plan read back through the roll-forward
    # (`meaning.of_plan`) against the meaning it was compiled from: a compiler that
    # swapped two places would otherwise write a wrong plan with every instruction check
    # passing (those judge the meaning)
    import osdag.llm.planner as planner
    from osdag.llm.compile import compile_meaning
    from osdag.model import Task

    def swapped(mr, scene, **kw):
        c = compile_meaning(mr, scene, **kw)
        swap = {"red_bowl": "blue_bowl", "blue_bowl": "red_bowl"}
        c.tasks = [Task(t.id, t.robot, t.action, t.object, swap.get(t.destination, t.destination),
                        t.dependencies) for t in c.tasks]
        return c

    monkeypatch.setattr(planner, "compile_meaning", swapped)
    res = make_plan(INSTR, load_scene(TASK1), Answerer.reader())
    assert res.plan is None
    att = res.attempts[-1]
    assert set(att.failed_checks) == {"meaning"}
    assert "the plan puts red_cube into blue_bowl; the meaning puts it into red_bowl" in att.problems
    assert {(f.object, f.expected, f.got) for f in att.findings} == {
        ("red_cube", "red_bowl", "blue_bowl"), ("blue_cube", "blue_bowl", "red_bowl")}


def test_a_written_answers_attempts_carry_typed_findings():
    # json method: the model's first answer puts the red cube into the blue bowl; the
    # attempt carries the place finding as data (object, expected, got), the second
    # answer is right and becomes the plan
    import json

    from osdag.llm.backends import Backend, Reply

    class Scripted(Backend):
        name = "scripted"

        def __init__(self, answers):
            super().__init__("m")
            self.answers = [json.dumps(a) for a in answers]

        def _complete(self, messages, schema, grammar):
            return Reply(self.answers.pop(0), 0.0)

    cubes = ("red", "blue", "green", "yellow")
    good = {"moves": [{"object": f"{c}_cube", "destination": f"{c}_bowl", "after": []} for c in cubes]}
    bad = {"moves": [dict(m, destination="blue_bowl") if m["object"] == "red_cube" else m for m in good["moves"]]}
    res = make_plan(INSTR, load_scene(TASK1), Answerer.json(Scripted([bad, good])))
    assert res.ok and len(res.attempts) == 2
    assert [(f.check, f.object, f.expected, f.got) for f in res.attempts[0].findings] == [
        ("place", "red_cube", "red_bowl", "blue_bowl")]
    assert res.attempts[1].findings == []
