"""The Python API: the five things a user does with OSDAG, as functions.

`import osdag` gives them (`osdag.simulate`, …) without importing this module until
one is used; `docs/api.md` shows each with examples that run. Every function takes a
plan as a `Plan` or as the path of a plan file, and raises an `OsdagError` subclass
(never a bare `KeyError`) when the input cannot be used:

* `load_plan(path)` — read a plan and its scene and manifests (`FileError`);
* `validate(plan)` — every problem of a plan (or scene) or its file, as a list of
  `Problem` (empty: valid);
* `simulate(plan, policy)` — the dry run on a discrete-event clock: a `Schedule`;
* `execute(plan, policy)` — the same plan in SAPIEN physics: a `Schedule`;
* `plan(instruction, scene)` — ask an LLM for a plan: a `Plan` (write it with
  `osdag.files.save.write_plan`).

`simulate` and `execute` validate first and raise `ValidationError` listing every
problem (file, line, task, reason); pass `check=False` to skip that.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from osdag.core.schedule import Schedule
from osdag.errors import PhysicsError, Problem, ValidationError
from osdag.model import Plan, Scene

__all__ = ["load_plan", "load_scene", "validate", "simulate", "execute", "plan"]


def load_plan(path: str | Path, *, allow_outside: bool = False) -> Plan:
    """Read the plan file at `path`, with the scene and the manifests it names.

    The paths it names stay inside its workspace (the folder holding `.git` or
    `osdag.toml` above it, else its own folder) unless `allow_outside`. Raises
    `FileError` listing every problem found (file, line, what is wrong).
    """
    from osdag.files.load import load_plan as _load

    return _load(path, allow_outside=allow_outside)


def load_scene(path: str | Path, *, allow_outside: bool = False) -> Scene:
    """Read a scene file and every robot and skill manifest it names (`FileError`);
    the paths it names stay inside its workspace unless `allow_outside`."""
    from osdag.files.load import load_scene as _load

    return _load(path, allow_outside=allow_outside)


def _plan(p: Plan | str | Path) -> Plan:
    return p if isinstance(p, Plan) else load_plan(p)


def validate(plan: Plan | Scene | str | Path) -> list[Problem]:
    """Every problem that keeps `plan` from running, each naming the file, the line and
    the task; an empty list means the plan is valid.

    A path is checked as `osdag validate` checks it (`osdag.cli.check`): a file that
    cannot be read or does not follow its schema gives its problems too (all of them,
    not the loader's first stage), and a scene file (robots and objects, no tasks) is
    checked as a scene. Only the physics-only checks of `validate --for physics` (the
    scene's geometry, reach by IK) are left out."""
    if isinstance(plan, (str, Path)):
        from osdag.cli.check import check_file

        return check_file(plan)[2]
    if isinstance(plan, Scene):
        from osdag.core.validate import scene_problems

        return list(scene_problems(plan))
    from osdag.core.validate import validate as _validate

    return _validate(plan)


def _checked(plan: Plan | str | Path, check: bool) -> Plan:
    p = _plan(plan)
    if check:
        problems = validate(p)
        if problems:
            raise ValidationError(problems)
    return p


def simulate(plan: Plan | str | Path, policy: Any = "online", *, check: bool = True,
             noise: float = 0.0, seed: int = 0, time_limit: float | None = None) -> Schedule:
    """Dry-run `plan` under `policy` (a name, see `osdag policies`, or a `Policy`).

    `noise` (percent) scales every duration by 1 + Normal(0, noise/100), drawn from
    `seed`; `time_limit` is the seconds the `optimal` policy may search. The schedule
    says who did what when (`tasks`), the `makespan`, whether every task finished
    (`complete`) and the scene's goals that do not hold at the end (`unmet_goals`).
    Raises `ValidationError` (unless `check=False`), `SchedulingError` for an unknown
    policy, `PlanError` for a plan that names what the scene lacks, and `OsdagError`
    for a setting out of the range `osdag simulate` allows (`osdag.run.ranges`: noise
    0 to 1000 %, a whole seed ≥ 0, a time limit of 0.01 s to a day).
    """
    import random

    from osdag.policies.registry import make_policy
    from osdag.run import ranges
    from osdag.run.sim import noisy, simulate as _simulate

    noise, seed = ranges.noise_pct(noise), ranges.seed(seed)  # the CLI's ranges, checked by the same code
    if time_limit is not None:
        time_limit = ranges.time_limit(time_limit)
    p = _checked(plan, check)
    pol = make_policy(policy, time_limit=time_limit)
    perturb = noisy(noise, random.Random(seed)) if noise else None
    return _simulate(p, pol, perturb=perturb)


def execute(plan: Plan | str | Path, policy: Any = "online", *, check: bool = True,
            **options: Any) -> Schedule:
    """Run `plan` in SAPIEN physics under `policy`; `options` are those of
    `osdag.physics.execute.execute` (`seed`, `faults`, `record`, `humans`, …).

    Raises `PhysicsError` when the `sapien` extra is not installed, and what
    `simulate` raises for a bad plan or policy.
    """
    import importlib.util

    from osdag.policies.registry import make_policy

    if "seed" in options:
        from osdag.run.ranges import seed

        options["seed"] = seed(options["seed"])
    p = _checked(plan, check)
    pol = make_policy(policy)
    if importlib.util.find_spec("sapien") is None:
        raise PhysicsError("physics needs the sapien extra: pip install 'osdag[sapien]'")
    from osdag.physics.execute import execute as _execute

    return _execute(p, pol, **options)


def plan(instruction: str, scene: Scene | str | Path, *, backend: str | None = None,
         model: str | None = None, mode: str | None = None, attempts: int | None = None,
         **settings: Any) -> Plan:
    """Ask an LLM for a plan that carries out `instruction` in `scene`.

    `backend` is ollama, openai, llamacpp or replay (defaults and the other `settings`
    — timeout, temperature, seed, replay, record — as `osdag plan`'s options and its
    OSDAG_LLM_* variables), or none: the instruction reader alone, no model (as
    `osdag plan --backend none`). The plan passed validation and a dry run; its
    `provenance` says how it was made. Raises `NeedsAnswer` (its `questions`) when the
    words leave something open, `LLMError` when the model cannot be asked or no answer
    held up within `attempts`.
    """
    from osdag.llm.backends import NO_MODEL, LLMError, make_backend, settings as llm_settings
    from osdag.llm.answerer import Answerer
    from osdag.llm.planner import make_plan

    sc = scene if isinstance(scene, Scene) else load_scene(scene)
    cfg = llm_settings(allow_none=True, backend=backend, model=model, mode=mode, attempts=attempts, **settings)
    if cfg["backend"] == NO_MODEL and cfg["mode"] != "goals":
        raise LLMError("backend none is the instruction reader alone: it plans in goals mode "
                       "(a model writes tasks)")
    res = make_plan(instruction, sc, Answerer.of(make_backend(cfg), mode=cfg["mode"], attempts=cfg["attempts"]))
    if res.plan is None:
        why = "; ".join(res.problems[:3]) or "no answer"
        raise LLMError(f"no valid plan after {len(res.attempts)} attempt(s): {why}")
    return res.plan
