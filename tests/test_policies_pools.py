"""Capability pools (`robot: any` or a list) with hands and distances: `optimal` against
an optimum worked out by hand and by brute force, every bound below it, every policy
finishing with a valid schedule (new-user review 31, A2–A4)."""

from __future__ import annotations

import itertools
import math

import pytest

from osdag.model import ANY, DurationModel, Plan, Robot, Scene, SceneObject, Skill, Task
from osdag.policies import make_policy
from osdag.policies.bounds import best_bound, longest_chain, lower_bounds
from osdag.run.sim import simulate

POLICIES = ("online", "fixed", "sequential", "critical-path", "rollout", "optimal")

# -- a small pool plan, worked out by hand ----------------------------------------------
#
# Three arms on a line: a at x=0 and b at x=10 (reach 4.5), c between them at x=5
# (reach 3). pick and place take 1 s + 1 s per metre from the base to the target.
#
#   red cube x=3, red bowl x=4      a: 3 m, 4 m   c: 2 m, 1 m   (b: too far)
#   green cube x=7, green bowl x=6  b: 3 m, 4 m   c: 2 m, 1 m   (a: too far)
#   blue cube x=1, blue bowl x=1.5  a only (c: 4 m, 3.5 m: too far)
#   yellow cube x=9, bowl x=8.5     b only
#
# An arm holds one cube at a time, so each cube's pick and place go to one arm:
#   red on a: 4 + 5 = 9 s, on c: 3 + 2 = 5 s; green on b: 9 s, on c: 5 s;
#   blue on a: 2 + 2.5 = 4.5 s; yellow on b: 4.5 s.
# Placing green (task 4) also waits for blue to be placed (task 6).
# Allocations: c takes red and green (a: blue 4.5, b: yellow 4.5, c: 5 + 5):
#   red first: pick green at 5..8, blue is placed at 4.5, place green 8..10 -> 10 s;
#   green first: pick 0..3, wait for blue (4.5), place 4.5..6.5, red 6.5..11.5 -> 11.5 s.
# c takes one: the other cube's 9 s on its own side after 4.5 s -> 13.5 s; none: 13.5 s.
# The optimum is 10 s, and it needs the third arm for both cubes.
OPTIMUM = 10.0


def _skill(name, dest, pre, eff):
    return Skill(name, dest, DurationModel(1.0, 1.0), pre, eff)


PICK = _skill("pick", False, ("hand_empty", "object_reachable", "object_free"), ("grasp",))
PLACE = _skill("place", True, ("holding_object", "destination_reachable", "object_free"), ("release",))


def line_plan(cross_dependency: bool = True) -> Plan:
    robots = (Robot("a", "manipulator", (0.0, 0.0, 0.0), 4.5, ("pick", "place")),
              Robot("b", "manipulator", (10.0, 0.0, 0.0), 4.5, ("pick", "place")),
              Robot("c", "manipulator", (5.0, 0.0, 0.0), 3.0, ("pick", "place")))
    at = {"red": (3.0, 4.0), "green": (7.0, 6.0), "blue": (1.0, 1.5), "yellow": (9.0, 8.5)}
    objs = []
    for colour, (cube, bowl) in at.items():
        objs += [SceneObject(f"{colour}_cube", "cube", (cube, 0.0, 0.0)),
                 SceneObject(f"{colour}_bowl", "bowl", (bowl, 0.0, 0.0))]
    scene = Scene("line", robots, tuple(objs), {"pick": PICK, "place": PLACE})
    tasks = []
    for i, colour in enumerate(at):
        deps = (2 * i + 1,) + ((6,) if cross_dependency and colour == "green" else ())
        tasks += [Task(2 * i + 1, ANY, "pick", f"{colour}_cube"),
                  Task(2 * i + 2, ANY, "place", f"{colour}_cube", f"{colour}_bowl", deps)]
    return Plan("line", scene, tuple(tasks))


