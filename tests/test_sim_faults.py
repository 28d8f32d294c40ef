"""The dry run's fault injection (`simulate --faults P`), as `osdag execute --faults P`
has it in physics: each pick attempt fails with probability P and is tried again.
Expected numbers by hand, or by replaying the same random draws a second way."""

from __future__ import annotations

import json
import random

import pytest
from typer.testing import CliRunner

from osdag.cli.app import app
from osdag.model import Task, toy_plan
from osdag.run.sim import FAULT_COST, FAULT_RETRIES, INJECTED, monte_carlo, simulate, with_faults

from conftest import ROOT


def pick_then_work():
    """r1 picks a (2 s), then works on b (3 s): 5 s with no fault."""
    return toy_plan([Task(1, "r1", "pick", "a", duration=2.0),
                     Task(2, "r1", "work", "b", None, (1,), 3.0)])


def test_every_attempt_failing_spends_the_retries_and_the_run_is_incomplete():
    d = monte_carlo(pick_then_work(), noise_pct=0.0, runs=5, faults=1.0, max_retries=2)
    # 1 + 2 attempts of 2 s each, all failed (each charged FAULT_COST × 2 s); the work never starts
    assert d.incomplete == 5 and d.faulted == 15
    assert d.makespans == pytest.approx((3 * 2.0 * FAULT_COST,) * 5)
    assert d.mean == pytest.approx(3 * 2.0 * FAULT_COST)  # none finished: over all runs
    once = monte_carlo(pick_then_work(), noise_pct=0.0, runs=1, faults=1.0, max_retries=2, fault_cost=1.0)
    assert once.makespans == (6.0,)


def test_no_faults_is_the_plain_dry_run():
    d = monte_carlo(pick_then_work(), noise_pct=0.0, runs=3, faults=0.0)
    assert d.makespans == (5.0,) * 3 and d.faulted == 0 and d.incomplete == 0


def test_the_makespans_match_the_same_draws_replayed_by_hand():
    # the second method: the draws `monte_carlo` makes — per pick start one uniform from
    # the faults' own stream — replayed without the simulator
    p, runs, seed = 0.4, 300, 11
    d = monte_carlo(pick_then_work(), noise_pct=0.0, runs=runs, seed=seed, faults=p)
    rng = random.Random(f"osdag-faults-{seed}")
    want, finished = [], []
    failures = []
    for _ in range(runs):
        failed = 0
        while True:
            if not rng.random() < p:  # this attempt holds: then the work
                want.append(2.0 * FAULT_COST * failed + 2.0 + 3.0)
                finished.append(True)
                break
            failed += 1
            if failed > FAULT_RETRIES:
                want.append(2.0 * FAULT_COST * failed)
                finished.append(False)
                break
        failures.append(failed)
    assert list(d.makespans) == pytest.approx(want)
    assert d.incomplete == finished.count(False) and d.incomplete > 0  # 0.4⁴: a few of 300
    done = sorted(x for x, ok in zip(want, finished) if ok)
    assert d.mean == pytest.approx(sum(done) / len(done))  # over the runs that finished
    assert (d.minimum, d.maximum) == pytest.approx((done[0], done[-1]))
    assert d.maximum <= 3 * 2.0 * FAULT_COST + 5.0 + 1e-9  # at most 3 failed attempts, then 2 + 3 s
    assert d.finished_makespans() == pytest.approx([x for x, ok in zip(want, finished) if ok])
    assert d.faulted == sum(failures)


def test_faults_leave_the_noise_draws_as_they_were():
    # the faults draw from their own stream: with faults that never fire (P tiny, one run)
    # the noisy makespans are those without faults
    a = monte_carlo(pick_then_work(), noise_pct=10.0, runs=20, seed=4)
    b = monte_carlo(pick_then_work(), noise_pct=10.0, runs=20, seed=4, faults=1e-12)
    assert a.makespans == b.makespans and b.faulted == 0


