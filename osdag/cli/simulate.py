"""`osdag simulate`: the dry run on the SimPy clock, and what it prints and writes.

Options are checked here (usage errors, exit 2), the plan loaded and validated
(`osdag.cli.app.load_valid_plan`, exit 1), the run made by `osdag.run.sim`, its lower
bound and gap attached by `osdag.policies.bounds.attach_gap`, and the report printed
(the terminal Gantt and tables of `osdag.analysis.report`) or the `--json` object;
a run that ends short exits 3. Registered on the app by `register(app)`.
"""

import sys
from pathlib import Path
from typing import Optional

import typer

from osdag.cli import exits
from osdag.cli.app import (
    SERVE_DEFAULT,
    allow_outside_option,
    check_policy,
    finite_option,
    load_valid_plan,
    picture_path,
    serve_address,
    usage_error,
    write_output,
)
from osdag.cli.exits import fail
from osdag.errors import OsdagError, Problem, printable
from osdag.files.limits import MAX_RUNS, MAX_TIME_LIMIT

__all__ = ["simulate", "register", "critical_path_ids"]


def _durations_choice(value: Optional[str]) -> Optional[str]:
    """`--durations`: kinematic, manifest or calibrated."""
    if value is None:
        return None
    from osdag.cli.durations import check_choice

    return check_choice(value)


def in_range(check: str, flag: str):
    """An option callback from a check of `osdag.run.ranges` (the one the Python API runs):
    its refusal is a usage error (exit 2)."""
    def callback(value):
        if value is None:
            return value
        from osdag.run import ranges

        try:
            return getattr(ranges, check)(value, flag)
        except OsdagError as e:
            raise typer.BadParameter(e.problems[0].message.removeprefix(flag + " ")) from None
    return callback