def brute_force_pairs(plan: Plan) -> float:
    """The optimum over every allocation of each cube's pick+place to an arm of its
    pool that reaches both, and every order of each arm's cubes: a semi-active schedule (each task
    as early as its arm and its dependencies allow), durations from the geometry."""
    scene = plan.scene
    by = plan.by_id
    pos = {o.id: o.position for o in scene.objects}
    pairs = [(t.id, t.id + 1) for t in plan.tasks if t.action == "pick"]

    def dur(task, r):
        target = pos[task.destination] if task.destination else pos[task.object]
        return 1.0 + math.dist(r.base, target)

    def can(r, pair):
        pool = by[pair[0]].robot
        mine = r.id == pool if isinstance(pool, str) and pool != ANY else pool == ANY or r.id in pool
        return mine and all(r.reaches(pos[by[t].destination or by[t].object]) for t in pair)

    best = math.inf
    for alloc in itertools.product(*([r for r in scene.robots if can(r, pq)] for pq in pairs)):
        per = {r.id: [pq for pq, who in zip(pairs, alloc) if who is r] for r in scene.robots}
        for orders in itertools.product(*(itertools.permutations(v) for v in per.values())):
            seq = {r.id: list(o) for r, o in zip(scene.robots, orders)}
            end: dict[int, float] = {}
            free = dict.fromkeys(seq, 0.0)
            progressed = True
            while progressed:  # the arms in turn, each pair once its dependencies ended
                progressed = False
                for r in scene.robots:
                    while seq[r.id]:
                        p, q = seq[r.id][0]
                        deps = [d for t in (p, q) for d in by[t].dependencies if d not in (p, q)]
                        if any(d not in end for d in deps):
                            break
                        s = max([free[r.id]] + [end[d] for d in by[p].dependencies])
                        end[p] = s + dur(by[p], r)
                        s = max([end[p]] + [end[d] for d in by[q].dependencies])
                        end[q] = free[r.id] = s + dur(by[q], r)
                        seq[r.id].pop(0)
                        progressed = True
            if len(end) == len(by):
                best = min(best, max(end.values()))
    return best


def check_schedule(plan: Plan, sched) -> None:
    """A valid schedule: every task done once, by a robot of its pool that reaches
    it, after its dependencies; one task at a time per robot; a cube's place by the
    arm that picked it, which picks nothing else in between."""
    assert sched.complete, sched.blocked
    by = {t.id: t for t in sched.tasks}
    assert sorted(by) == sorted(plan.by_id)
    for t in plan.tasks:
        s = by[t.id]
        if t.is_pooled:
            assert t.robot == ANY or s.robot in t.robot
        else:
            assert s.robot == t.robot
        for d in t.dependencies:
            assert s.start >= by[d].end - 1e-9, (t.id, d)
    for r in plan.scene.robot_ids:
        mine = sorted((s for s in sched.tasks if s.robot == r), key=lambda s: s.start)
        for x, y in zip(mine, mine[1:]):
            assert y.start >= x.end - 1e-9, (r, x.id, y.id)
    for t in plan.tasks:
        if t.action == "pick":
            place = next(u for u in plan.tasks if u.action == "place" and u.object == t.object)
            p, q = by[t.id], by[place.id]
            assert p.robot == q.robot
            assert not any(s.robot == p.robot and p.end - 1e-9 < s.start < q.start - 1e-9
                           for s in sched.tasks if plan.by_id[s.id].action == "pick")


def test_brute_force_agrees_with_the_hand_worked_optimum():
    assert brute_force_pairs(line_plan()) == pytest.approx(OPTIMUM)
    # without the cross dependency the order no longer matters: still c for red and green
    assert brute_force_pairs(line_plan(cross_dependency=False)) == pytest.approx(10.0)


def test_optimal_lets_every_robot_of_the_pool_take_a_pooled_pair():
    p = line_plan()
    s = simulate(p, make_policy("optimal", time_limit=10.0))
    check_schedule(p, s)
    assert s.makespan == pytest.approx(OPTIMUM)
    by = s.by_id()
    assert {by[i].robot for i in (1, 2, 3, 4)} == {"c"}  # the third arm takes red and green
    assert [by[i].start for i in (1, 2, 3, 4)] == pytest.approx([0.0, 3.0, 5.0, 8.0])
    # durations are multiples of 0.5 s: the model is exact, and the optimum proven
    assert s.extra["optimal"] is True and s.extra["lower_bound"] == pytest.approx(OPTIMUM)


