"""llm/ reads the world from core and keeps no copy of it.

One world model: where each object is, what each hand holds and what is open are
`osdag.core.world.World` (σ), and how a plan goes is `osdag.core.rollforward`. The
guard below checks three things over every module of osdag/llm:

* no class stores a world on `self`: no attribute named for one (`WORLD_ATTRS`:
  where, holding, hold, held, handed, hands, in_hand, positions, is_open, closed,
  opened, placed, carried, picked);
* no code builds its own table of the scene's object positions or open states
  (a dict comprehension over `*.objects` whose values are `.position`, `.state` or
  `.state.get("open")`): the moment one is updated, it is a second world;
* nothing assigns into a world's `where`, `holding` or `state`: σ changes through
  `World.apply` (the skill vocabulary's effects) only;
* the modules that follow a world as it changes (the compiler, the tasks decoder's
  `Hands`, the schema's `x-hands`, `tasks.repair_tasks`, `meaning.of_plan`) import it
  from `osdag.core`.
"""

from __future__ import annotations

import ast

import pytest

from conftest import ROOT

LLM = ROOT / "osdag" / "llm"
#: attributes that hold a world: where each object is, what each robot holds, what is open
WORLD_ATTRS = {"where", "holding", "hold", "held", "handed", "hands", "in_hand", "positions",
               "is_open", "closed", "opened", "placed", "carried", "picked"}
#: module → what it must import from core to follow the world
FROM_CORE = {"compile.py": {"World"}, "hands.py": {"World"}, "schema.py": {"scene_facts"},
             "meaning.py": {"roll_forward", "World", "effect_of"}, "tasks.py": {"World", "effect_of"}}


def _trees():
    return [(p.name, ast.parse(p.read_text(encoding="utf-8"))) for p in sorted(LLM.glob("*.py"))]


def world_classes(trees=None) -> set[tuple[str, str]]:
    """(module, class) for each class of llm/ that stores a world attribute on self."""
    out = set()
    for name, tree in trees if trees is not None else _trees():
        for cls in [n for n in ast.walk(tree) if isinstance(n, ast.ClassDef)]:
            for node in ast.walk(cls):
                if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                        and node.value.id == "self" and isinstance(node.ctx, ast.Store) and node.attr in WORLD_ATTRS:
                    out.add((name, cls.name))
    return out


def _is_scene_fact(v: ast.AST) -> bool:
    """`o.position`, `o.state`, `(o.state or {}).get("open")`, `o.state.get("open")`."""
    if isinstance(v, ast.Attribute) and v.attr in ("position", "state"):
        return True
    if isinstance(v, ast.Call) and isinstance(v.func, ast.Attribute) and v.func.attr == "get":
        return _is_scene_fact(v.func.value) or (isinstance(v.func.value, ast.BoolOp)
                                                 and any(_is_scene_fact(x) for x in v.func.value.values))
    return False


def world_tables(trees=None) -> set[tuple[str, int]]:
    """(module, line) of each dict built from the scene's object positions or states."""
    out = set()
    for name, tree in trees if trees is not None else _trees():
        for node in ast.walk(tree):
            if isinstance(node, ast.DictComp) and _is_scene_fact(node.value) and any(
                    isinstance(g.iter, ast.Attribute) and g.iter.attr == "objects" for g in node.generators):
                out.add((name, node.lineno))
    return out


def test_no_class_in_llm_keeps_a_world():
    found = world_classes()
    assert found == set(), f"a copy of the world in llm/: {sorted(found)} (use osdag.core.world.World)"


def test_no_table_of_positions_or_open_states_in_llm():
    found = world_tables()
    assert found == set(), f"a world table in llm/: {sorted(found)} (use osdag.core.world.World)"


def world_writes(trees=None) -> set[tuple[str, int]]:
    """(module, line) of each assignment into a world's `where`, `holding` or `state`
    (`w.where[o] = ...`, `w.state.setdefault(o, {})["open"] = ...`): σ is changed by
    `World.apply` (the vocabulary's effects) or not at all."""
    out = set()
    for name, tree in trees if trees is not None else _trees():
        for node in ast.walk(tree):
            if not isinstance(node, ast.Subscript) or not isinstance(node.ctx, ast.Store):
                continue
            v = node.value
            while isinstance(v, (ast.Subscript, ast.Call)):  # w.state[o]["open"], w.state.setdefault(o, {})[...]
                v = v.value if isinstance(v, ast.Subscript) else getattr(v.func, "value", v.func)
            if isinstance(v, ast.Attribute) and v.attr in ("where", "holding", "state"):
                out.add((name, node.lineno))
    return out


def test_llm_changes_the_world_only_through_its_effects():
    assert world_writes() == set()
    old = ast.parse("""
def of_plan(plan, end):
    end.state.setdefault("drawer", {})["open"] = True
    end.where["apple"] = ("in", "box")
    seen["apple"] = 1
""")
    assert world_writes([("old.py", old)]) == {("old.py", 3), ("old.py", 4)}


def test_the_modules_that_follow_the_world_import_it_from_core():
    for name, tree in _trees():
        if name not in FROM_CORE:
            continue
        got = {a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)
               and (n.module or "").startswith("osdag.core") for a in n.names}
        assert FROM_CORE[name] <= got, f"{name} imports {sorted(got)} from core, not {sorted(FROM_CORE[name])}"


def test_the_guard_sees_the_copies_it_forbids():
    # the two copies this issue removed, as they were written: the guard catches both
    # (so the tests above do not pass by seeing nothing)
    old = ast.parse("""
class _Builder:
    def __init__(self, scene):
        self.where = {o.id: o.position for o in scene.objects}
        self.is_open = {o.id: (o.state or {}).get("open") for o in scene.objects}

class Hands:
    def __init__(self, spec):
        self.hold = {r: None for r in spec.get("robots", ())}
        self.closed = set(spec.get("closed", ()))
""")
    assert world_classes([("old.py", old)]) == {("old.py", "_Builder"), ("old.py", "Hands")}
    assert world_tables([("old.py", old)]) == {("old.py", 4), ("old.py", 5)}


