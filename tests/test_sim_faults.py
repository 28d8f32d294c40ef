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
from osdag.run.sim import FAULT_RETRIES, INJECTED, monte_carlo, simulate, with_faults

from conftest import ROOT


def pick_then_work():
    """r1 picks a (2 s), then works on b (3 s): 5 s with no fault."""
    return toy_plan([Task(1, "r1", "pick", "a", duration=2.0),
                     Task(2, "r1", "work", "b", None, (1,), 3.0)])


def test_every_attempt_failing_spends_the_retries_and_the_run_is_incomplete():
    d = monte_carlo(pick_then_work(), noise_pct=0.0, runs=5, faults=1.0, max_retries=2)
    # 1 + 2 attempts of 2 s each, all failed; the work never starts
    assert d.incomplete == 5 and d.faulted == 15
    assert d.makespans == (6.0,) * 5 and d.mean == 6.0  # none finished: over all runs


def test_no_faults_is_the_plain_dry_run():
    d = monte_carlo(pick_then_work(), noise_pct=0.0, runs=3, faults=0.0)
    assert d.makespans == (5.0,) * 3 and d.faulted == 0 and d.incomplete == 0


def test_the_makespans_match_the_same_draws_replayed_by_hand():
    # the second method: the draws `monte_carlo` makes, in its order — per start one
    # Gaussian for the noise (σ 0: no effect), then, for a pick only, one uniform for the
    # fault — replayed without the simulator
    p, runs, seed = 0.4, 300, 11
    d = monte_carlo(pick_then_work(), noise_pct=0.0, runs=runs, seed=seed, faults=p)
    rng = random.Random(seed)
    want, finished = [], []
    for _ in range(runs):
        attempts = 0
        while True:
            attempts += 1
            rng.gauss(0.0, 0.0)
            if not rng.random() < p:
                rng.gauss(0.0, 0.0)  # the work's start
                want.append(2.0 * attempts + 3.0)
                finished.append(True)
                break
            if attempts > FAULT_RETRIES:
                want.append(2.0 * attempts)
                finished.append(False)
                break
    assert list(d.makespans) == pytest.approx(want)
    assert d.incomplete == finished.count(False) and d.incomplete > 0  # 0.4⁴: a few of 300
    done = [x for x, ok in zip(want, finished) if ok]
    assert d.mean == pytest.approx(sum(done) / len(done))
    assert d.faulted == sum(round((x - 3.0) / 2.0) - 1 if ok else round(x / 2.0)
                            for x, ok in zip(want, finished))


def test_a_failed_pick_is_retried_in_the_schedule_with_its_reason():
    start, outcome = with_faults(1.0, random.Random(0))
    s = simulate(pick_then_work(), perturb=start, outcome=outcome, max_retries=1)
    assert [(t.start, t.end, t.status, t.note) for t in s.retried] == [(0.0, 2.0, "retried", INJECTED)]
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
    bad = CliRunner().invoke(app, ["simulate", task1, "--faults", "0.2"])
    assert bad.exit_code == 2 and "--faults belongs to a Monte Carlo run: add --runs N" in bad.output
    bad = CliRunner().invoke(app, ["simulate", task1, "--faults", "1.5", "--runs", "3"])
    assert bad.exit_code == 2 and "must be a finite number from 0 to 1" in bad.output
