"""The goals → tasks compiler, the prompt, the answer schemas and the planner's checks,
on the five scenarios (no model needed)."""

from __future__ import annotations

import dataclasses

import json
import math
from pathlib import Path

import pytest

from osdag.llm.backends import Backend, Reply, settings, LLMError
from osdag.llm.compile import compile_moves
from osdag.llm.planner import make_plan, parse_answer
from osdag.llm.prompt import build_prompt, token_count
from osdag.llm.schema import answer_schema, goals_schema, tasks_schema, to_gbnf
from osdag.files.load import load_plan, load_scene
from osdag.model import Plan, Task
from osdag.run.sim import simulate
from osdag.core.validate import validate

ROOT = Path(__file__).resolve().parents[1]
SCENES = {i: ROOT / "examples" / "scenes" / f"task{i}.yaml" for i in range(1, 6)}


pytestmark = pytest.mark.usefixtures("no_user_llm_settings")


def scene(i):
    return load_scene(SCENES[i])


def with_objects(sc, *objs):
    """`sc` with extra objects (id, kind, position)."""
    extra = tuple(sc.objects[0].__class__(i, k, p) for i, k, p in objs)
    return dataclasses.replace(sc, objects=sc.objects + extra)


def goal_moves(sc, chain=False):
    moves = [{"object": g.object, "destination": g.inside, "after": []} for g in sc.goal if g.inside]
    if chain:
        for a, b in zip(moves, moves[1:]):
            b["after"] = [a["object"]]
    return {"moves": moves}


def as_plan(sc, tasks):
    return Plan("compiled", sc, tuple(tasks))


@pytest.mark.parametrize("i", [1, 2, 3, 4, 5])
def test_compiled_plan_is_valid_and_reaches_the_goal(i):
    sc = scene(i)
    c = compile_moves(goal_moves(sc, chain=(i == 4)), sc)
    assert c.problems == [] and c.repairs == []
    plan = as_plan(sc, c.tasks)
    assert validate(plan) == []
    for policy in ("online", "fixed", "sequential"):
        s = simulate(plan, policy)
        assert s.complete and s.unmet_goals == [], (policy, s.blocked, s.unmet_goals)


@pytest.mark.parametrize("i", [1, 2, 4, 5])
def test_compiled_makespan_matches_the_hand_written_plan(i):
    # second method: the plans/ files were written by hand for these scenes
    sc = scene(i)
    c = compile_moves(goal_moves(sc, chain=(i == 4)), sc)
    ours = simulate(as_plan(sc, c.tasks)).makespan
    ref = simulate(load_plan(ROOT / "plans" / f"task{i}.yaml")).makespan
    assert ours == pytest.approx(ref, abs=1e-6)


def test_handoff_when_no_robot_reaches_both_ends():
    sc = scene(5)
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "red_bowl", "after": []}]}, sc)
    got = [(t.robot, t.action, t.object, t.destination, t.dependencies) for t in c.tasks]
    assert got == [
        ("arm_a", "pick", "red_cube", None, ()),
        ("arm_a", "handoff", "red_cube", "arm_b", (1,)),   # destination: the receiving robot
        ("arm_b", "pick", "red_cube", None, (2,)),         # the receiver picks at the handoff point
        ("arm_b", "place", "red_cube", "red_bowl", (3,)),
    ]


def test_closed_destination_is_opened_first_and_closed_after():
    sc = scene(3)
    c = compile_moves(goal_moves(sc), sc)
    by = {t.id: t for t in c.tasks}
    opens = [t for t in c.tasks if t.action == "open"]
    closes = [t for t in c.tasks if t.action == "close"]
    places = [t for t in c.tasks if t.action == "place"]
    assert len(opens) == 1 and len(closes) == 1 and len(places) == 4
    assert all(opens[0].id in p.dependencies for p in places)
    assert {p.id for p in places} <= set(closes[0].dependencies)
    assert by[closes[0].id].object == "drawer"
    s = simulate(as_plan(sc, c.tasks))
    assert s.unmet_goals == []  # everything in, and the drawer closed again


def test_robot_hand_is_empty_before_its_next_pick():
    sc = scene(2)
    c = compile_moves(goal_moves(sc), sc)
    for r in sc.robot_ids:
        mine = [t for t in c.tasks if t.robot == r]
        for prev, nxt in zip(mine, mine[1:]):
            if nxt.action == "pick":
                assert prev.action == "place" and prev.id in nxt.dependencies


