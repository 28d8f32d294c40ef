"""llm/ reads the world from core: no new private copy of where things are or what each
hand holds. Two copies remain (the compiler's `_Builder`, the tasks decoder's `Hands`):
this list may only shrink, and `meaning.of_plan` (the checks' and the judge's reading of a
plan) goes through the roll-forward."""

from __future__ import annotations

import ast

import pytest

from conftest import ROOT

LLM = ROOT / "osdag" / "llm"
#: attributes that hold a world: where each object is, what each robot holds
WORLD_ATTRS = {"where", "holding", "hands", "held", "handed", "in_hand", "positions"}
#: the copies still to go (issue 23, item 4)
KNOWN = {("hands.py", "Hands")}


def world_classes() -> set[tuple[str, str]]:
    out = set()
    for path in sorted(LLM.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for cls in [n for n in ast.walk(tree) if isinstance(n, ast.ClassDef)]:
            for node in ast.walk(cls):
                if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                        and node.value.id == "self" and isinstance(node.ctx, ast.Store) and node.attr in WORLD_ATTRS:
                    out.add((path.name, cls.name))
    return out


def test_no_new_copy_of_the_world_in_llm():
    found = world_classes()
    assert found <= KNOWN, f"a new copy of the world in llm/: {sorted(found - KNOWN)} (use osdag.core.world)"


def test_the_known_copies_are_still_there_or_the_list_shrinks():
    # when one goes, take it off KNOWN so it cannot come back
    assert world_classes() == KNOWN


def test_of_plan_reads_the_roll_forward():
    src = (LLM / "meaning.py").read_text(encoding="utf-8")
    fn = next(n for n in ast.walk(ast.parse(src)) if isinstance(n, ast.FunctionDef) and n.name == "of_plan")
    names = {a.name for n in ast.walk(fn) if isinstance(n, ast.ImportFrom) for a in n.names}
    assert "roll_forward" in names


def test_no_module_of_llm_over_500_lines():
    # backends.py is issue 24's to split (its HTTP side is being hardened there)
    long = {p.name: n for p in LLM.glob("*.py")
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > 500 and p.name != "backends.py"}
    assert long == {}


# -- meaning.of_plan agrees with the roll-forward whatever the task ids say -------------

def _renumbered(plan, perm):
    """The same plan with task ids renamed by `perm` (old → new), listed by new id:
    the dependency order is unchanged, the id order is not."""
    from osdag.model import Plan, Task

    tasks = sorted((Task(perm[t.id], t.robot, t.action, t.object, t.destination,
                         tuple(sorted(perm[d] for d in t.dependencies)), t.duration)
                    for t in plan.tasks), key=lambda t: t.id)
    return Plan(plan.name, plan.scene, tuple(tasks))


def _world_says(plan):
    """What the roll-forward's world holds at the end: each object inside something
    (object → container) and each open/closed state, worked out without `of_plan`."""
    from osdag.core.rollforward import roll_forward

    rf = roll_forward(plan)
    assert rf.finished
    w = rf.world
    places = {o: arg for o, (how, arg) in w.where.items() if how == "in"}
    moved = {t.object for t in plan.tasks}
    return ({o: d for o, d in places.items() if o in moved},
            {o: bool(s["open"]) for o, s in w.state.items() if "open" in s})


CASES = [  # (scene, the MR compiled; None: its goal): a drawer, nested containers, cubes
    # and bowls, handoffs across two and three robots
    ("task3", None),
    ("kitchen", {"moves": [{"object": "apple", "destination": "cup", "after": []},
                           {"object": "cup", "destination": "drawer", "after": ["apple"]},
                           {"object": "banana", "destination": "box", "after": []}]}),
    ("task2", None),
    ("handoff2", {"moves": [{"object": "apple", "destination": "basket", "after": []},
                            {"object": "cup", "destination": "box", "after": ["apple"]}]}),
    ("chain3", {"moves": [{"object": "red_cube", "destination": "basket", "after": []},
                          {"object": "yellow_cube", "destination": "bowl", "after": []}]}),
]


@pytest.mark.parametrize("name,mr", CASES)
def test_of_plan_is_the_roll_forward_under_any_numbering_of_the_tasks(name, mr):
    # a compiled plan, its ids reversed and shuffled (seeded): of_plan's places, states
    # and `after` never change, and its places and states are the roll-forward world's
    import random

    from osdag.llm.compile import compile_goal, compile_moves
    from osdag.llm.meaning import of_plan
    from osdag.model import Plan

    sc = _scene(name)
    c = compile_goal(sc) if mr is None else compile_moves(mr, sc)
    assert c.problems == []
    plan = Plan("p", sc, tuple(c.tasks))
    ids = [t.id for t in plan.tasks]
    base = of_plan(plan)
    want_places, want_states = _world_says(plan)
    assert {m.object: m.destination for m in base.moves} == want_places
    assert base.states == want_states
    perms = [dict(zip(ids, reversed(ids)))]
    rng = random.Random(23)
    for _ in range(5):
        new = ids[:]
        rng.shuffle(new)
        perms.append(dict(zip(ids, new)))
    for perm in perms:
        p2 = _renumbered(plan, perm)
        m = of_plan(p2)
        assert {x.object: x.destination for x in m.moves} == want_places, perm
        assert m.states == want_states, perm
        assert {x.object: set(x.after) for x in m.moves} == {x.object: set(x.after) for x in base.moves}, perm


def test_of_plan_reads_the_drawer_in_run_order_not_id_order():
    # open (id 2), pick the apple (10), place it (8), close (1, waiting on 8): by id the
    # drawer's last word is the open (2); the roll-forward runs 2, 10, 8, 1 and ends it
    # closed, with the apple in it
    from osdag.core.rollforward import roll_forward
    from osdag.llm.meaning import of_plan
    from osdag.model import Plan, Task

    sc = _scene("task3")
    arm = next(r.id for r in sc.robots if {"open", "pick"} <= set(r.skills)
               and r.reaches(sc.find_object("drawer").position) and r.reaches(sc.find_object("apple").position))
    tasks = (Task(2, arm, "open", "drawer", None, ()),
             Task(10, arm, "pick", "apple", None, (2,)),
             Task(8, arm, "place", "apple", "drawer", (10,)),
             Task(1, arm, "close", "drawer", None, (8,)))
    plan = Plan("p", sc, tuple(sorted(tasks, key=lambda t: t.id)))
    rf = roll_forward(plan)
    assert rf.finished and rf.order == [2, 10, 8, 1]
    m = of_plan(plan)
    assert m.states == {"drawer": False}
    assert [(x.object, x.destination) for x in m.moves] == [("apple", "drawer")]


def _scene(name):
    from osdag.files.load import load_scene

    p = ROOT / "benchmarks" / "instructions" / "scenes" / f"{name}.yaml"
    return load_scene(p if p.exists() else ROOT / "examples" / "scenes" / f"{name}.yaml")