def test_of_plan_reads_the_roll_forward():
    src = (LLM / "meaning.py").read_text(encoding="utf-8")
    fn = next(n for n in ast.walk(ast.parse(src)) if isinstance(n, ast.FunctionDef) and n.name == "of_plan")
    names = {a.name for n in ast.walk(fn) if isinstance(n, ast.ImportFrom) for a in n.names}
    assert "roll_forward" in names


def test_no_module_of_llm_over_500_lines():
    long = {p.name: n for p in LLM.glob("*.py") if (n := len(p.read_text(encoding="utf-8").splitlines())) > 500}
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


# -- the tasks decoder's Hands run on the core world ------------------------------------

def _walk(hands, scene, spec):
    """The task list `hands` lets be written, taking the first allowed value each time."""
    robots, objs = list(scene.robot_ids), list(scene.object_ids)
    acts = sorted(set().union(*(spec[k] for k in ("grasp", "place", "handoff", "open", "close"))))
    out = []
    while not hands.done() and len(out) < 40:
        vals = {}
        for key, cands in (("robot", robots), ("action", acts), ("object", objs), ("destination", objs + robots)):
            ok = [x for x in cands if hands.allowed(key, vals, x)]
            vals[key] = ok[0] if ok and not (key == "destination" and vals["action"] not in
                                             spec["place"] + spec["handoff"]) else None
        hands.apply(vals)
        out.append(vals)
    return out


def test_hands_writes_a_list_the_roll_forward_runs_to_the_places_asked():
    # kitchen: the apple (arm_a's half) into the closed drawer, the banana (arm_b's
    # half) into the box; the drawer closed again at the end. The list Hands allows,
    # its implied dependencies added, runs to the end with both in place.
    from osdag.core.rollforward import roll_forward
    from osdag.llm.hands import Hands
    from osdag.llm.schema import hands_spec
    from osdag.llm.tasks import repair_tasks
    from osdag.model import Plan, Task

    sc = _scene("kitchen")
    spec = hands_spec(sc, {"apple": "drawer", "banana": "box"}, [], {})
    h = Hands(spec)
    rows = _walk(h, sc, spec)
    assert h.done() and h.world.holding == {"arm_a": None, "arm_b": None}
    assert [(r["action"], r["object"]) for r in rows][0] == ("open", "drawer")  # nothing goes into it closed
    steps = [(r["action"], r["object"]) for r in rows]
    assert steps.index(("close", "drawer")) > steps.index(("place", "apple"))  # closed once it is in
    assert len(steps) == 6  # open, pick, place, close; pick, place: nothing else written
    tasks = [Task(i, r["robot"], r["action"], r["object"], r["destination"]) for i, r in enumerate(rows, 1)]
    fixed, _ = repair_tasks(tasks, sc)
    rf = roll_forward(Plan("p", sc, tuple(fixed)))
    assert rf.finished
    assert rf.world.where["apple"] == ("in", "drawer") and rf.world.where["banana"] == ("in", "box")
    assert rf.world.is_open("drawer") is False
    assert h.world.where == {o: w for o, w in rf.world.where.items()}  # the same world, step by step


def test_a_task_the_world_cannot_run_changes_nothing_in_hands():
    # the decoder writes a task Hands did not allow only when nothing was allowed: a
    # place of something not in the hand, a pick into a full hand: the world stays
    from osdag.llm.hands import Hands
    from osdag.llm.schema import hands_spec

    sc = _scene("kitchen")
    h = Hands(hands_spec(sc, {"apple": "bowl"}, [], {}))
    before = (dict(h.world.holding), dict(h.world.where))
    h.apply({"robot": "arm_a", "action": "place", "object": "apple", "destination": "bowl"})
    assert (h.world.holding, h.world.where) == before and not h.placed("apple")
    h.apply({"robot": "arm_a", "action": "pick", "object": "apple", "destination": None})
    h.apply({"robot": "arm_a", "action": "pick", "object": "cup", "destination": None})
    assert h.world.holding["arm_a"] == "apple" and h.world.where["cup"][0] == "at"
    h.apply({"robot": "arm_a", "action": "place", "object": "apple", "destination": "apple"})  # into itself
    assert h.world.holding["arm_a"] == "apple"


def test_repair_reads_the_handoff_and_the_drawer_from_the_world():
    # a tasks answer with no dependencies: arm_a picks the apple and hands it to arm_b,
    # which puts it in the basket (handoff2); the receiver's pick waits on the handoff
    # because the world has the apple lying at the handoff point for arm_b, and the list
    # then runs to the end with the apple in the basket
    from osdag.core.rollforward import roll_forward
    from osdag.llm.tasks import repair_tasks
    from osdag.model import Plan, Task

    sc = _scene("handoff2")
    tasks = [Task(1, "arm_a", "pick", "apple"), Task(2, "arm_a", "handoff", "apple", "arm_b"),
             Task(3, "arm_b", "pick", "apple"), Task(4, "arm_b", "place", "apple", "basket")]
    fixed, notes = repair_tasks(tasks, sc)
    assert {t.id: t.dependencies for t in fixed} == {1: (), 2: (1,), 3: (2,), 4: (3,)}
    assert "task 3: added dependency on task 2 (the handoff of apple to arm_b)" in notes
    rf = roll_forward(Plan("p", sc, tuple(fixed)))
    assert rf.finished and rf.world.where["apple"] == ("in", "basket")