def test_after_orders_the_places_but_leaves_the_picks_free():
    sc = scene(4)
    c = compile_moves(goal_moves(sc, chain=True), sc)
    place = {t.object: t for t in c.tasks if t.action == "place"}
    pick = {t.object: t for t in c.tasks if t.action == "pick"}
    assert place["apple"].id in place["banana"].dependencies
    assert place["banana"].id in place["cup"].dependencies
    assert place["apple"].id not in pick["banana"].dependencies  # arm_b fetches the banana meanwhile
    s = simulate(as_plan(sc, c.tasks))
    ends = {st.id: st.end for st in s.tasks}
    assert ends[place["apple"].id] <= ends[place["banana"].id] <= ends[place["cup"].id]


def test_compile_problems_are_sentences():
    sc = scene(1)
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "nowhere", "after": []}]}, sc)
    assert c.problems == ["move 1 (red_cube): destination 'nowhere' is not an object of the scene"]
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "red_bowl", "after": ["blue_cube"]},
                                 {"object": "blue_cube", "destination": "blue_bowl", "after": ["red_cube"]}]}, sc)
    assert c.problems and "cycle" in c.problems[0]
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "red_bowl", "after": ["green_cube", "red_cube"]},
                                 {"object": "red_cube", "destination": "red_bowl", "after": []}]}, sc)
    assert c.problems == []
    assert sorted(c.repairs) == sorted([
        "dropped red_cube from its own \"after\" list", "dropped a second move of red_cube into red_bowl",
        "red_cube: dropped \"after\" green_cube, which no move moves"])
    assert compile_moves({"nope": 1}, sc).problems == ['the answer must be a JSON object {"moves": [...]}']
    sc3 = with_objects(scene(3), ("mug", "cup", (0.1, -0.1, 0.05)))
    c = compile_moves({"moves": [{"object": "cup", "destination": "mug", "after": []},
                                 {"object": "mug", "destination": "cup", "after": []}]}, sc3)
    assert c.problems == ["mug cannot go into cup: cup would be inside mug"]


def test_moves_go_into_containers_and_only_movable_things_move():
    sc = scene(1)
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "arm_b", "after": []}]}, sc)
    assert c.problems == ["move 1 (red_cube): destination arm_b is a robot; a move names the "
                          "container red_cube ends up in (handoffs are added by OSDAG)"]
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "blue_cube", "after": []}]}, sc)
    assert c.problems == ["move 1 (red_cube): blue_cube (cube) cannot hold things; the destination must be a container"]
    # a bowl is small: it can be carried (into another bowl, here); furniture cannot
    c = compile_moves({"moves": [{"object": "red_bowl", "destination": "blue_bowl", "after": []}]}, sc)
    assert c.problems == []
    sc3 = scene(3)
    c = compile_moves({"moves": [{"object": "drawer", "destination": "cup", "after": []}]}, sc3)
    assert c.problems == ["move 1: drawer (drawer) is not something that moves; it stays where it is"]
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "cup", "after": []}]}, sc3)
    assert c.problems == []  # a cup holds things
    # and through the planner: a named problem, then a good answer
    b = Scripted([{"moves": [{"object": "red_cube", "destination": "arm_a", "after": []}]}, goal_moves(sc)])
    res = make_plan("Put each cube into the bowl of the same colour.", sc, b)
    assert res.ok and len(res.attempts) == 2
    assert "destination arm_a is a robot" in res.attempts[0].problems[0]


def test_a_container_moves_only_after_what_goes_into_it():
    sc = scene(3)
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "cup", "after": []},
                                 {"object": "cup", "destination": "drawer", "after": []}]}, sc)
    assert c.problems == []
    place_in_cup = [t for t in c.tasks if t.action == "place" and t.destination == "cup"][0]
    pick_cup = [t for t in c.tasks if t.action == "pick" and t.object == "cup"][0]
    assert place_in_cup.id in pick_cup.dependencies
    plan = as_plan(sc, c.tasks)
    assert validate(plan) == []
    s = simulate(plan)
    ends = {st.id: st.end for st in s.tasks}
    starts = {st.id: st.start for st in s.tasks}
    assert s.complete and ends[place_in_cup.id] <= starts[pick_cup.id]


