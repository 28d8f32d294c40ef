"""Calibration: measure each skill in physics and fit its duration model.

`calibrate(plans, out)` executes every plan in physics and takes each task that
succeeded at its first attempt (not a person's) as one sample: its seconds (divided by
the robot's speed) and the geometry its duration model measures, as the dry run
measures it (`osdag.core.world.motion_of`: metres from the base to the target; for a carry,
the metres and the turn about the base from where the object was picked; the target's
height; the heading: the angle about the base from the arm's rest heading — or from
the handle its last open/close left the hand at — to the target; a place's depth: how
far the destination's floor lies below its rim, `osdag.shapes.depth_of`). Per skill it fits

    seconds = base + per_metre·metres + per_carry_metre·carry + per_radian·turn
              + per_lift_metre·lift + per_heading_radian·heading + per_depth_metre·depth
              + per_fold_metre·max(0, fold_within − metres)

with every coefficient >= 0 (non-negative least squares, Lawson–Hanson; the fold
radius is one of `FOLD_RADII`, chosen like a term), so a written model is valid by
construction. Terms are added only when they pay: forward
selection from `base` alone, a term kept only if it cuts the leave-one-out RMSE by at
least `MIN_GAIN`, its feature varies over the samples (`MIN_SPAN`) and the model keeps
`SAMPLES_PER_TERM` samples per coefficient. A sample's seconds leave out the time the
arm waited for a work zone another robot held; the models of the skills that take
zones in physics (`ZONED`) get `zone`, the median shares of their duration between
which the arm asked for the zone and let it go (`zone_window`), so the dry run adds
those waits itself. A
skill with fewer than `MIN_SAMPLES` samples gets no model (its manifest is not
written, so the shipped one stays), and the report says so. Each model carries its
spread: the samples, their RMSE around it and `noise_pct` (σ of the relative
residuals), which `osdag simulate --noise calibrated` uses.

The makespans `calibrate` prints are in sample (the models were fitted to these very
runs); `benchmarks/physics_calibration.py` judges out of sample.

numpy is needed (the sapien extra brings it); no scipy.
"""

from __future__ import annotations

import dataclasses
import math
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

from osdag.core.world import destination_depth
from osdag.files.load import DURATION_TERMS
from osdag.model import DurationModel, Plan

#: a skill with fewer samples than this gets no model (3: the least that gives a spread)
MIN_SAMPLES = 3
#: a model with k coefficients needs SAMPLES_PER_TERM·k samples
SAMPLES_PER_TERM = 3
#: a term is added only if it cuts the leave-one-out RMSE by this fraction (0.10 and
#: 0.05 were tried too: benchmarks/physics_calibration.py, docs/physics.md)
MIN_GAIN = 0.02
#: ... and only if its feature varies over the samples: std ≥ this fraction of its mean
MIN_SPAN = 0.10
#: the skills whose physics handlers work over a zone one robot at a time
#: (`physics.skills.acquire`: a place's destination, a handoff's stand, a pick from a
#: stand): their models get `zone`, so the dry run adds the waits as physics has them
ZONED = ("pick", "place", "handoff")
#: the outcome keys of the terms' features, in `DURATION_TERMS` order
FEATURES = ("metres", "carry", "turn", "lift", "heading", "depth")
#: the fold term (`per_fold_metre`: seconds per metre the target is nearer the base than
#: `fold_within`: an arm folds to reach close in, and is slower there): the radii tried
#: (m), one chosen by the leave-one-out RMSE of the training samples, like any term
FOLD_RADII = (0.3, 0.35, 0.4, 0.45, 0.5)
#: every term a fit may choose from
ALL_TERMS = DURATION_TERMS + ("per_fold_metre",)


@dataclass(frozen=True)
class Sample:
    """One measured task: its skill, where it came from, its features and seconds."""

    skill: str
    plan: str
    task: int
    features: tuple[float, ...]  # FEATURES
    seconds: float  # physics seconds / robot speed, less the zone wait
    #: the shares of `seconds` at which the arm asked for a work zone and let it go
    zone: tuple[float, float] | None = None


@dataclass(frozen=True)
class Fit:
    """A skill's fitted model and what it rests on (`model` None: refused, see `why`)."""

    skill: str
    samples: int
    mean: float  # mean seconds of the samples
    spread: float  # their standard deviation (s)
    model: DurationModel | None
    terms: tuple[str, ...] = ()
    rmse: float = 0.0  # of the samples around the model (s)
    loo_rmse: float = 0.0  # leave-one-out
    why: str = ""


