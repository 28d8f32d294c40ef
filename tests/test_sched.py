"""Scheduling beyond the paper: critical-path, rollout, optimal (CP-SAT), bounds,
capability pools, importers, `osdag compare` — on hand-worked examples and against a
brute force."""

from __future__ import annotations

import itertools
import json
import random
from pathlib import Path

import pytest

from osdag.files.importers import import_jssp, import_stg, jssp_plan, parse_jssp, parse_stg, stg_plan
from osdag.model import ANY, DurationModel, Plan, Robot, Scene, SceneObject, Skill, Task, toy_plan
from osdag.policies import make_policy as make
from osdag.policies.bounds import best_bound, gap, jackson_preemptive, lower_bounds, random_job_shop
from osdag.policies.heuristics import CriticalPath, Rollout
from osdag.policies.optimal import Optimal, solve
from osdag.run.sim import simulate

DATA = Path(__file__).parent / "data"


def W(tid, robot, dur, *deps, obj=None):
    return Task(tid, robot, "work", obj or f"o{tid}", None, tuple(deps), float(dur))


def starts(s):
    return {t.id: (t.robot, t.start) for t in s.tasks}


def run_optimal(plan: Plan, time_limit: float):
    """The dry run of the optimal policy (which adds its proven bound to `extra`)."""
    return simulate(plan, Optimal(time_limit=time_limit))


# -- critical-path ------------------------------------------------------------------


def test_critical_path_starts_the_longest_chain_first():
    # r1 may do 1 (1 s, nothing after it) or 2 (2 s, then 5 s on r2).
    p = toy_plan([W(1, "r1", 1), W(2, "r1", 2), W(3, "r2", 5, 2)])
    assert simulate(p, "online").makespan == 8.0  # 1 at 0, 2 at 1, 3 at 3..8
    s = simulate(p, "critical-path")
    assert starts(s) == {2: ("r1", 0.0), 1: ("r1", 2.0), 3: ("r2", 2.0)}
    assert s.makespan == 7.0


def test_critical_path_ties_go_to_the_smallest_id():
    # 3 and 5 both head a 3 s chain: 3 first; at 2, 5 (3 s left) before 4 (1 s);
    # at 4, 4 and 6 tie at 1 s: 4 first
    p = toy_plan([W(5, "r1", 2), W(3, "r1", 2), W(4, "r1", 1, 3), W(6, "r1", 1, 5)])
    s = simulate(p, "critical-path")
    assert [t.id for t in sorted(s.tasks, key=lambda t: t.start)] == [3, 5, 4, 6]


def test_critical_path_uses_the_skill_model_without_durations():
    # no `duration`: task 2 takes 4 s on the slow robot (base 2 × speed 2), task 1 1 s
    skill = Skill("work", False, DurationModel(2.0))
    slow = Robot("slow", "manipulator", (0.0, 0.0, 0.0), 10.0, ("work",), speed=2.0)
    fast = Robot("fast", "manipulator", (1.0, 0.0, 0.0), 10.0, ("work",), speed=0.5)
    objs = tuple(SceneObject(f"o{i}", "box", (0.0, 0.0, 0.0)) for i in range(1, 4))
    scene = Scene("s", (slow, fast), objs, {"work": skill})
    p = Plan("p", scene, (Task(1, "slow", "work", "o1"), Task(2, "slow", "work", "o2"),
                          Task(3, "fast", "work", "o3", dependencies=(2,))))
    pol = CriticalPath()
    s = simulate(p, pol)
    assert pol.tail == {1: 4.0, 2: 5.0, 3: 1.0}
    assert starts(s) == {2: ("slow", 0.0), 1: ("slow", 4.0), 3: ("fast", 4.0)}


# -- rollout --------------------------------------------------------------------------


def wait_example():
    # r1: 4 (5 s) is ready at 0; 2 (1 s) is ready at 1 and unlocks 3 (9 s on r2).
    return toy_plan([W(1, "r2", 1), W(2, "r1", 1, 1), W(3, "r2", 9, 2), W(4, "r1", 5)])