def simulate(
    plan: Path = typer.Argument(..., help="The plan file to dry-run."),
    policy: str = typer.Option(
        "online", "--policy", "-p", callback=check_policy,
        help="Scheduling policy: online (the paper's Algorithm 1), fixed, sequential, and any "
        "added ones (osdag policies lists them).",
    ),
    as_json: bool = typer.Option(False, "--json", help="Print the schedule as one JSON object (its keys: docs/formats.md) instead of the chart."),
    gantt: Optional[Path] = typer.Option(None, "--gantt", callback=picture_path,
                                         help="Also draw the Gantt chart to this .png, .svg or .pdf."),
    trace: Optional[Path] = typer.Option(None, "--trace", help="Also write the schedule as Chrome-trace / "
                                         "Perfetto JSON (open it in ui.perfetto.dev or about://tracing)."),
    csv_out: Optional[Path] = typer.Option(None, "--csv", help="Also write the schedule as CSV, one row per task."),
    noise: Optional[str] = typer.Option(None, "--noise",
                                        help="Monte Carlo (with --runs): duration noise σ, in % of each duration; "
                                        "or 'calibrated': each skill's σ as physics showed it (`duration.noise_pct`, "
                                        "from `osdag calibrate`; use with --skills DIR)."),
    runs: Optional[int] = typer.Option(None, "--runs", min=1, max=MAX_RUNS,
                                       help=f"Monte Carlo: number of noisy runs (needs --noise or --faults; at "
                                       f"most {MAX_RUNS:,}). Its mean and percentiles are over the runs that "
                                       "finished every task; those that did not (a pick failed for good) are "
                                       "counted and warned of."),
    faults: Optional[float] = finite_option(
        None, "--faults", 0.0, 1.0,
        "Monte Carlo (with --runs): the probability that a pick attempt fails and is tried again, "
        "as `osdag execute --faults P` injects in physics (a failed attempt takes 1.17× its duration, "
        "as measured there; retries: --max-retries, default 3).",
    ),
    seed: Optional[int] = typer.Option(None, "--seed", callback=in_range("seed", "--seed"),
                                       help="Monte Carlo (with --runs): random seed [default 0]."),
    workers: Optional[int] = typer.Option(None, "--workers", "-w", min=1, max=4096,
                                          help="Monte Carlo (with --runs): share the runs among this many local "
                                          "processes (the sweep engine's pool); the same draws, so the same "
                                          "numbers as one process [default 1]."),
    histogram: Optional[Path] = typer.Option(None, "--histogram", callback=picture_path,
                                             help="Monte Carlo (with --runs): draw the makespan histogram "
                                             "to this .png, .svg or .pdf."),
    time_limit: Optional[float] = typer.Option(
        None, "--time-limit", callback=in_range("time_limit", "--time-limit"),
        help=f"With --policy optimal: seconds CP-SAT may search [default 10; at most {MAX_TIME_LIMIT:g}]."
    ),
    skills: Optional[Path] = typer.Option(
        None, "--skills", help="A folder of skill manifests (e.g. from `osdag calibrate`) "
        "that replace the scene's skills of the same names (their duration models, preconditions "
        "and effects); the plan is checked again with them.",
    ),
    ask_humans: bool = typer.Option(
        False, "--ask-humans", help="Show the tasks of `kind: human` robots on the terminal "
        "and ask the person done/failed when each is due.",
    ),
    max_retries: Optional[int] = typer.Option(None, "--max-retries", min=0, max=1000,
                                              help="With --ask-humans: retries of a failed task [default 1]; "
                                              "with --faults: [default 3, as osdag execute]."),
    serve: Optional[str] = typer.Option(
        None, "--serve", metavar="[HOST:PORT]", callback=serve_address, help="Show the run live in the browser at "
        f"HOST:PORT (default {SERVE_DEFAULT}; :0 picks a free port), paced at real time × "
        "--speed; people (kind: human) answer on their worker pages instead of the terminal. "
        "Off loopback every request needs the token printed at start.",
    ),
    speed: Optional[float] = finite_option(
        None, "--speed", 0.001, 1e6, "With --serve: simulated seconds per wall second (default 1).",
    ),
    durations: Optional[str] = typer.Option(
        None, "--durations", callback=_durations_choice, metavar="kinematic|manifest|calibrated",
        help="What times each task: kinematic (the motions `osdag execute` would run — grasps, IK, "
        "paths, phases — timed without physics; cached), manifest (the skill manifests' models), "
        "calibrated (the models in --skills DIR). Default: manifest (the formula of docs/formats.md), "
        "calibrated with --skills; OSDAG_DURATIONS=kinematic makes kinematic the default where it "
        "can time the plan. The output says which timed the run.",
    ),
    no_goal: bool = typer.Option(False, "--no-goal", help="Exit 0 when every task finished even if the "
                                 "scene's goal does not hold (a plan made for another instruction than "
                                 "the scene's goal); the unmet goal is still printed, as a note."),
    allow_outside: bool = allow_outside_option(),
) -> None:
    """Dry-run a plan on a discrete-event clock: makespan, schedule, Gantt.

    Durations are each task's `duration`, else its skill's model × the robot's speed
    (`--durations manifest`, the default), or the motion the executor would run
    (`--durations kinematic`, with the physics extra).
    Exit 0 when every task finished and the scene's goal holds (--no-goal: goal not judged),
    3 when the run ends short.

    \b
    Examples:  osdag simulate plans/task4.yaml --policy fixed --gantt task4.png
               osdag simulate plans/task5.yaml --noise 10 --runs 500 --histogram mc.png
               osdag simulate plans/task5.yaml --durations kinematic   # the executor's motions, no physics
               osdag simulate plans/task5.yaml --durations kinematic --noise calibrated --runs 500
               osdag simulate plans/task1.yaml --skills cal/skills --noise calibrated --faults 0.2 --runs 500
               osdag simulate plans/task5.yaml --trace task5.trace.json --csv task5.csv
               osdag simulate plans/human-robot.yaml --serve --speed 2   # live, in the browser
    """
    if noise is not None and runs is None:
        usage_error("--noise does nothing without --runs N (the number of noisy runs)")
    if runs is not None and noise is None and not faults:
        usage_error("--runs needs --noise PCT (or --faults P above 0): without either every run is the same "
                    "dry run")
    for name, value in (("--seed", seed), ("--histogram", histogram), ("--faults", faults), ("--workers", workers)):
        if value is not None and runs is None:
            usage_error(f"{name} belongs to a Monte Carlo run: add "
                        + ("--runs N" if name == "--faults" else "--noise PCT (or --faults P) --runs N"))
    if max_retries is not None and not ask_humans and serve is None and not faults:
        usage_error("--max-retries applies to --ask-humans, --serve or --faults P above 0 only (otherwise a "
                    "dry run's tasks do not fail)")
    if speed is not None and serve is None:
        usage_error("--speed paces a live run: use it with --serve")
    if serve is not None and runs is not None:
        usage_error("--serve shows one run: leave out --runs")
    if time_limit is not None and policy != "optimal":
        usage_error(f"--time-limit applies to --policy optimal only (this run uses {policy})")
    from osdag.files.atomic import one_path_each

    if clash := one_path_each([("--gantt", gantt), ("--histogram", histogram), ("--trace", trace),
                               ("--csv", csv_out)]):
        usage_error(clash)

    from osdag.policies.registry import make_policy
    from osdag.run.sim import FAULT_RETRIES, simulate as run

    noise_v = _noise(noise) if noise is not None else (0.0 if faults is not None else None)
    p = load_valid_plan(plan, allow_outside)
    if skills is not None:
        from osdag.files.load import override_skills

        p = override_skills(p, skills)
        from osdag.core.validate import validate

        if problems := validate(p):  # the plan again, with the skills it will run with
            from osdag.cli.check import with_columns

            fail(with_columns(problems, plan))
    hooks = {}
    if ask_humans:
        from osdag.run.human import TerminalHumans

        people = TerminalHumans(p, sys.stdin, sys.stderr if as_json else sys.stdout)
        if not people.humans:
            fail([Problem(str(plan), "--ask-humans: the scene has no robot of kind human")], exits.USAGE)
        hooks = dict(on_start=people.on_start, outcome=people.outcome,
                     max_retries=1 if max_retries is None else max_retries)
    from osdag.cli.durations import resolve

    model, timed, note = resolve(p, durations, skills, policy,
                                 {} if time_limit is None else {"time_limit": time_limit})
    live = _open_live(p, serve, "dry run", policy, speed or 1.0) if serve is not None else None
    if live is not None:
        hooks = dict(feed=live.feed, realtime=speed or 1.0,
                     max_retries=1 if max_retries is None else max_retries)
        if live.people is not None:  # the worker pages replace the terminal prompt
            people = live.people
            hooks.update(on_start=people.on_start, outcome=people.outcome)
    try:
        pol = make_policy(policy, **({} if time_limit is None else {"time_limit": time_limit}))
        sched = run(p, pol, durations=timed, **hooks)
        sched.extra["durations"] = model
        if note:
            sched.extra["durations_note"] = note
    except BaseException as e:
        if live is not None:
            live.close()
        if isinstance(e, OsdagError):
            fail(e)
        raise
    try:
        _report(p, plan, sched, live, as_json=as_json, gantt=gantt, histogram=histogram, trace=trace,
                csv_out=csv_out, policy=policy, noise=noise_v, runs=runs, seed=seed or 0,
                faults=None if faults is None else (faults, FAULT_RETRIES if max_retries is None else max_retries),
                durations=timed, workers=workers or 1, no_goal=no_goal)
    finally:
        if live is not None:
            live.close()