@pytest.mark.parametrize("policy", POLICIES)
def test_every_policy_finishes_a_valid_schedule_no_better_than_the_optimum(policy):
    p = line_plan()
    s = simulate(p, make_policy(policy, time_limit=10.0))
    check_schedule(p, s)
    assert s.makespan >= OPTIMUM - 1e-9


def test_every_bound_is_below_the_optimum_and_the_same_for_every_policy():
    p = line_plan()
    b = lower_bounds(p)
    # critical path, each task at its fastest arm: blue's pick 2 + place 2.5, then
    # green's place (it waits for blue's) on c 2 = 6.5 s (red or green alone: 5 s)
    assert b["critical_path"] == pytest.approx(6.5)
    # load: a or c must do red and blue, b or c green and yellow, at their fastest:
    # (3 + 2 + 4.5) / 2 = 4.75 (no task may go to all three arms)
    assert b["robot_load"] == pytest.approx(4.75)
    # head + load + tail on a alone: blue's pick [0, 2] then 4.5 s after, its place
    # from 2 for 2.5 s then 2 s after: 6.5 s
    assert b["head_load_tail"] == pytest.approx(6.5)
    assert best_bound(p) == pytest.approx(6.5) and best_bound(p) <= OPTIMUM
    assert longest_chain(p) == ([5, 6, 4], pytest.approx(6.5))
    for policy in ("online", "critical-path"):  # the chain is the plan's, not a schedule's
        s = simulate(p, policy)
        assert s.makespan >= best_bound(p)


# -- the reviewer's plan: task1's scene plus a third arm, 8 pooled tasks ---------------

THREE = """\
osdag: 1
name: three
robots:
  - {id: arm_a, manifest: ../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
  - {id: arm_c, manifest: ../../robots/arm.yaml, base: [0.6, 0.0, 0.0], reach: 0.5}
objects:
  - {id: red_cube, kind: cube, color: red, position: [0.35, -0.35, 0.02]}
  - {id: red_bowl, kind: bowl, color: red, position: [0.15, -0.15, 0.03]}
  - {id: blue_cube, kind: cube, color: blue, position: [-0.35, -0.3, 0.02]}
  - {id: blue_bowl, kind: bowl, color: blue, position: [-0.2, -0.1, 0.03]}
  - {id: green_cube, kind: cube, color: green, position: [0.35, 0.3, 0.02]}
  - {id: green_bowl, kind: bowl, color: green, position: [0.2, 0.1, 0.03]}
  - {id: yellow_cube, kind: cube, color: yellow, position: [-0.3, 0.35, 0.02]}
  - {id: yellow_bowl, kind: bowl, color: yellow, position: [-0.15, 0.15, 0.03]}
"""

POOL = """\
osdag: 1
name: pool
scene: ../examples/scenes/three.yaml
tasks:
  - {id: 1, robot: any, action: pick, object: red_cube, dependencies: []}
  - {id: 2, robot: any, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}
  - {id: 3, robot: any, action: pick, object: green_cube, dependencies: []}
  - {id: 4, robot: any, action: place, object: green_cube, destination: green_bowl, dependencies: [3]}
  - {id: 5, robot: [arm_a, arm_c], action: pick, object: blue_cube, dependencies: []}
  - {id: 6, robot: any, action: place, object: blue_cube, destination: blue_bowl, dependencies: [5]}
  - {id: 7, robot: any, action: pick, object: yellow_cube, dependencies: []}
  - {id: 8, robot: any, action: place, object: yellow_cube, destination: yellow_bowl, dependencies: [7]}
"""