def test_unreachable_destination_is_named():
    sc = scene(1)
    far = sc.objects[0].__class__("far_bowl", "bowl", (5.0, 5.0, 0.0))
    sc2 = dataclasses.replace(sc, objects=sc.objects + (far,), goal=())
    c = compile_moves({"moves": [{"object": "red_cube", "destination": "far_bowl", "after": []}]}, sc2)
    assert c.problems == ["no robot can put red_cube into far_bowl: no robot that can place reaches far_bowl"]


# -- prompt and schemas ---------------------------------------------------------------


@pytest.mark.parametrize("i", [1, 2, 3, 4, 5])
def test_prompt_is_grounded_and_compact(i):
    sc = scene(i)
    p = build_prompt("Do it.", sc, "tasks")
    assert p.tokens < 800
    for r in sc.robots:
        # reach worked out again here, from the raw distances
        near = [o.id for o in sc.objects if math.dist(r.base, o.position) <= r.reach]
        assert f"- {r.id} ({r.kind}): skills {', '.join(r.skills)}; reaches {', '.join(near)}" in p.user
    g = build_prompt("Do it.", sc, "goals")
    assert g.tokens < 400 and "Robots: " + ", ".join(sc.robot_ids) in g.user
    for o in sc.objects:
        assert f"- {o.id}: " in g.user
    if i == 3:
        assert "- drawer: drawer closed" in p.user and "- drawer: drawer closed" in g.user
    if i == 5:
        assert "- arm_a -> arm_b at (0.20, 0.00, 0.25)" in p.user
    ungrounded = build_prompt("Do it.", sc, "tasks", grounded=False)
    assert "; reaches" not in ungrounded.user and "Handoff points" not in ungrounded.user and ungrounded.tokens < p.tokens + 200


def test_token_count_is_a_fair_estimate():
    # hand count: { " object " : " red _ cube " } → word pieces and punctuation
    assert token_count('{"object": "red_cube"}') == 11
    assert token_count("") == 0


def test_goals_schema_enums():
    sc = scene(3)
    s = goals_schema(sc)
    item = s["properties"]["moves"]["items"]["properties"]
    assert item["object"]["enum"] == ["red_cube", "cup", "apple", "banana"]
    assert item["destination"]["enum"] == ["drawer", "cup"]  # a cup holds things too (its kind)


def test_tasks_schema_branches_follow_skills_and_reach():
    sc = scene(5)
    s = tasks_schema(sc)
    branches = s["properties"]["tasks"]["items"]["anyOf"]
    pairs = {(b["properties"]["robot"]["const"], b["properties"]["action"]["const"]) for b in branches}
    # no open/close branch: nothing in task5 opens
    assert pairs == {(r, a) for r in ("arm_a", "arm_b") for a in ("pick", "place", "handoff")}
    hand = [b for b in branches if b["properties"]["action"]["const"] == "handoff"
            and b["properties"]["robot"]["const"] == "arm_a"][0]
    assert hand["properties"]["destination"]["enum"] == ["arm_b"]
    flat = tasks_schema(sc, flat=True)["properties"]["tasks"]["items"]["anyOf"][0]
    assert "dependencies" not in flat["properties"]


def test_gbnf_has_every_rule_it_names():
    import re

    for i in range(1, 6):
        for mode in ("tasks", "goals"):
            g = to_gbnf(answer_schema(scene(i), mode))
            defined = set(re.findall(r"^(\w+) ::=", g, re.M))
            used = set(re.findall(r"\b(v\d+|ws)\b", g))
            assert used <= defined and "root" in defined


def test_parse_answer_never_evaluates():
    assert parse_answer('```json\n{"moves": []}\n```') == ({"moves": []}, None)
    assert parse_answer('Sure! {"a": 1} hope that helps')[0] == {"a": 1}
    assert parse_answer("__import__('os').system('echo hi')")[1] == "the answer has no JSON object in it"
    assert parse_answer("[1, 2]")[1] == "the answer has no JSON object in it"
    assert "not valid JSON" in parse_answer('{"a": ')[1]


# -- planner with a scripted backend ----------------------------------------------------


class Scripted(Backend):
    name = "scripted"

    def __init__(self, answers):
        super().__init__("script-1")
        self.answers = [a if isinstance(a, str) else json.dumps(a) for a in answers]
        self.requests = []

    def _complete(self, messages, schema, grammar):
        self.requests.append((messages, schema, grammar))
        return Reply(self.answers.pop(0), 0.0)