def critical_path_ids(p, sched) -> list[int]:
    """The ids of the critical path of a run's schedule (`simulate` and `execute`
    report it)."""
    from osdag.analysis.report import schedule_critical_path

    return [t.id for t in schedule_critical_path(sched, {t.id: t.dependencies for t in p.tasks})]


def _report(p, plan, sched, live, *, as_json, gantt, histogram, trace, csv_out, policy, noise, runs,
            seed, faults=None, durations=None, workers=1, no_goal=False) -> None:
    """What `simulate` prints after the run (and shows on the live page), then its exit."""
    from osdag.files.atomic import inputs_of
    from osdag.files.save import json_text

    bounds_of = p  # the bounds and the longest chain: the plan at the durations that timed the run
    if durations is not None:  # (each task's own, as measured)
        import dataclasses

        bounds_of = dataclasses.replace(p, tasks=tuple(
            dataclasses.replace(t, duration=durations.seconds[t.id]) if t.duration is None
            and t.id in durations.seconds else t for t in p.tasks))
    inst = None
    if sched.complete or not as_json:
        from osdag.policies.bounds import bound_instance

        inst = bound_instance(bounds_of)  # worked out once, for the gap and the chain
    if sched.complete:  # how far above the best lower bound (issue: bounds for every plan)
        from osdag.policies.bounds import attach_gap

        # a policy's own bound (optimal's) was proven under the manifests' durations
        attach_gap(sched, bounds_of, inst, policy_bound=durations is None)
    crit = critical_path_ids(p, sched)
    inputs = inputs_of(p)  # no output may be written over one of these
    dist = None
    if runs is not None:
        try:
            dist = _monte_carlo(p, policy, noise, runs, seed, quiet=as_json, faults=faults, durations=durations,
                                workers=workers)
        except OsdagError as e:
            fail(e)
        if dist.incomplete:  # not the plan's fault: the draws failed a task for good
            typer.echo(f"warning: {dist.incomplete} of {dist.runs} Monte Carlo runs did not finish (a task "
                       "failed for good after its retries); the statistics are over "
                       + ("the rest: the lucky ones" if dist.incomplete < dist.runs else
                          "all runs, when each stopped: none finished"), err=True)
    written = []
    if gantt is not None:
        _write_picture(lambda: _save_gantt(p, sched, crit, gantt, inputs), gantt)
        written.append(f"Gantt chart written to {gantt}")
    if histogram is not None:
        from osdag.analysis.report import save_histogram

        _write_picture(lambda: save_histogram(
            dist.finished_makespans(), histogram, dry_run=sched.makespan,
            title=f"{p.name} — {sched.policy}: makespan over {_runs_label(dist)}, noise {_noise_label(noise)}"
                  + _faults_label(faults) + f" (seed {seed})",
            inputs=inputs),
            histogram)
        written.append(f"makespan histogram written to {histogram}")
    if trace is not None or csv_out is not None:
        from osdag.analysis.export import chrome_trace, schedule_csv

        if trace is not None:
            write_output(json_text(chrome_trace(sched, p, crit)) + "\n", trace, inputs)
            written.append(f"trace written to {trace} (open it in ui.perfetto.dev)")
        if csv_out is not None:
            write_output(schedule_csv(sched, p, crit), csv_out, inputs)
            written.append(f"CSV written to {csv_out}")
    out = sched.to_json() if as_json or live is not None else {}  # (the text report does without it)
    out["critical_path"] = crit
    if dist is not None:
        out["monte_carlo"] = {"noise_pct": noise, "seed": seed, **dist.summary()}
        if faults is not None:
            out["monte_carlo"].update(faults=faults[0], max_retries=faults[1])
    if live is not None:
        live.finish(out)
    if as_json:
        typer.echo(json_text(out))  # stdout is this object alone (strict JSON): no other line
    else:
        _print_schedule(p, sched, crit, dist, noise, seed, faults,
                        chain=_chain_line(bounds_of, inst, pooled_timed=durations is not None
                                          and any(t.is_pooled for t in p.tasks)))
        for w in written:
            typer.echo(printable(w))
    short = not sched.complete or (bool(sched.unmet_goals) and not no_goal)
    if not short and sched.unmet_goals and not as_json:
        typer.echo(printable(f"{plan}: note: the scene's goal is not reached (not judged: --no-goal): "
                             + "; ".join(sched.unmet_goals)), err=True)
    if short and not as_json:  # with --json the object says it: complete, blocked, unmet_goals
        for t in sched.tasks:
            if t.status != "done":
                typer.echo(printable(f"{plan}: task {t.id}: {t.status}: {t.note}"), err=True)
        for b in sched.blocked:
            typer.echo(printable(f"{plan}: task {b['id']}: blocked: {b['reason']}"), err=True)
        if sched.unmet_goals:
            typer.echo(printable(f"{plan}: goal not reached: " + "; ".join(sched.unmet_goals)), err=True)
    if live is not None:
        live.linger()
    if short:
        raise typer.Exit(exits.SHORT)


