"""Who may do the work (`osdag.llm.crew`): a robot or person the instruction leaves out
gets no task, and the plan is made by the others; when the others reach none of a thing,
the planner asks. examples/scenes/task1.yaml: arm_a (y = -0.5) reaches red_cube and
blue_cube, arm_b (y = +0.5) green_cube and yellow_cube; all four bowls sit in the middle
where both reach. human-robot.yaml: a worker beside two arms."""

from __future__ import annotations

from pathlib import Path

import pytest

from osdag.errors import NeedsAnswer
from osdag.files.load import load_scene
from osdag.llm.planner import make_plan

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.usefixtures("no_user_llm_settings")


def _plan(instruction, scene="task1", **kw):
    return make_plan(instruction, load_scene(ROOT / f"examples/scenes/{scene}.yaml"), None, method="read",
                     chooser="none", **kw)


@pytest.mark.parametrize("instruction", [
    "arm_b is broken, so put the red cube in the blue bowl.",
    "Put the red cube in the blue bowl without arm_b.",
    "Keep arm_b out of the way and put the red cube in the blue bowl.",
    "Use only arm_a: put the red cube in the blue bowl.",
    "Put the red cube in the blue bowl, and don't let arm_b touch anything.",
])
def test_a_robot_left_out_does_no_task(instruction):
    res = _plan(instruction)
    assert {t.robot for t in res.plan.tasks} == {"arm_a"}
    assert res.reading.excluded == ("arm_b",)


def test_when_the_others_reach_nothing_the_planner_asks_and_an_answer_lets_it_back_in():
    ins = "arm_b is broken, so put the green cube in the yellow bowl."  # only arm_b reaches green_cube
    with pytest.raises(NeedsAnswer) as e:
        _plan(ins)
    (q,) = e.value.questions
    assert q.phrase == "arm_b is broken" and q.candidates == ["arm_b"]
    res = _plan(ins, answers={q.text: ["arm_b"]})
    assert {t.robot for t in res.plan.tasks} == {"arm_b"}


def test_a_robot_named_to_do_the_work_is_not_left_out():
    res = _plan("Have arm_a put the red cube in the blue bowl.")
    assert res.reading.excluded == () and {t.robot for t in res.plan.tasks} == {"arm_a"}


def test_the_robots_left_out_are_in_the_plans_provenance():
    res = _plan("arm_b is broken, so put the red cube in the blue bowl.")
    assert res.plan.provenance["left_out"] == ["arm_b"]


@pytest.mark.parametrize("instruction, robot", [
    # a word of the command ("set … down") is no predicate of the robot that is told to do it
    ("arm_c should set the purple cube down in the orange bowl.", "arm_c"),
    # a negation turns the predicate round: the robot may work
    ("Put the purple cube in the orange bowl, arm_c isn't busy.", "arm_c"),
    ("arm_c is back from its break: put the purple cube in the orange bowl.", "arm_c"),
    ("arm_b is no longer out of order. Put the green cube in the green bowl.", "arm_b"),
])
def test_a_word_not_said_of_the_robot_or_negated_leaves_nobody_out(instruction, robot):
    """task2: arm_c alone reaches purple_cube at (0.2, 0.2) and arm_b green_cube; before,
    'down' / 'busy' / 'break' / 'out' anywhere in the clause left them out (arm_a got the
    purple cube, or the green cube was asked about)."""
    res = _plan(instruction, scene="task2")
    assert {t.robot for t in res.plan.tasks} == {robot}
    assert res.reading.excluded == ()


@pytest.mark.parametrize("instruction", [
    "arm_c is down, put the purple cube in the orange bowl.",
    "arm_c is powered down; put the purple cube in the orange bowl.",
    "arm_c needs a break, so put the purple cube in the orange bowl.",
])
def test_a_robot_said_to_be_down_is_still_left_out(instruction):
    res = _plan(instruction, scene="task2")
    assert "arm_c" not in {t.robot for t in res.plan.tasks}
    assert res.reading.excluded == ("arm_c",)
