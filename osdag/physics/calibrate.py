"""Calibration: measure each skill in physics and fit its duration model.

`calibrate(plans, out)` executes every plan in physics, takes each task that succeeded
at its first attempt as one measurement (seconds, metres from the robot's base to the
point the skill measures, as `osdag.world.duration_of` does), fits `base + per_metre *
metres` per skill by least squares (divided by the robot's speed), and writes
`out/skills/NAME.yaml` — the shipped manifest with the measured `duration`. It then
dry-runs each plan with those models (task `duration:` overrides dropped) and reports
the predicted makespan against the physics one.

A per-task fit alone misses what a task's duration model cannot see: a place's
duration depends on how far the object is carried (pick spot to destination), not only
on base-to-destination, and arms wait for one another at a shared container or handoff
stand. So a second stage (`refine`) keeps the simulator's form, `(base + per_metre *
distance) * speed` per skill, and adjusts those per-skill numbers, starting from the
least-squares fit, to minimise the worst relative makespan error over the measured
plans (a bounded pattern search, with a small pull toward the per-task fit so that
the models stay physical: no negative terms). The table shows both stages.
"""

from __future__ import annotations

import dataclasses
import itertools
from pathlib import Path
from typing import Any

from osdag.model import DurationModel, Plan


def fit(xs: list[float], ys: list[float]) -> tuple[float, float]:
    """Least-squares line y = a + b x, with b >= 0 (a flat line for one point).

    >>> fit([0.0, 1.0, 2.0], [1.0, 3.0, 5.0])
    (1.0, 2.0)
    """
    n = len(xs)
    if n == 0:
        return 0.0, 0.0
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if n < 2 or sxx < 1e-9:
        return round(my, 3), 0.0
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    if b < 0:
        return round(my, 3), 0.0
    return round(my - b * mx, 3), round(b, 3)


def with_models(plan: Plan, models: dict[str, DurationModel]) -> Plan:
    """The plan with its skills' duration models replaced and task durations dropped."""
    skills = {
        n: dataclasses.replace(s, duration=models.get(n, s.duration)) for n, s in plan.scene.skills.items()
    }
    scene = dataclasses.replace(plan.scene, skills=skills)
    tasks = tuple(dataclasses.replace(t, duration=None) for t in plan.tasks)
    return dataclasses.replace(plan, scene=scene, tasks=tasks)


#: refined models keep every duration >= MIN_SECONDS up to REACH_MAX metres: a
#: per_metre may turn negative (an arm is slower near its base, where it must fold)
REACH_MAX = 1.0
MIN_SECONDS = 0.5


def _errors(runs, models, policy) -> list[float]:
    from osdag.run.sim import simulate

    return [100.0 * (simulate(with_models(p, models), policy).makespan - s.makespan) / s.makespan
            for p, s in runs if s.makespan > 0]


def refine(runs, models: dict[str, DurationModel], policy: str = "online",
           rounds: int = 200, counts: dict[str, int] | None = None) -> dict[str, DurationModel]:
    """Adjust the per-skill models to minimise the worst makespan error (%) over `runs`.

    A deterministic pattern search over (base, per_metre) of every skill, steps halving
    when no move helps; then (given `counts`, samples per skill) a coarse grid over the
    two skills with the most samples, and the pattern search again from its best point.
    Cost = max |error| + 0.5 * mean |error| + a small penalty for leaving the per-task
    fit (so that ties go to the physical numbers).
    """
    start = {k: (m.base, m.per_metre) for k, m in models.items()}

    def cost(ps):
        ms = {k: DurationModel(a, b) for k, (a, b) in ps.items()}
        e = [abs(x) for x in _errors(runs, ms, policy)]
        drift = sum(abs(ps[k][0] - start[k][0]) / (1 + start[k][0]) for k in ps)
        return max(e) + 0.5 * sum(e) / len(e) + 0.1 * drift

    def pattern(cur, best):
        step = 0.5
        for _ in range(rounds):
            improved = False
            for k in sorted(cur):
                for i in (0, 1):
                    for sgn in (1, -1):
                        a, b = cur[k]
                        delta = step * (1.0 + (a if i == 0 else b)) * sgn * 0.25
                        cand = (max(a + delta, 0.0), b) if i == 0 else (a, b + delta)
                        if cand[0] + min(cand[1], 0.0) * REACH_MAX < MIN_SECONDS:
                            continue  # a duration must stay positive over the whole reach
                        trial = dict(cur)
                        trial[k] = cand
                        c = cost(trial)
                        if c < best - 1e-9:
                            cur, best, improved = trial, c, True
            if not improved:
                step /= 2
                if step < 0.02:
                    break
        return cur, best

    def grid(cur, best):
        """The best point of a coarse grid over the two most-used skills' (base,
        per_metre), the other skills as they are."""
        top = [k for k in sorted(cur, key=lambda k: (-counts.get(k, 0), k)) if counts.get(k, 0) >= 3][:2]

        def axis(k):
            a, b = start[k]
            return [(round(a * f, 3), round(b + d, 3)) for f in (0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8)
                    for d in (-4.0, -3.0, -2.0, -1.0, 0.0, 1.0)
                    if a * f + min(b + d, 0.0) * REACH_MAX >= MIN_SECONDS]

        for combo in itertools.product(*(axis(k) for k in top)) if top else ():
            trial = dict(cur)
            trial.update(zip(top, combo))
            c = cost(trial)
            if c < best - 1e-9:
                cur, best = trial, c
        return cur, best

    cur, best = pattern(dict(start), cost(start))
    # the pattern search alone stalls in a local minimum (task1 and task2 pull the
    # shared pick/place models in opposite directions): a coarse grid over the two
    # most-used skills, the others as the first search left them, then search again
    if counts:
        cur, best = pattern(*grid(cur, best))
    return {k: DurationModel(round(a, 3), round(b, 3)) for k, (a, b) in cur.items()}


