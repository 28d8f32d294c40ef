"""What one run of a sweep is: a row of `osdag.sweep.grid` → the JSON its command prints.

`JOBS[kind](context, row)` runs one row — `simulate` (the dry run, as `osdag simulate
--json`), `execute` (SAPIEN physics, as `osdag execute --json`), `compare` (every
policy, as `osdag compare --json`) or `eval` (one benchmark case planned by one arm, as
a trial of `osdag eval`) — and `measures(kind, json)` gives the results table's columns
of its answer. Each is a pure function of its row: every random draw is seeded from the
row's `seed` (the dry run's noise and faults as `monte_carlo`'s run of that seed; a
perturbed layout by `osdag.physics.layouts.perturbed(plan, seed, shift)`; physics'
faults and drops as `execute --seed`), wall times are left out of the answer, so a row
gives the same JSON on any worker.

A worker process keeps what it loaded: plans (with their skills folder), and for
physics SAPIEN, the robot models and their stripped URDFs (`execute_row`).
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path
from typing import Any

from osdag.errors import OsdagError

#: kinds of run that take seconds each (sent to workers one row at a time)
SLOW = ("execute", "eval")


@lru_cache(maxsize=64)
def _base_plan(root: str, plan: str, durations: str | None):
    """The plan file, validated as `osdag simulate` does (with `durations`: the skill
    manifests of that folder, as `--skills`)."""
    from osdag.core.validate import validate
    from osdag.files.load import load_plan, override_skills

    p = load_plan(Path(root) / plan)
    if durations is not None:
        p = override_skills(p, Path(root) / durations)
    problems = validate(p)
    if problems:
        raise OsdagError(problems)
    return p


def _files_of(plan) -> set[Path]:
    """Every file a run of `plan` reads: the plan, its scene, the robots' manifests and
    models, the skills' manifests (those of a `durations` folder where it overrides)."""
    files = {plan.source, plan.scene.source}
    for r in plan.scene.robots:
        files |= {r.source, r.model}
    files |= {s.source for s in plan.scene.skills.values()}
    return {Path(f) for f in files if f is not None}


@lru_cache(maxsize=256)
def _digest(root: str, plan: str, durations: str | None) -> str:
    import hashlib

    try:
        files = _files_of(_base_plan(root, plan, durations))
    except OsdagError:  # the run fails with its message; its key still follows the file
        files = {Path(root) / plan}
    h = hashlib.sha256()
    for f in sorted(files, key=str):
        try:
            data = f.read_bytes()
        except OSError:
            data = b"(unreadable)"
        h.update(f"{os.path.relpath(f, root)}\0{len(data)}\0".encode())
        h.update(data)
    return h.hexdigest()[:16]


def inputs(context: dict):
    """`params → digest` of the files the row's run reads (`osdag.sweep.grid.rows`
    hashes it into the row's key, so `--resume` reruns a row after an edit to its plan,
    scene, manifests, robot models or skills folder). Eval rows: the case's file."""
    root = context.get("root", ".")

    def digest(params: dict) -> str | None:
        if "plan" in params:
            return _digest(str(root), params["plan"], params.get("durations"))
        if "case" in params and "cases_folder" in context:
            case = _cases(context["cases_folder"], context.get("split", "test")).get(params["case"])
            src = getattr(case, "source", None)
            if src is not None and Path(src).is_file():
                import hashlib

                return hashlib.sha256(Path(src).read_bytes()).hexdigest()[:16]
        return None

    return digest


def cost(context: dict):
    """`row → an estimate of its run's time` for the slow kinds (the engine sends the
    longest runs first): physics takes about as long as the plan's dry run lasts, in
    simulated seconds (the row's layout moves little). None for the other kinds."""
    root = str(context.get("root", "."))

    @lru_cache(maxsize=256)
    def dry(plan: str) -> float:
        from osdag.run.sim import simulate

        try:
            return float(simulate(_base_plan(root, plan, None), "online").makespan)
        except OsdagError:  # the run fails at once
            return 0.0

    def estimate(row: dict) -> float:
        return dry(row["plan"]) if row.get("run") == "execute" else 0.0

    return estimate


