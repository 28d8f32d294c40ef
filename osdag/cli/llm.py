"""`osdag plan` and `osdag eval`: the LLM commands, added to the app by `register(app)`.

    osdag plan "Put each cube into the bowl of the same colour." --scene examples/scenes/task1.yaml -o plans/mine.yaml
    osdag plan "..." --scene S --show-prompt          # print Φ, ask nothing
    osdag plan --from-goal --scene S -o P             # the scene's goal compiled, no model
    osdag eval                                        # the instruction benchmark (test split), controls, the paper's tables

Every failure is one clear message on stderr and a non-zero exit (1: the model could
not be asked or no answer held up; 2: bad usage; 5: the planner needs an answer, each
question on stderr); no plan file is written unless a plan passed every check.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Optional

import typer

from osdag.cli.exits import fail
from osdag.errors import OsdagError, printable




def _mode(mode: Optional[str]) -> Optional[str]:
    if mode is not None and mode not in ("tasks", "goals"):
        raise typer.BadParameter(f"unknown mode {mode!r}; choose tasks or goals")
    return mode


def _method(method: Optional[str]) -> Optional[str]:
    if method is not None and method not in ("read", "ask", "json"):
        raise typer.BadParameter(f"unknown method {method!r}; choose read, ask or json")
    return method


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
        backend: Optional[str] = typer.Option(None, "--backend", "-b", help="ollama, openai, llamacpp or replay [env OSDAG_LLM_BACKEND; default ollama]; none: the instruction reader alone, no model (what the words leave open is asked)."),
        model: Optional[str] = typer.Option(None, "--model", "-m", help="Model name (llamacpp: a GGUF path) [env OSDAG_LLM_MODEL]."),
        mode: Optional[str] = typer.Option(None, "--mode", callback=_mode, help="tasks: the model writes the task list; goals: it says what moves where and OSDAG compiles the tasks [default goals]."),
        method: Optional[str] = typer.Option(None, "--method", callback=_method, help="goals mode: read (the instruction reader; the model answers what the words leave open), ask (the model alone, object by object) or json (the model writes the whole answer) [default read for llamacpp, json for the others]."),
        attempts: Optional[int] = typer.Option(None, "--attempts", min=1, help="Ask again, naming the problems, up to this many times [default 3]."),
        show_prompt: bool = typer.Option(False, "--show-prompt", help="Print the prompt and the answer schema; ask no model."),
        timeout: Optional[float] = typer.Option(None, "--timeout", callback=_positive, help="Seconds per request (more than 0) [default 120]."),
        max_tokens: Optional[int] = typer.Option(None, "--max-tokens", min=1, help="openai: the most tokens an answer may have [env OSDAG_LLM_MAX_TOKENS; default the server's]."),
        temperature: Optional[float] = typer.Option(None, "--temperature", help="Sampling temperature (0: the most likely answer) [default: the backend's]."),
        seed: Optional[int] = typer.Option(None, "--seed", help="Sampling seed, for a repeatable answer where the backend supports one."),
        no_repair: bool = typer.Option(False, "--no-repair", help="tasks mode: do not add implied dependencies."),
        no_grounding: bool = typer.Option(False, "--no-grounding", help="Leave reach and skills out of the prompt and schema (ablation)."),
        flat: bool = typer.Option(False, "--flat", help="tasks mode: ask for a list without dependencies, run in order (ablation)."),
        unconstrained: bool = typer.Option(False, "--unconstrained", help="Do not decode under the answer schema."),
        replay: Optional[Path] = typer.Option(None, "--replay", help="replay backend: the recorded answers (JSONL)."),
        record: Optional[Path] = typer.Option(None, "--record", help="Append every exchange to this JSONL file (for --backend replay later)."),
        verbose: bool = typer.Option(False, "--verbose", "-v", help="Print each attempt's problems."),
        from_goal: bool = typer.Option(False, "--from-goal", help="Compile the scene's `goal:` into a plan; no model, no instruction."),
        allow_outside: bool = typer.Option(False, "--allow-outside", help="Read manifests the scene "
                                           "names outside its workspace."),
        no_input: bool = typer.Option(False, "--no-input", help="Never ask: when a phrase could mean "
                                      "several things or nothing here, print the questions and exit 5 "
                                      "(also when stdin is not a terminal)."),
        as_json: bool = typer.Option(False, "--json", help="When the planner needs an answer, print "
                                     '{"questions": [...]} on stdout (and exit 5).'),
        force: bool = typer.Option(False, "--force", help="Replace the file -o names when it is already there "
                                   "(else it is refused before any model is asked)."),
    ):
        """Ask an LLM for a plan and write it as a plan file with provenance.

        The planner never reads the scene's `goal:` (the judge's key); `--from-goal`
        compiles that goal instead, with no model. A scene's goal that the plan misses
        is a warning: the instruction is what you want now.

        When a phrase could mean several things ("the cube" among four) or nothing in the
        scene ("the shelf"), the planner asks: in a terminal, the question is put to you
        and planning goes on with your answer (kept in the plan's provenance); with
        --no-input or no terminal, the questions go to stderr, nothing is written and the
        exit status is 5."""
        from osdag.files.atomic import inputs_of
        from osdag.files.load import load_scene
        from osdag.llm.backends import NO_MODEL, LLMError, make_backend, settings
        from osdag.llm.answerer import Answerer
        from osdag.llm.planner import make_plan
        from osdag.llm.prompt import build_prompt
        from osdag.llm.schema import answer_schema
        from osdag.files.atomic import one_path_each

        if instruction is not None:  # before any model is asked
            try:
                instruction.encode("utf-8")
            except UnicodeEncodeError as e:
                fail(f"the instruction is not UTF-8 text (a byte 0x{ord(instruction[e.start]) & 0xFF:02x} "
                     f"at character {e.start + 1}): write it in UTF-8; no model was asked", 2)
        if clash := one_path_each([("--output", output), ("--record", record)]):
            fail(clash, 2)
        try:
            cfg = settings(allow_none=True, backend=backend, model=model, mode=mode, attempts=attempts,
                           timeout=timeout, temperature=temperature, seed=seed, max_tokens=max_tokens,
                           replay=str(replay) if replay else None,
                           record=str(record) if record else None)
        except LLMError as e:
            fail(str(e), 2)
        reader_only = cfg["backend"] == NO_MODEL  # no model at all (--backend none)
        if cfg["mode"] not in ("tasks", "goals"):
            fail(f"unknown mode {cfg['mode']!r}; choose tasks or goals", 2)
        if flat and cfg["mode"] != "tasks":
            fail("--flat is for --mode tasks (goals are compiled with dependencies)", 2)
        if no_repair and cfg["mode"] != "tasks":
            fail("--no-repair is for --mode tasks (goals are compiled, nothing to repair)", 2)
        if from_goal and instruction is not None and instruction.strip():
            fail("--from-goal compiles the scene's goal and reads no instruction: give the instruction "
                 "or --from-goal, not both", 2)
        if show_prompt and output is not None:
            fail("--show-prompt asks no model and writes no plan: leave out -o/--output", 2)
        try:
            sc = load_scene(scene, allow_outside=allow_outside)
        except OsdagError as e:
            fail(e)
        if output is not None:  # what writing would refuse, said before any model is asked
            from osdag.files.atomic import check_target

            try:
                there = check_target(output, inputs_of(sc, replay, record))
            except OsdagError as e:
                fail(e)
            if there is not None and not force:  # a plan there may hold the user's edits
                fail("already exists; no model was asked and nothing was written (--force replaces it, "
                     "or choose another path)", file=output)
        if output is not None:  # a plan that reading will refuse without --allow-outside: say so first
            from osdag.files.save import scene_reference

            try:
                scene_reference(output, scene, allow_outside)
            except OsdagError as e:
                for p in e.problems:
                    typer.echo(printable(f"note: {p}"), err=True)
        if from_goal:
            _write(_from_goal(sc, _plan_name(output, sc.name)), scene, output,
                   inputs=inputs_of(sc))
            return
        if instruction is None or not instruction.strip():
            fail("give the instruction (what the robots should do), or --from-goal", 2)
        if show_prompt:
            p = build_prompt(instruction, sc, cfg["mode"], grounded=not no_grounding, flat=flat)
            typer.echo(p.text)
            typer.echo("\n# answer schema")
            typer.echo(json.dumps(answer_schema(sc, cfg["mode"], grounded=not no_grounding, flat=flat), indent=1))
            from osdag.llm.instruction import read
            from osdag.llm.meaning import explain
            from osdag.llm.planner import without_goal

            r = read(instruction, without_goal(sc))
            typer.echo("\n# the instruction as the reader reads it (method read)")
            typer.echo(explain(r.meaning()))
            for q in r.questions:
                if q.user is None:
                    typer.echo(printable(f"# open question for the model: {q.kind} '{q.phrase}' among "
                                         f"{', '.join(q.options)}"))
                else:
                    typer.echo(printable(f"# question for you ({q.user}): {q.for_user().text}"))
            typer.echo(f"\n# about {p.tokens} tokens, sha256 {p.sha256}", err=True)
            return
        name = _plan_name(output, sc.name)

        def show(n, att):
            if verbose or att.problems:
                state = "rejected" if att.problems else "accepted"
                typer.echo(f"attempt {n}: {state} ({att.seconds:.1f} s)", err=True)
                for pr in att.problems[:10]:  # words about the model's answer: escaped
                    typer.echo(printable(f"  - {pr}"), err=True)

        if method is not None and cfg["mode"] == "tasks":
            fail("--method is for --mode goals (tasks mode: the model writes the task list)", 2)
        if reader_only and (cfg["mode"] == "tasks" or method not in (None, "read")):
            fail("--backend none is the instruction reader alone: it plans in goals mode with --method read "
                 "(a model writes tasks and the json/ask answers)", 2)
        from osdag.errors import NeedsAnswer

        answers: dict[str, list[str]] = {}
        try:
            be = make_backend(cfg)
            if method is None:
                method = "read" if be is None or be.name == "llamacpp" else "json"
            answerer = Answerer.of(be, mode=cfg["mode"], method=method, attempts=cfg["attempts"],
                                   repair=not no_repair, grounded=not no_grounding, flat=flat,
                                   constrained=not unconstrained)
            for _round in range(8):
                try:
                    res = make_plan(instruction, sc, answerer, name=name, on_attempt=show,
                                    answers=answers or None)
                    break
                except NeedsAnswer as q:
                    if no_input or as_json or not _stdin_is_terminal():
                        _questions_out(q.questions, as_json)
                    for question in q.questions:
                        answers[question.text] = _ask(question)
            else:
                fail("still unresolved after 8 rounds of answers; nothing written")
        except LLMError as e:
            fail(str(e))
        except OsdagError as e:
            for p in e.problems:
                typer.echo(str(p), err=True)
            raise typer.Exit(1)
        if not res.ok:
            failed = sorted({c for a in res.attempts for c in a.failed_checks})
            fail(f"no valid plan after {len(res.attempts)} attempt(s)"
                 + (f" (instruction checks failed: {', '.join(failed)})" if failed else "")
                 + "; nothing written")
        if sc.goal:  # judged here, after planning: the planner never saw the goal
            from osdag.run.sim import simulate

            unmet = simulate(res.plan, "online").unmet_goals
            if unmet:  # a warning: the instruction is what the user wants now
                typer.echo(printable(f"osdag: warning: the plan follows the instruction; the scene's goal "
                                     f"is not reached ({'; '.join(unmet)}) — planning never reads it; `osdag validate` and "
                                     f"`osdag simulate` judge by that goal unless given --no-goal"),
                           err=True)
        _write(res.plan, scene, output, res.makespan, inputs=inputs_of(sc, replay, record))

    @app.command("eval")
    def eval_cmd(
        bench: Optional[Path] = typer.Option(None, "--bench", help="Folder of benchmark case files [default: benchmarks/instructions of this checkout]."),
        split: str = typer.Option("test", "--split", help="test (the held-out cases, the default), dev (the tuning cases), all (both), reworded (the test cases reworded by benchmarks/reword.py), fresh (held-out cases in other wording styles that nobody tuned on), outside (held-out cases written as strangers write, round 3), or several joined by commas: test,reworded,fresh,outside prints them side by side."),
        planners: str = typer.Option(",".join(("model", "random", "first", "overlap")), "--planners", "-p",
                                     help="Comma-separated arms: model, reader, ask, ask-0shot, json, tasks, random, first, overlap."),
        category: Optional[str] = typer.Option(None, "--category", help="Only these categories (comma-separated)."),
        trials: int = typer.Option(5, "--trials", "-n", min=1, help="Seeds for the random control."),
        model_trials: int = typer.Option(1, "--model-trials", min=1, help="Trials per case for the model arms (seed = trial; 1 when greedy)."),
        backend: Optional[str] = typer.Option(None, "--backend", "-b", help="The model's backend [default llamacpp]."),
        model: Optional[str] = typer.Option(None, "--model", "-m", help="Model name (llamacpp: a GGUF path) [env OSDAG_LLM_MODEL]."),
        temperature: Optional[float] = typer.Option(None, "--temperature", help="[default 0: greedy]"),
        attempts: Optional[int] = typer.Option(None, "--attempts", min=1, help="Attempts per planning, each told the last one's problems [default 3]."),
        timeout: Optional[float] = typer.Option(None, "--timeout", callback=_positive, help="Seconds per request (more than 0)."),
        max_tokens: Optional[int] = typer.Option(None, "--max-tokens", min=1, help="openai: the most tokens an answer may have."),
        replay: Optional[Path] = typer.Option(None, "--replay", help="replay backend: the recorded answers (JSONL)."),
        record: Optional[Path] = typer.Option(None, "--record", help="Append every exchange to this JSONL file (for --backend replay later)."),
        no_paper: bool = typer.Option(False, "--no-paper", help="Leave out the paper's Table 1 and Table 2."),
        verbose: bool = typer.Option(False, "--verbose", "-v", help="Print every case as it is judged."),
        as_json: bool = typer.Option(False, "--json", help="One JSON object with every trial and row."),
        workers: int = typer.Option(1, "--workers", "-w", min=1, max=4096, help="Run the trials of the arms that "
                                    "use no model (reader, random, first, overlap) on this many local processes "
                                    "(the same trials); the model arms run here, on the one model [default 1]."),
    ):
        """Score planners and controls on the instruction benchmark (strict SR, SSE, RT,
        attempts per category), beside the paper's Table 1 and Table 2.

        Each case is a goal-free scene, an instruction and a separate judge; planners
        never see the judge. The model arms need a backend (the embedded llamacpp by
        default); the reader and the controls need none."""
        from osdag.llm.backends import LLMError, make_backend, settings
        from osdag.llm.bench import default_folder, load_splits, parse_splits
        from osdag.llm.evaluate import ARMS, evaluate, paper_tables, rows, side_by_side, split_rows, table
        from osdag.llm.targets import done_rows, done_when

        arms = [a.strip() for a in planners.split(",") if a.strip()]
        bad = [a for a in arms if a not in ARMS]
        if bad:
            fail(f"unknown planner(s) {', '.join(bad)} (known: {', '.join(ARMS)})", 2)
        try:
            splits = parse_splits(split)
        except ValueError as e:
            fail(str(e), 2)
        folder = bench or default_folder()
        try:
            cases = load_splits(folder, splits, categories=category.split(",") if category else None)
        except OsdagError as e:
            for p in e.problems:
                typer.echo(str(p), err=True)
            raise typer.Exit(1)
        if not cases:
            fail(f"no benchmark cases in {folder} (split {split})", 2)
        try:
            cfg = settings(backend=backend or "llamacpp", model=model, attempts=attempts, timeout=timeout,
                           temperature=temperature, max_tokens=max_tokens, replay=str(replay) if replay else None,
                           record=str(record) if record else None)
        except LLMError as e:
            fail(str(e), 2)
        made = {}

        def backend_for(trial: int):
            key = 0 if cfg["backend"] == "replay" or not cfg["temperature"] else trial
            if key not in made:  # one backend (one loaded model) per seed
                made[key] = make_backend(dict(cfg, seed=cfg["seed"] + trial))
            return made[key]

        try:
            trs = evaluate(cases, arms, backend_for, trials=trials, model_trials=model_trials,
                           attempts=cfg["attempts"], workers=workers,
                           progress=(lambda s: typer.echo(s, err=True)) if verbose else None)
        except LLMError as e:
            fail(str(e))
        rws = rows(trs)
        model_name = next((b.model for b in made.values()), None)
        if as_json:
            import dataclasses

            typer.echo(json.dumps({"bench": str(folder), "split": split, "backend": cfg["backend"],
                                   "model": model_name, "rows": [r.as_dict() for r in rws],
                                   "split_rows": [r.as_dict() for r in split_rows(trs)],
                                   "done_when": done_rows(trs),
                                   "trials": [dataclasses.asdict(t) for t in trs]}, indent=1))
            return
        typer.echo(f"{len(cases)} cases ({split}) from {folder}; model arms: {cfg['backend']} "
                   f"{model_name or '(not used)'}, temperature {cfg['temperature']:g}")
        typer.echo(table(rws, per_category=len(splits) == 1))
        typer.echo("")
        typer.echo(side_by_side(trs))
        typer.echo("")
        typer.echo(done_when(trs))
        if not no_paper:
            typer.echo("")
            typer.echo(paper_tables(trs, arm=next((a for a in arms if a in ("model", "json", "ask", "tasks", "reader")), "model")))


def _stdin_is_terminal() -> bool:
    """Whether a person can be asked (stdin is a terminal); tests replace this."""
    try:
        return sys.stdin.isatty()
    except (AttributeError, ValueError):
        return False


def _questions_out(questions, as_json: bool) -> None:
    """The planner's open questions: on stderr (and as JSON on stdout); exit 5."""
    from osdag.cli.exits import QUESTION

    for q in questions:
        typer.echo(printable(f"osdag: question: {q.text}"), err=True)
    if as_json:
        typer.echo(json.dumps({"questions": [q.to_json() for q in questions]}, indent=1))
    typer.echo("osdag: the planner needs an answer; nothing written (run in a terminal to answer, "
               "or reword the instruction)", err=True)
    raise typer.Exit(QUESTION)


def _ask(question) -> list[str]:
    """Put one question to the person at the terminal: ids or numbers, or 'none'."""
    cands = list(question.candidates)
    typer.echo(printable(question.text), err=True)
    for i, c in enumerate(cands, 1):
        typer.echo(printable(f"  {i}. {c}"), err=True)
    by_name = {c.lower(): c for c in cands}
    while True:
        raw = typer.prompt("answer (ids or numbers, comma-separated; 'none' for none of these)"
                           if cands else "answer ('none' to plan without it)", err=True).strip()
        if raw.lower() in ("none", "none of these", "nothing", "-"):
            return []
        if not cands:  # nothing to pick from: only 'none' can be used
            typer.echo(printable(f"  '{raw}' is no answer this question can use: type 'none' to plan without "
                                 f"'{question.phrase}', or press Ctrl-C and say the instruction another way"),
                       err=True)
            continue
        picked, bad = [], []
        for part in [p for p in raw.replace(",", " ").split() if p and p.lower() != "and"]:
            if part.isdigit() and 1 <= int(part) <= len(cands):
                picked.append(cands[int(part) - 1])
            elif part.lower() in by_name:
                picked.append(by_name[part.lower()])
            else:
                bad.append(part)
        if picked and not bad:
            return list(dict.fromkeys(picked))
        typer.echo(printable(f"  not one of the choices ({', '.join(bad) or raw}); the choices are "
                             f"1-{len(cands)}, {', '.join(cands)} or 'none'"), err=True)


def _write(plan, scene: Path, output: Optional[Path], makespan: Optional[float] = None,
           inputs=()) -> None:
    """Print the plan, or write it to `output` (atomically, never over one of `inputs`)."""
    from osdag.files.save import dumps, plan_to_data, printed_scene_reference, write_plan

    if output is None:
        ref, note = printed_scene_reference(scene)
        sys.stdout.write(dumps(plan_to_data(plan, ref)))
        if note:
            typer.echo(note, err=True)
        return
    try:
        write_plan(plan, output, scene_path=scene, inputs=inputs)
    except OsdagError as e:
        for p in e.problems:
            typer.echo(str(p), err=True)
        raise typer.Exit(1)
    prov = plan.provenance
    if prov["backend"] == "from-goal":  # compiled: no one was asked, no attempt made
        typer.echo(printable(f"{output}: {len(plan.tasks)} tasks compiled from the scene's goal (no model asked)"))
        return
    who = "the instruction reader (no model asked)" if prov["backend"] == "none" else \
        f"{prov['backend']} {prov['model']}"
    typer.echo(printable(f"{output}: {len(plan.tasks)} tasks from {who} "
                         f"in {prov['attempts']} attempt(s), {prov['reasoning_seconds']:.1f} s"
                         + (f"; makespan {makespan:.1f} s" if makespan is not None else "")))


def _from_goal(sc, name: str):
    """The plan compiled from the scene's goal (no model), checked like any plan."""
    from datetime import datetime, timezone

    from osdag.core.validate import validate
    from osdag.llm.compile import compile_goal
    from osdag.model import Plan
    from osdag.run.sim import simulate

    where = str(sc.source) if sc.source else sc.name
    if not sc.goal:
        fail(f"{where}: the scene has no goal: to compile, --from-goal needs one", 2)
    c = compile_goal(sc)
    if c.problems:
        fail(f"{where}: the goal cannot be compiled: " + "; ".join(c.problems))
    prov = {"backend": "from-goal", "model": "none", "mode": "goals",
            "created": datetime.now(timezone.utc).replace(microsecond=0).isoformat().replace("+00:00", "Z"),
            "attempts": 0, "reasoning_seconds": 0.0, "repairs": list(c.repairs)}
    plan = Plan(name, sc, tuple(c.tasks), provenance=prov)
    problems = [str(p) for p in validate(plan)]
    if not problems:
        s = simulate(plan, "online")
        problems = [f"task {b['id']} never runs: {b['reason']}" for b in s.blocked]
        problems += [f"the goal is not reached: {u}" for u in s.unmet_goals]
    if problems:
        fail(f"{where}: the plan compiled from the goal does not hold: " + "; ".join(problems))
    return plan


def _plan_name(output: Optional[Path], scene_name: str) -> str:
    import re

    base = output.stem if output is not None else f"{scene_name}-llm"
    s = re.sub(r"[^a-z0-9]+", "-", base.lower()).strip("-")
    return s or "plan"