def calibrate(plans: list[Plan], out: Path | None, *, policy: str = "online",
              refine_makespans: bool = True) -> dict[str, Any]:
    import yaml

    from osdag.run.sim import simulate
    from osdag.physics.execute import execute

    samples: dict[str, list[tuple[float, float]]] = {}
    runs = []
    for p in plans:
        s = execute(p, policy)
        runs.append((p, s))
        robots = {r.id: r for r in p.scene.robots}
        for o in s.extra["outcomes"]:
            if (o["status"] == "done" and o["attempts"] == 1 and "metres" in o
                    and "reported_by" not in o):  # a person's task measures nothing
                t = p.task(o["id"])
                speed = robots[o["robot"]].speed or 1.0
                samples.setdefault(t.action, []).append((o["metres"], o["seconds"] / speed))
    models = {}
    for name, xy in sorted(samples.items()):
        a, b = fit([x for x, _ in xy], [y for _, y in xy])
        models[name] = DurationModel(a, b)
    fitted = dict(models)
    per_plan: dict[str, dict[str, DurationModel]] = {}
    if refine_makespans:
        counts = {k: len(v) for k, v in samples.items()}
        models = refine(runs, models, policy, counts=counts)
        for p, s in runs:  # one scene's own models: what `simulate --skills DIR/NAME` reads
            used = {t.action for t in p.tasks}
            per_plan[p.name] = {**models, **refine([(p, s)], {k: v for k, v in models.items()
                                                               if k in used}, policy)}
    if out is not None:
        skills = {}
        for p in plans:
            skills.update(p.scene.skills)
        _write(Path(out) / "skills", models, skills, samples)
        for pname, ms in per_plan.items():
            _write(Path(out) / pname / "skills", ms, skills, samples)
    rows = []
    for p, s in runs:
        pred = simulate(with_models(p, models), policy).makespan
        pred0 = simulate(with_models(p, fitted), policy).makespan
        row = {"plan": p.name, "physics": s.makespan, "predicted": pred,
               "error_pct": 100.0 * (pred - s.makespan) / s.makespan if s.makespan else 0.0,
               "fit_predicted": pred0,
               "fit_error_pct": 100.0 * (pred0 - s.makespan) / s.makespan if s.makespan else 0.0,
               "success": s.extra["success"]}
        if p.name in per_plan:
            pp = simulate(with_models(p, per_plan[p.name]), policy).makespan
            row["scene_predicted"] = pp
            row["scene_error_pct"] = 100.0 * (pp - s.makespan) / s.makespan if s.makespan else 0.0
        rows.append(row)
    return {"models": {k: (m.base, m.per_metre, len(samples[k])) for k, m in models.items()},
            "fitted": {k: (m.base, m.per_metre) for k, m in fitted.items()},
            "rows": rows}


def _write(folder: Path, models, skills, samples) -> None:
    """Write one skill manifest per model into `folder` (the shipped one, measured duration)."""
    import yaml

    from osdag.files.atomic import write_files

    files = []
    for name, m in models.items():
        sk = skills[name]
        doc = {
            "osdag": 1,
            "name": name,
            "needs_destination": sk.needs_destination,
            "duration": {"base": m.base, "per_metre": m.per_metre},
            "preconditions": list(sk.preconditions),
            "effects": list(sk.effects),
        }
        files.append((folder / f"{name}.yaml",
                      f"# measured by `osdag calibrate` over {len(samples[name])} physics samples\n"
                      + yaml.safe_dump(doc, sort_keys=False)))
    # atomic, and never over a manifest the plans were read with (e.g. --out .)
    write_files(files, inputs=[s.source for s in skills.values() if s.source is not None],
                what="skill manifest")


def table(res: dict[str, Any]) -> str:
    fitted = res.get("fitted", {})
    lines = ["skill      base s  per_metre s/m  samples   (per-task fit: base, per_metre)"]
    for k, (a, b, n) in res["models"].items():
        fa, fb = fitted.get(k, (a, b))
        lines.append(f"{k:<10} {a:6.2f}  {b:13.2f}  {n:7d}   ({fa:.2f}, {fb:.2f})")
    lines.append("")
    lines.append(f"{'plan':<28} {'physics s':>9} {'predicted s':>11} {'error':>7} "
                 f"{'fit only':>9} {'per scene':>9}  success")
    for r in res["rows"]:
        lines.append(f"{r['plan']:<28} {r['physics']:9.2f} {r['predicted']:11.2f} "
                     f"{r['error_pct']:6.1f}% {r.get('fit_error_pct', r['error_pct']):8.1f}% "
                     f"{r.get('scene_error_pct', r['error_pct']):8.1f}%  {r['success']}")
    lines.append("")
    lines.append("error: the shared models of OUT/skills; fit only: the per-task least-squares fit; "
                 "per scene: OUT/PLAN/skills, fitted to that plan alone")
    return "\n".join(lines)