def test_rollout_waits_when_waiting_pays():
    p = wait_example()
    assert simulate(p, "critical-path").makespan == 15.0  # 4 at 0..5, 2 at 5, 3 at 6..15
    s = simulate(p, "rollout")
    assert starts(s) == {1: ("r2", 0.0), 2: ("r1", 1.0), 3: ("r2", 2.0), 4: ("r1", 2.0)}
    assert s.makespan == 11.0 == brute_force(p)


def test_rollout_without_waiting_is_non_delay():
    assert simulate(wait_example(), Rollout(wait=False)).makespan == 15.0


def test_rollout_beats_critical_path_on_the_classic_instances():
    # the gap table's numbers: ft06 59 (optimum 55), la01 666 (= optimum)
    assert simulate(jssp_plan(DATA / "ft06.jss"), "rollout").makespan == 59.0
    assert simulate(jssp_plan(DATA / "la01.jss"), "rollout").makespan == 666.0
    assert simulate(jssp_plan(DATA / "la01.jss"), "critical-path").makespan == 735.0


def test_rollout_never_worse_than_its_base_on_random_job_shops():
    for seed in range(8):
        p = random_jssp(4, 4, seed)
        assert simulate(p, "rollout").makespan <= simulate(p, "critical-path").makespan


# -- optimal and the brute force ------------------------------------------------------


def brute_force(plan: Plan) -> float:
    """Best semi-active schedule over every topological order × robot assignment."""
    tasks = plan.by_id
    ids = sorted(tasks)
    robots = [r.id for r in plan.scene.robots]
    cands = {t: ([tasks[t].robot] if not tasks[t].is_pooled else
                 (robots if tasks[t].robot == ANY else list(tasks[t].robot))) for t in ids}
    best = float("inf")
    for perm in itertools.permutations(ids):
        pos = {t: i for i, t in enumerate(perm)}
        if any(pos[d] > pos[t] for t in ids for d in tasks[t].dependencies):
            continue
        for assign in itertools.product(*(cands[t] for t in perm)):
            free = dict.fromkeys(robots, 0.0)
            end = {}
            for t, r in zip(perm, assign):
                st = max([free[r]] + [end[d] for d in tasks[t].dependencies])
                end[t] = free[r] = st + tasks[t].duration
            best = min(best, max(end.values()))
    return best


def random_jssp(n, m, seed):
    return random_job_shop(n, m, seed, max_duration=9)


def random_dag(n, robots, seed, pool):
    rng = random.Random(seed)
    tasks = []
    for i in range(1, n + 1):
        deps = tuple(d for d in range(1, i) if rng.random() < 0.3)
        r = pool if pool is not None else f"r{rng.randint(1, robots)}"
        tasks.append(W(i, r, rng.randint(1, 6), *deps))
    return toy_plan(tasks, robots)


@pytest.mark.parametrize("seed", range(4))
def test_cp_sat_equals_brute_force_fixed_robots(seed):
    p = random_jssp(3, 2, seed)
    sol = solve(p, 5.0)
    assert sol.optimal and sol.makespan == brute_force(p) == sol.lower_bound


@pytest.mark.parametrize("seed,pool", [(0, ANY), (1, ANY), (2, ("r1", "r2")), (3, ("r2", "r3"))])
def test_cp_sat_equals_brute_force_with_pools(seed, pool):
    p = random_dag(6, 3, seed, pool)
    s = run_optimal(p, 5.0)
    assert s.extra["optimal"] and s.complete
    assert s.makespan == brute_force(p) == s.extra["lower_bound"]
    if pool != ANY:
        assert {t.robot for t in s.tasks} <= set(pool)


def test_ft06_optimum_55_proven():
    s = run_optimal(jssp_plan(DATA / "ft06.jss"), 10.0)
    assert s.makespan == 55.0
    assert s.extra["optimal"] is True and s.extra["lower_bound"] == 55.0
    assert s.to_json()["lower_bound"] == 55.0


def test_la01_optimum_666_proven():
    s = run_optimal(jssp_plan(DATA / "la01.jss"), 10.0)
    assert (s.makespan, s.extra["optimal"]) == (666.0, True)


