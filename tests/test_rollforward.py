"""The roll-forward engine, and the fast copies that must agree with it.

`osdag.core.rollforward` is the dispatcher driven without a clock; validation and the
duration estimates use it. `Rollout.simulate_rest` is a faster hand model of the same
dispatcher (it runs thousands of times per schedule): it is kept only because the
property test here shows it predicts the makespan the dispatcher really gives, from
every state a critical-path run passes through.
"""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from osdag.core.rollforward import roll_forward
from osdag.core.validate import validate
from osdag.errors import PlanError
from osdag.model import ANY, DurationModel, Plan, Robot, Scene, SceneObject, Skill, Task, toy_plan
from osdag.policies.bounds import estimate
from osdag.policies.heuristics import Rollout
from osdag.run.sim import simulate

SETTINGS = settings(max_examples=int(os.environ.get("OSDAG_FUZZ_EXAMPLES", 150)), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

PICK = ("hand_empty", "object_reachable", "object_free")
HOLD = ("holding_object", "destination_reachable", "object_free")


def skills(per_metre: float) -> dict[str, Skill]:
    return {
        "pick": Skill("pick", False, DurationModel(1.0, per_metre), PICK, ("grasp",)),
        "place": Skill("place", True, DurationModel(0.5, per_metre), HOLD, ("release",)),
        "handoff": Skill("handoff", True, DurationModel(0.75, per_metre), HOLD, ("release",)),
        "work": Skill("work", False, DurationModel(2.0, per_metre), ("object_free",), ()),
        "open": Skill("open", False, DurationModel(1.5, per_metre), ("hand_empty", "object_reachable", "object_free"), ("open",)),
        "close": Skill("close", False, DurationModel(1.5, per_metre), ("hand_empty", "object_reachable", "object_free"), ("close",)),
        "stow": Skill("stow", True, DurationModel(0.5, per_metre), HOLD + ("destination_open",), ("release",)),
    }


@st.composite
def plans(draw):
    """Robots on a line; cubes each moved into a bin by one robot, by a pool, or handed
    from one robot to another first, or stowed into a drawer that must be opened (the
    stow may not depend on the open: then only the world makes it wait); `work` on
    stations; random extra dependencies on earlier tasks; durations from the skill
    models (distances matter) or explicit."""
    n_robots = draw(st.integers(1, 3))
    rids = [f"r{i}" for i in range(n_robots)]
    per_metre = draw(st.sampled_from([0.0, 1.5]))
    robots = tuple(Robot(r, "manipulator", (float(i), 0.0, 0.0), 1.2, tuple(skills(0)))
                   for i, r in enumerate(rids))
    objects = [SceneObject("bin", "bowl", (0.5, 0.6, 0.0))]
    tasks: list[Task] = []
    explicit = draw(st.booleans())

    def add(robot, action, obj, dest=None, deps=()):
        tid = len(tasks) + 1
        extra = draw(st.lists(st.sampled_from(range(1, tid)), max_size=2)) if tid > 1 and draw(
            st.booleans()) else []
        dur = float(draw(st.integers(1, 4))) if explicit else None
        tasks.append(Task(tid, robot, action, obj, dest, tuple(sorted(set(deps) | set(extra))), dur))
        return tid

    kinds = ["move", "pooled", "work", "drawer"] + (["handoff"] if n_robots > 1 else [])
    for k in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(kinds))
        x = draw(st.sampled_from([0.0, 0.3, 0.6, 1.0, 1.5, 2.0]))
        if kind == "work":
            objects.append(SceneObject(f"s{k}", "station", (x, -0.4, 0.0)))
            add(draw(st.sampled_from(rids + [ANY])), "work", f"s{k}")
            continue
        objects.append(SceneObject(f"c{k}", "cube", (x, 0.3, 0.0)))
        a = draw(st.sampled_from(rids))
        if kind == "move":
            p = add(a, "pick", f"c{k}")
            add(a, "place", f"c{k}", "bin", (p,))
        elif kind == "pooled":
            p = add(ANY, "pick", f"c{k}")
            add(ANY, "place", f"c{k}", "bin", (p,))
        elif kind == "drawer":  # the place may or may not wait for the open explicitly
            objects.append(SceneObject(f"d{k}", "drawer", (x, -0.2, 0.0), state={"open": False}))
            o = add(draw(st.sampled_from(rids)), "open", f"d{k}")
            p = add(a, "pick", f"c{k}")
            q = add(a, "stow", f"c{k}", f"d{k}", (p, o) if draw(st.booleans()) else (p,))
            if draw(st.booleans()):
                add(draw(st.sampled_from(rids)), "close", f"d{k}", deps=(q,))
        else:
            b = draw(st.sampled_from([r for r in rids if r != a]))
            p = add(a, "pick", f"c{k}")
            h = add(a, "handoff", f"c{k}", b, (p,))
            q = add(b, "pick", f"c{k}", deps=(h,))
            add(b, "place", f"c{k}", "bin", (q,))
    scene = Scene("s", robots, tuple(objects), skills(per_metre))
    return Plan("p", scene, tuple(tasks))


class Probe(Rollout):
    """The critical-path rule (non-delay, Rollout's own keys), asking `simulate_rest`
    at every decision what the makespan will be if the robot starts its choice now."""

    def __init__(self):
        super().__init__()
        self.predictions: list[tuple[float, str, int, float]] = []

    def choose(self, view, robot, now, candidates):
        first = next(candidates, None)
        if first is not None:
            span = self.simulate_rest(view, now, first.id, robot, now)
            self.predictions.append((now, robot, first.id, span))
        return first