def test_tasks_mode_repairs_implied_dependencies_and_records_them():
    sc = scene(1)
    tasks = []
    for n, (r, c) in enumerate((("arm_a", "red"), ("arm_a", "blue"), ("arm_b", "green"), ("arm_b", "yellow"))):
        tasks += [{"id": 2 * n + 1, "robot": r, "action": "pick", "object": f"{c}_cube", "destination": None, "dependencies": []},
                  {"id": 2 * n + 2, "robot": r, "action": "place", "object": f"{c}_cube", "destination": f"{c}_bowl", "dependencies": [99]}]
    b = Scripted([{"tasks": tasks}])
    res = make_plan("Put each cube into the bowl of the same colour.", sc, b, mode="tasks")
    assert res.ok and len(res.attempts) == 1
    rep = res.plan.provenance["repairs"]
    assert "task 2: dropped dependency on task 99, which does not exist" in rep
    assert "task 2: added dependency on task 1 (the pick of red_cube)" in rep
    assert "task 3: added dependency on task 2 (arm_a's hand must be empty first)" in rep
    assert res.plan.task(4).dependencies == (3,)
    # without repair the same answer is rejected, naming the dangling dependency
    b = Scripted([{"tasks": tasks}])
    res = make_plan("Put each cube into the bowl of the same colour.", sc, b, mode="tasks", repair=False, attempts=1)
    assert not res.ok and any("task 99" in p for p in res.problems)


def test_goals_mode_feedback_names_the_missing_object_and_the_grammar_is_sent():
    sc = scene(4)
    first = {"moves": [{"object": "apple", "destination": "box", "after": []},
                       {"object": "banana", "destination": "box", "after": ["apple"]}]}
    second = {"moves": first["moves"] + [{"object": "cup", "destination": "box", "after": ["banana"]}]}
    b = Scripted([first, second])
    res = make_plan("Put the apple, then the banana, then the cup into the box, in that order.", sc, b)
    assert res.ok and res.plan.provenance["attempts"] == 2
    msgs, schema, grammar = b.requests[1]
    assert "the instruction asks to move cup, and the answer leaves it where it is" in msgs[-1]["content"]
    assert grammar.startswith("root ::=")
    # the refined schema: cup must now be moved
    assert schema["properties"]["moves"]["x-must"] == ["cup"]
    assert schema["properties"]["moves"]["allOf"][0]["contains"]["properties"]["object"] == {"const": "cup"}
    # the instruction names the apple, the banana and the cup: the answer is about them
    assert b.requests[0][1] == goals_schema(sc, only=["apple", "banana", "cup"])
    assert res.makespan == pytest.approx(simulate(load_plan(ROOT / "plans" / "task4.yaml")).makespan)


def test_flat_tasks_run_in_list_order():
    sc = scene(4)
    tasks = [{"id": i + 1, "robot": r, "action": a, "object": o, "destination": d}
             for i, (r, a, o, d) in enumerate([("arm_a", "pick", "apple", None), ("arm_a", "place", "apple", "box"),
                                                ("arm_b", "pick", "banana", None), ("arm_b", "place", "banana", "box"),
                                                ("arm_a", "pick", "cup", None), ("arm_a", "place", "cup", "box")])]
    res = make_plan("Put the apple, then the banana, then the cup into the box.", sc, Scripted([{"tasks": tasks}]),
                    mode="tasks", flat=True)
    assert res.ok
    assert [t.dependencies for t in sorted(res.plan.tasks, key=lambda t: t.id)] == [(), (1,), (2,), (3,), (4,), (5,)]
    assert res.plan.provenance["flat"] is True


def test_settings_precedence(tmp_path, monkeypatch):
    cfg = tmp_path / "llm.yaml"
    cfg.write_text("backend: openai\nmodel: from-file\nattempts: 5\n")
    monkeypatch.setenv("OSDAG_LLM_CONFIG", str(cfg))
    monkeypatch.setenv("OSDAG_LLM_MODEL", "from-env")
    s = settings()
    assert (s["backend"], s["model"], s["attempts"]) == ("openai", "from-env", 5)
    assert settings(model="from-cli")["model"] == "from-cli"
    cfg.write_text("colour: blue\n")
    with pytest.raises(LLMError, match="unknown setting"):
        settings()
    monkeypatch.setenv("OSDAG_LLM_CONFIG", "")
    monkeypatch.setenv("OSDAG_LLM_BACKEND", "nope")
    with pytest.raises(LLMError, match="unknown backend 'nope'"):
        settings()