def _noise(text: str) -> float | str:
    """`--noise`: a σ in % (0 to MAX_NOISE_PCT), or `calibrated` (`osdag.run.ranges`, as the API)."""
    from osdag.run.ranges import noise_pct

    try:
        return noise_pct(text, "--noise", calibrated=True)
    except OsdagError as e:
        usage_error(e.problems[0].message)


def _noise_label(noise: float | str) -> str:
    return f"{noise:g}%" if isinstance(noise, float) else "calibrated per skill"


def _faults_label(faults: tuple[float, int] | None) -> str:
    """', pick faults P (R retries)' for a Monte Carlo run with --faults, else ''."""
    if faults is None:
        return ""
    return f", pick faults {faults[0]:g} ({faults[1]} {'retry' if faults[1] == 1 else 'retries'})"


def _runs_label(dist) -> str:
    """'N runs', or what the statistics are over when some runs did not finish."""
    if not dist.incomplete:
        return f"{dist.runs} runs"
    done = dist.runs - dist.incomplete
    return (f"the {done} of {dist.runs} runs that finished" if done
            else f"{dist.runs} runs (none finished: when each stopped)")


def _open_live(plan, address: str, mode: str, policy: str, speed: float | None):
    """Start the live view (`osdag.live`) of a run of `plan`, or exit with why not."""
    from osdag.live.session import open_live

    try:
        return open_live(plan, address, mode=mode, policy=policy, speed=speed)
    except OsdagError as e:
        fail(e)