def plan_of(context: dict, row: dict):
    """The row's plan: its file, skills folder and layout (objects moved by up to
    `layout` m, drawn from the row's seed)."""
    p = _base_plan(context.get("root", "."), row["plan"], row.get("durations"))
    shift = row.get("layout") or 0.0
    if shift:
        from osdag.physics.layouts import perturbed

        try:
            p = perturbed(p, int(row["seed"]), float(shift))
        except ValueError as e:
            raise _refused(str(e)) from None
    return p


def _refused(message: str) -> OsdagError:
    from osdag.errors import Problem

    return OsdagError(Problem(None, message))


_BOUNDS: dict[tuple, float] = {}


def _bound(plan, context: dict, row: dict) -> float:
    """The plan's best lower bound, worked out once per worker for each plan, skills
    folder and layout (a dry run's noise and faults do not change it)."""
    from osdag.policies.bounds import best_bound

    key = (context.get("root", "."), row["plan"], row.get("durations"), row.get("layout") or 0.0,
           row.get("seed") if row.get("layout") else None)
    if key not in _BOUNDS:
        if len(_BOUNDS) > 4096:
            _BOUNDS.clear()
        _BOUNDS[key] = best_bound(plan)
    return _BOUNDS[key]


def _with_bound(plan, sched, out: dict, context: dict, row: dict) -> dict:
    """`simulate --json`'s lower bound and gap for a complete run, and the critical path."""
    from osdag.analysis.report import schedule_critical_path

    if sched.complete:
        from osdag.policies.bounds import gap

        lb, g = gap(sched.makespan, plan, max(_bound(plan, context, row), sched.extra.get("lower_bound", 0.0)))
        out["lower_bound"] = round(lb, 9)
        out["gap"] = round(g, 6) if g > 1e-9 else 0.0
    deps = {t.id: t.dependencies for t in plan.tasks}
    out["critical_path"] = [t.id for t in schedule_critical_path(sched, deps)]
    return out


def simulate_row(context: dict, row: dict) -> dict:
    """One dry run: `osdag simulate PLAN --policy P --json`, with the noise and faults of
    the row's seed (as the run of that seed in `monte_carlo`)."""
    from osdag.policies.registry import make_policy
    from osdag.run.sim import FAULT_RETRIES, noisy_hooks, simulate

    plan = plan_of(context, row)
    settings = row.get("settings") or {}
    noise, faults = row.get("noise") or 0.0, row.get("faults") or 0.0
    hooks = {}
    if noise or faults:
        hooks = noisy_hooks(plan, noise, int(row["seed"]), faults=faults,
                            max_retries=settings.get("max_retries", FAULT_RETRIES))
    pol = make_policy(row["policy"], time_limit=settings.get("time_limit"), deterministic=True)
    sched = simulate(plan, pol, **hooks)
    out = sched.to_json()
    out.pop("solve_seconds", None)  # a wall time
    return _with_bound(plan, sched, out, context, row)


def execute_row(context: dict, row: dict) -> dict:
    """One physics run: `osdag execute PLAN --policy P --seed S --faults F --drops D --json`.

    Each run builds its world (`execute` does): what is slow to build is built once
    per worker process — SAPIEN and the robot models load, the URDFs are stripped and
    cached, the first build takes 1.2 s and later ones 0.07 s (task5) — and the plan,
    scene and manifests are read once (`_base_plan`). Reusing the built world itself
    would need its every state put back as the build left it, which
    `osdag.physics` has no way to do."""
    from osdag.analysis.report import schedule_critical_path
    from osdag.physics.execute import MAX_RETRIES, execute

    plan = plan_of(context, row)
    settings = row.get("settings") or {}
    res = execute(plan, row["policy"], seed=int(row["seed"]), faults=float(row.get("faults") or 0.0),
                  drops=float(row.get("drops") or 0.0), max_retries=settings.get("max_retries", MAX_RETRIES))
    out = res.to_json()
    deps = {t.id: t.dependencies for t in plan.tasks}
    out["critical_path"] = [t.id for t in schedule_critical_path(res.schedule, deps)]
    return out


