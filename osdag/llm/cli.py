"""`osdag plan` and `osdag eval`: the LLM commands, added to the app by `register(app)`.

    osdag plan "Put each cube into the bowl of the same colour." --scene examples/scenes/task1.yaml -o plans/mine.yaml
    osdag plan "..." --scene S --show-prompt          # print Φ, ask nothing
    osdag eval --backend llamacpp --trials 10         # Table 1 over the five scenarios

Every failure is one clear message on stderr and a non-zero exit (1: the model could
not be asked or no answer held up; 2: bad usage); no plan file is written unless a
plan passed every check.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Optional

import typer

from ..errors import OsdagError


def _die(msg: str, code: int = 1) -> None:
    typer.echo(f"osdag: {msg}", err=True)
    raise typer.Exit(code)


def _mode(mode: Optional[str]) -> Optional[str]:
    if mode is not None and mode not in ("tasks", "goals"):
        raise typer.BadParameter(f"unknown mode {mode!r}; choose tasks or goals")
    return mode


def _positive(value: Optional[float]) -> Optional[float]:
    if value is not None and not value > 0:
        raise typer.BadParameter(f"must be more than 0 seconds, not {value:g}")
    return value


def register(app: typer.Typer) -> None:
    """Add `plan` and `eval` to the `osdag` app."""

    @app.command("plan")
    def plan_cmd(
        instruction: Optional[str] = typer.Argument(None, help="What the robots should do, in plain words."),
        scene: Path = typer.Option(..., "--scene", "-s", help="The scene file (robots, objects, state)."),
        output: Optional[Path] = typer.Option(None, "--output", "-o", help="Write the plan here (else print it)."),
        backend: Optional[str] = typer.Option(None, "--backend", "-b", help="ollama, openai, llamacpp or replay [env OSDAG_LLM_BACKEND; default ollama]."),
        model: Optional[str] = typer.Option(None, "--model", "-m", help="Model name (llamacpp: a GGUF path) [env OSDAG_LLM_MODEL]."),
        mode: Optional[str] = typer.Option(None, "--mode", callback=_mode, help="tasks: the model writes the task list; goals: it says what moves where and OSDAG compiles the tasks [default goals]."),
        attempts: Optional[int] = typer.Option(None, "--attempts", min=1, help="Ask again, naming the problems, up to this many times [default 3]."),
        show_prompt: bool = typer.Option(False, "--show-prompt", help="Print the prompt and the answer schema; ask no model."),
        timeout: Optional[float] = typer.Option(None, "--timeout", callback=_positive, help="Seconds per request (more than 0) [default 120]."),
        temperature: Optional[float] = typer.Option(None, "--temperature"),
        seed: Optional[int] = typer.Option(None, "--seed"),
        no_repair: bool = typer.Option(False, "--no-repair", help="tasks mode: do not add implied dependencies."),
        no_grounding: bool = typer.Option(False, "--no-grounding", help="Leave reach and skills out of the prompt and schema (ablation)."),
        flat: bool = typer.Option(False, "--flat", help="tasks mode: ask for a list without dependencies, run in order (ablation)."),
        unconstrained: bool = typer.Option(False, "--unconstrained", help="Do not decode under the answer schema."),
        replay: Optional[Path] = typer.Option(None, "--replay", help="replay backend: the recorded answers (JSONL)."),
        record: Optional[Path] = typer.Option(None, "--record", help="Append every exchange to this JSONL file (for --backend replay later)."),
        verbose: bool = typer.Option(False, "--verbose", "-v", help="Print each attempt's problems."),
        from_goal: bool = typer.Option(False, "--from-goal", help="Compile the scene's `goal:` into a plan; no model, no instruction."),
    ):
        """Ask an LLM for a plan and write it as a plan file with provenance.

        The planner never reads the scene's `goal:` (the judge's key); `--from-goal`
        compiles that goal instead, with no model."""
        from ..load import load_scene
        from .backends import LLMError, make_backend, settings
        from .planner import make_plan
        from .prompt import build_prompt
        from .schema import answer_schema

        try:
            cfg = settings(backend=backend, model=model, mode=mode, attempts=attempts,
                           timeout=timeout, temperature=temperature, seed=seed,
                           replay=str(replay) if replay else None,
                           record=str(record) if record else None)
        except LLMError as e:
            _die(str(e), 2)
        if cfg["mode"] not in ("tasks", "goals"):
            _die(f"unknown mode {cfg['mode']!r}; choose tasks or goals", 2)
        if flat and cfg["mode"] != "tasks":
            _die("--flat is for --mode tasks (goals are compiled with dependencies)", 2)
        try:
            sc = load_scene(scene)
        except OsdagError as e:
            for p in e.problems:
                typer.echo(str(p), err=True)
            raise typer.Exit(1)
        if from_goal:
            _write(_from_goal(sc, instruction, _plan_name(output, sc.name)), scene, output)
            return
        if instruction is None or not instruction.strip():
            _die("give the instruction (what the robots should do), or --from-goal", 2)
        if show_prompt:
            p = build_prompt(instruction, sc, cfg["mode"], grounded=not no_grounding, flat=flat)
            typer.echo(p.text)
            typer.echo("\n# answer schema")
            typer.echo(json.dumps(answer_schema(sc, cfg["mode"], grounded=not no_grounding, flat=flat), indent=1))
            typer.echo(f"\n# about {p.tokens} tokens, sha256 {p.sha256}", err=True)
            return
        name = _plan_name(output, sc.name)

        def show(n, att):
            if verbose or att.problems:
                state = "rejected" if att.problems else "accepted"
                typer.echo(f"attempt {n}: {state} ({att.seconds:.1f} s)", err=True)
                for pr in att.problems[:10]:
                    typer.echo(f"  - {pr}", err=True)

        try:
            be = make_backend(cfg)
            res = make_plan(instruction, sc, be, mode=cfg["mode"], attempts=cfg["attempts"],
                            repair=not no_repair, grounded=not no_grounding, flat=flat,
                            constrained=not unconstrained, name=name, on_attempt=show)
        except LLMError as e:
            _die(str(e))
        except OsdagError as e:
            for p in e.problems:
                typer.echo(str(p), err=True)
            raise typer.Exit(1)
        if not res.ok:
            _die(f"no valid plan after {len(res.attempts)} attempt(s); nothing written")
        _write(res.plan, scene, output, res.makespan)

    @app.command("eval")
    def eval_cmd(
        backend: Optional[str] = typer.Option(None, "--backend", "-b", help="ollama, openai, llamacpp or replay."),
        model: Optional[str] = typer.Option(None, "--model", "-m"),
        trials: int = typer.Option(10, "--trials", "-n", min=1, help="Plannings per scenario and mode."),
        mode: Optional[str] = typer.Option(None, "--mode", callback=_mode, help="Only this mode (default: both)."),
        attempts: Optional[int] = typer.Option(None, "--attempts", min=1),
        temperature: Optional[float] = typer.Option(None, "--temperature", help="[default 0.7 for eval: trials differ by seed]"),
        timeout: Optional[float] = typer.Option(None, "--timeout", callback=_positive, help="Seconds per request (more than 0)."),
        no_grounding: bool = typer.Option(False, "--no-grounding", help="Ablation: no reach/skill grounding."),
        flat: bool = typer.Option(False, "--flat", help="Ablation (tasks mode): no dependencies, run in order."),
        scenes: Path = typer.Option(Path("examples/scenes"), "--scenes", help="Folder of taskN.yaml scenes with goals."),
        plans: Path = typer.Option(Path("plans"), "--plans", help="Folder of taskN.yaml plans (for the instructions)."),
        only: Optional[str] = typer.Option(None, "--only", help="Comma-separated scenario names, e.g. task1,task3."),
        replay: Optional[Path] = typer.Option(None, "--replay"),
        record: Optional[Path] = typer.Option(None, "--record"),
        as_json: bool = typer.Option(False, "--json", help="One JSON object with every row."),
    ):
        """Score LLM planning over the five scenarios: SR, SSE, RT, MS (the paper's Table 1)."""
        from .backends import LLMError, make_backend, settings
        from .evaluate import evaluate, find_scenarios, table

        try:
            cfg = settings(backend=backend, model=model, attempts=attempts, timeout=timeout,
                           temperature=0.7 if temperature is None else temperature,
                           replay=str(replay) if replay else None,
                           record=str(record) if record else None)
        except LLMError as e:
            _die(str(e), 2)
        modes = (mode,) if mode else (("tasks",) if flat else ("goals", "tasks"))
        if flat and "goals" in modes:
            _die("--flat is for --mode tasks", 2)
        if not scenes.is_dir():
            _die(f"no scenes folder {scenes} (use --scenes)", 2)
        try:
            scs = find_scenarios(scenes, plans, only.split(",") if only else None)
        except OsdagError as e:
            for p in e.problems:
                typer.echo(str(p), err=True)
            raise typer.Exit(1)
        if not scs:
            _die(f"no scenario with a goal and an instruction in {scenes} / {plans}", 2)
        shared = {}

        def backend_for(trial: int):
            c = dict(cfg, seed=cfg["seed"] + trial)
            if c["backend"] == "replay":  # one reader for the whole run: answers in order
                if "b" not in shared:
                    shared["b"] = make_backend(c)
                return shared["b"]
            return make_backend(c)

        try:
            rows = evaluate(scs, backend_for, modes=modes, trials=trials, attempts=cfg["attempts"],
                            grounded=not no_grounding, flat=flat,
                            progress=None if as_json else (lambda s: typer.echo(s, err=True)))
        except LLMError as e:
            _die(str(e))
        model = cfg["model"]
        if cfg["backend"] == "llamacpp":  # the file it loads, not a name
            try:
                model = make_backend(cfg).model
            except LLMError:
                pass
        if as_json:
            typer.echo(json.dumps({"backend": cfg["backend"], "model": model,
                                   "trials": trials, "grounded": not no_grounding, "flat": flat,
                                   "rows": [r.as_dict() for r in rows]}, indent=1))
            return
        typer.echo(f"backend {cfg['backend']}, model {model}, {trials} trial(s), "
                   f"{cfg['attempts']} attempt(s) max"
                   + (", no grounding" if no_grounding else "") + (", flat" if flat else ""))
        typer.echo(table(rows))


def _write(plan, scene: Path, output: Optional[Path], makespan: Optional[float] = None) -> None:
    from ..save import dumps, plan_to_data, write_plan

    if output is None:
        sys.stdout.write(dumps(plan_to_data(plan, str(Path(scene)))))
        return
    try:
        write_plan(plan, output, scene_path=scene)
    except OSError as e:
        _die(f"cannot write {output}: {e.strerror}")
    prov = plan.provenance
    typer.echo(f"{output}: {len(plan.tasks)} tasks from {prov['backend']} {prov['model']} "
               f"in {prov['attempts']} attempt(s), {prov['reasoning_seconds']:.1f} s"
               + (f"; makespan {makespan:.1f} s" if makespan is not None else ""))


def _from_goal(sc, instruction: Optional[str], name: str):
    """The plan compiled from the scene's goal (no model), checked like any plan."""
    from datetime import datetime, timezone

    from ..model import Plan
    from ..sim import simulate
    from ..validate import validate
    from .compile import compile_goal

    where = str(sc.source) if sc.source else sc.name
    if not sc.goal:
        _die(f"{where}: the scene has no goal: to compile, --from-goal needs one", 2)
    c = compile_goal(sc)
    if c.problems:
        _die(f"{where}: the goal cannot be compiled: " + "; ".join(c.problems))
    prov = {"backend": "from-goal", "model": "none", "mode": "goals",
            "created": datetime.now(timezone.utc).replace(microsecond=0).isoformat().replace("+00:00", "Z"),
            "attempts": 0, "reasoning_seconds": 0.0, "repairs": list(c.repairs)}
    plan = Plan(name, sc, tuple(c.tasks), instruction=instruction, provenance=prov)
    problems = [str(p) for p in validate(plan)]
    if not problems:
        s = simulate(plan, "online")
        problems = [f"task {b['id']} never runs: {b['reason']}" for b in s.blocked]
        problems += [f"the goal is not reached: {u}" for u in s.unmet_goals]
    if problems:
        _die(f"{where}: the plan compiled from the goal does not hold: " + "; ".join(problems))
    return plan


def _plan_name(output: Optional[Path], scene_name: str) -> str:
    import re

    base = output.stem if output is not None else f"{scene_name}-llm"
    s = re.sub(r"[^a-z0-9]+", "-", base.lower()).strip("-")
    return s or "plan"