def _monte_carlo(plan, policy, noise, runs, seed, quiet, faults=None, durations=None, workers=1):
    from rich.progress import Progress

    from osdag.run.sim import monte_carlo

    with Progress(transient=True, disable=quiet or not sys.stderr.isatty()) as bar:
        job = bar.add_task(f"{runs} noisy runs", total=runs)
        return monte_carlo(
            plan, policy, noise_pct=noise, runs=runs, seed=seed,
            progress=lambda i: bar.update(job, completed=i), durations=durations, workers=workers,
            **({} if faults is None else {"faults": faults[0], "max_retries": faults[1]}),
        )


def _save_gantt(plan, sched, crit, path: Path, inputs=()):
    from osdag.analysis.report import TaskLabels, save_gantt

    return save_gantt([sched], path, labels=TaskLabels(plan.by_id),
                      critical=[crit], robots=list(plan.scene.robot_ids), inputs=inputs)


def _write_picture(draw, path: Path) -> None:
    """Run `draw()`; a missing matplotlib or an unwritable path is one clear line."""
    try:
        draw()
    except ImportError:
        fail([Problem(str(path), "drawing a picture needs matplotlib: pip install 'osdag[plot]'")])
    except ValueError as e:
        fail([Problem(str(path), str(e))])
    except OSError as e:
        fail([Problem(str(path), f"cannot write: {e.strerror or e}")])