def compare_row(context: dict, row: dict) -> dict:
    """`osdag compare PLAN --json` (each policy's `seconds`, a wall time, left out)."""
    from osdag.analysis.compare import DEFAULT_POLICIES, compare

    plan = plan_of(context, row)
    settings = row.get("settings") or {}
    comp = compare(plan, tuple(settings.get("policies", DEFAULT_POLICIES)), time_limit=settings.get("time_limit"),
                   deterministic=True)
    out = comp.to_json()
    for p in out["policies"]:
        p.pop("seconds", None)
        p.pop("solve_seconds", None)
    return out


@lru_cache(maxsize=8)
def _cases(folder: str, split: str) -> dict:
    from osdag.llm.bench import load_cases

    return {c.id: c for c in load_cases(Path(folder), split=None if split == "all" else split)}


@lru_cache(maxsize=4)
def _backend(name: str, seed: int):
    from osdag.llm.backends import make_backend, settings

    return make_backend(dict(settings(backend=name), seed=seed))


def eval_row(context: dict, row: dict) -> dict:
    """One trial of `osdag eval` (`osdag.llm.evaluate.trial`): the row's arm plans the
    row's case (trial = the seed); the judge scores it; a successful plan's dry-run
    makespan. The reasoning time is a wall time: it stays out of the answer."""
    from osdag.llm.bench import reference_steps
    from osdag.llm.evaluate import planner_for, trial

    cases = _cases(context["cases_folder"], context.get("split", "test"))
    case = cases[row["case"]]
    settings = row.get("settings") or {}
    plan = planner_for(row["arm"], lambda t: _backend(row["backend"], t), settings.get("attempts", 3))
    tr = trial(plan, row["arm"], case, int(row["seed"]), reference_steps(case))
    out: dict[str, Any] = {"case": case.id, "category": case.category, "arm": row["arm"], "trial": tr.trial,
                           "success": tr.success, "SSE": tr.sse, "attempts": tr.attempts,
                           "refused": tr.refused, "problems": tr.problems}
    if tr.makespan is not None:
        out["makespan"] = tr.makespan
    return out


JOBS = {"simulate": simulate_row, "execute": execute_row, "compare": compare_row, "eval": eval_row}
#: the results table's columns beyond `osdag.sweep.table.MEASURES`, per kind
EXTRA = {"simulate": (), "execute": (), "compare": ("best_policy",), "eval": ("category", "SSE", "attempts")}


def measures(kind: str, out: dict) -> dict:
    """The results table's columns of one run's JSON."""
    if kind == "compare":
        done = [p for p in out["policies"] if p["complete"]]
        best = min(done, key=lambda p: (p["makespan"], p["policy"])) if done else None
        return {"complete": bool(done), "success": bool(done), "lower_bound": out["lower_bound"],
                "makespan": best and best["makespan"], "gap": best and best["gap"],
                "best_policy": best and best["policy"]}
    if kind == "eval":
        return {"complete": out["success"], "success": out["success"], "makespan": out.get("makespan"),
                "category": out["category"], "SSE": out["SSE"], "attempts": out["attempts"]}
    complete = bool(out["complete"])
    success = out["success"] if "success" in out else complete and not out.get("unmet_goals")
    if kind == "execute":
        retried = sum(max(0, o.get("attempts", 1) - 1) for o in out.get("outcomes", []))
    else:
        retried = len(out.get("retried", []))
    return {"complete": complete, "success": bool(success), "makespan": out["makespan"],
            "lower_bound": out.get("lower_bound"), "gap": out.get("gap"), "retried": retried}