@pytest.fixture
def pool_plan(workspace):
    from osdag.files.load import load_plan

    (workspace / "examples" / "scenes" / "three.yaml").write_text(THREE)
    (workspace / "plans" / "pool.yaml").write_text(POOL)
    return load_plan(workspace / "plans" / "pool.yaml")


def _pair_seconds(plan: Plan, obj: str, robot: str) -> float:
    """A cube's pick then place by `robot`, timed by the dispatcher itself: the plan
    with that one pair fixed to `robot` and nothing else."""
    import dataclasses

    tasks = tuple(dataclasses.replace(t, robot=robot) for t in plan.tasks if t.object == obj)
    return simulate(dataclasses.replace(plan, tasks=tasks), "online").makespan


def test_the_reviewers_pool_plan_optimum_by_brute_force_over_allocations(pool_plan):
    p = pool_plan
    # who reaches what (0.85 m; arm_c 0.5 m): red a|c, green b|c, blue a, yellow b —
    # the cubes are independent, so the optimum is the best split of the pairs, an arm
    # doing its pairs one after another
    options = {"red_cube": ("arm_a", "arm_c"), "green_cube": ("arm_b", "arm_c"),
                "blue_cube": ("arm_a",), "yellow_cube": ("arm_b",)}
    secs = {(o, r): _pair_seconds(p, o, r) for o, rs in options.items() for r in rs}
    best = min(
        max(sum(secs[o, r] for o, r in zip(options, alloc) if r == arm) for arm in ("arm_a", "arm_b", "arm_c"))
        for alloc in itertools.product(*options.values()))
    # red on c, green on b: b 5.70 + 5.44 = 11.14 s (red on a instead: a 11.23 s)
    assert best == pytest.approx(secs["green_cube", "arm_b"] + secs["yellow_cube", "arm_b"])
    assert best == pytest.approx(11.1396, abs=1e-3)
    runs = {pol: simulate(p, make_policy(pol, time_limit=10.0)) for pol in POLICIES}
    for pol, s in runs.items():  # none raises (rollout did: KeyError 'arm_c'), each valid
        check_schedule(p, s)
        assert s.makespan >= best - 1e-6, pol
    assert runs["optimal"].makespan == pytest.approx(best, abs=1e-6)
    assert runs["optimal"].extra["optimal"] is True  # durations at 10 ns: the bound meets it
    assert {t.robot for t in runs["optimal"].tasks} == {"arm_a", "arm_b", "arm_c"}
    lb = best_bound(p)
    assert lb <= best + 1e-9 and runs["optimal"].extra["lower_bound"] <= best + 1e-6
    chain = longest_chain(p)[1]
    assert chain <= lb + 1e-9  # the chain is the critical-path bound, never above the best bound


def test_rollout_with_a_robot_that_has_nothing_to_do(pool_plan):
    # arm_c may take red or green; rollout asked each robot about tasks the estimate's
    # candidates did not list and raised KeyError: 'arm_c'
    s = simulate(pool_plan, make_policy("rollout"))
    check_schedule(pool_plan, s)


def random_line_plan(seed: int, cubes: int = 3) -> Plan:
    """`line_plan`'s three arms, `cubes` cubes and bowls at random half-metre points each
    reached by some arm, every task `any` or a random pair of arms, and a random place
    waiting for an earlier cube's place."""
    import random

    rng = random.Random(seed)
    robots = line_plan().scene.robots
    objs, tasks = [], []
    for i in range(cubes):
        while True:  # some arm of the pool reaches both the cube and its bowl
            cube, bowl = rng.randrange(0, 21) / 2, rng.randrange(0, 21) / 2
            pool = ANY if rng.random() < 0.5 else tuple(rng.sample(["a", "b", "c"], 2))
            if any(r.reaches((cube, 0.0, 0.0)) and r.reaches((bowl, 0.0, 0.0))
                   for r in robots if pool == ANY or r.id in pool):
                break
        objs += [SceneObject(f"c{i}", "cube", (cube, 0.0, 0.0)), SceneObject(f"b{i}", "bowl", (bowl, 0.0, 0.0))]
        deps = (2 * i + 1,) + ((2 * rng.randrange(i) + 2,) if i and rng.random() < 0.5 else ())
        tasks += [Task(2 * i + 1, pool, "pick", f"c{i}"), Task(2 * i + 2, pool, "place", f"c{i}", f"b{i}", deps)]
    scene = Scene("rline", robots, tuple(objs), {"pick": PICK, "place": PLACE})
    return Plan(f"rline{seed}", scene, tuple(tasks))


