"""The planner never sees the scene's goal: the same instruction, scene and seed give
byte-identical requests (prompts, schemas, grammars, questions) and plans with the goal
in the scene file and without it. The goal serves judging only (`--from-goal`)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from osdag.cli.app import app
from osdag.errors import NeedsAnswer
from osdag.llm.backends import Backend, Reply
from osdag.llm.planner import make_plan
from osdag.files.load import load_plan, load_scene
from osdag.run.sim import simulate

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.usefixtures("no_user_llm_settings")

CASES = [
    (1, "Put each cube into the bowl of the same colour."),
    (3, "Clear the table: put everything into the drawer, then close it."),
    (4, "Put the apple, then the banana, then the cup into the box, in that order."),
    (5, "Put each cube into the bowl of the same colour; hand a cube over when its bowl is out of reach."),
    (1, "Put the red cube in the blue bowl and the blue cube in the red bowl."),
]


class Recording(Backend):
    """Records every request byte for byte and answers from a fixed script (a wrong
    answer first, so feedback and refined constraints are exercised too)."""

    name = "recording"

    def __init__(self, answers):
        super().__init__("recording")
        self.answers = list(answers)
        self.log: list[str] = []

    def _complete(self, messages, schema, grammar):
        self.log.append(json.dumps({"messages": messages, "schema": schema, "grammar": grammar},
                                   sort_keys=True))
        return Reply(json.dumps(self.answers.pop(0)) if self.answers else "{}", 0.0)

    def score(self, messages, prefix, options):
        self.log.append(json.dumps({"messages": messages, "prefix": prefix, "options": options}))
        # a fixed preference that does not depend on anything but the text asked
        return [float(-len(o) + (sum(map(ord, o)) % 7) / 10) for o in options]


def strip_goal(src: Path, dst: Path) -> Path:
    text = src.read_text(encoding="utf-8")
    # the goal block alone: `goal:` and its indented items; what follows it stays
    blind = re.sub(r"^goal:[^\n]*\n(?:[ \t].*\n?)*", "", text, flags=re.M)
    dst.write_text(blind, encoding="utf-8")
    return dst


def plan_bytes(plan) -> str:
    # when and how long are clocks, not decisions
    prov = {k: v for k, v in (plan.provenance or {}).items() if k not in ("created", "reasoning_seconds")}
    return json.dumps({"tasks": [[t.id, t.robot, t.action, t.object, t.destination,
                                  list(t.dependencies)] for t in plan.tasks],
                       "provenance": prov}, sort_keys=True)


def answers_for(i):
    sc = load_scene(ROOT / "examples" / "scenes" / f"task{i}.yaml")
    moves = [{"object": g.object, "destination": g.inside, "after": []} for g in sc.goal if g.inside]
    return [{"moves": moves[:1]}, {"moves": moves}]


# the read method asks the model only what the words leave open: these do
OPEN = [
    (3, "Put the groceries into the drawer."),
    (4, "Put the groceries in the box and leave the cup."),
]


@pytest.mark.parametrize("i, instruction", CASES + OPEN)
@pytest.mark.parametrize("mode, method", [("goals", "json"), ("goals", "read"), ("goals", "ask"),
                                          ("tasks", None)])
def test_with_and_without_goal_the_planner_asks_and_answers_the_same(workspace, i, instruction, mode, method):
    src = workspace / "examples" / "scenes" / f"task{i}.yaml"
    blind = strip_goal(src, src.with_name(f"task{i}-nogoal.yaml"))
    with_goal, no_goal = load_scene(src), load_scene(blind)
    assert with_goal.goal and not no_goal.goal
    logs, plans = [], []
    for sc in (with_goal, no_goal):
        b = Recording(answers_for(i))
        try:
            res = make_plan(instruction, sc, b, mode=mode, method=method, attempts=3, name="p")
        except NeedsAnswer as e:  # the model was unsure: the same questions for the user
            logs.append(b.log)
            plans.append(repr(e.questions))
            continue
        logs.append(b.log)
        plans.append(plan_bytes(res.plan) if res.ok else repr([a.problems for a in res.attempts]))
    if method != "read" or (i, instruction) in OPEN:
        assert logs[0]  # the model was asked something
    assert logs[0] == logs[1]
    assert plans[0] == plans[1]


def test_feedback_never_quotes_the_goal(workspace):
    # the goal wants all four cubes sorted; the answer sorts one. Nothing in the second
    # request may come from the goal: the instruction names no cube by id or colour
    src = workspace / "examples" / "scenes" / "task1.yaml"
    b = Recording(answers_for(1))
    make_plan("Put each cube into the bowl of the same colour.", load_scene(src), b, attempts=2)
    assert len(b.log) >= 1
    assert all("goal" not in entry for entry in b.log)


def test_from_goal_compiles_the_scene_goal_without_a_model(workspace):
    out = workspace / "plans" / "from-goal.yaml"
    r = CliRunner().invoke(app, ["plan", "--from-goal", "-s", str(workspace / "examples/scenes/task3.yaml"),
                                 "-o", str(out)], env={"OSDAG_LLM_CONFIG": ""})
    assert r.exit_code == 0, r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)
    plan = load_plan(out)
    assert plan.provenance["backend"] == "from-goal" and plan.provenance["attempts"] == 0
    s = simulate(plan)
    assert s.complete and s.unmet_goals == []
    # open first, four places, closed at the end (the goal says closed)
    acts = [t.action for t in sorted(plan.tasks, key=lambda t: t.id)]
    assert acts.count("open") == 1 and acts.count("close") == 1 and acts.count("place") == 4


def test_from_goal_without_a_goal_is_a_clear_error(workspace):
    src = workspace / "examples" / "scenes" / "task1.yaml"
    blind = strip_goal(src, src.with_name("nogoal.yaml"))
    r = CliRunner().invoke(app, ["plan", "--from-goal", "-s", str(blind)], env={"OSDAG_LLM_CONFIG": ""})
    assert r.exit_code == 2
    assert "has no goal" in r.output and "Traceback" not in r.output


def run_cli(args):
    return CliRunner().invoke(app, args, env={"OSDAG_LLM_CONFIG": ""})


def test_a_plan_that_keeps_failing_the_instruction_is_refused(workspace):
    scene4 = strip_goal(workspace / "examples/scenes/task4.yaml", workspace / "examples/scenes/t4.yaml")
    wrong = json.dumps({"moves": [{"object": o, "destination": "box", "after": []}
                                  for o in ("apple", "cup", "banana")]})
    rec = workspace / "answers.jsonl"
    rec.write_text("".join(json.dumps({"key": None, "answer": wrong}) + "\n" for _ in range(3)))
    out = workspace / "p.yaml"
    r = run_cli(["plan", "Put everything except the banana into the box.", "-s", str(scene4),
                 "-b", "replay", "--replay", str(rec), "-o", str(out)])
    assert r.exit_code == 1, r.output
    assert "the instruction says to leave banana alone, and the answer moves it into box" in r.output
    assert "no valid plan after 3 attempt(s) (instruction checks failed: negated); nothing written" in r.output
    assert not out.exists() and "Traceback" not in r.output


def test_provenance_says_how_the_plan_was_read(workspace):
    scene4 = strip_goal(workspace / "examples/scenes/task4.yaml", workspace / "examples/scenes/t4.yaml")
    out = workspace / "p.yaml"
    rec = workspace / "none.jsonl"
    rec.write_text("")
    r = run_cli(["plan", "Put everything except the banana into the box, the cup first.", "-s", str(scene4),
                 "-b", "replay", "--replay", str(rec), "--method", "read", "-o", str(out)])
    assert r.exit_code == 0, r.output
    prov = load_plan(out).provenance
    assert prov["method"] == "read" and prov["attempts"] == 1 and prov["questions"] == []
    assert prov["checks"] == ["named", "negated", "place", "order", "state", "extra"]
    assert prov["meaning"] == "apple into box after cup; cup into box; banana untouched"
    assert prov["backend"] == "none"  # the words settled everything: no model was asked


def test_a_plan_that_misses_the_scene_goal_is_written_with_a_warning(workspace):
    # the instruction differs from the scene's goal: the instruction is what the user
    # wants now, so the plan is written; the unmet goal is a warning on stderr, not a refusal
    out = workspace / "p.yaml"
    rec = workspace / "none.jsonl"
    rec.write_text("")
    r = run_cli(["plan", "Put the red cube in the blue bowl.", "-s", str(workspace / "examples/scenes/task1.yaml"),
                 "-b", "replay", "--replay", str(rec), "--method", "read", "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert "warning: the plan follows the instruction; the scene's goal is not reached" in r.output
    assert "red_cube is not in red_bowl" in r.output
    plan = load_plan(out)
    # one pick and one place: the red cube into the blue bowl, nothing else
    assert [(t.action, t.object, t.destination) for t in sorted(plan.tasks, key=lambda t: t.id)] == \
        [("pick", "red_cube", None), ("place", "red_cube", "blue_bowl")]