def test_instruction_order_is_checked_and_refined():
    sc = scene(4)
    instr = "Put the apple, then the banana, then the cup into the box, in that order."
    unordered = {"moves": [{"object": o, "destination": "box", "after": []} for o in ("cup", "banana", "apple")]}
    ordered = {"moves": [{"object": "apple", "destination": "box", "after": []},
                         {"object": "banana", "destination": "box", "after": ["apple"]},
                         {"object": "cup", "destination": "box", "after": ["banana"]}]}
    # what the words settle about order is repaired in, and said so in provenance
    res = make_plan(instr, sc, Scripted([unordered]))
    assert res.ok and len(res.attempts) == 1
    assert res.plan.provenance["repairs"] == ['cup: added "after" banana (the instruction\'s order)',
                                              'banana: added "after" apple (the instruction\'s order)']
    # without repairs: named, and asked again with the order as a constraint
    b = Scripted([unordered, ordered])
    res = make_plan(instr, sc, b, repair=False)
    assert res.ok and len(res.attempts) == 2
    assert res.attempts[0].problems == [
        'the instruction puts apple before banana: the move of banana needs "after": ["apple"]',
        'the instruction puts banana before cup: the move of cup needs "after": ["banana"]']
    assert b.requests[1][1]["properties"]["moves"]["x-order"] == [["apple", "banana"], ["banana", "cup"]]
    # tasks mode: the same check on the dependency graph
    plan = load_plan(ROOT / "plans" / "task4.yaml")
    from osdag.llm.instruction import read
    from osdag.llm.meaning import of_plan
    r = read(instr, sc)
    assert r.check(of_plan(plan), checks=["order"]) == []
    flat = Plan("x", sc, tuple(Task(t.id, t.robot, t.action, t.object, t.destination,
                                    tuple(d for d in t.dependencies if sc and plan.task(d).object == t.object))
                               for t in plan.tasks))
    assert r.check(of_plan(flat), checks=["order"]) == [
        ("order", 'the instruction puts apple before banana: the move of banana needs "after": ["apple"]'),
        ("order", 'the instruction puts banana before cup: the move of cup needs "after": ["banana"]')]


# -- answers with garbage fields, refinements, instruction checks ------------------------


GARBAGE = [None, 3, 2.5, True, [], ["red_cube"], {}, {"a": 1}, "", "nowhere"]


@pytest.mark.parametrize("mode", ["goals", "tasks"])
def test_garbage_fields_become_named_problems_and_are_asked_again(mode):
    sc = scene(1)
    instr = "Put each cube into the bowl of the same colour."
    if mode == "goals":
        good = goal_moves(sc)
        base = good["moves"][0]
        keys = ("object", "destination", "after")
        wrap = lambda item: {"moves": [item] + good["moves"][1:]}  # noqa: E731
    else:
        plan = load_plan(ROOT / "plans" / "task1.yaml")
        good = {"tasks": [{"id": t.id, "robot": t.robot, "action": t.action, "object": t.object,
                           "destination": t.destination, "dependencies": list(t.dependencies)}
                          for t in plan.tasks]}
        base = good["tasks"][0]
        keys = tuple(base)
        wrap = lambda item: {"tasks": [item] + good["tasks"][1:]}  # noqa: E731
    bad_answers = [wrap(dict(base, **{k: g})) for k in keys for g in GARBAGE]
    bad_answers += [{"moves": g} for g in GARBAGE] + [{"tasks": g} for g in GARBAGE]
    bad_answers += [wrap(g) for g in GARBAGE]
    for bad in bad_answers:
        b = Scripted([bad, good])
        res = make_plan(instr, sc, b, mode=mode, attempts=2)
        assert res.ok, (bad, res.problems)
        if len(res.attempts) == 2:  # rejected first (some garbage is harmless, e.g. after: null)
            assert res.attempts[0].problems and all(isinstance(p, str) for p in res.attempts[0].problems)
            assert res.attempts[0].problems[0] in b.requests[1][0][-1]["content"]


def test_the_reviewers_answer_with_a_list_for_an_object():
    sc = scene(1)
    bad = {"moves": [{"object": ["red_cube"], "destination": "red_bowl", "after": []}]}
    res = make_plan("Put each cube into the bowl of its colour", sc, Scripted([bad, goal_moves(sc)]))
    assert res.ok and len(res.attempts) == 2
    assert res.attempts[0].problems == ['move 1: "object" must be an object id (a string), not a list']