def _chain(ids: list[int], most: int = 40) -> str:
    """A chain of task ids for people: all of it, or its ends and how many lie between."""
    if len(ids) <= most:
        return " → ".join(map(str, ids))
    head, tail = ids[:most - 10], ids[-10:]
    return (" → ".join(map(str, head)) + f" → … {len(ids) - len(head) - len(tail)} more … → "
            + " → ".join(map(str, tail)) + f" ({len(ids)} tasks; --json has them all)")


def _chain_line(plan, inst, *, pooled_timed: bool = False) -> str:
    """The longest dependency chain of the plan, every task at its fastest robot (the
    critical-path bound: the same whichever policy ran, never above the lower bound)."""
    from osdag.policies.bounds import longest_chain

    ids, secs = longest_chain(plan, inst)
    what = ("a lower bound at the durations this run measured, pooled tasks on the robots it chose"
            if pooled_timed else "a lower bound on any schedule")
    return f"longest dependency chain ({secs:.2f} s, {what}): " + _chain(ids)


def _print_schedule(plan, sched, crit, dist, noise, seed, faults=None, chain=None) -> None:
    from osdag.files.bulk import gc_paused

    with gc_paused():  # (a table of 100,000 tasks: see osdag.files.bulk)
        _print_tables(plan, sched, crit, dist, noise, seed, faults, chain)


def _print_tables(plan, sched, crit, dist, noise, seed, faults=None, chain=None) -> None:
    from osdag.analysis.report import TaskLabels, one_line, summary_rows, terminal_gantt

    robots = list(plan.scene.robot_ids)
    typer.echo(printable(f"{plan.name} — policy {sched.policy}: makespan {sched.makespan:.2f} s"))
    if "durations" in sched.extra:
        from osdag.cli.durations import WHAT

        model = sched.extra["durations"]
        note = sched.extra.get("durations_note")
        typer.echo(printable(f"durations: {model} ({WHAT.get(model, model)})" + (f"; {note}" if note else "")))
    typer.echo("")
    typer.echo(terminal_gantt(sched, critical=crit, labels=TaskLabels(plan.by_id),
                              robots=robots))
    typer.echo("")
    typer.echo(f"{'robot':<12} {'tasks':>5} {'busy':>8} {'idle':>8}")
    for robot, n, busy, idle in summary_rows(sched, robots):
        typer.echo(f"{one_line(robot):<12} {n:>5} {busy:>7.2f}s {idle:>7.2f}s")
    done = {t.id: t for t in sched.tasks if t.status == "done"}
    on_path = sum(done[i].duration for i in crit if i in done)
    typer.echo(f"critical path of this schedule ({on_path:.2f} s, drawn = above; each task starts as the "
               "one before it ends): " + _chain(crit))
    if chain:
        typer.echo(printable(chain))
    if "lower_bound" in sched.extra:
        proven = " (proven optimal)" if sched.extra.get("optimal") else ""
        typer.echo(f"lower bound {sched.extra['lower_bound']:.2f} s; makespan is "
                   f"{sched.extra.get('gap', 0.0):.1%} above it{proven}")
    if sched.unmet_goals:
        typer.echo("goal not reached: " + "; ".join(sched.unmet_goals))
    if dist is not None:
        typer.echo(
            f"Monte Carlo, {dist.runs} runs, noise {_noise_label(noise)}{_faults_label(faults)} (seed {seed}): "
            f"mean {dist.mean:.2f} s, "
            f"p50 {dist.p50:.2f} s, p95 {dist.p95:.2f} s, minimum {dist.minimum:.2f} s, "
            f"maximum {dist.maximum:.2f} s"
            + (f" over {_runs_label(dist)}, {dist.incomplete} incomplete" if dist.incomplete else "")
            + (f", {dist.faulted} failed pick attempts ({dist.faulted / dist.runs:.2f} per run)"
               if faults is not None else "")
        )


def register(app: typer.Typer) -> None:
    """Add `simulate` to the main app."""
    app.command("simulate")(simulate)
