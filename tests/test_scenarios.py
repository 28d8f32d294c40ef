"""The five paper scenarios: valid, goal reached, makespans checked by a second method.

The second method reads the YAML files directly, computes each duration with the
FORMATS.md formula by its own arithmetic, tracks where each object is (handoffs leave
it at the handoff point) and schedules with the naive reference in `reference.py`.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from osdag.files.load import load_plan
from osdag.run.sim import simulate
from osdag.core.validate import validate

import reference
from conftest import ROOT

PLANS = sorted((ROOT / "plans").glob("task*.yaml"))


def test_there_are_five_scenarios():
    assert [p.stem for p in PLANS] == ["task1", "task2", "task3", "task4", "task5"]


def second_method(plan_path: Path):
    plan = yaml.safe_load(plan_path.read_text())
    scene_path = (plan_path.parent / plan["scene"]).resolve()
    scene = yaml.safe_load(scene_path.read_text())
    robots, pos, skill_of = {}, {}, {}
    for r in scene["robots"]:
        man_path = (scene_path.parent / r["manifest"]).resolve()
        man = yaml.safe_load(man_path.read_text())
        robots[r["id"]] = (r["base"], man.get("speed", 1.0))
        for s in man["skills"]:
            skill_of[s] = yaml.safe_load((man_path.parent.parent / "skills" / f"{s}.yaml").read_text())
    for o in scene["objects"]:
        pos[o["id"]] = o["position"]
    handoff = {(h["from"], h["to"]): h["position"] for h in scene.get("handoffs", [])}
    tasks = sorted(plan["tasks"], key=lambda t: t["id"])
    # durations in dependency order, tracking where each object lies
    done, durs = set(), {}
    while len(done) < len(tasks):
        for t in tasks:
            if t["id"] in done or not set(t["dependencies"]) <= done:
                continue
            base, speed = robots[t["robot"]]
            sk = skill_of[t["action"]]
            dest = t.get("destination")
            if sk["needs_destination"]:
                if dest in robots:
                    target = handoff.get((t["robot"], dest)) or [
                        (a + b) / 2 for a, b in zip(base, robots[dest][0])]
                else:
                    target = pos[dest]
            else:
                target = pos[t["object"]]
            d = sk["duration"]
            durs[t["id"]] = (d["base"] + d.get("per_metre", 0.0) * math.dist(base, target)) * speed
            if sk["needs_destination"]:
                pos[t["object"]] = target
            done.add(t["id"])
            break
    action = {"pick": "pick", "place": "place", "handoff": "place"}
    ref_tasks = [{"id": t["id"], "robot": t["robot"], "action": action.get(t["action"], "work"),
                  "object": t["object"], "deps": t["dependencies"], "dur": durs[t["id"]]} for t in tasks]
    return ref_tasks, [r["id"] for r in scene["robots"]]


@pytest.mark.parametrize("path", PLANS, ids=lambda p: p.stem)
def test_scenario_is_valid_and_reaches_its_goal(path: Path):
    plan = load_plan(path)
    assert validate(plan) == []
    assert plan.scene.goal, "every scenario declares its goal"
    for policy in ("online", "fixed", "sequential"):
        s = simulate(plan, policy)
        assert s.complete and s.unmet_goals == [], (policy, s.blocked, s.unmet_goals)


@pytest.mark.parametrize("policy", ["online", "fixed", "sequential"])
@pytest.mark.parametrize("path", PLANS, ids=lambda p: p.stem)
def test_scenario_schedule_matches_the_second_method(path: Path, policy: str):
    ref_tasks, robots = second_method(path)
    expected = reference.simulate(ref_tasks, robots, policy)
    got = {t.id: (t.start, t.end) for t in simulate(load_plan(path), policy).tasks}
    assert got.keys() == expected.keys()
    for tid in got:
        assert got[tid] == pytest.approx(expected[tid], abs=1e-6), tid


def test_online_beats_fixed_on_the_handoff_scenario():
    plan = load_plan(ROOT / "plans" / "task5.yaml")
    online, fixed = simulate(plan, "online").makespan, simulate(plan, "fixed").makespan
    assert online < 0.75 * fixed


def test_drawer_is_opened_before_anything_goes_in():
    plan = load_plan(ROOT / "plans" / "task3.yaml")
    s = simulate(plan, "online").by_id()
    opening = [t for t in plan.tasks if t.action == "open"][0]
    for t in plan.tasks:
        if t.destination == opening.object:
            assert s[t.id].start >= s[opening.id].end