def test_refined_schema_requires_only_movable_objects():
    sc = scene(4)
    instr = "Put the apple, the banana and the cup into the box."
    bad = {"moves": [{"object": o, "destination": "cup", "after": []} for o in ("apple", "banana")]}
    good = goal_moves(sc)
    b = Scripted([bad, good])
    res = make_plan(instr, sc, b)
    assert res.ok and len(res.attempts) == 2
    # the box is where things go: never required to move; the cup is named, so it must
    assert res.attempts[0].problems == [
        "the instruction asks to move cup, and the answer leaves it where it is",
        "the instruction puts apple into box, not into cup",
        "the instruction puts banana into box, not into cup"]
    sch = b.requests[1][1]["properties"]["moves"]
    assert sch["x-must"] == ["cup"]
    assert ["apple", "cup"] in sch["x-forbid"] and ["banana", "cup"] in sch["x-forbid"]


def without_goal(sc):
    return dataclasses.replace(sc, goal=())


@pytest.mark.parametrize("instr", [
    "Put the apple and the banana into the box. Do not touch the cup.",
    "Put the apple and the banana into the box, but leave the cup where it is.",
    "Put the apple and the banana into the box and don't move the cup.",
    "Put everything except the cup into the box: the apple and the banana.",
])
def test_negated_objects_are_not_demanded(instr):
    sc = without_goal(scene(4))
    ans = {"moves": [{"object": o, "destination": "box", "after": []} for o in ("apple", "banana")]}
    res = make_plan(instr, sc, Scripted([ans]), attempts=1)
    assert res.ok, res.problems


def test_objects_the_instruction_names_are_still_demanded():
    sc = without_goal(scene(4))
    ans = {"moves": [{"object": o, "destination": "box", "after": []} for o in ("apple", "banana")]}
    res = make_plan("Put the apple, the banana and the cup into the box.", sc, Scripted([ans]), attempts=1)
    assert not res.ok and "the instruction asks to move cup, and the answer leaves it where it is" in res.problems


def test_order_follows_the_clauses_around_then():
    from osdag.llm.instruction import read

    sc = scene(4)
    order = lambda instr: read(instr, sc).order  # noqa: E731
    assert order("Put the cup and the banana into the box, then the apple") == [
        ("cup", "apple"), ("banana", "apple")]
    assert order("Put the apple, then the banana, then the cup into the box, in that order.") == [
        ("apple", "banana"), ("banana", "cup")]
    assert order("Put the apple into the box, then close it.") == []
    assert order("Put the banana, the apple and the cup into the box, in that order.") == [
        ("banana", "apple"), ("apple", "cup")]
    assert order("Put the apple and the banana into the box.") == []
    assert order("Put the apple into the box, then the banana; do not touch the cup.") == [
        ("apple", "banana")]


def test_empty_config_variable_means_no_config_file(tmp_path, monkeypatch):
    (tmp_path / "osdag-llm.yaml").write_text("backend: replay\nattempts: 1\n")  # in the working folder
    assert settings()["backend"] == "replay"
    monkeypatch.setenv("OSDAG_LLM_CONFIG", "")
    s = settings()
    assert (s["backend"], s["attempts"]) == ("ollama", 3)


def test_built_in_defaults_whatever_the_user_has():
    s = settings()
    assert (s["backend"], s["mode"], s["attempts"], s["timeout"]) == ("ollama", "goals", 3, 120.0)


@pytest.mark.parametrize("bad", [{"timeout": -1}, {"timeout": 0}, {"attempts": 0}])
def test_settings_out_of_range_are_refused(bad):
    with pytest.raises(LLMError):
        settings(**bad)


def test_a_close_waits_for_what_goes_in():
    from osdag.llm.planner import repair_tasks

    sc = scene(3)
    tasks = [Task(1, "arm_a", "open", "drawer"), Task(2, "arm_a", "pick", "cup"),
             Task(3, "arm_a", "place", "cup", "drawer"), Task(4, "arm_b", "close", "drawer")]
    fixed, notes = repair_tasks(tasks, sc)
    deps = {t.id: t.dependencies for t in fixed}
    assert deps == {1: (), 2: (), 3: (1, 2), 4: (3,)}
    assert "task 4: added dependency on task 3 (what goes into drawer must be in before it is closed)" in notes
    s = simulate(as_plan(sc, fixed))
    assert s.complete