def samples_of(plan: Plan, schedule) -> list[Sample]:
    """The samples of one physics run: its tasks done at the first attempt by an arm."""
    robots = {r.id: r for r in plan.scene.robots}
    out = []
    for o in schedule.extra.get("outcomes", []):
        if o.get("status") != "done" or o.get("attempts") != 1 or "metres" not in o:
            continue
        if "reported_by" in o or o.get("confirmed_after_failure"):  # a person's word measures nothing
            continue
        t = plan.task(o["id"])
        speed = robots[o["robot"]].speed or 1.0
        if "depth" not in o:  # recorded before the depth term: the scene fixes it
            sk = plan.scene.skills.get(t.action)
            o = {**o, "depth": destination_depth(t, plan.scene, sk.needs_destination) if sk else 0.0}
        feats = tuple(float(o.get(k, 0.0)) for k in FEATURES)
        # the wait for a work zone is the dry run's to add (`zone`), not the skill's time
        waited = float(o.get("waited", 0.0))
        secs = o["seconds"] - waited
        zone = None
        if o.get("zone") and secs > 0:
            asked, freed = o["zone"]
            zone = (min(1.0, max(0.0, asked / secs)), min(1.0, max(0.0, (freed - waited) / secs)))
        out.append(Sample(t.action, plan.name, t.id, feats, secs / speed, zone))
    return out


def nnls(X, y):
    """Non-negative least squares: argmin |X b - y| with b >= 0 (Lawson & Hanson's
    active-set method, 1974; numpy only). Every coefficient, the base's too, is >= 0.

    >>> import numpy as np
    >>> X = np.array([[1.0, 0.0], [1.0, 1.0], [1.0, 2.0]])
    >>> [round(float(v), 6) for v in nnls(X, np.array([3.0, 2.0, 1.0]))]  # slope would be -1
    [2.0, 0.0]
    """
    import numpy as np

    X, y = np.asarray(X, dtype=float), np.asarray(y, dtype=float)
    k = X.shape[1]
    b = np.zeros(k)
    passive = np.zeros(k, dtype=bool)
    tol = 1e-10 * max(1.0, float(np.abs(X).max(initial=0.0)) * float(np.abs(y).max(initial=0.0)))
    for _ in range(3 * k + 10):
        w = X.T @ (y - X @ b)
        if passive.all() or float(np.max(np.where(passive, -np.inf, w))) <= tol:
            break
        passive[int(np.argmax(np.where(passive, -np.inf, w)))] = True
        while True:
            z = np.zeros(k)
            z[passive], *_ = np.linalg.lstsq(X[:, passive], y, rcond=None)
            if np.all(z[passive] > 0):
                b = z
                break
            neg = passive & (z <= 0)
            alpha = float(np.min(b[neg] / (b[neg] - z[neg])))
            b = b + alpha * (z - b)
            passive &= b > 1e-12
            b[~passive] = 0.0
    return b


def _column(samples: list[Sample], i: int):
    """Term `i`'s feature over the samples: a `FEATURES` value, or (past them) the fold
    below the `FOLD_RADII` radius it stands for: max(0, radius − metres)."""
    import numpy as np

    if i < len(FEATURES):
        return np.array([s.features[i] for s in samples])
    r = FOLD_RADII[i - len(FEATURES)]
    return np.array([max(0.0, r - s.features[0]) for s in samples])


def _term_name(i: int) -> str:
    return DURATION_TERMS[i] if i < len(FEATURES) else "per_fold_metre"


def _design(samples: list[Sample], terms: Iterable[int]):
    import numpy as np

    cols = [np.ones(len(samples))] + [_column(samples, i) for i in terms]
    return np.column_stack(cols), np.array([s.seconds for s in samples])


def _loo_rmse(X, y) -> float:
    """Leave-one-out RMSE of the NNLS fit (each sample predicted by the others)."""
    import numpy as np

    n = len(y)
    errs = []
    for i in range(n):
        keep = np.arange(n) != i
        b = nnls(X[keep], y[keep])
        errs.append(float(X[i] @ b - y[i]))
    return math.sqrt(sum(e * e for e in errs) / n)