def pick_place_plan(pool=ANY):
    """Three cubes, each picked then placed by whichever robot of the pool; 1 s each."""
    pick = Skill("pick", False, DurationModel(1.0), ("hand_empty", "object_reachable"), ("grasp",))
    place = Skill("place", True, DurationModel(1.0), ("holding_object", "destination_reachable"), ("release",))
    rs = tuple(Robot(r, "manipulator", (float(i), 0.0, 0.0), 5.0, ("pick", "place"))
               for i, r in enumerate(("a", "b")))
    objs = tuple(SceneObject(o, "cube", (0.5, 0.5, 0.0)) for o in ("c1", "c2", "c3")) + (
        SceneObject("bin", "bowl", (0.5, -0.5, 0.0)),)
    scene = Scene("pp", rs, objs, {"pick": pick, "place": place})
    tasks = []
    for i, o in enumerate(("c1", "c2", "c3")):
        tasks.append(Task(2 * i + 1, pool, "pick", o))
        tasks.append(Task(2 * i + 2, pool, "place", o, "bin", (2 * i + 1,)))
    return Plan("pp", scene, tuple(tasks))


def test_optimal_never_picks_with_a_full_hand():
    # 6 s of work on 2 robots, but a robot must place before it picks again: 4 s, not 3
    p = pick_place_plan()
    s = run_optimal(p, 5.0)
    assert s.complete and s.makespan == 4.0
    assert s.extra["optimal"] and s.extra["lower_bound"] == 4.0
    by = s.by_id()
    for i in (1, 3, 5):  # picked and placed by the same robot
        assert by[i].robot == by[i + 1].robot


@pytest.mark.parametrize("policy", ["online", "fixed", "sequential", "critical-path", "rollout", "optimal"])
def test_every_policy_allocates_pooled_tasks(policy):
    p = pick_place_plan()
    s = simulate(p, make(policy, time_limit=5.0))
    assert s.complete
    assert {t.robot for t in s.tasks} <= {"a", "b"}
    by = s.by_id()
    assert all(by[i].robot == by[i + 1].robot for i in (1, 3, 5))
    if policy in ("online", "critical-path", "rollout", "optimal"):
        assert s.makespan == 4.0


@pytest.mark.parametrize("policy", ["online", "fixed", "critical-path", "rollout", "optimal"])
def test_pool_as_a_list_keeps_to_its_robots(policy):
    p = stg_plan(DATA / "rand0000.stg", 3)
    p = Plan(p.name, p.scene, tuple(Task(t.id, ("p1", "p3"), t.action, t.object, None, t.dependencies,
                                         t.duration) for t in p.tasks))
    s = simulate(p, make(policy, time_limit=5.0))
    assert s.complete and {t.robot for t in s.tasks} <= {"p1", "p3"}


# -- bounds ---------------------------------------------------------------------------


def test_bounds_hand_worked():
    p = toy_plan([W(1, "r1", 3), W(2, "r1", 2), W(3, "r2", 4, 1), W(4, "r2", 1)])
    assert lower_bounds(p) == {"critical_path": 7.0, "robot_load": 5.0, "head_load_tail": 7.0}
    # head + load + tail on r2: 3 and 4 need [0..1] (4) and [3..7] (3): preemptive 7
    assert gap(14.0, p) == (7.0, 1.0)


def test_jackson_preemptive_beats_plain_load():
    # both jobs released at 0, one must be followed by 10 s: bound 1 + 1 + 10... =
    assert jackson_preemptive([(0, 1, 10), (0, 1, 0)]) == 11
    assert jackson_preemptive([(5, 1, 0), (0, 1, 0)]) == 6


def test_pooled_load_bound_is_spread_over_the_pool():
    p = toy_plan([W(i, ANY, 3) for i in range(1, 6)], 2)
    assert lower_bounds(p)["robot_load"] == 8.0  # ceil(15 / 2)
    assert best_bound(p) == 8.0


def test_bounds_are_below_every_optimum():
    for seed in range(5):
        p = random_dag(6, 2, seed, None)
        assert best_bound(p) <= brute_force(p)


# -- importers ------------------------------------------------------------------------


