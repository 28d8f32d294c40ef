"""Calibration: valid models by construction, terms only where they pay, too few samples
refused, calibrated noise; and, with sapien, measured in physics and judged out of sample."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

np = pytest.importorskip("numpy")

from typer.testing import CliRunner  # noqa: E402

from osdag.cli.app import app  # noqa: E402
from osdag.files.load import load_plan, load_skill  # noqa: E402
from osdag.model import DurationModel  # noqa: E402
from osdag.files.load import DURATION_TERMS  # noqa: E402
from osdag.physics.calibrate import Sample, fit_skill, nnls, write_manifests  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PLANS = ROOT / "plans"


def samples(skill, rows, depths=None):
    """rows: (metres, carry, turn, lift, seconds); heading 0; depth 0 or `depths[i]`"""
    return [Sample(skill, "p", i, tuple(r[:4]) + (0.0, depths[i] if depths else 0.0), r[4])
            for i, r in enumerate(rows)]


def test_nnls_clips_a_negative_slope_to_zero_and_refits_the_rest():
    X = np.array([[1.0, 0.2], [1.0, 0.4], [1.0, 0.6]])
    y = np.array([3.0, 2.8, 2.6])  # unconstrained: 3.2 - 1.0·x
    b = nnls(X, y)
    assert b[1] == 0.0 and b[0] == pytest.approx(2.8)  # the mean, by hand
    b = nnls(X, np.array([1.4, 1.8, 2.2]))  # exactly 1 + 2x
    assert b == pytest.approx([1.0, 2.0])


def test_a_term_that_pays_is_found_with_its_coefficients():
    # place seconds = 2 + 3·carry exactly; metres and turn vary but explain nothing
    rows = [(0.3 + 0.05 * (i % 3), c, 0.4 + 0.1 * (i % 4), 0.03, 2.0 + 3.0 * c)
            for i, c in enumerate([0.2, 0.35, 0.5, 0.65, 0.8, 0.3, 0.45, 0.7, 0.9])]
    f = fit_skill("place", samples("place", rows))
    assert f.terms == ("per_carry_metre",)
    assert f.model.base == pytest.approx(2.0) and f.model.per_carry_metre == pytest.approx(3.0)
    assert f.model.per_metre == 0.0 and f.model.per_radian == 0.0
    assert f.rmse == pytest.approx(0.0, abs=1e-9) and f.samples == 9


def test_a_deeper_destination_is_found_as_the_depth_term_and_written():
    # place seconds = 2 + 3·carry + 12·depth: bowls (0.05 m), boxes (0.09), drawers (0.07)
    carries = [0.2, 0.35, 0.5, 0.65, 0.8, 0.3, 0.45, 0.7, 0.9, 0.25, 0.55, 0.6]
    depths = [(0.05, 0.09, 0.07)[i % 3] for i in range(len(carries))]
    rows = [(0.4, c, 0.5, 0.03, 2.0 + 3.0 * c + 12.0 * d) for c, d in zip(carries, depths)]
    f = fit_skill("place", samples("place", rows, depths))
    assert f.terms == ("per_carry_metre", "per_depth_metre")
    assert f.model.per_depth_metre == pytest.approx(12.0) and f.model.base == pytest.approx(2.0)
    without = fit_skill("place", samples("place", rows, depths), terms=("per_carry_metre",))
    assert without.rmse > 0.1 and f.rmse == pytest.approx(0.0, abs=1e-9)


def test_a_skill_slower_near_the_base_gets_no_negative_term():
    # slower near the base: 3.6 - 2·metres, a negative slope a valid model may not have
    rows = [(d, 0, 0, 0.02, 3.6 - 2.0 * d) for d in (0.2, 0.3, 0.4, 0.5, 0.6, 0.25, 0.35, 0.45, 0.55)]
    f = fit_skill("pick", samples("pick", rows), terms=DURATION_TERMS)
    m = f.model
    assert all(getattr(m, k) >= 0 for k in ("base", "per_metre", "per_carry_metre", "per_radian",
                                            "per_lift_metre", "per_heading_radian"))
    mean = sum(r[4] for r in rows) / len(rows)
    assert m.base == pytest.approx(mean, abs=1e-3) and f.terms == ()
    # its spread: sd of the relative residuals around the mean, in %
    rel = [(r[4] - mean) / mean for r in rows]
    assert m.noise_pct == pytest.approx(100 * math.sqrt(sum(x * x for x in rel) / (len(rows) - 1)), abs=0.01)


def test_the_fold_term_models_a_skill_slower_near_the_base():
    # 2.4 s, plus 4 s per metre nearer the base than 0.4 m; the fit finds the radius
    rows = [(d, 0, 0, 0.02, 2.4 + 4.0 * max(0.0, 0.4 - d))
            for d in (0.2, 0.3, 0.4, 0.5, 0.6, 0.25, 0.35, 0.45, 0.55, 0.22, 0.33, 0.58)]
    f = fit_skill("pick", samples("pick", rows))
    assert f.terms == ("per_fold_metre",) and f.model.fold_within == 0.4
    assert f.model.base == pytest.approx(2.4) and f.model.per_fold_metre == pytest.approx(4.0)
    assert f.model.seconds(0.3) == pytest.approx(2.8) and f.model.seconds(0.7) == pytest.approx(2.4)


def test_nnls_matches_the_best_fit_over_every_support():
    # second method: for few columns the NNLS optimum is the least-squares fit on its own
    # support; try every support and keep the best feasible one
    import itertools

    rng = np.random.default_rng(7)
    for _ in range(300):
        n, k = int(rng.integers(5, 30)), int(rng.integers(1, 6))
        X = np.column_stack([np.ones(n)] + [rng.random(n) * 3 for _ in range(k - 1)])
        y = X @ rng.normal(size=k) + rng.normal(size=n) * 0.3
        b = nnls(X, y)
        assert (b >= 0).all()
        best = float(y @ y)
        for sup in itertools.product((0, 1), repeat=k):
            idx = [i for i in range(k) if sup[i]]
            if idx:
                c, *_ = np.linalg.lstsq(X[:, idx], y, rcond=None)
                if (c >= -1e-12).all():
                    full = np.zeros(k)
                    full[idx] = c
                    best = min(best, float(((X @ full - y) ** 2).sum()))
        assert float(((X @ b - y) ** 2).sum()) == pytest.approx(best, rel=1e-9, abs=1e-9)


def test_too_few_samples_are_refused_and_no_manifest_is_written(tmp_path):
    f = fit_skill("open", samples("open", [(0.7, 0, 0, 0.15, 5.3), (0.7, 0, 0, 0.15, 5.31)]))
    assert f.model is None and "2 sample(s) < 3" in f.why
    plan = load_plan(PLANS / "task3.yaml")
    write_manifests(tmp_path, {"open": f}, plan.scene.skills)
    assert not (tmp_path / "open.yaml").exists()


def test_written_manifests_load_and_give_the_fitted_durations(tmp_path):
    plan = load_plan(PLANS / "task1.yaml")
    rows = [(0.3 + 0.02 * i, 0.2 + 0.08 * i, 0.5, 0.03, 2.0 + 3.0 * (0.2 + 0.08 * i)) for i in range(8)]
    fits = {"place": fit_skill("place", samples("place", rows))}
    write_manifests(tmp_path, fits, plan.scene.skills)
    sk = load_skill(tmp_path / "place.yaml")  # the schema check passes: every term >= 0
    assert sk.duration == fits["place"].model
    assert sk.duration.seconds(0.4, carry=0.5) == pytest.approx(3.5)
    # with a depth term too (its key is in the schema; 12 samples: 3 per coefficient)
    depths = [(0.05, 0.09)[i % 2] for i in range(12)]
    rows = [(0.3, 0.2 + 0.08 * i, 0.5, 0.03, 2.0 + 3.0 * (0.2 + 0.08 * i) + 10.0 * d)
            for i, d in enumerate(depths)]
    fits = {"place": fit_skill("place", samples("place", rows, depths))}
    write_manifests(tmp_path / "deep", fits, plan.scene.skills)
    sk = load_skill(tmp_path / "deep" / "place.yaml")
    assert sk.duration == fits["place"].model and sk.duration.per_depth_metre == pytest.approx(10.0)
    assert sk.duration.seconds(0.4, carry=0.5, depth=0.09) == pytest.approx(4.4)


def test_shipped_manifests_load_as_before():
    pick = load_skill(ROOT / "skills" / "pick.yaml")
    assert pick.duration == DurationModel(2.0, 2.0)  # no new terms, no noise
    assert pick.duration.noise_pct is None


def test_noise_calibrated_needs_measured_noise_and_says_which_skill(tmp_path):
    r = CliRunner().invoke(app, ["simulate", str(PLANS / "task1.yaml"), "--noise", "calibrated",
                                 "--runs", "5"])
    assert r.exit_code == 1 and (r.exception is None or isinstance(r.exception, SystemExit))
    assert "skill pick has no calibrated noise" in r.output and "Traceback" not in r.output
    r = CliRunner().invoke(app, ["simulate", str(PLANS / "task1.yaml"), "--noise", "lots", "--runs", "5"])
    assert r.exit_code == 2 and "--noise must be a percentage from 0 to 1000 or 'calibrated', not 'lots'" in r.output  # usage


def _manifests(folder, plan, sigmas):
    folder.mkdir(exist_ok=True)
    for name, sigma in sigmas.items():
        sk = plan.scene.skills[name]
        (folder / f"{name}.yaml").write_text(
            f"osdag: 1\nname: {name}\nneeds_destination: {str(sk.needs_destination).lower()}\n"
            f"duration: {{base: 2.0, per_metre: 0.0, noise_pct: {sigma}}}\n"
            f"preconditions: [{', '.join(sk.preconditions)}]\neffects: [{', '.join(sk.effects)}]\n")
    return folder


def test_noise_calibrated_uses_each_skills_sigma(tmp_path):
    plan = load_plan(PLANS / "task1.yaml")

    def mc(folder):
        r = CliRunner().invoke(app, ["simulate", str(PLANS / "task1.yaml"), "--skills", str(folder),
                                     "--json", "--runs", "200", "--noise", "calibrated"])
        assert r.exit_code == 0, r.output
        return json.loads(r.output)["monte_carlo"]

    still = mc(_manifests(tmp_path / "a", plan, {"pick": 0.0, "place": 0.0}))
    assert still["noise_pct"] == "calibrated"
    assert still["minimum"] == still["maximum"] == pytest.approx(8.0)  # two lanes of 4 × 2 s
    noisy = mc(_manifests(tmp_path / "b", plan, {"pick": 0.0, "place": 20.0}))
    assert noisy["maximum"] > 8.0 > noisy["minimum"]


physics = pytest.mark.physics


@physics
def test_calibrate_in_physics_writes_valid_models_that_predict_a_layout_left_out(tmp_path):
    pytest.importorskip("sapien")
    pytest.importorskip("pybullet_data")
    from osdag.physics.calibrate import calibrate, fit_models, models_of, predict, samples_of
    from osdag.physics.execute import execute
    from osdag.physics.layouts import perturbed

    plans = [load_plan(PLANS / "task1.yaml"), load_plan(PLANS / "task4.yaml")]
    res = calibrate(plans, tmp_path)
    fits = res["fits"]
    assert set(fits) == {"pick", "place"}
    # every first-attempt success is one sample
    assert fits["pick"].samples == 4 + 3 and fits["place"].samples == 4 + 3
    for name in ("pick", "place"):
        sk = load_skill(tmp_path / "skills" / f"{name}.yaml")  # valid by the project's own schema
        assert sk.duration == fits[name].model and sk.duration.noise_pct is not None
    assert not (tmp_path / "skills" / "open.yaml").exists()
    # out of sample: a task1 layout with every object moved by up to 5 cm
    held = perturbed(plans[0], 3)
    real = execute(held).schedule
    assert real.extra["success"]
    pred = predict(held, models_of(res["fits"]))
    # within 15 %: the per-metre models cannot see the waits between arms that pass close
    # (physics' arm model is the links' own hulls since issue 27's round 2: this layout
    # waits 1.9 s more than the models say; docs/physics.md's leave-one-out table)
    assert abs(pred - real.makespan) / real.makespan < 0.15, (pred, real.makespan)
    assert fit_models(samples_of(held, real))["pick"].samples == 4
