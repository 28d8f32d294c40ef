"""The dispatcher's policies: the spec vectors, hand-worked cases, and a second implementation."""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest

from osdag.core.dispatch import Dispatcher
from osdag.errors import SchedulingError
from osdag.policies import make_policy
from osdag.files.load import load_plan
from osdag.model import DurationModel, Plan, Robot, Scene, SceneObject, Skill, Task
from osdag.run.sim import simulate

from conftest import vector_root
import reference

VECTOR_DIRS = sorted(p for p in vector_root().iterdir() if p.is_dir())


@pytest.mark.parametrize("policy", ["online", "fixed", "sequential"])
@pytest.mark.parametrize("vector", VECTOR_DIRS, ids=lambda p: p.name)
def test_spec_vectors_reproduce_every_start_time(vector: Path, policy: str):
    plan = load_plan(vector / "plans" / "plan.yaml")
    expected = json.loads((vector / "expected" / f"{policy}.json").read_text())
    got = simulate(plan, policy).to_json()
    assert got["plan"] == expected["plan"] and got["policy"] == policy
    assert got["makespan"] == expected["makespan"]
    assert [(t["id"], t["robot"], t["start"], t["end"]) for t in got["tasks"]] == [
        (t["id"], t["robot"], t["start"], t["end"]) for t in expected["tasks"]
    ]


# -- small plans built in code ----------------------------------------------------------

WORK = Skill("work", False, DurationModel(1.0))
PICK = Skill("pick", False, DurationModel(1.0), ("hand_empty", "object_reachable", "object_free"), ("grasp",))
PLACE = Skill("place", True, DurationModel(1.0), ("holding_object", "destination_reachable", "object_free"), ("release",))
HANDOFF = Skill("handoff", True, DurationModel(1.0), ("holding_object", "destination_reachable", "object_free"), ("release",))
LOCKED = Skill("locked", False, DurationModel(1.0), ("object_free",), ())
SKILLS = {"work": WORK, "pick": PICK, "place": PLACE, "handoff": HANDOFF, "locked": LOCKED}


def make_plan(tasks, robots=("a", "b"), objects=("x", "y", "z", "bin"), reach=5.0) -> Plan:
    scene = Scene(
        "s",
        tuple(Robot(r, "manipulator", (float(i), 0.0, 0.0), reach, tuple(SKILLS)) for i, r in enumerate(robots)),
        tuple(SceneObject(o, "cube", (0.5, 0.0, 0.0)) for o in objects),
        SKILLS,
    )
    return Plan("p", scene, tuple(tasks))


def T(i, robot, action="work", obj="x", dest=None, deps=(), dur=1.0):
    return Task(i, robot, action, obj, dest, tuple(deps), dur)


def starts(sched):
    return {t.id: t.start for t in sched.tasks}


def test_online_skips_a_pick_while_the_hand_is_full():
    # 1 pick x, 2 pick y (ready, but the hand holds x), 3 place x: online runs 1, 3, 2, 4.
    plan = make_plan([T(1, "a", "pick", "x"), T(2, "a", "pick", "y"),
                      T(3, "a", "place", "x", "bin", [1]), T(4, "a", "place", "y", "bin", [2])])
    s = simulate(plan, "online")
    assert starts(s) == {1: 0.0, 3: 1.0, 2: 2.0, 4: 3.0}
    assert s.complete


def test_fixed_order_that_picks_with_a_full_hand_is_reported_stuck_not_hung():
    plan = make_plan([T(1, "a", "pick", "x"), T(2, "a", "pick", "y"),
                      T(3, "a", "place", "x", "bin", [1]), T(4, "a", "place", "y", "bin", [2])])
    s = simulate(plan, "fixed")  # Kahn order 1, 2, 3, 4: task 2 needs an empty hand
    assert not s.complete
    reasons = {b["id"]: b["reason"] for b in s.blocked}
    assert reasons[2] == "robot a still holds x"
    assert reasons[3] == "it is not next in its robot's fixed order"


def test_two_robots_never_handle_one_object_at_once():
    # a skill that declares object_free: b waits until a's task on x has ended
    plan = make_plan([T(1, "a", "locked", "x", dur=2.0), T(2, "b", "locked", "x", dur=1.0)])
    assert starts(simulate(plan, "online")) == {1: 0.0, 2: 2.0}


def test_skills_without_object_free_may_share_an_object():
    # FORMATS.md's policies know no object lock: a bare `work` skill runs at once
    plan = make_plan([T(1, "a", "work", "x", dur=2.0), T(2, "b", "work", "x", dur=1.0)])
    assert starts(simulate(plan, "online")) == {1: 0.0, 2: 0.0}