def fit_skill(skill: str, samples: list[Sample], terms: Iterable[str] = ALL_TERMS) -> Fit:
    """The model of one skill from its samples: forward selection, among `terms`, of
    those that pay."""
    import numpy as np

    n = len(samples)
    ys = [s.seconds for s in samples]
    mean = sum(ys) / n if n else 0.0
    spread = math.sqrt(sum((y - mean) ** 2 for y in ys) / n) if n else 0.0
    if n < MIN_SAMPLES:
        return Fit(skill, n, mean, spread, None,
                   why=f"{n} sample(s) < {MIN_SAMPLES}: no model written (the shipped one stays)")
    allowed = set(terms)
    chosen: list[int] = []
    X, y = _design(samples, chosen)
    score = _loo_rmse(X, y)
    while True:
        if n < SAMPLES_PER_TERM * (len(chosen) + 2):
            break
        trials = []
        folded = any(i >= len(FEATURES) for i in chosen)  # one fold radius at most
        for i in range(len(FEATURES) + len(FOLD_RADII)):
            if i in chosen or _term_name(i) not in allowed or (folded and i >= len(FEATURES)):
                continue
            col = _column(samples, i)
            if float(np.std(col)) < max(1e-6, MIN_SPAN * abs(float(np.mean(col)))):
                continue  # the samples do not span it: nothing to learn from them
            Xi, _ = _design(samples, chosen + [i])
            trials.append((_loo_rmse(Xi, y), i))
        if not trials:
            break
        best, i = min(trials)
        if best > (1.0 - MIN_GAIN) * score:
            break
        chosen.append(i)
        score = best
    X, y = _design(samples, chosen)
    b = nnls(X, y)
    pred = X @ b
    rmse = float(np.sqrt(np.mean((pred - y) ** 2)))
    rel = (y - pred) / np.maximum(pred, 1e-9)
    dof = max(1, n - 1 - len(chosen))
    noise = 100.0 * math.sqrt(float(np.sum(rel ** 2)) / dof)
    coef = dict.fromkeys(ALL_TERMS, 0.0)
    fold_within = 0.0
    for k, i in enumerate(chosen):
        coef[_term_name(i)] = round(float(b[k + 1]), 4)
        if i >= len(FEATURES):
            fold_within = FOLD_RADII[i - len(FEATURES)]
    if not coef["per_fold_metre"]:
        fold_within = 0.0
    model = DurationModel(round(float(b[0]), 4), **coef, noise_pct=round(noise, 2),
                          zone=zone_window(skill, samples), fold_within=fold_within)
    # a term NNLS set to 0 is not in the model
    return Fit(skill, n, mean, spread, model,
               tuple(_term_name(i) for i in sorted(chosen) if coef[_term_name(i)]), rmse, score)


def zone_window(skill: str, samples: list[Sample]) -> tuple[float, float] | None:
    """The shares of a task's duration between which a skill works over its zone: the
    medians over its samples that took one (None: not a `ZONED` skill, or fewer than
    `MIN_SAMPLES` such samples)."""
    if skill not in ZONED:
        return None
    got = [s.zone for s in samples if s.zone is not None]
    if len(got) < MIN_SAMPLES:
        return None
    a = round(statistics.median(z[0] for z in got), 3)
    b = round(statistics.median(z[1] for z in got), 3)
    return (a, max(a, b))


def fit_models(samples: list[Sample], terms: Iterable[str] = ALL_TERMS) -> dict[str, Fit]:
    """One `Fit` per skill seen in `samples` (terms chosen among `terms`)."""
    by: dict[str, list[Sample]] = {}
    for s in samples:
        by.setdefault(s.skill, []).append(s)
    terms = tuple(terms)
    return {k: fit_skill(k, v, terms) for k, v in sorted(by.items())}


def with_models(plan: Plan, models: dict[str, DurationModel]) -> Plan:
    """The plan with its skills' duration models replaced and task durations dropped."""
    skills = {
        n: dataclasses.replace(s, duration=models.get(n, s.duration)) for n, s in plan.scene.skills.items()
    }
    scene = dataclasses.replace(plan.scene, skills=skills)
    tasks = tuple(dataclasses.replace(t, duration=None) for t in plan.tasks)
    return dataclasses.replace(plan, scene=scene, tasks=tasks)


def models_of(fits: dict[str, Fit]) -> dict[str, DurationModel]:
    """The models the fits give (refused skills left out)."""
    return {k: f.model for k, f in fits.items() if f.model is not None}


def predict(plan: Plan, models: dict[str, DurationModel], policy: str = "online") -> float:
    """The dry run's makespan of `plan` with `models` (and no task `duration:` overrides)."""
    from osdag.run.sim import simulate

    return simulate(with_models(plan, models), policy).makespan


def measured_run(context: dict, row: dict):
    """The physics schedule of plan `row["plan"]` (an index; default `row["row"]`) of
    `context["plans"]` under `context["policy"]`, with the row's `seed` and `faults`
    where it has them (a sweep job)."""
    from osdag.physics.execute import execute

    plan = context["plans"][row.get("plan", row["row"])]
    return execute(plan, context["policy"], seed=row.get("seed", 0), faults=row.get("faults", 0.0)).schedule


