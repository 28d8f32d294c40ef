"""The dry run's clock (`osdag.run.clock`, SimPy's `Environment`): events by time, then as
scheduled; the paced clock of the live view gives the same schedules, bit for bit, as the
unpaced one on many random plans (ties in time on purpose, pools, preconditions, zones,
noise, injected faults with retries) and the shipped plans, under every policy that runs
without a solver; and the dry run really runs on SimPy."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from osdag.files.load import load_plan
from osdag.model import DurationModel, Plan, Robot, Scene, SceneObject, Skill, Task, toy_plan
from osdag.run.clock import Clock, Paced
from osdag.run.sim import noisy, simulate, with_faults

ROOT = Path(__file__).resolve().parent.parent
POLICIES = ("online", "critical-path", "fixed", "sequential")


def same_runs(plan: Plan, policy: str, make_hooks=dict) -> None:
    """The schedule on `Clock` and on a `Paced` clock (too fast to wait), with fresh
    (equally seeded) hooks each."""
    ours = simulate(plan, policy, clock=lambda: Paced(1e12), **make_hooks())
    ref = simulate(plan, policy, clock=Clock, **make_hooks())
    assert [vars(t) for t in ours.tasks] == [vars(t) for t in ref.tasks]
    assert [vars(t) for t in ours.retried] == [vars(t) for t in ref.retried]
    assert ours.blocked == ref.blocked and ours.unmet_goals == ref.unmet_goals
    assert ours.makespan == ref.makespan


def random_plan(rng: random.Random, n: int) -> Plan:
    """n tasks on 2–6 robots, durations from a few tenths (sums of them tie and miss
    each other by a unit in the last place), 0–3 dependencies on any earlier task,
    some tasks pooled over two or three robots."""
    robots = [f"r{i}" for i in range(1, rng.randint(2, 6) + 1)]
    tasks = []
    for i in range(1, n + 1):
        deps = tuple(sorted({rng.randrange(1, i) for _ in range(rng.randint(0, 3))})) if i > 1 else ()
        robot = tuple(rng.sample(robots, rng.randint(2, min(3, len(robots))))) if rng.random() < 0.2 \
            else rng.choice(robots)
        tasks.append(Task(i, robot, "work", f"o{rng.randrange(4)}", None, deps,
                          rng.choice((0.1, 0.2, 0.3, 0.7, 1.0, 1.1))))
    return toy_plan(tasks, robots=tuple(robots))


@pytest.mark.parametrize("seed", range(40))
def test_random_plans_give_the_same_schedule_paced_or_not(seed):
    rng = random.Random(seed)
    plan = random_plan(rng, rng.randint(5, 120))
    for policy in POLICIES:
        same_runs(plan, policy)


@pytest.mark.parametrize("seed", range(15))
def test_noise_and_injected_faults_with_retries_give_the_same_schedule(seed):
    rng = random.Random(1000 + seed)
    plan = random_plan(rng, rng.randint(10, 80))
    plan = Plan(plan.name, plan.scene, tuple(Task(t.id, t.robot, "pick", t.object, None, t.dependencies,
                                                  t.duration) for t in plan.tasks))
    sc = plan.scene
    plan = Plan(plan.name, Scene(sc.name, tuple(Robot(r.id, r.kind, r.base, r.reach, ("pick",),
                                                      manifest_name="worker") for r in sc.robots),
                                 sc.objects, {"pick": Skill("pick", False, DurationModel(1.0))}), plan.tasks)

    def hooks():
        start, outcome = with_faults(0.3, random.Random(seed), noisy(10.0, random.Random(seed + 1)))
        return {"perturb": start, "outcome": outcome, "max_retries": 1}

    for policy in ("online", "fixed"):
        same_runs(plan, policy, hooks)


def zone_plan(rng: random.Random) -> Plan:
    """Two arms moving cubes into one bowl whose place works over a zone (random window)."""
    lo = rng.choice((0.0, 0.25, 0.5))
    zone = (lo, rng.choice((lo + 0.25, 0.9, 1.0)))
    skills = ("pick", "place")
    arms = (Robot("a", "manipulator", (0.0, -0.4, 0.0), 1.0, skills),
            Robot("b", "manipulator", (0.0, 0.4, 0.0), 1.0, skills))
    cubes = [f"c{i}" for i in range(rng.randint(2, 6))]
    objs = (SceneObject("bowl", "bowl", (0.0, 0.0, 0.03)),
            *(SceneObject(c, "cube", (0.3, rng.uniform(-0.35, 0.35), 0.02)) for c in cubes))
    sk = {"pick": Skill("pick", False, DurationModel(rng.choice((1.0, 2.0))), ("hand_empty", "object_reachable"),
                        ("grasp",)),
          "place": Skill("place", True, DurationModel(3.0, zone=zone), ("holding_object", "destination_reachable"),
                         ("release",))}
    tasks, i = [], 1
    for c in cubes:
        arm = rng.choice("ab")
        tasks += [Task(i, arm, "pick", c), Task(i + 1, arm, "place", c, "bowl", (i,))]
        i += 2
    return Plan("zones", Scene("s", arms, objs, sk), tuple(tasks))


@pytest.mark.parametrize("seed", range(15))
def test_plans_with_zones_and_preconditions_give_the_same_schedule(seed):
    rng = random.Random(500 + seed)
    plan = zone_plan(rng)
    for policy in POLICIES:
        same_runs(plan, policy)


@pytest.mark.parametrize("name", sorted(p.name for p in (ROOT / "plans").glob("*.yaml")))
def test_the_shipped_plans_give_the_same_schedule(name):
    plan = load_plan(ROOT / "plans" / name)
    for policy in POLICIES:
        same_runs(plan, policy)


def test_the_clock_orders_ties_as_they_were_scheduled_and_refuses_the_past():
    c, seen = Clock(), []
    for delay, v in ((1.0, "x"), (0.5, "y"), (1.0, "z"), (0.0, "w")):
        c.schedule(delay, v)
    assert c.peek() == 0.0
    c.run(lambda v: seen.append((c.now, v)) or (v == "y" and c.schedule(0.5, "after y")))
    assert seen == [(0.0, "w"), (0.5, "y"), (1.0, "x"), (1.0, "z"), (1.0, "after y")]
    assert c.peek() == float("inf")
    with pytest.raises(ValueError):
        c.schedule(-0.1, "past")


def test_the_dry_run_runs_on_simpys_environment(monkeypatch):
    import simpy

    made = []

    class Spy(simpy.Environment):
        def __init__(self, *a, **k):
            made.append(self)
            super().__init__(*a, **k)

    monkeypatch.setattr(simpy, "Environment", Spy)
    plan = load_plan(ROOT / "plans" / "task1.yaml")
    assert simulate(plan).makespan > 0 and len(made) == 1
    assert made[0].now == simulate(plan).makespan