def test_a_persons_pick_is_never_faulted_as_in_physics():
    # physics injects no fault into a person's task (`execute`: fault = False if human)
    from osdag.files.load import load_plan

    plan = load_plan(ROOT / "plans" / "human-robot.yaml")
    people = {r.id for r in plan.scene.robots if r.kind == "human"}
    picks = [t for t in plan.tasks if t.action == "pick"]
    assert people and any(t.robot in people for t in picks) and any(t.robot not in people for t in picks)
    d = monte_carlo(plan, noise_pct=0.0, runs=3, faults=1.0, max_retries=0)
    start, outcome = with_faults(1.0, random.Random(0), people=frozenset(people))
    s = simulate(plan, perturb=start, outcome=outcome, max_retries=0)
    failed = {t.id for t in s.tasks if t.status == "failed"}
    assert failed and all(plan.task(i).robot not in people for i in failed)
    assert d.faulted == 3 * len(failed)


def test_the_fault_retries_are_executes():
    from osdag.physics.execute import MAX_RETRIES

    assert FAULT_RETRIES == MAX_RETRIES


def test_a_failed_pick_is_retried_in_the_schedule_with_its_reason():
    start, outcome = with_faults(1.0, random.Random(0))
    s = simulate(pick_then_work(), perturb=start, outcome=outcome, max_retries=1)
    assert [(t.start, t.end, t.status, t.note) for t in s.retried] == [
        (0.0, pytest.approx(2.0 * FAULT_COST), "retried", INJECTED)]
    assert not s.complete


def test_simulate_faults_on_the_command_line():
    task1 = str(ROOT / "plans" / "task1.yaml")
    r = CliRunner().invoke(app, ["simulate", task1, "--json", "--faults", "0.2", "--runs", "50", "--seed", "1"])
    assert r.exit_code == 0, r.output
    mc = json.loads(r.output)["monte_carlo"]
    assert mc["faults"] == 0.2 and mc["max_retries"] == 3 and mc["noise_pct"] == 0.0
    assert mc["faulted"] > 0 and mc["mean"] > json.loads(r.output)["makespan"]
    text = CliRunner().invoke(app, ["simulate", task1, "--faults", "0.2", "--runs", "50", "--seed", "1"]).output
    assert "pick faults 0.2 (3 retries)" in text and "failed pick attempts" in text
    one = json.loads(CliRunner().invoke(app, ["simulate", task1, "--json", "--faults", "1", "--runs", "2",
                                              "--max-retries", "1"]).stdout)["monte_carlo"]  # stderr warns
    # 4 picks, each tried twice and failing; no run finishes
    assert one["max_retries"] == 1 and one["faulted"] == 2 * 4 * 2 and one["incomplete"] == 2
    bad = CliRunner().invoke(app, ["simulate", task1, "--faults", "0", "--runs", "3"])
    assert bad.exit_code == 2 and "--runs needs --noise PCT (or --faults P above 0)" in bad.output
    bad = CliRunner().invoke(app, ["simulate", task1, "--faults", "0.2"])
    assert bad.exit_code == 2 and "--faults belongs to a Monte Carlo run: add --runs N" in bad.output
    bad = CliRunner().invoke(app, ["simulate", task1, "--faults", "1.5", "--runs", "3"])
    assert bad.exit_code == 2 and "must be a finite number from 0 to 1" in bad.output


def test_runs_that_did_not_finish_are_warned_of():
    task1 = str(ROOT / "plans" / "task1.yaml")
    r = CliRunner().invoke(app, ["simulate", task1, "--faults", "0.3", "--runs", "40", "--max-retries", "0"])
    assert r.exit_code == 0  # the plan is sound: the draws failed its tasks
    assert "Monte Carlo runs did not finish" in r.output and "over the " in r.output


def test_the_words_say_the_numbers_the_code_uses():
    # the help and a message spell out FAULT_COST and calibrate's MIN_SAMPLES: keep them so
    import inspect

    from osdag.physics.calibrate import MIN_SAMPLES
    from osdag.run import sim

    text = CliRunner().invoke(app, ["simulate", "--help"], terminal_width=400).output
    assert f"takes {FAULT_COST:g}× its duration" in " ".join(text.split())
    assert f"fewer than {MIN_SAMPLES} samples" in inspect.getsource(sim.skill_noise)