def calibrate(plans: list[Plan], out: Path | None, *, policy: str = "online", workers: int = 1) -> dict[str, Any]:
    """Execute `plans` in physics, fit one model per skill, write `out/skills/NAME.yaml`
    for every skill that got one; the fits and the (in-sample) makespans. The runs go
    through the sweep engine: in this process, or on `workers` local processes (one
    plan each; the samples are fitted in plan order either way)."""
    from osdag.sweep.backends import run_all

    got = run_all(measured_run, {"plans": list(plans), "policy": policy},
                  [{"row": i} for i in range(len(plans))], workers=workers)
    runs, samples = [], []
    for i, p in enumerate(plans):
        s = got[i]
        runs.append((p, s))
        if s.extra.get("success"):
            samples += samples_of(p, s)
    fits = fit_models(samples)
    models = models_of(fits)
    if out is not None:
        skills = {}
        for p in plans:
            skills.update(p.scene.skills)
        write_manifests(Path(out) / "skills", fits, skills)
    rows = []
    for p, s in runs:
        pred = predict(p, models, policy)
        rows.append({"plan": p.name, "physics": s.makespan, "predicted": pred,
                     "error_pct": 100.0 * (pred - s.makespan) / s.makespan if s.makespan else 0.0,
                     "success": bool(s.extra.get("success"))})
    return {"fits": fits, "rows": rows}


def manifest_doc(name: str, fit: Fit, skill) -> dict[str, Any]:
    """The skill manifest of a fitted model (the shipped skill, measured duration)."""
    m = fit.model
    dur: dict[str, Any] = {"base": m.base}
    for k in ALL_TERMS:
        v = getattr(m, k)
        if v or k == "per_metre":
            dur[k] = v
    if m.per_fold_metre:
        dur["fold_within"] = m.fold_within
    dur["noise_pct"] = m.noise_pct
    if m.zone is not None:
        dur["zone"] = {"from": m.zone[0], "to": m.zone[1]}
    dur["x-samples"] = fit.samples
    dur["x-rmse"] = round(fit.rmse, 4)
    return {
        "osdag": 1,
        "name": name,
        "needs_destination": skill.needs_destination,
        "duration": dur,
        "preconditions": list(skill.preconditions),
        "effects": list(skill.effects),
    }


def write_manifests(folder: Path, fits: dict[str, Fit], skills) -> None:
    """One skill manifest per fitted model into `folder`; refused skills get none."""
    import yaml

    from osdag.files.atomic import write_files

    files = []
    for name, fit in fits.items():
        if fit.model is None or name not in skills:
            continue
        files.append((folder / f"{name}.yaml",
                      f"# measured by `osdag calibrate`: {fit.samples} physics samples, "
                      f"RMSE {fit.rmse:.2f} s around the model, terms: {', '.join(fit.terms) or 'base only'}\n"
                      + yaml.safe_dump(manifest_doc(name, fit, skills[name]), sort_keys=False)))
    # atomic, and never over a manifest the plans were read with (e.g. --out .)
    write_files(files, inputs=[s.source for s in skills.values() if s.source is not None],
                what="skill manifest")


def fits_table(fits: dict[str, Fit]) -> list[str]:
    """One line per skill: samples, spread and the model (or why there is none)."""
    lines = [f"{'skill':<9} {'n':>4} {'mean s':>7} {'sd s':>5}  {'model (s; per unit speed)':<58} "
             f"{'rmse':>5} {'loo':>5} {'noise':>6}"]
    for k, f in fits.items():
        if f.model is None:
            lines.append(f"{k:<9} {f.samples:>4} {f.mean:7.2f} {f.spread:5.2f}  {f.why}")
            continue
        m = f.model
        parts = [f"{m.base:.2f}"] + [
            f"{getattr(m, t):.2f}·" + (FEATURES[DURATION_TERMS.index(t)] if t in DURATION_TERMS
                                       else f"fold<{m.fold_within:.2f}") for t in f.terms]
        lines.append(f"{k:<9} {f.samples:>4} {f.mean:7.2f} {f.spread:5.2f}  {' + '.join(parts):<58} "
                     f"{f.rmse:5.2f} {f.loo_rmse:5.2f} {m.noise_pct:5.1f}%")
    import textwrap

    lines += textwrap.wrap(
        f"(n samples, their mean and sd; rmse: seconds around the model, loo: leave-one-out; noise: "
        f"σ of the relative residuals. Tried for each: {', '.join(FEATURES)} and the fold radii "
        f"{', '.join(f'{r:g}' for r in FOLD_RADII)} m; a term is kept only where it cuts the "
        f"leave-one-out RMSE by {MIN_GAIN:.0%} or more, its feature varies and there are "
        f"{SAMPLES_PER_TERM} samples per coefficient)", 100)
    return lines


def table(res: dict[str, Any]) -> str:
    lines = fits_table(res["fits"])
    lines.append("")
    lines.append(f"{'plan':<28} {'physics s':>9} {'predicted s':>11} {'error':>7}  success")
    for r in res["rows"]:
        lines.append(f"{r['plan']:<28} {r['physics']:9.2f} {r['predicted']:11.2f} "
                     f"{r['error_pct']:6.1f}%  {r['success']}")
    lines.append("")
    lines.append("in sample: the models were fitted to these runs; benchmarks/physics_calibration.py "
                 "judges plans left out of the fit")
    return "\n".join(lines)