@pytest.mark.parametrize("seed", range(6))
def test_optimal_equals_the_brute_force_on_random_pool_plans(seed):
    p = random_line_plan(seed)
    opt = brute_force_pairs(p)
    s = simulate(p, make_policy("optimal", time_limit=10.0))
    check_schedule(p, s)
    assert s.makespan == pytest.approx(opt, abs=1e-9)
    assert best_bound(p) <= opt + 1e-9 and s.extra["lower_bound"] <= opt + 1e-9
    for policy in POLICIES[:-1]:
        r = simulate(p, make_policy(policy))
        check_schedule(p, r)
        assert r.makespan >= opt - 1e-9


# -- review 31 #3/#8: a place that also depends on an earlier grasp of its object ---------

REGRASP = """\
osdag: 1
name: regrasp
scene: ../examples/scenes/task2.yaml
tasks:
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}
  - {id: 3, robot: arm_b, action: pick, object: red_cube, dependencies: [2]}
  - {id: 4, robot: any, action: place, object: red_cube, destination: green_bowl, dependencies: [1, 3]}
"""


def test_a_place_holds_the_last_grasp_not_an_earlier_one_it_also_depends_on(workspace):
    """Task 4 depends on pick 1 (arm_a, transitively redundant) and on the re-grasp 3
    (arm_b): arm_b holds the cube, so only arm_b can place it. The bound paired 4 with
    1 (any grasp among its dependencies), narrowed 4 to arm_a: bound 12.43 s above the
    11.63 s every policy reaches, and `optimal` blocked ("arm_a does not hold")."""
    import dataclasses

    from osdag.files.load import load_plan
    from osdag.policies.bounds import attach_gap, bound_instance, estimate, hold_pairs

    (workspace / "plans" / "regrasp.yaml").write_text(REGRASP)
    p = load_plan(workspace / "plans" / "regrasp.yaml")
    # the brute force: task 4 on each robot of its pool, timed by the dispatcher; only
    # the holder (arm_b) finishes, the whole plan a chain 1→2→3→4
    ends = {}
    for r in p.scene.robot_ids:
        fixed = dataclasses.replace(p, tasks=tuple(dataclasses.replace(t, robot=r) if t.id == 4 else t
                                                   for t in p.tasks))
        s = simulate(fixed, "online")
        if s.complete:
            ends[r] = s.makespan
    assert list(ends) == ["arm_b"]
    best = ends["arm_b"]
    assert best == pytest.approx(11.632, abs=1e-3)
    # the one pairing rule, used by the bound and by optimal's hand model
    assert hold_pairs(estimate(p)) == [(1, 2), (3, 4)]
    assert bound_instance(p).cand[4] == ("arm_b",)
    lb = best_bound(p)
    assert lb <= best + 1e-9
    for pol in POLICIES:
        s = simulate(p, make_policy(pol, time_limit=10.0))
        assert s.complete, (pol, s.blocked)
        assert s.makespan == pytest.approx(best, abs=1e-6), pol
        attach_gap(s, p)  # a bound above the makespan would raise (BoundAboveMakespan)
        assert s.extra["gap"] == 0.0 and s.extra["lower_bound"] <= best + 1e-6, pol
    assert simulate(p, make_policy("optimal", time_limit=10.0)).extra["optimal"] is True


