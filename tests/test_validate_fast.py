"""The shortcuts validation takes at scale say what the full checks say.

`validate._task_problems` clears the usual task in one pass and sends every other
through `_each_check`; `handoff_problems` answers at once for a scene where no skill
releases anything. Random tasks, valid and broken every way the checks know (unknown
robot, pool, `any`, skill, object, destination missing or extra or a robot or itself,
self- and missing dependencies, duplicated ids), must get the same problems both ways."""

from __future__ import annotations

import random

import pytest

from osdag.core import validate as v
from osdag.core.rollforward import roll_forward
from osdag.model import ANY, DurationModel, Plan, Robot, Scene, SceneObject, Skill, Task


def scene() -> Scene:
    robots = (Robot("a", "manipulator", (0.0, 0.0, 0.0), 5.0, ("pick", "place", "work")),
              Robot("b", "manipulator", (1.0, 0.0, 0.0), 5.0, ("work",)))
    objs = tuple(SceneObject(o, "cube", (0.2, 0.1 * i, 0.0)) for i, o in enumerate(("c1", "c2", "bowl")))
    skills = {"pick": Skill("pick", False, DurationModel(1.0)), "place": Skill("place", True, DurationModel(1.0)),
              "work": Skill("work", False, DurationModel(1.0))}
    return Scene("s", robots, objs, skills)


def random_task(rng: random.Random, tid: int, n: int) -> Task:
    robot = rng.choice(["a", "b", "a", "b", "zz", ANY, ("a", "b"), ("a", "zz"), ""])
    action = rng.choice(["pick", "place", "work", "work", "fly"])
    obj = rng.choice(["c1", "c2", "bowl", "a", "nope"])
    dest = rng.choice([None, None, "bowl", "c1", "a", "b", "nowhere", ""])
    deps = tuple(rng.choice([tid, n + 5, *range(1, n + 1)]) for _ in range(rng.randint(0, 3)))
    return Task(tid, robot, action, obj, dest, deps, 1.0)


@pytest.mark.parametrize("seed", range(30))
def test_the_one_pass_clears_only_tasks_every_check_clears(seed):
    rng = random.Random(seed)
    n = 40
    tasks = tuple(random_task(rng, rng.randint(1, n) if rng.random() < 0.1 else i, n) for i in range(1, n + 1))
    plan = Plan("p", scene(), tasks)
    robots = {r.id: r for r in plan.scene.robots}
    objects = set(plan.scene.object_ids)
    ids = [t.id for t in tasks]
    dup = frozenset(i for i in ids if ids.count(i) > 1)
    cleared = 0
    for t in tasks:
        fast = v._task_problems(plan, t, "p.yaml", robots, objects, dup)
        assert fast == v._each_check(plan, t, "p.yaml", robots, objects, dup), t
        cleared += not fast
    assert 0 < cleared < n  # both kinds were drawn


def test_a_scene_where_nothing_is_released_has_no_handoff_problems_to_find():
    tasks = tuple(Task(i, "a", "work", "c1", None, (i - 1,) if i > 1 else (), 1.0) for i in range(1, 6))
    plan = Plan("p", scene(), tasks)
    assert v.handoff_problems(plan, roll_forward(plan)) == []


@pytest.mark.parametrize("seed", range(40))
def test_a_plan_with_nothing_to_roll_forward_gets_the_problems_of_the_full_path(seed, monkeypatch):
    # mostly sound tasks of a scene whose skills have no preconditions and no effects, a
    # few broken every way (random_task), dependencies back and, in some plans, forward
    # (a cycle now and then): validate without the roll-forward says what it says with it
    rng = random.Random(1000 + seed)
    n = rng.choice((10, 40, 120))
    forward = seed % 3 == 0
    tasks = []
    for i in range(1, n + 1):
        if rng.random() < (0.05 if seed % 2 else 0.0):
            tasks.append(random_task(rng, i, n))
            continue
        hi = n if forward else i - 1
        deps = tuple(sorted({rng.randint(1, hi) for _ in range(rng.randint(0, 2))} - {i})) if hi >= 1 else ()
        tasks.append(Task(i, rng.choice(["a", "b"]), "work", rng.choice(["c1", "c2"]), None, deps, 1.0))
    plan = Plan("p", scene(), tuple(tasks))
    took = []
    real = v._nothing_to_roll
    monkeypatch.setattr(v, "_nothing_to_roll", lambda p, d: took.append(real(p, d)) or took[-1])
    quick = v.validate(plan)
    quick_taken = took[:]
    monkeypatch.setattr(v, "QUICK", False)
    full = v.validate(plan)
    assert [str(p) for p in quick] == [str(p) for p in full]
    assert [p.code for p in quick] == [p.code for p in full]
    if not forward and not seed % 2:  # sound and acyclic: the quick path is taken, and finds nothing
        assert quick_taken == [True] and quick == []


def test_the_quick_path_is_taken_and_refused_where_it_should_be():
    a = Task(1, "a", "work", "c1", None, (), 1.0)
    b = Task(2, "b", "work", "c2", None, (1,), 1.0)
    assert v._nothing_to_roll(Plan("p", scene(), (a, b)), set())
    cyc = (Task(1, "a", "work", "c1", None, (2,), 1.0), b)
    assert not v._nothing_to_roll(Plan("p", scene(), cyc), set())  # a cycle: the full path names it
    up = (Task(1, "a", "work", "c1", None, (2,), 1.0), Task(2, "b", "work", "c2", None, (), 1.0))
    assert v._nothing_to_roll(Plan("p", scene(), up), set())  # a dependency up, but no cycle
    pooled = (a, Task(2, ANY, "work", "c2", None, (1,), 1.0))
    assert not v._nothing_to_roll(Plan("p", scene(), pooled), set())
    assert not v._nothing_to_roll(Plan("p", scene(), (a, b)), {1})  # a duplicated id
    s = scene()
    held = Scene(s.name, s.robots, s.objects, {**s.skills, "work": Skill("work", False, DurationModel(1.0),
                                                                         preconditions=("reachable",))})
    assert not v._nothing_to_roll(Plan("p", held, (a, b)), set())  # a precondition: roll forward


def test_with_the_goal_asked_a_scene_goal_is_judged_on_the_rolled_forward_end_state():
    # `osdag validate` asks for the goal: a plan of skills without effects leaves c1 where
    # it is, so a goal of c1 in the bowl is unmet, quick path or not
    from osdag.model import Goal

    s = scene()
    goal_scene = Scene(s.name, s.robots, s.objects, s.skills, goal=(Goal("c1", inside="bowl"),))
    plan = Plan("p", goal_scene, (Task(1, "a", "work", "c1", None, (), 1.0),))
    assert [p.code for p in v.validate(plan, goal=True)] == ["goal"]
    assert v.validate(plan) == []  # without the goal asked: nothing to say