@SETTINGS
@given(plans())
def test_simulate_rest_predicts_the_dispatchers_makespan_from_every_state(plan):
    # on valid plans: simulate_rest checks no reach (validation has), so a pick out of
    # reach would be a false prediction
    assume(validate(plan) == [])
    probe = Probe()
    sched = simulate(plan, probe)
    expect = sched.makespan if sched.complete else float("inf")
    assert probe.predictions
    for now, robot, tid, span in probe.predictions:
        assert span == pytest.approx(expect, abs=1e-6), (now, robot, tid, sched.to_json())


@SETTINGS
@given(plans())
def test_timed_roll_forward_is_the_dry_run(plan):
    # the engine with expected durations and SimPy give the same schedule
    for policy in ("online", "critical-path"):
        from osdag.policies import make_policy

        rf = roll_forward(plan, make_policy(policy), timed=True)
        s = simulate(plan, policy)
        assert {t.id: (t.robot, t.start, t.end) for t in s.tasks} == {
            x.task.id: (x.robot, x.time, e) for x, e in rf.starts}
        assert rf.finished == s.complete


def test_validation_names_what_the_dispatcher_would_block_on():
    # robot r0 picks c0 and then must pick c1 with c0 still in hand: the dispatcher
    # (online) finishes it by placing c0 first; with no place for c0 it can never run
    sk = skills(0.0)
    r = Robot("r0", "manipulator", (0.0, 0.0, 0.0), 2.0, tuple(sk))
    objs = (SceneObject("c0", "cube", (0.3, 0.0, 0.0)), SceneObject("c1", "cube", (0.6, 0.0, 0.0)),
            SceneObject("bin", "bowl", (0.0, 0.5, 0.0)))
    scene = Scene("s", (r,), objs, sk)
    plan = Plan("p", scene, (Task(1, "r0", "pick", "c0"), Task(2, "r0", "pick", "c1"),
                             Task(3, "r0", "place", "c1", "bin", (2,))))
    rf = roll_forward(plan)
    assert rf.order == [1] and rf.stuck == {2: "robot r0 still holds c0"} and rf.waiting == [3]
    assert [str(p) for p in validate(plan)] == [
        "<input>: task 2: can never run: robot r0 still holds c0",
        "osdag: 1 more task(s) can never start because they wait on those: 3"]
    assert not simulate(plan).complete  # and the dry run agrees


def test_durations_are_measured_where_the_object_is_when_the_task_starts():
    # the receiver's pick after a handoff is measured from the handoff point (the
    # midpoint of the bases, 1 m from each), not from where the cube started (0.2 m)
    sk = skills(2.0)
    a = Robot("a", "manipulator", (0.0, 0.0, 0.0), 1.5, tuple(sk))
    b = Robot("b", "manipulator", (2.0, 0.0, 0.0), 1.5, tuple(sk))
    objs = (SceneObject("c", "cube", (0.2, 0.0, 0.0)), SceneObject("bin", "bowl", (2.0, 0.5, 0.0)))
    plan = Plan("p", Scene("s", (a, b), objs, sk), (
        Task(1, "a", "pick", "c"), Task(2, "a", "handoff", "c", "b", (1,)),
        Task(3, "b", "pick", "c", dependencies=(2,)), Task(4, "b", "place", "c", "bin", (3,))))
    rf = roll_forward(plan)
    assert rf.durations == pytest.approx({1: 1.0 + 2 * 0.2, 2: 0.75 + 2 * 1.0, 3: 1.0 + 2 * 1.0,
                                          4: 0.5 + 2 * 0.5})
    inst = estimate(plan)
    assert inst.dur[3] == {"b": pytest.approx(3.0)}
    assert roll_forward(plan, timed=True).makespan == pytest.approx(1.4 + 2.75 + 3.0 + 1.5)


def test_estimate_names_the_task_it_cannot_measure_instead_of_calling_it_0_s():
    plan = toy_plan([Task(1, "r1", "work", "a"), Task(2, "r1", "work", "b", duration=1.0)])
    scene = plan.scene
    import dataclasses

    # a skill the scene does not have: the plan is invalid, and the estimate says so
    bad = dataclasses.replace(plan, tasks=(Task(1, "r1", "weld", "a", line=7),))
    bad_scene = dataclasses.replace(scene, robots=(dataclasses.replace(scene.robots[0],
                                                                       skills=("work", "weld")),))
    bad = dataclasses.replace(bad, scene=bad_scene)
    with pytest.raises(PlanError) as e:
        estimate(bad)
    assert str(e.value) == "<input>:7: task 1: weld a: the scene has no 'weld' (osdag validate names every such problem)"


def test_the_dispatcher_refuses_an_unknown_robot_by_task():
    plan = toy_plan([Task(1, "r1", "work", "a", duration=1.0)])
    import dataclasses

    bad = dataclasses.replace(plan, tasks=(Task(1, "arm_z", "work", "a", duration=1.0, line=3),))
    with pytest.raises(PlanError, match=r"^<input>:3: task 1: unknown robot 'arm_z' \(the scene has r1\)$"):
        roll_forward(bad)