def test_a_pool_never_hands_an_object_to_itself():
    plan = make_plan([T(1, "a", "pick", "x"), T(2, ("a", "b"), "handoff", "x", "b", [1]),
                      T(3, "b", "pick", "x", deps=[2]), T(4, "b", "place", "x", "bin", [3])])
    # the handoff's receiver b is left out of its pool; a, who holds x, hands it over
    rows = {t.id: t.robot for t in simulate(plan, "online").tasks}
    assert rows[2] == "a"
    from osdag.core.validate import validate
    bad = make_plan([T(1, "a", "pick", "x"), T(2, ("a", "b"), "handoff", "x", "a", [1])])
    assert any("can never run" in p.message for p in validate(bad))


def test_a_pooled_pick_is_bound_to_the_robot_that_must_then_hold_it():
    # a is busy for 10 s; b is free but must not take the pick, since a places x
    plan = make_plan([T(1, "a", "work", "y", dur=10.0), T(2, "any", "pick", "x"),
                      T(3, "a", "place", "x", "bin", [2])])
    s = simulate(plan, "online")
    assert s.complete and {t.id: t.robot for t in s.tasks}[2] == "a"


def test_a_pooled_task_needs_a_robot_that_reaches_the_object():
    far = make_plan([T(1, "any", "work", "x")], robots=("a", "b"), reach=5.0)
    scene = far.scene
    import dataclasses
    robots = (dataclasses.replace(scene.robots[0], reach=0.1), scene.robots[1])
    plan = dataclasses.replace(far, scene=dataclasses.replace(scene, robots=robots))
    assert {t.id: t.robot for t in simulate(plan, "online").tasks} == {1: "b"}


def test_completion_at_t_counts_for_decisions_at_t():
    plan = make_plan([T(1, "a", dur=1.5), T(2, "b", deps=[1], dur=1.0), T(3, "a", deps=[2])],
                     objects=("x",))
    # object x is shared: 2 starts at 1.5 exactly, 3 at 2.5 exactly
    assert starts(simulate(plan, "online")) == {1: 0.0, 2: 1.5, 3: 2.5}


def test_failure_cancels_dependents_and_the_rest_goes_on():
    plan = make_plan([T(1, "a"), T(2, "a", deps=[1]), T(3, "b", obj="y")])
    d = Dispatcher(plan, make_policy("online"))
    first = {s.task.id for s in d.dispatch(0.0)}
    assert first == {1, 3}
    d.fail(1, 1.0, "gripper slipped")
    d.complete(3, 1.0)
    assert d.dispatch(1.0) == []
    assert d.settled and not d.all_done
    assert [(b.task.id, b.reason) for b in d.blocked()] == [(2, "depends on failed task 1")]


def test_retry_puts_the_task_back():
    plan = make_plan([T(1, "a"), T(2, "a", deps=[1])])
    d = Dispatcher(plan, make_policy("online"))
    (s,) = d.dispatch(0.0)
    d.fail(1, 1.0, "missed", retry=True)
    (again,) = d.dispatch(1.0)
    assert again.task.id == 1 and d.attempts[1] == 2


def test_capability_pool_goes_to_the_first_free_capable_robot():
    plan = make_plan([T(1, "a", dur=3.0), T(2, ("a", "b"), obj="y"), T(3, "any", obj="z", deps=[2])])
    s = simulate(plan, "online")
    rows = {t.id: (t.robot, t.start) for t in s.tasks}
    assert rows == {1: ("a", 0.0), 2: ("b", 0.0), 3: ("b", 1.0)}


def test_unknown_policy_is_a_clear_error():
    with pytest.raises(SchedulingError, match="unknown policy 'fastest'"):
        make_policy("fastest")


# -- against the naive second implementation --------------------------------------------