def test_jssp_round_trip(tmp_path):
    from osdag.files.load import load_plan

    path = import_jssp(DATA / "ft06.jss", tmp_path)
    plan = load_plan(path)
    n, m, jobs = parse_jssp(DATA / "ft06.jss")
    assert (n, m) == (6, 6) and len(plan.tasks) == 36
    for j, ops in enumerate(jobs):
        for k, (mach, dur) in enumerate(ops):
            t = plan.task(j * m + k + 1)
            assert (t.robot, t.duration, t.object) == (f"m{mach}", dur, f"job{j}")
            assert t.dependencies == ((t.id - 1,) if k else ())
    for f in ("scenes/ft06.yaml", "robots/worker.yaml", "skills/work.yaml"):
        assert (tmp_path / f).is_file()
    s = run_optimal(plan, 10.0)
    assert s.makespan == 55.0 and s.extra["optimal"]


def test_stg_round_trip(tmp_path):
    from osdag.files.load import load_plan
    from osdag.core.validate import validate

    path = import_stg(DATA / "rand0000.stg", 2, tmp_path)
    plan = load_plan(path)
    assert validate(plan) == []
    g = parse_stg(DATA / "rand0000.stg")
    assert len(plan.tasks) == 50 == len(g)
    for t in plan.tasks:
        assert t.robot == ANY and t.duration == g[t.id][0] and set(t.dependencies) == set(g[t.id][1])
    assert [r.id for r in plan.scene.robots] == ["p1", "p2"]
    s = run_optimal(plan, 10.0)
    assert s.makespan == 131.0 and s.extra["optimal"]  # optimum.csv: rand0000, 2 robots


def test_bad_instances_name_the_file_and_line(tmp_path):
    from osdag.errors import OsdagError

    bad = tmp_path / "bad.jss"
    bad.write_text("2 2\n0 3 1 x\n1 2 0 4\n")
    with pytest.raises(OsdagError) as e:
        parse_jssp(bad)
    assert str(e.value).startswith(f"{bad}:2:")
    bad.write_text("3\n0 0 0\n1 4 1 0\n")
    with pytest.raises(OsdagError, match="expected tasks 0..4"):
        parse_stg(bad)


# -- the command line -----------------------------------------------------------------


@pytest.fixture
def app():
    import typer

    from osdag.cli.sched import register

    a = typer.Typer()
    a.command("noop")(lambda: None)
    register(a)
    return a


def test_cli_import_and_compare(app, tmp_path):
    from typer.testing import CliRunner

    r = CliRunner().invoke(app, ["import", "jssp", str(DATA / "ft06.jss"), "-o", str(tmp_path)])
    assert r.exit_code == 0, r.output
    plan = tmp_path / "plans" / "ft06.yaml"
    r = CliRunner().invoke(app, ["compare", str(plan), "--json", "-p", "online", "-p", "critical-path",
                                 "-p", "optimal", "--time-limit", "10"])
    assert r.exit_code == 0, r.output
    out = json.loads(r.stdout)
    assert out["lower_bound"] == 55.0 and out["optimal_known"] is True
    assert [(x["policy"], x["makespan"]) for x in out["policies"]] == [
        ("online", 68.0), ("critical-path", 61.0), ("optimal", 55.0)]
    assert out["policies"][0]["gap"] == pytest.approx(13 / 55, abs=1e-6)


def test_cli_gantt(app, tmp_path):
    pytest.importorskip("matplotlib")
    from typer.testing import CliRunner

    CliRunner().invoke(app, ["import", "stg", str(DATA / "rand0001.stg"), "--robots", "4", "-o", str(tmp_path)])
    png = tmp_path / "g.png"
    r = CliRunner().invoke(app, ["compare", str(tmp_path / "plans" / "rand0001-m4.yaml"), "-p", "online",
                                 "-p", "rollout", "--gantt", str(png)])
    assert r.exit_code == 0, r.output
    assert png.stat().st_size > 1000


def test_cli_bad_input_is_a_message_not_a_traceback(app, tmp_path):
    from typer.testing import CliRunner

    bad = tmp_path / "broken.stg"
    bad.write_text("2\n0 0 0\n1 x 0\n")
    r = CliRunner().invoke(app, ["import", "stg", str(bad), "--robots", "2", "-o", str(tmp_path / "o")])
    assert r.exit_code == 1 and str(bad) in r.output and "Traceback" not in r.output
    r = CliRunner().invoke(app, ["import", "jssp", str(tmp_path / "missing.jss"), "-o", str(tmp_path)])
    assert r.exit_code == 1 and "missing.jss: cannot read" in r.output
