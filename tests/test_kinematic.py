"""Kinematic durations: the executor's motions timed without physics, in the dry run.

The worked examples: a pick's kinematic duration is its planned trajectory's own timing
(the joint move above the grasp, the planned line down, the gripper closing, the lift
back up, the pause) added up tick by tick; the cache gives the same durations without a
second run; `osdag simulate` says which model timed it, and a plan of skills physics
has no motion for keeps the manifests without importing sapien.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from osdag.cli.app import app
from osdag.core.zones import ZoneBook
from osdag.files.load import load_plan
from osdag.model import Task
from osdag.run.sim import Timed, simulate

from conftest import ROOT

TASK1 = ROOT / "plans" / "task1.yaml"


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A fresh kinematic cache (memory and disk), and `--durations` left to its default."""
    monkeypatch.setenv("OSDAG_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv("OSDAG_DURATIONS", raising=False)
    from osdag.physics import kinematic

    monkeypatch.setattr(kinematic, "_MEMO", {})
    return tmp_path / "cache" / "kinematic"


def _ticks(seconds: float, dt: float) -> int:
    """Control ticks `skills.follow` takes for a motion of `seconds` (speed 1)."""
    return max(1, int(math.ceil(seconds / dt)))


def test_a_pick_lasts_its_planned_trajectory_tick_by_tick(cache):
    pytest.importorskip("sapien")
    from osdag.physics import skills
    from osdag.physics.build import build
    from osdag.physics.kinematic import KinematicWorld, kinematic_run
    from osdag.physics.motion import path_seconds

    base = load_plan(TASK1)
    plan = dataclasses.replace(base, tasks=(Task(1, "arm_a", "pick", "red_cube"),))
    res = kinematic_run(plan)
    (o,) = res.outcomes
    assert o["status"] == "done" and o["waited"] == 0.0
    # the second way: plan the same pick in a fresh world and time its pieces
    w = KinematicWorld.of(build(plan.scene))
    arm = w.arms["arm_a"]
    g, rise, (q, qs) = skills.choose_grasp(w, arm, "red_cube")
    path, _clear = skills.motion.plan(w, arm, q[arm.arm_idx], exclude=("red_cube",))
    dt = w.tick
    move = _ticks(max(skills.JOINT_MOVE_MIN, path_seconds(arm, path)), dt)
    line = max(skills.line_seconds(rise), path_seconds(arm, qs))
    down = up = _ticks(line, dt)
    close = int(math.ceil(0.3 / dt)) + 1  # `grip(least=0.3)`: at least 0.3 s, then one tick still
    pause = round(0.1 / dt)  # `wait(0.1)`
    expected = (move + down + close + up + pause) * dt
    assert o["seconds"] == pytest.approx(expected, abs=1e-6)
    assert 2.0 < o["seconds"] < 4.0  # a pick by hand: ~1 s over, ~0.6 s down, 0.3 closing, up


def test_durations_are_cached_in_memory_and_on_disk(cache, monkeypatch):
    pytest.importorskip("sapien")
    from osdag.physics import kinematic

    plan = load_plan(TASK1)
    first = kinematic.kinematic_durations(plan)
    assert sorted(first.seconds) == [1, 2, 3, 4, 5, 6, 7, 8]
    assert first.model == "kinematic" and set(first.zones) == {2, 4, 6, 8}  # the places, over their bowls

    def no_run(*_a, **_k):
        raise AssertionError("the cache should have answered")

    monkeypatch.setattr(kinematic, "kinematic_run", no_run)
    assert kinematic.kinematic_durations(plan) is first  # memory
    monkeypatch.setattr(kinematic, "_MEMO", {})
    again = kinematic.kinematic_durations(plan)  # disk
    assert again.seconds == first.seconds and again.zones == first.zones
    assert len(list(cache.glob("*.json"))) == 1
    # the key is what moves: a renamed plan hits, an object moved 2 cm misses
    renamed = dataclasses.replace(plan, name="other")
    assert kinematic.fingerprint(renamed, "online") == kinematic.fingerprint(plan, "online")
    objs = tuple(dataclasses.replace(o, position=(o.position[0] + 0.02, *o.position[1:]))
                 if o.id == "red_cube" else o for o in plan.scene.objects)
    moved = dataclasses.replace(plan, scene=dataclasses.replace(plan.scene, objects=objs))
    assert kinematic.fingerprint(moved, "online") != kinematic.fingerprint(plan, "online")
    assert kinematic.fingerprint(plan, "fixed") != kinematic.fingerprint(plan, "online")


def test_the_dry_run_with_kinematic_durations_is_the_kinematic_schedule(cache, monkeypatch):
    pytest.importorskip("sapien")
    from osdag.physics.kinematic import kinematic_durations, kinematic_run

    # task5: arm_b's handoff (task 6) waits at the shared stand while arm_a picks there
    plan = load_plan(ROOT / "plans" / "task5.yaml")
    res = kinematic_run(plan)
    run = res.schedule
    timed = kinematic_durations(plan)
    dry = simulate(plan, durations=timed)
    assert dry.extra["durations"] == "kinematic"
    assert [(t.id, t.robot) for t in dry.tasks] == [(t.id, t.robot) for t in run.tasks]
    for a, b in zip(dry.tasks, run.tasks):
        assert (a.start, a.end) == pytest.approx((b.start, b.end), abs=1e-6)
    waited = {o["id"]: o["waited"] for o in res.outcomes}
    assert waited[6] > 3.0 and 6 in timed.zones  # the wait the executor's acquire measured ...
    six = next(t for t in dry.tasks if t.id == 6)  # ... the dry run's ZoneBook gives again
    assert six.end - six.start == pytest.approx(timed.seconds[6] + waited[6], abs=1e-6)
    # a Monte Carlo of 200 runs costs no second kinematic run, and spreads around it
    from osdag.physics import kinematic
    from osdag.run.sim import monte_carlo

    one = simulate(plan, durations=kinematic_durations(plan)).makespan

    def no_run(*_a, **_k):
        raise AssertionError("a second kinematic run")

    monkeypatch.setattr(kinematic, "kinematic_run", no_run)
    d = monte_carlo(plan, noise_pct=5, runs=200, durations=kinematic_durations(plan))
    assert d.runs == 200 and abs(d.mean - one) / one < 0.03 and d.maximum > d.minimum


def test_simulate_says_which_model_timed_it(cache):
    pytest.importorskip("sapien")
    r = CliRunner().invoke(app, ["simulate", str(TASK1), "--json", "--durations", "kinematic"])
    assert r.exit_code == 0, r.output
    kin = json.loads(r.output)
    assert kin["durations"] == "kinematic"
    man = json.loads(CliRunner().invoke(app, ["simulate", str(TASK1), "--json", "--durations", "manifest"]).output)
    assert man["durations"] == "manifest"
    # the default is the contract's formula (FORMATS.md), whatever is installed
    default = json.loads(CliRunner().invoke(app, ["simulate", str(TASK1), "--json"]).output)
    assert default["durations"] == "manifest" and default["makespan"] == man["makespan"]
    # FORMATS.md's formula: task 1 is a pick 0.25 m... by its manifest, as before
    plain = simulate(load_plan(TASK1))
    assert man["makespan"] == pytest.approx(plain.makespan) and plain.extra["durations"] == "manifest"
    assert kin["makespan"] > man["makespan"] + 1.0  # the executor's motions take longer
    # the lower bound is the one under the durations that timed the run: here the busier
    # arm's four tasks back to back (each arm works alone: no zone is shared)
    from osdag.physics.kinematic import kinematic_durations

    secs = kinematic_durations(load_plan(TASK1)).seconds
    busiest = max(sum(secs[t.id] for t in load_plan(TASK1).tasks if t.robot == r) for r in ("arm_a", "arm_b"))
    assert kin["lower_bound"] == pytest.approx(busiest) and kin["makespan"] == pytest.approx(busiest)
    assert kin["gap"] == 0.0 and man["lower_bound"] == pytest.approx(man["makespan"])
    text = CliRunner().invoke(app, ["simulate", str(TASK1)], env={"OSDAG_DURATIONS": "kinematic"}).output
    assert "durations: kinematic (the motions the executor would run" in text
    r = CliRunner().invoke(app, ["simulate", str(TASK1), "--durations", "calibrated"])
    assert r.exit_code == 2 and "--durations calibrated times the run by the models in --skills DIR" in r.output


def _work_plan(folder):
    """Two tasks of a `work` skill (no motion in physics), as the scale benchmark writes them."""
    (folder / "skills").mkdir()
    (folder / "skills" / "work.yaml").write_text(
        "osdag: 1\nname: work\nneeds_destination: false\nduration: {base: 1.5}\npreconditions: []\neffects: []\n")
    (folder / "robots").mkdir()
    (folder / "robots" / "r.yaml").write_text(
        "osdag: 1\nname: r\nkind: manipulator\nreach: 1.0\nskills: [work]\n")
    (folder / "scene.yaml").write_text(
        "osdag: 1\nname: s\nrobots:\n  - {id: a, manifest: robots/r.yaml, base: [0, 0, 0]}\n"
        "objects:\n  - {id: x, kind: cube, position: [0.3, 0, 0.02]}\n")
    (folder / "osdag.toml").write_text("")
    (folder / "plan.yaml").write_text(
        "osdag: 1\nname: w\nscene: scene.yaml\ntasks:\n  - {id: 1, robot: a, action: work, object: x, dependencies: []}\n"
        "  - {id: 2, robot: a, action: work, object: x, dependencies: [1]}\n")
    return folder / "plan.yaml"


def test_a_plan_without_motions_keeps_the_manifests_and_never_imports_sapien(cache, tmp_path):
    plan = _work_plan(tmp_path)
    r = CliRunner().invoke(app, ["simulate", str(plan), "--json"], env={"OSDAG_DURATIONS": "kinematic"})
    assert r.exit_code == 0, r.output
    out = json.loads(r.output)
    assert out["durations"] == "manifest" and out["makespan"] == 3.0  # 2 × base 1.5
    assert "task 1's skill work has no motion in physics" in out["durations_note"]
    r = CliRunner().invoke(app, ["simulate", str(plan), "--durations", "kinematic"])
    assert r.exit_code == 2 and "--durations kinematic cannot time" in r.output and "work" in r.output
    code = ("import sys\nfrom osdag.cli.app import app\n"
            f"app(['simulate', {str(plan)!r}], standalone_mode=False)\n"
            "print('LOADED', [m for m in sys.modules if m.split('.')[0] in ('sapien', 'numpy')])")
    env = {k: v for k, v in os.environ.items() if k != "OSDAG_DURATIONS"}
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                       env=dict(env, PYTHONPATH=str(ROOT)), cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip().splitlines()[-1] == "LOADED []"


def test_zone_windows_per_task_by_hand():
    # two robots' places into one bowl: task 2 (arm_b) comes to the bowl 1 s into its 4 s
    # and holds it for 2; task 1 (arm_a) holds it from 0.5 s to 3.5 s of its own 4 s
    plan = load_plan(TASK1)
    book = ZoneBook(plan, {1: (0.125, 0.875), 2: (0.25, 0.75)})
    from osdag.core.world import World

    w = World.initial(plan.scene)
    t1 = Task(1, "arm_a", "place", "red_cube", "red_bowl")
    t2 = Task(2, "arm_b", "place", "green_cube", "red_bowl")
    assert book.wait(t1, "arm_a", w, 0.0, 4.0) == 0.0  # books 0.5..3.5
    assert book.wait(t2, "arm_b", w, 0.0, 4.0) == pytest.approx(2.5)  # asks at 1.0, gets it at 3.5
    assert book.wait(Task(3, "arm_a", "pick", "red_cube"), "arm_a", w, 0.0, 4.0) == 0.0  # no window of its own
    # a Timed keeps a task's own `duration` and replaces the rest
    from osdag.core.dispatch import Start

    timed = Timed("kinematic", {1: 7.0, 2: 9.0})
    assert timed.start(Start(t1, "arm_a", 0.0, 3.0)).duration == 7.0
    fixed = dataclasses.replace(t2, duration=2.0)
    assert timed.start(Start(fixed, "arm_b", 0.0, 2.0)).duration == 2.0


def test_calibrated_noise_with_kinematic_durations_is_that_models_own_spread():
    from osdag.run.sim import CALIBRATED, monte_carlo, skill_noise

    plan = load_plan(TASK1)
    with pytest.raises(Exception, match="no calibrated noise"):
        skill_noise(plan)  # the shipped manifests carry no noise_pct: --noise calibrated needs --skills
    secs = {t.id: 3.0 if t.action == "pick" else 4.0 for t in plan.tasks}
    still = Timed("kinematic", secs, noise_pct={"pick": 0.0, "place": 0.0})
    d = monte_carlo(plan, noise_pct=CALIBRATED, runs=30, durations=still)
    assert d.minimum == d.maximum == 14.0  # each arm: pick 3 + place 4, twice; no spread
    spread = Timed("kinematic", secs, noise_pct={"pick": 0.0, "place": 10.0})
    d = monte_carlo(plan, noise_pct=CALIBRATED, runs=300, seed=2, durations=spread)
    # each arm's two places: σ = 0.4·√2 = 0.57 s; the makespan is the later of two such
    # arms, E[max] = 14 + σ/√π = 14.32 s (standard error over 300 runs ~0.03 s)
    assert d.maximum > d.minimum + 1.0 and 14.15 < d.mean < 14.5


def test_a_place_lasts_the_sum_of_its_motions_each_timed_from_its_own_waypoints(cache, monkeypatch):
    pytest.importorskip("sapien")
    import numpy as np

    from osdag.physics import skills
    from osdag.physics.kinematic import kinematic_run
    from osdag.physics.motion import path_seconds

    base = load_plan(TASK1)
    plan = dataclasses.replace(base, tasks=(Task(1, "arm_a", "pick", "red_cube"),
                                            Task(2, "arm_a", "place", "red_cube", "red_bowl", (1,))))
    moves, grips = [], []
    follow, grip = skills.follow, skills.grip

    def record_follow(world, arm, waypoints, seconds, what="its goal", settle=1.0):
        moves.append((world.now, arm, [np.asarray(q, dtype=float) for q in waypoints], seconds))
        return (yield from follow(world, arm, waypoints, seconds, what, settle))

    def record_grip(world, arm, fraction, least=0.25):
        grips.append((world.now, least))
        return (yield from grip(world, arm, fraction, least))

    monkeypatch.setattr(skills, "follow", record_follow)
    monkeypatch.setattr(skills, "grip", record_grip)
    res = kinematic_run(plan)
    place = next(o for o in res.outcomes if o["id"] == 2)
    assert place["status"] == "done" and place["waited"] == 0.0
    began = next(t.start for t in res.schedule.tasks if t.id == 2)
    dt = res.world.tick

    def hand_at(arm, q):  # the grasp frame where joints `q` put it (forward kinematics)
        arm.pin.compute_forward_kinematics(arm.seeded(q))
        return np.asarray(arm.pin.get_link_pose(arm.ee_index).p, dtype=float)
    ticks = 0
    for _t, arm, qs, seconds in (m for m in moves if m[0] >= began - 1e-9):
        joint = path_seconds(arm, qs)
        metres = float(np.linalg.norm(hand_at(arm, qs[-1]) - hand_at(arm, qs[0])))
        # a joint move (`joint_move`) or a straight line (`follow_line`), timed the second way
        ways = (max(skills.JOINT_MOVE_MIN, joint), max(skills.line_seconds(metres), joint))
        assert min(abs(seconds - w) for w in ways) < 0.02, (seconds, ways)
        ticks += _ticks(seconds, dt)
    opening = [g for g in grips if g[0] >= began - 1e-9]
    assert len(opening) == 1  # the release: at least 0.25 s, then one tick more
    ticks += int(math.ceil(opening[0][1] / dt)) + 1
    ticks += round(0.2 / dt)  # the pause before the place reports
    assert place["seconds"] == pytest.approx(ticks * dt, abs=1e-6)
    assert len([m for m in moves if m[0] >= began - 1e-9]) >= 4  # rise?, over, down, up, home


def test_manifest_durations_and_replaced_skills_contradict_each_other(tmp_path):
    # --skills replaces the manifests, so "timed by the manifests" would be a false label
    r = CliRunner().invoke(app, ["simulate", str(TASK1), "--durations", "manifest", "--skills", str(ROOT / "skills")])
    assert r.exit_code == 2 and "--durations manifest times the run by the skill manifests" in r.output
    r = CliRunner().invoke(app, ["simulate", str(TASK1), "--json"], env={"OSDAG_DURATIONS": "calibrated"})
    out = json.loads(r.output)
    assert r.exit_code == 0 and out["durations"] == "manifest"
    assert out["durations_note"].startswith("OSDAG_DURATIONS=calibrated needs --skills DIR")


def test_calibrated_noise_draws_the_shape_of_the_spread_not_only_its_width():
    """`Timed.spread`: ratios drawn from a skill's quantiles (inverse CDF). With the
    place's quantiles (1.0, 1.0, 1.5) half the places take exactly their time and half
    take 1 to 1.5 times it (uniform): each arm's two places both exact with chance 1/4,
    both arms 1/16 — the makespan is then exactly 14 s (pick 3 + place 4, twice); never
    more than 3 + 6 + 3 + 6 = 18 s. A normal σ of the same width never gives 14.0 exactly."""
    from osdag.run.sim import CALIBRATED, monte_carlo

    plan = load_plan(TASK1)
    secs = {t.id: 3.0 if t.action == "pick" else 4.0 for t in plan.tasks}
    shaped = Timed("kinematic", secs, noise_pct={"pick": 0.0, "place": 15.0},
                   spread={"pick": (1.0, 1.0), "place": (1.0, 1.0, 1.5)})
    d = monte_carlo(plan, noise_pct=CALIBRATED, runs=2000, seed=3, durations=shaped)
    exact = sum(abs(m - 14.0) < 1e-9 for m in d.makespans) / len(d.makespans)
    assert 0.04 < exact < 0.085  # 1/16 = 0.0625, standard error 0.0054
    assert d.minimum == 14.0 and d.maximum <= 18.0 + 1e-9
    normal = dataclasses.replace(shaped, spread={})  # the σ alone: no point mass at 1
    d = monte_carlo(plan, noise_pct=CALIBRATED, runs=500, seed=3, durations=normal)
    assert not any(abs(m - 14.0) < 1e-9 for m in d.makespans)


def test_waits_for_another_arm_in_the_way_stay_in_the_durations(cache):
    """A wait for another arm's swept volume (`share`) is no work zone the dry run books
    again: it stays in the task's kinematic seconds, so the dry run still gives the
    kinematic run's schedule (taking them out, as before, makes the dry run of this
    three-arm crossing more than 3 s shorter than the kinematic run itself)."""
    pytest.importorskip("sapien")
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from physics_robust import crossing

    from osdag.physics.kinematic import kinematic_run, timed_of

    plan = crossing(load_plan(ROOT / "plans" / "task2.yaml"), 102)
    res = kinematic_run(plan)
    kept = res.schedule.extra["share_waited"]
    assert sum(kept.values()) > 5.0  # the arms held still for each other
    waited = {o["id"]: o["waited"] for o in res.outcomes}
    assert all(kept[k] <= waited[k] + 1e-9 for k in kept)  # a part of what the executor counted
    dry = simulate(plan, durations=timed_of(plan, res.schedule))
    for a, b in zip(sorted(dry.tasks, key=lambda t: t.id), sorted(res.schedule.tasks, key=lambda t: t.id)):
        assert (a.start, a.end) == pytest.approx((b.start, b.end), abs=1e-6)
    leave_out = simulate(plan, durations=timed_of(plan, res.schedule, all_waits=True))
    assert leave_out.makespan < res.schedule.makespan - 3.0


def test_a_zone_wait_is_never_counted_as_a_wait_for_an_arm(cache, monkeypatch):
    """Task5's handoff waits for the shared stand (a work zone, booked again by the dry
    run). Were `skills.acquire` to mark that wait with `waiting_for` too (as a wait for
    the zone's holder), the kinematic world must still count it as a zone wait and not
    keep it in the task's seconds as well (it would count twice): the waits for an arm
    in the way and the durations come out as without the mark."""
    pytest.importorskip("sapien")
    from osdag.physics import skills
    from osdag.physics.kinematic import kinematic_run, timed_of

    plan = load_plan(ROOT / "plans" / "task5.yaml")
    first = kinematic_run(plan).schedule
    plain = timed_of(plan, first)
    orig = skills.acquire

    def marked(world, arm, zone, limit=30.0):
        world.waiting_for[arm.id] = "the zone's holder"
        try:
            return (yield from orig(world, arm, zone, limit))
        finally:
            world.waiting_for.pop(arm.id, None)

    monkeypatch.setattr(skills, "acquire", marked)
    res = kinematic_run(plan)
    assert sum(o["waited"] for o in res.outcomes) > 3.0  # the stand wait is there ...
    # ... and the waits for an arm in the way are what they were without the mark
    assert res.schedule.extra["share_waited"] == pytest.approx(first.extra["share_waited"], abs=1e-9)
    assert timed_of(plan, res.schedule).seconds == pytest.approx(plain.seconds, abs=1e-9)


def test_crossing_carries_wait_the_same_in_physics_and_the_dry_run(cache):
    """Two arms whose carries cross (crossing2, layouts 103 and 201). Before: physics
    read the other arm's PhysX pose, so on 103 arm_a pushed the tucked arm_b 0.28 rad off
    its target and then waited the full 15 s for the pushed arm (physics 33.09 s, the
    dry run 15.94 s); on 201 arm_b moved into arm_a, which stood waiting, and was blocked
    twice (physics 37.15 s, 14.82 s dry). Now the shared-space model reads the commanded
    state, a move waits for an arm standing where it ends, and an idle arm is parked clear
    first: physics and the kinematic dry run give the same schedule, task by task, with
    no failed attempt, and 103's idle arm_b is turned aside rather than pushed."""
    pytest.importorskip("sapien")
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from physics_robust import crossing

    from osdag.physics.execute import execute
    from osdag.physics.kinematic import kinematic_durations

    t1 = load_plan(ROOT / "plans" / "task1.yaml")
    for seed in (103, 201):
        plan = crossing(t1, seed)
        phys = execute(plan, "online")
        assert phys.schedule.extra["success"]
        assert not any(o.get("failures") for o in phys.outcomes)
        dry = simulate(plan, durations=kinematic_durations(plan))
        assert dry.makespan == pytest.approx(phys.schedule.makespan, abs=1e-6)
        by_id = {t.id: t for t in dry.tasks}
        for t in phys.schedule.tasks:
            assert (t.start, t.end) == pytest.approx((by_id[t.id].start, by_id[t.id].end), abs=1e-6)
    from osdag.physics.build import build
    from osdag.physics.execute import PhysicsRun
    from osdag.physics.kinematic import KinematicWorld

    plan = crossing(t1, 103)
    w = KinematicWorld.of(build(plan.scene))
    PhysicsRun(plan, "online", world=w).run()
    assert any("moves idle arm_b aside (tucked, turned" in n for n in w.motion.notes)