def random_plan(rng: random.Random, n: int, robots=("a", "b", "c"), handling=False):
    tasks = []
    if handling:  # pick/place pairs on distinct objects, with random cross dependencies
        objs = [f"o{i}" for i in range(n // 2)]
        ids = rng.sample(range(1, 4 * n), 2 * len(objs))
        for k, o in enumerate(objs):
            r = rng.choice(robots)
            pid, qid = sorted(ids[2 * k: 2 * k + 2])
            extra = [t.id for t in tasks if t.action == "place" and rng.random() < 0.3]
            tasks.append(T(pid, r, "pick", o, deps=extra, dur=rng.choice([1.0, 1.5, 2.0])))
            tasks.append(T(qid, r, "place", o, "bin", [pid], dur=rng.choice([1.0, 2.5])))
        return make_plan(tasks, robots, tuple(objs) + ("bin",))
    ids = rng.sample(range(1, 3 * n), n)
    for k, i in enumerate(ids):
        earlier = ids[:k]
        deps = [d for d in earlier if rng.random() < 0.25]
        tasks.append(T(i, rng.choice(robots), "work", f"o{k}", deps=deps,
                       dur=float(rng.randint(1, 6)) / 2))
    return make_plan(tasks, robots, tuple(f"o{k}" for k in range(n)))


def as_ref(plan):
    return [{"id": t.id, "robot": t.robot, "action": t.action, "object": t.object,
             "deps": list(t.dependencies), "dur": t.duration} for t in plan.tasks]


@pytest.mark.parametrize("handling", [False, True], ids=["work", "pick-place"])
@pytest.mark.parametrize("policy", ["online", "fixed", "sequential"])
def test_dispatcher_agrees_with_the_naive_implementation(policy, handling):
    rng = random.Random(7)
    compared = 0
    for trial in range(60):
        plan = random_plan(rng, rng.randint(2, 12), handling=handling)
        try:
            ref = reference.simulate(as_ref(plan), list(plan.scene.robot_ids), policy)
        except RuntimeError:
            assert not simulate(plan, policy).complete
            continue
        got = simulate(plan, policy)
        assert got.complete
        assert {t.id: (t.start, t.end) for t in got.tasks} == ref, f"trial {trial}"
        compared += 1
    assert compared >= 30


def test_an_instant_reached_by_different_float_sums_is_one_instant():
    # 0.3 + 0.6 and 0.9 differ in the last bit; both end "at 0.9", so at 0.9 robot b
    # already sees task 2 done and takes task 4 (smaller id) before task 5.
    plan = make_plan([T(1, "a", obj="x", dur=0.3), T(2, "a", obj="x", deps=[1], dur=0.6),
                      T(3, "b", obj="y", dur=0.9), T(4, "b", obj="z", deps=[2], dur=1.0),
                      T(5, "b", obj="bin", dur=1.0)])
    assert starts(simulate(plan, "online")) == {1: 0.0, 2: 0.3, 3: 0.0, 4: 0.9, 5: 1.9}


def test_lower_bound_holds_when_pooled_tasks_move_objects():
    from osdag.policies.bounds import best_bound

    skills = {n: Skill(n, k.needs_destination, DurationModel(2.0, 4.0), k.preconditions, k.effects)
              for n, k in SKILLS.items()}
    robots = tuple(Robot(r, "manipulator", base, 5.0, tuple(SKILLS))
                   for r, base in (("a", (0.0, 0.0, 0.0)), ("b", (0.2, 0.0, 0.0)), ("c", (2.0, 0.0, 0.0))))
    scene = Scene("s", robots, (SceneObject("cube", "cube", (1.0, 0.0, 0.0)),), skills)
    plan = Plan("p", scene, (
        Task(1, ("c", "a"), "pick", "cube"),
        Task(2, ("c", "a"), "handoff", "cube", "b", (1,)),
        Task(3, "b", "pick", "cube", dependencies=(2,)),
    ))
    lb = best_bound(plan)
    for policy in ("online", "fixed", "sequential", "critical-path", "rollout"):
        s = simulate(plan, policy)
        assert s.complete and lb <= s.makespan + 1e-9, (policy, lb, s.makespan)


@pytest.mark.parametrize("name", ["task1", "task2", "task3", "task4", "task5"])
def test_scenarios_with_every_task_pooled_still_finish(workspace, name):
    import yaml as _yaml

    from osdag.core.validate import validate

    data = _yaml.safe_load((workspace / "plans" / f"{name}.yaml").read_text())
    for t in data["tasks"]:
        t["robot"] = "any"
    path = workspace / "plans" / f"{name}-any.yaml"
    path.write_text(_yaml.safe_dump(data))
    plan = load_plan(path)
    assert validate(plan) == []
    for policy in ("online", "fixed", "sequential", "critical-path", "rollout"):
        s = simulate(plan, policy)
        assert s.complete and s.unmet_goals == [], (policy, s.blocked, s.unmet_goals)


# -- review 31 #4: durations up to the documented 1e9 s fit CP-SAT's integers ------------

def _long_task2(workspace):
    """plans/task2.yaml with its four arm_a/arm_b picks at 9e8 s each (the limit is 1e9)."""
    import re

    text = (workspace / "plans" / "task2.yaml").read_text()
    text = re.sub(r"(\{id: (1|3|7|9), robot: arm_[ab], action: pick, [^}]*dependencies: \[\])",
                  r"\1, duration: 900000000", text)
    assert text.count("duration: 900000000") == 4
    (workspace / "plans" / "long.yaml").write_text(text)
    return load_plan(workspace / "plans" / "long.yaml")


def test_optimal_solves_a_plan_of_9e8_second_tasks(workspace):
    """Every other duration is a manifest's irrational seconds, so the scale was 10^8
    and the horizon (~3.6e9 s) × 10^8 overflowed CP-SAT: MODEL_INVALID, reported as a
    time-out. Each of arm_a and arm_b does its two 9e8 s picks one after the other
    (the two places between them are a few seconds), so the optimum is 1.8e9 s plus
    one arm's places; the bound (bounds.py, no CP-SAT) meets it."""
    from osdag.policies.bounds import best_bound
    from osdag.run.sim import simulate

    p = _long_task2(workspace)
    s = simulate(p, make_policy("optimal", time_limit=10.0))
    assert s.complete
    assert 1.8e9 < s.makespan < 1.8e9 + 10
    assert s.makespan == pytest.approx(best_bound(p), rel=1e-12)
    online = simulate(p, "online").makespan
    assert s.makespan <= online + 1e-6


def test_the_scale_keeps_the_horizon_inside_2_to_the_53():
    from osdag.policies.optimal import FINE, MAX_SCALED, _scale

    assert _scale([1.5, 2.25]) == (100, True)
    assert _scale([0.1234567891, 2.0]) == (FINE, False)
    s, exact = _scale([9e8 + 0.123456789] * 4 + [1.0 / 3])
    assert not exact and s * (4 * 9e8) < MAX_SCALED and s * 10 * (4 * 9e8) >= MAX_SCALED
    assert s == 10**6  # horizon 3.6e9 s: × 10^6 = 3.6e15 < 2^53 ≈ 9.0e15 ≤ × 10^7 = 3.6e16


def test_a_model_cp_sat_refuses_is_named_so_not_a_time_out(workspace, monkeypatch):
    import osdag.policies.optimal as opt

    monkeypatch.setattr(opt, "MAX_SCALED", 2**80)  # the old scale: 10^8 on a 3.6e9 s horizon
    with pytest.raises(SchedulingError, match="MODEL_INVALID") as e:
        opt.solve(_long_task2(workspace), time_limit=10.0)
    assert "--time-limit" not in str(e.value)


# -- review 31 #5: validate's stuck-policy warnings roll nothing forward where nothing can stop a task

def test_stuck_policies_rolls_nothing_forward_where_no_skill_has_a_precondition(monkeypatch):
    """A plan whose skills have no precondition and no effect (validate's quick path:
    `core.validate._nothing_to_roll`) cannot stop any policy: no roll-forward is made
    (each was a full dispatcher run, 2 per validate: 50k tasks 7.8 -> 4.0 s CPU). A
    plan whose hands can stop `fixed` still gets its warning."""
    import osdag.core.rollforward as rfm
    from osdag.policies.stuck import stuck_policies

    work = Skill("work", False, DurationModel(1.0), (), ())
    s = Scene("s", (Robot("a", "manipulator", (0.0, 0.0, 0.0), 1.0, ("work",)),),
              (SceneObject("x", "cube", (0.5, 0.0, 0.0)),), {"work": work})
    p = Plan("p", s, tuple(Task(i, "a", "work", "x", dependencies=(i - 1,) if i > 1 else ())
                           for i in range(1, 4)))
    real = rfm.roll_forward
    calls = []
    monkeypatch.setattr(rfm, "roll_forward", lambda *a, **k: calls.append(1) or real(*a, **k))
    assert stuck_policies(p) == [] and calls == []
    pick = Skill("pick", False, DurationModel(1.0), ("hand_empty",), ("grasp",))
    place = Skill("place", True, DurationModel(1.0), ("holding_object",), ("release",))
    s2 = Scene("s", (Robot("a", "manipulator", (0.0, 0.0, 0.0), 1.0, ("pick", "place")),), tuple(SceneObject(o, "cube", (0.5, 0.0, 0.0)) for o in ("x", "y", "bin")),
               {"pick": pick, "place": place})
    p2 = Plan("p", s2, (Task(1, "a", "pick", "x"), Task(2, "a", "pick", "y"),
                        Task(3, "a", "place", "y", "bin", (2,)), Task(4, "a", "place", "x", "bin", (1,))))
    found = stuck_policies(p2)
    assert [(w.policies, w.task, w.fix) for w in found] == [(("fixed", "sequential"), 2, 4)] and calls
