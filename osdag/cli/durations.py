"""`osdag simulate --durations`: which model times a dry run.

* `kinematic` — each task timed by the motion the executor would run
  (`osdag.physics.kinematic`: the same grasps, IK, paths and phases as `osdag execute`,
  no physics stepping; cached, so repeated and Monte Carlo runs cost one). Asked for
  with `--durations kinematic`, or made the default with `OSDAG_DURATIONS=kinematic`
  (then a plan it cannot time — skills with no motion in physics, a person, no sapien —
  falls back to the manifests, and the output says why).
* `manifest` — the skill manifests' duration models: the formula of the file and CLI
  contract (a task's `duration`, else `(base + per_metre × distance) × speed`), which
  scripts outside the project rely on, so it is the default; it never imports sapien.
* `calibrated` — the models in `--skills DIR` (what `osdag calibrate` wrote); the default
  with `--skills`.

The run lies in this layer because `run/` may not import `physics/`: the CLI asks
physics for the durations and hands them to the dry run (`run.sim.Timed`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

CHOICES = ("kinematic", "manifest", "calibrated")
#: the environment variable that sets the default model
ENV = "OSDAG_DURATIONS"
#: what each model is, in the text output
WHAT = {
    "kinematic": "the motions the executor would run, timed without physics",
    "manifest": "the skill manifests' duration models",
    "calibrated": "the skill manifests of --skills DIR: fitted in physics by `osdag calibrate`, or written by hand",
}


def check_choice(value: str | None) -> str | None:
    """typer callback: one of `CHOICES`, case-insensitive."""
    if value is None:
        return None
    v = value.strip().lower()
    if v not in CHOICES:
        import typer

        raise typer.BadParameter(f"choose kinematic, manifest or calibrated, not {value!r}")
    return v


def resolve(plan, choice: str | None, skills: Path | None, policy: str, settings: dict[str, Any] | None = None):
    """(model, durations, note): the model that times the run, the `run.sim.Timed` for
    `simulate` (None for the manifests'), and, where `kinematic` was passed over by
    default, why. A usage error (exit 2) when the model asked for cannot time this plan."""
    import os

    from osdag.cli.app import usage_error

    preferred = None  # a default asked for by OSDAG_DURATIONS: falls back where it cannot time the plan
    env_note = None
    if choice is None and os.environ.get(ENV):
        env = os.environ[ENV].strip().lower()
        if env not in CHOICES:
            usage_error(f"{ENV}={os.environ[ENV]!r}: choose kinematic, manifest or calibrated")
        if env == "kinematic":
            preferred = env
        elif env == "calibrated" and skills is None:
            env_note = f"{ENV}=calibrated needs --skills DIR (the fitted models): the manifests timed the run"
        elif skills is None:  # with --skills, the models given time the run (calibrated)
            choice = env
    if choice == "manifest" and skills is not None:
        usage_error("--durations manifest times the run by the skill manifests, and --skills DIR replaces "
                    "them: leave out --skills, or use --durations calibrated")
    if choice == "calibrated" and skills is None:
        usage_error("--durations calibrated times the run by the models in --skills DIR (what "
                    "`osdag calibrate` wrote): add --skills DIR, or choose kinematic or manifest")
    if choice in ("manifest", "calibrated"):
        return choice, None, None
    if choice is None and skills is not None:
        return "calibrated", None, None
    if choice is None and preferred is None:  # the contract's formula
        return "manifest", None, env_note
    from osdag.physics.kinematic import why_not

    why = why_not(plan)
    if why is not None:
        if choice == "kinematic":
            usage_error(f"--durations kinematic cannot time {plan.source or plan.name}: {why}")
        return "manifest", None, f"not kinematic: {why}"
    import sys

    from osdag.errors import OsdagError
    from osdag.physics.kinematic import is_cached, kinematic_durations
    from osdag.policies.registry import make_policy

    key = policy + "".join(f";{k}={v}" for k, v in sorted((settings or {}).items()))
    if sys.stderr.isatty() and not is_cached(plan, key):
        print(f"timing {len(plan.tasks)} tasks by the motions the executor would run (kinematic; "
              "cached for the next run) …", file=sys.stderr, flush=True)
    try:
        return "kinematic", kinematic_durations(plan, make_policy(policy, **(settings or {})), key=key), None
    except OsdagError as e:
        if choice == "kinematic":
            raise
        return "manifest", None, f"not kinematic: {e}"