def test_a_bound_above_a_reached_makespan_is_reported_not_rounded_to_zero(pool_plan):
    """attach_gap with a bound 5 % above the makespan: a BoundAboveMakespan warning
    (an error under the tests' filterwarnings) and a negative gap, never 0.0."""
    import warnings

    from osdag.policies.bounds import BoundAboveMakespan, attach_gap

    s = simulate(pool_plan, "online")
    s.extra["lower_bound"] = s.makespan * 1.05
    with pytest.raises(BoundAboveMakespan, match="above the makespan"):
        attach_gap(s, pool_plan)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BoundAboveMakespan)
        attach_gap(s, pool_plan)
    assert s.extra["gap"] == pytest.approx(1 / 1.05 - 1, abs=1e-6)
    s.extra["lower_bound"] = s.makespan * (1 + 1e-12)  # float rounding: 0.0, no warning
    attach_gap(s, pool_plan)
    assert s.extra["gap"] == 0.0


def _regrasp_plan(workspace, seed: int) -> Plan:
    """A re-grasp chain per cube (pick, place, pick again, place elsewhere), each task
    on a random arm or left to the pool, the second place depending at random on the
    first pick too (a transitive dependency, as #3's plan has)."""
    import random

    from osdag.files.load import load_plan

    rng = random.Random(seed)
    rows, i = [], 0
    for cube, home, first, second in (("red_cube", "arm_a", "red_bowl", "green_bowl"),
                                      ("green_cube", "arm_b", "green_bowl", "red_bowl")):
        # the first grasp on the cube's own side, the re-grasp from the middle bowl by either
        # arm; a place by the arm of its grasp or by the pool
        g1, g2 = home, rng.choice(("arm_a", "arm_b", "any"))
        who = [g1, rng.choice((g1, "any")), g2, rng.choice((g2, "any", "any"))]
        ids = [i + 1, i + 2, i + 3, i + 4]
        deps = [[], [ids[0]], [ids[1]], [ids[2]] + ([ids[0]] if rng.random() < 0.7 else [])]
        acts = [("pick", ""), ("place", f", destination: {first}"), ("pick", ""), ("place", f", destination: {second}")]
        for k in range(4):
            rows.append(f"  - {{id: {ids[k]}, robot: {who[k]}, action: {acts[k][0]}, object: {cube}"
                        f"{acts[k][1]}, dependencies: {deps[k]}}}")
        i += 4
    text = "osdag: 1\nname: regrasp{}\nscene: ../examples/scenes/task2.yaml\ntasks:\n{}\n".format(seed, "\n".join(rows))
    (workspace / "plans" / f"regrasp{seed}.yaml").write_text(text)
    return load_plan(workspace / "plans" / f"regrasp{seed}.yaml")


@pytest.mark.parametrize("seed", range(12))
def test_the_bound_is_below_every_makespan_a_brute_force_reaches_on_regrasp_plans(workspace, seed):
    """Every allocation of the pooled tasks to the three arms, each timed by the
    dispatcher: the best bound is below each makespan reached (a bound above one is a
    wrong bound), and `optimal` finishes no later than the best of them. Before the one
    pairing rule (`hold_pairs`), seeds 9 and 10 gave a bound of 15.14 s above 11.63 s."""
    import dataclasses

    from osdag.policies.bounds import attach_gap

    p = _regrasp_plan(workspace, seed)
    pooled = [t.id for t in p.tasks if t.is_pooled]
    reached = []
    for alloc in itertools.product(p.scene.robot_ids, repeat=len(pooled)):
        fix = dict(zip(pooled, alloc))
        s = simulate(dataclasses.replace(p, tasks=tuple(dataclasses.replace(t, robot=fix[t.id]) if t.id in fix
                                                        else t for t in p.tasks)), "online")
        if s.complete:
            reached.append(s.makespan)
    if not reached:
        pytest.skip(f"seed {seed}: no allocation finishes (an arm is out of reach)")
    best = min(reached)
    assert best_bound(p) <= best + 1e-6
    s = simulate(p, make_policy("optimal", time_limit=10.0))
    assert s.complete, s.blocked
    assert s.makespan <= best + 1e-6
    attach_gap(s, p)  # BoundAboveMakespan is an error here
    assert s.extra["lower_bound"] <= s.makespan + 1e-6
