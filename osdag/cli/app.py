"""The `osdag` command line: parse, call, print. No logic of its own lives here.

Human-readable output goes to stdout (tables, Gantt charts); problems go to stderr as
`file:line: task N: what is wrong`, with a non-zero exit and no traceback. `--json`
prints the machine-readable object of FORMATS.md instead.

Exit status (`osdag.cli.exits`, one path for every command): 0 done; 1 problems in the
input (each printed); 2 usage (an unknown option, a bad value); 3 a run that ended
short — a task failed or stayed blocked, or the goal does not hold; 4 an internal error;
130 interrupted.

Other parts of OSDAG add their commands through a `register(app)` function in their own
module (`EXTENSIONS`); such a module is imported only when one of its commands runs
or `--help` lists them, so `osdag simulate` loads none of them.
"""

from __future__ import annotations

import importlib
import json
import os
import sys
from pathlib import Path
from typing import Optional

import typer

from osdag.cli import exits
from osdag.cli.exits import INTERNAL, INTERRUPTED, OsdagGroup, fail, report
from osdag.errors import OsdagError, Problem, printable
from osdag.files.limits import MAX_NOISE_PCT, MAX_RUNS, MAX_TIME_LIMIT

#: command → the module whose `register(app)` adds it (with its siblings)
EXTENSIONS = {
    "import": "osdag.cli.sched", "compare": "osdag.cli.sched",
    "plan": "osdag.cli.llm", "eval": "osdag.cli.llm",
    "execute": "osdag.cli.physics", "calibrate": "osdag.cli.physics",
}


class _Group(OsdagGroup):
    """The app's commands, and those of `EXTENSIONS`, built when first asked for."""

    def list_commands(self, ctx) -> list[str]:
        return list(dict.fromkeys([*super().list_commands(ctx), *EXTENSIONS]))

    def get_command(self, ctx, name: str):
        cmd = super().get_command(ctx, name)
        if cmd is None and name in EXTENSIONS:
            for n, c in _extension_commands(EXTENSIONS[name]).items():
                self.commands.setdefault(n, c)
            cmd = super().get_command(ctx, name)
        return cmd


def _extension_commands(module: str) -> dict:
    """The click commands `module.register` adds to an app (none when the part is
    not installed)."""
    try:
        m = importlib.import_module(module)
    except ModuleNotFoundError as e:
        if e.name != module and not module.startswith(str(e.name)):
            raise
        return {}
    part = typer.Typer(rich_markup_mode=None, pretty_exceptions_enable=False, add_completion=False)
    m.register(part)
    return dict(typer.main.get_command(part).commands)


#: where `--serve` alone puts the live view (osdag.live.session.DEFAULT_ADDRESS)
SERVE_DEFAULT = "127.0.0.1:8765"

app = typer.Typer(
    name="osdag",
    cls=_Group,
    help=(
        "OSDAG — declarative multi-robot workflows.\n\n"
        "A plan file lists robot subtasks and their dependencies; OSDAG checks it, "
        "schedules it online (a free robot starts its next dependency-ready task at once), "
        "and runs it as a dry run or in physics.\n\n"
        "\b\nStart with:\n"
        "  osdag examples my-cell           # plans, scenes, robots, skills to edit\n"
        "  cd my-cell\n"
        "  osdag simulate plans/task1.yaml  # the schedule, as a Gantt chart\n"
        "  osdag validate plans/task3.yaml  # every problem, by file, line and task\n"
        "  osdag bench                      # the paper's makespan table\n\n"
        "Every file kind, the --json outputs, the policies and the exit codes: formats.md "
        "in that folder. Exit codes: 0 done, 1 a problem with the input or the run "
        "(printed on stderr), 2 a usage error or an internal error, 130 interrupted."
    ),
    epilog=exits.EPILOG,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import PackageNotFoundError, version

        from osdag import __version__

        try:
            v = version("osdag")
        except PackageNotFoundError:  # a source tree on sys.path, not installed
            v = __version__
        typer.echo(f"osdag {v}")
        raise typer.Exit()


@app.callback()
def _main(
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                 help="Print the version and exit."),
) -> None:
    pass


ALLOW_OUTSIDE_HELP = ("Read files the plan names outside its workspace (the folder holding .git "
                      "or osdag.toml above the plan, else the folder above the plan's).")


def allow_outside_option():
    return typer.Option(False, "--allow-outside", help=ALLOW_OUTSIDE_HELP)


def finite_option(default, flag: str, lo: float, hi: float, help: str):
    """A float option that must be a finite number in [lo, hi] (click lets nan and inf by)."""
    import math

    def check(value):
        if value is not None and not (math.isfinite(value) and lo <= value <= hi):
            raise typer.BadParameter(f"must be a finite number from {lo:g} to {hi:g}, not {value}")
        return value

    return typer.Option(default, flag, callback=check, help=help)


def write_output(text: str | bytes, path: Path, inputs=()) -> None:
    """Write an output file safely (atomic, mode kept, never over an input), or fail."""
    from osdag.files.atomic import write_file

    try:
        write_file(path, text, inputs=inputs)
    except OsdagError as e:
        fail(e)


def load_valid_plan(path: Path, allow_outside: bool = False):
    """Load and validate a plan; raises `FileError` / `ValidationError` (exit 1)."""
    from osdag.core.validate import validate
    from osdag.files.load import load_plan

    try:
        plan = load_plan(path, allow_outside=allow_outside)
    except OsdagError as e:  # the loader stops at the first stage that fails: say everything
        from osdag.cli.check import check_plan

        fail(check_plan(path, goal=False, allow_outside=allow_outside)[1] or e.problems)
    problems = validate(plan)
    if problems:
        from osdag.cli.check import with_columns

        fail(with_columns(problems, path))
    return plan


def policy_names() -> list[str]:
    from osdag.policies.registry import names

    return names()


def check_policy(name):
    """Option callback: a known policy name (or a list of them), else a usage error (exit 2)."""
    if name is None:
        return name
    names = policy_names()
    for n in [name] if isinstance(name, str) else name:
        if n not in names:
            raise typer.BadParameter(f"unknown policy {n!r}; choose one of: {', '.join(names)}")
    return name


_check_policy = check_policy


def usage_error(message: str) -> None:
    """Options that conflict or would do nothing: a usage error, exit 2."""
    raise exits.UsageError(message)


def picture_path(value: Optional[Path]) -> Optional[Path]:
    """Option callback: a picture is written as .png, .svg or .pdf."""
    from osdag.analysis.report import PICTURE_SUFFIXES

    if value is not None and value.suffix.lower() not in PICTURE_SUFFIXES:
        got = f"'{value.suffix}'" if value.suffix else "no extension"
        raise typer.BadParameter(f"{value}: pictures are written as .png, .svg or .pdf (this name has {got})")
    return value


VALIDATE_FORMATS = ("text", "json", "github", "sarif")


def _one_of(what: str, choices: tuple[str, ...]):
    """An option callback: the value must be one of `choices` (a usage error names them)."""
    def check(value: str) -> str:
        if value not in choices:
            raise typer.BadParameter(f"unknown {what} {value!r}; choose one of: {', '.join(choices)}")
        return value

    return check


_validate_format = _one_of("format", VALIDATE_FORMATS)


@app.command()
def validate(
    files: list[Path] = typer.Argument(..., help="Plan or scene files (.yaml, .yml or .json); a file "
                                       "with robots/objects and no tasks is checked as a scene."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing when valid."),
    reach: bool = typer.Option(False, "--reach", help="Also print the reachability matrix R "
                               "(distance from each robot base to each object and handoff point)."),
    fmt: str = typer.Option("text", "--format", "-f", callback=_validate_format,
                            help="text (problems on stderr), json, github (workflow annotations) "
                            "or sarif (code scanning), the last three on stdout."),
    as_json: bool = typer.Option(False, "--json", help="The same as --format json."),
    allow_outside: bool = allow_outside_option(),
) -> None:
    """Check plans or scenes: every problem at once, in file order, with a fix hint.

    Each problem names the file, line and column, the task, what is wrong and how to
    fix it:  plans/p.yaml:12:12: task 7: unknown robot 'arm_x' …; did you mean arm_b?
    Checks YAML and the schema, that robots, skills, objects and destinations exist and
    fit, reachability, dependency ids and cycles, handoffs (a declared point, the right
    receiver), and rolls the plan forward symbolically to find tasks that can never
    run and a goal the plan never reaches. Exit status 0 when every file is valid, 1
    otherwise.

    \b
    In CI:  osdag validate plans/*.yaml --format github
            osdag validate plans/*.yaml --format sarif > osdag.sarif
    """
    from osdag.cli.check import check_file

    if as_json:
        if fmt not in ("text", "json"):
            usage_error(f"--json and --format {fmt} ask for two outputs: give one")
        fmt = "json"
    if reach and fmt != "text":
        usage_error("--reach prints a table for people: leave out --format/--json")
    results = []
    for f in files:
        kind, obj, problems = check_file(f, allow_outside=allow_outside)
        how = None
        if obj is not None and not problems:  # the physical checks: geometry, reach by IK
            more, how = _physical_checks(kind, obj)
            if more:
                obj, problems = None, more
        results.append((f, kind, obj, problems, how))
    every = [p for _, _, _, ps, _ in results for p in ps]
    if fmt == "json":
        typer.echo(json.dumps({"valid": not every, "files": [
            {"file": str(f), "kind": k, "valid": not ps} for f, k, _, ps, _ in results],
            "problems": [p.to_json() for p in every]}, indent=1))
    elif fmt == "github":
        for p in every:
            typer.echo(_github_annotation(p))
    elif fmt == "sarif":
        typer.echo(json.dumps(_sarif(every), indent=1))
    else:
        for p in every:
            typer.echo(str(p), err=True)
        for f, kind, obj, problems, how in results:
            if problems or obj is None:
                continue
            if quiet:
                continue
            if kind == "scene":
                typer.echo(printable(f"{f}: valid scene — {len(obj.robots)} robots, {len(obj.objects)} objects, "
                                     f"{len(obj.handoffs)} handoff point(s), {len(obj.goal)} goal(s)"))
            else:
                n_robots = len({t.robot if isinstance(t.robot, str) else tuple(t.robot) for t in obj.tasks})
                typer.echo(printable(f"{f}: valid — {len(obj.tasks)} tasks, {n_robots} robot assignment(s), "
                                     f"scene {obj.scene.name}"))
                typer.echo(f"  checks: schema, references, dependencies, roll-forward, handoffs, goal, scene "
                           f"geometry (no overlaps, nothing in a drawer's travel); reach {how}")
            if reach:
                typer.echo(_reach_table(obj if kind == "scene" else obj.scene))
    if every:
        if fmt == "text" and len(every) > 1:
            typer.echo(f"{len(every)} problems", err=True)
        raise typer.Exit(exits.INPUT)


def _github_annotation(p: Problem) -> str:
    """A GitHub Actions workflow command: the problem shows on the line in the diff."""
    def prop(v) -> str:
        return str(v).replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A").replace(
            ":", "%3A").replace(",", "%2C")

    def data(v) -> str:
        return str(v).replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")

    props = [f"file={prop(_relative(p.file))}"] if p.file else []
    if p.line is not None:
        props.append(f"line={p.line}")
        if p.column is not None:
            props.append(f"col={p.column}")
    props.append(f"title={prop('osdag ' + (p.code or 'problem'))}")
    task = f"task {p.task}: " if p.task is not None else ""
    hint = f"; {p.hint}" if p.hint else ""
    return f"::error {','.join(props)}::{data(task + p.message + hint)}"


def _relative(file: str) -> str:
    """A path as CI tools want it: relative to the working folder when inside it."""
    try:
        return Path(file).resolve().relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return Path(file).as_posix()


def _sarif(problems: list[Problem]) -> dict:
    """SARIF 2.1.0 (GitHub code scanning and other tools read it)."""
    from osdag import __version__ as version

    rules = sorted({p.code or "problem" for p in problems})
    results = []
    for p in problems:
        task = f"task {p.task}: " if p.task is not None else ""
        r: dict = {"ruleId": p.code or "problem", "level": "error",
                   "message": {"text": task + p.message + (f"; {p.hint}" if p.hint else "")}}
        if p.file:
            loc: dict = {"artifactLocation": {"uri": _relative(p.file)}}
            if p.line is not None:
                loc["region"] = {"startLine": p.line, **({"startColumn": p.column} if p.column else {})}
            r["locations"] = [{"physicalLocation": loc}]
        results.append(r)
    return {"$schema": "https://json.schemastore.org/sarif-2.1.0.json", "version": "2.1.0",
            "runs": [{"tool": {"driver": {"name": "osdag", "version": version,
                                          "informationUri": "https://osdag.dev",
                                          "rules": [{"id": r} for r in rules]}},
                      "results": results}]}


def _physical_checks(kind: str, obj) -> tuple[list[Problem], str]:
    """The checks of a valid file that need shapes or kinematics: the scene's geometry
    (pure Python: overlaps, objects in a drawer's travel) and, for a plan where the
    physics extra is installed, reach by the arms' IK for every grasp and set-down.
    The problems, and which reach check ran, in words."""
    from osdag.physics.footprint import scene_check

    scene = obj if kind == "scene" else obj.scene
    problems = list(scene_check(scene))
    if problems or kind == "scene":
        return problems, "by radius"
    try:
        import pybullet_data  # noqa: F401
        import sapien  # noqa: F401
    except ImportError:
        return [], "by radius only (the IK check needs the physics extra: pip install 'osdag[sapien]')"
    from osdag.physics.reach import reach_problems

    try:
        return list(reach_problems(obj)), "by IK for every grasp and set-down the plan asks for (physics extra)"
    except OsdagError as e:  # a robot model that cannot be loaded
        return list(e.problems), "by IK (a robot model could not be loaded)"


def _reach_table(scene) -> str:
    """R as text: one row per object or handoff point, one column per robot."""
    from osdag.core.world import reach_matrix

    R = reach_matrix(scene)
    robots = list(scene.robot_ids)
    targets = list(dict.fromkeys(t for _, t in R))
    w = max(len(t) for t in targets)
    lines = [f"{'':<{w}}  " + "  ".join(f"{r:>10}" for r in robots)]
    for t in targets:
        cells = []
        for r in robots:
            if (r, t) in R:
                d, ok = R[(r, t)]
                cells.append(f"{d:>7.2f} m{'✓' if ok else '✗'}")
            else:
                cells.append(f"{'':>10}")
        lines.append(f"{t:<{w}}  " + "  ".join(cells))
    return printable("\n".join(lines))


def _durations_choice(value: Optional[str]) -> Optional[str]:
    """`--durations`: kinematic, manifest or calibrated."""
    from osdag.cli.durations import check_choice

    return check_choice(value)


@app.command()
def simulate(
    plan: Path = typer.Argument(..., help="The plan file to dry-run."),
    policy: str = typer.Option(
        "online", "--policy", "-p", callback=check_policy,
        help="Scheduling policy: online (the paper's Algorithm 1), fixed, sequential, and any "
        "added ones (osdag policies lists them).",
    ),
    as_json: bool = typer.Option(False, "--json", help="Print the FORMATS.md JSON object instead of the chart."),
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
    seed: Optional[int] = typer.Option(None, "--seed", help="Monte Carlo (with --runs): random seed [default 0]."),
    histogram: Optional[Path] = typer.Option(None, "--histogram", callback=picture_path,
                                             help="Monte Carlo (with --runs): draw the makespan histogram "
                                             "to this .png, .svg or .pdf."),
    time_limit: Optional[float] = finite_option(
        None, "--time-limit", 0.01, MAX_TIME_LIMIT,
        f"With --policy optimal: seconds CP-SAT may search [default 10; at most {MAX_TIME_LIMIT:g}]."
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
        None, "--serve", metavar="[HOST:PORT]", help="Show the run live in the browser at "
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
        "calibrated (the models in --skills DIR). Default: calibrated with --skills, else kinematic "
        "where every task is a physics skill and the physics extra is installed, else manifest. "
        "The output says which timed the run.",
    ),
    allow_outside: bool = allow_outside_option(),
) -> None:
    """Dry-run a plan on a discrete-event clock: makespan, schedule, Gantt.

    Durations are each task's `duration`, else the motion the executor would run
    (`--durations kinematic`, where the physics extra is installed) or its skill's model ×
    the robot's speed (`--durations manifest`).
    Exit 0 when every task finished and the scene's goal holds, 3 when the run ends short.

    \b
    Examples:  osdag simulate plans/task4.yaml --policy fixed --gantt task4.png
               osdag simulate plans/task5.yaml --noise 10 --runs 500 --histogram mc.png
               osdag simulate plans/task5.yaml --noise calibrated --runs 500   # kinematic: physics' own spread
               osdag simulate plans/task5.yaml --durations manifest   # the skill manifests' times
               osdag simulate plans/task1.yaml --skills cal/skills --noise calibrated --faults 0.2 --runs 500
               osdag simulate plans/task5.yaml --trace task5.trace.json --csv task5.csv
               osdag simulate plans/human-robot.yaml --serve --speed 2   # live, in the browser
    """
    if noise is not None and runs is None:
        usage_error("--noise does nothing without --runs N (the number of noisy runs)")
    if runs is not None and noise is None and not faults:
        usage_error("--runs needs --noise PCT (or --faults P above 0): without either every run is the same "
                    "dry run")
    for name, value in (("--seed", seed), ("--histogram", histogram), ("--faults", faults)):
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
                durations=timed)
    finally:
        if live is not None:
            live.close()


def critical_path_ids(p, sched) -> list[int]:
    """The ids of the critical path of a run's schedule (`simulate` and `execute`
    report it)."""
    from osdag.analysis.report import schedule_critical_path

    return [t.id for t in schedule_critical_path(sched, {t.id: t.dependencies for t in p.tasks})]


def _report(p, plan, sched, live, *, as_json, gantt, histogram, trace, csv_out, policy, noise, runs,
            seed, faults=None, durations=None) -> None:
    """What `simulate` prints after the run (and shows on the live page), then its exit."""
    from osdag.files.atomic import inputs_of
    from osdag.files.save import json_text

    if sched.complete:  # how far above the best lower bound (issue: bounds for every plan)
        from osdag.policies.bounds import best_bound, gap

        if durations is None:
            lb, g = gap(sched.makespan, p, max(best_bound(p), sched.extra.get("lower_bound", 0.0)))
        else:  # the bound under the durations that timed the run (each task's own, as measured)
            import dataclasses

            timed_plan = dataclasses.replace(p, tasks=tuple(
                dataclasses.replace(t, duration=durations.seconds[t.id]) if t.duration is None
                and t.id in durations.seconds else t for t in p.tasks))
            lb, g = gap(sched.makespan, timed_plan, best_bound(timed_plan))
        sched.extra["lower_bound"] = round(lb, 9)
        sched.extra["gap"] = round(g, 6) if g > 1e-9 else 0.0
    crit = critical_path_ids(p, sched)
    inputs = inputs_of(p)  # no output may be written over one of these
    dist = None
    if runs is not None:
        try:
            dist = _monte_carlo(p, policy, noise, runs, seed, quiet=as_json, faults=faults, durations=durations)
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
    out = sched.to_json()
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
        _print_schedule(p, sched, crit, dist, noise, seed, faults)
        for w in written:
            typer.echo(w)
    short = not sched.complete or bool(sched.unmet_goals)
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
    """`--noise`: a σ in % (0 to MAX_NOISE_PCT), or `calibrated`."""
    from osdag.run.sim import CALIBRATED

    if text.strip().lower() == CALIBRATED:
        return CALIBRATED
    try:
        v = float(text)
    except ValueError:
        v = -1.0
    if not 0.0 <= v <= MAX_NOISE_PCT:  # nan and inf fail this too
        finite = " finite" if v != v or v in (float("inf"), float("-inf")) else ""
        usage_error(f"--noise must be a{finite} percentage from 0 to {MAX_NOISE_PCT:g} or 'calibrated', "
                    f"not {text!r}")
    return v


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


def optional_value(argv: list[str], option: str, default: str) -> list[str]:
    """`--serve` alone (not followed by an address) means `--serve=DEFAULT`.

    >>> optional_value(["simulate", "p.yaml", "--serve"], "--serve", "127.0.0.1:8765")
    ['simulate', 'p.yaml', '--serve=127.0.0.1:8765']
    >>> optional_value(["simulate", "--serve", ":0", "p.yaml"], "--serve", "x")
    ['simulate', '--serve', ':0', 'p.yaml']
    """
    import re

    address = re.compile(r"^(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]*)(:\d+)?$")
    out = list(argv)
    for i, a in enumerate(out):
        if a == "--":
            break
        if a != option:
            continue
        nxt = out[i + 1] if i + 1 < len(out) else None
        is_address = nxt is not None and bool(address.match(nxt)) and (
            ":" in nxt or nxt.isdigit() or nxt == "localhost" or nxt.count(".") == 3)
        if not is_address:
            out[i] = f"{option}={default}"
    return out


def _monte_carlo(plan, policy, noise, runs, seed, quiet, faults=None, durations=None):
    from rich.progress import Progress

    from osdag.run.sim import monte_carlo

    with Progress(transient=True, disable=quiet or not sys.stderr.isatty()) as bar:
        job = bar.add_task(f"{runs} noisy runs", total=runs)
        return monte_carlo(
            plan, policy, noise_pct=noise, runs=runs, seed=seed,
            progress=lambda i: bar.update(job, completed=i), durations=durations,
            **({} if faults is None else {"faults": faults[0], "max_retries": faults[1]}),
        )


def _save_gantt(plan, sched, crit, path: Path, inputs=()):
    from osdag.analysis.report import save_gantt

    return save_gantt([sched], path, labels={t.id: t.label() for t in plan.tasks},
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


def _print_schedule(plan, sched, crit, dist, noise, seed, faults=None) -> None:
    from osdag.core.graph import critical_path
    from osdag.analysis.report import one_line, summary_rows, terminal_gantt
    from osdag.core.rollforward import roll_forward

    robots = list(plan.scene.robot_ids)
    typer.echo(f"{plan.name} — policy {sched.policy}: makespan {sched.makespan:.2f} s")
    if "durations" in sched.extra:
        from osdag.cli.durations import WHAT

        model = sched.extra["durations"]
        note = sched.extra.get("durations_note")
        typer.echo(printable(f"durations: {model} ({WHAT.get(model, model)})" + (f"; {note}" if note else "")))
    typer.echo("")
    typer.echo(terminal_gantt(sched, critical=crit, labels={t.id: t.label() for t in plan.tasks},
                              robots=robots))
    typer.echo("")
    typer.echo(f"{'robot':<12} {'tasks':>5} {'busy':>8} {'idle':>8}")
    for robot, n, busy, idle in summary_rows(sched, robots):
        typer.echo(f"{one_line(robot):<12} {n:>5} {busy:>7.2f}s {idle:>7.2f}s")
    done = {t.id: t for t in sched.tasks if t.status == "done"}
    on_path = sum(done[i].duration for i in crit if i in done)
    typer.echo(f"critical path of this schedule ({on_path:.2f} s, drawn = above; each task starts as the "
               "one before it ends): " + _chain(crit))
    est = {t.id: t.duration for t in sched.tasks}  # what this schedule really took
    if len(est) < len(plan.tasks):  # tasks that never ran: their estimated durations
        est = {**roll_forward(plan).durations, **est}
    if len(est) >= len(plan.by_id):
        chain = critical_path(plan.tasks, est)
        typer.echo(f"longest dependency chain ({sum(est[i] for i in chain):.2f} s, a lower bound on any "
                   "schedule): " + _chain(chain))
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


GRAPH_FORMATS = ("mermaid", "dot")


def _graph_format(value: str) -> str:
    if value not in GRAPH_FORMATS:
        hint = " (for a picture: osdag graph PLAN -f dot | dot -Tpng > plan.png)" if value in (
            "png", "svg", "pdf", "jpg") else ""
        raise typer.BadParameter(f"unknown format {value!r}; choose mermaid or dot{hint}")
    return value


@app.command()
def graph(
    plan: Path = typer.Argument(..., help="The plan file."),
    fmt: str = typer.Option("mermaid", "--format", "-f", callback=_graph_format,
                            help="mermaid (pastes into a GitHub issue or pull request) or dot (Graphviz)."),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="Write here instead of stdout "
                                          "(atomically; never over the plan or a file it names)."),
    allow_outside: bool = allow_outside_option(),
) -> None:
    """Draw the task graph: one colour per robot, the longest dependency chain thick.

    Mermaid pastes into a pull request or an issue (GitHub renders it); DOT goes to
    Graphviz:  osdag graph plans/task5.yaml -f dot | dot -Tsvg > task5.svg

    An invalid plan is drawn too, with the tasks that have problems and the wrong
    dependency edges (cycles, missing tasks) in dashed red; its problems go to stderr
    and the exit status is 1.
    """
    from osdag.core.graph import bad_edges, critical_path, mark_invalid, to_dot, to_mermaid
    from osdag.core.validate import roll_forward, validate as check
    from osdag.files.load import load_plan

    from osdag.cli.check import check_plan, with_columns

    try:
        p = load_plan(plan, allow_outside=allow_outside)
    except OsdagError as e:  # nothing to draw: say every problem
        fail(check_plan(plan, goal=False, allow_outside=allow_outside)[1] or e.problems)

    problems = with_columns(check(p), plan)
    if problems:
        crit: list[int] = []
    else:
        crit = critical_path(p.tasks, roll_forward(p).durations)
    text = (to_mermaid if fmt == "mermaid" else to_dot)(p, crit)
    if problems:
        ids = {t.id for t in p.tasks}
        missing = {d for t in p.tasks for d in t.dependencies if d not in ids}
        text = mark_invalid(text, fmt, {q.task for q in problems if q.task is not None},
                            bad_edges(p.tasks), missing)
    if output is None:
        typer.echo(text)
    else:
        from osdag.files.atomic import inputs_of

        write_output(text + "\n", output, inputs_of(p))
        typer.echo(printable(f"{fmt} graph written to {output}"), err=bool(problems))
    if problems:
        fail(problems)


@app.command()
def bench(
    plans: Optional[Path] = typer.Option(
        None, "--plans", help="Folder with task*.yaml scenario plans [default: ./plans when it "
        "has them, else the five scenarios OSDAG ships]."),
    as_json: bool = typer.Option(False, "--json", help="Print the rows as JSON."),
    allow_outside: bool = allow_outside_option(),
) -> None:
    """The paper's makespan table: online vs fixed vs sequential on each scenario."""
    from osdag.analysis.bench import bench as run, format_table, scenario_files
    from osdag.files.save import json_text

    if plans is None:
        from osdag.shipped import shipped

        plans = Path("plans") if scenario_files("plans") else shipped("plans")
    files = scenario_files(plans)
    if not files:
        fail([Problem(str(plans), "no task*.yaml scenario plans in this folder")])
    loaded = [load_valid_plan(f, allow_outside) for f in files]
    rows = run(files, plans=loaded)
    if as_json:
        typer.echo(json_text([
            {"plan": r.plan, "file": r.file, **r.makespans, "reduction": r.reduction,
             "paper": r.paper} for r in rows]))
    else:
        typer.echo(format_table(rows))


@app.command()
def examples(
    folder: Path = typer.Argument(..., help="Where to write them (made when missing)."),
    force: bool = typer.Option(False, "--force", help="Overwrite files that are already there."),
) -> None:
    """Write the shipped scenarios into FOLDER, ready to edit and run.

    plans/ (the paper's five tasks and a human–robot one), examples/scenes/, robots/,
    skills/ and formats.md (the reference of every file kind), with the relative paths
    between them intact. Nothing is overwritten without --force.
    Example:  osdag examples my-cell && cd my-cell && osdag simulate plans/task5.yaml
    """
    from osdag.shipped import copy_examples

    try:
        written = copy_examples(folder, force=force)
    except FileExistsError as e:
        there = e.args[0]
        more = f" (and {len(there) - 1} more)" if len(there) > 1 else ""
        fail([Problem(there[0], f"already exists{more}; nothing was written (--force overwrites)")])
    except OSError as e:
        fail([Problem(str(folder), f"cannot write: {e.strerror or e}")])
    typer.echo(f"wrote {len(written)} files into {folder}/: plans/, examples/scenes/, robots/, "
               f"skills/, formats.md")
    typer.echo(f"next:  cd {folder} && osdag simulate plans/task1.yaml")


@app.command()
def policies() -> None:
    """List the scheduling policies and what each does."""
    from osdag.policies.registry import POLICIES, available, needs_hint

    for name in policy_names():
        note = "" if available(name) else f"  [needs: {needs_hint(name)}]"
        typer.echo(f"{name:<14} {POLICIES[name].description}{note}")


SCHEMA_KINDS = ("plan", "scene", "robot", "skill")


_schema_kind = _one_of("kind", SCHEMA_KINDS)


@app.command()
def schema(
    kind: str = typer.Argument(..., callback=_schema_kind, help="plan, scene, robot or skill."),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="Write the schema here instead of stdout."),
) -> None:
    """Print the JSON Schema (draft 2020-12) of a kind of file, for editors and CI.

    An editor with the YAML language server (VS Code's YAML extension, neovim, …)
    checks and completes a file whose first line names its schema, as the shipped
    files do:   # yaml-language-server: $schema=../schemas/plan.schema.json
    Example:    osdag schema plan -o plan.schema.json
    """
    from osdag.files.load import schema as load_schema

    text = json.dumps(load_schema(kind), indent=2, ensure_ascii=False) + "\n"
    if output is None:
        typer.echo(text, nl=False)
    else:
        write_output(text, output)
        typer.echo(f"{kind} schema written to {output}")




def main() -> None:
    """Entry point: run the app; an unexpected error is one line, not a traceback."""
    try:
        app(args=optional_value(sys.argv[1:], "--serve", SERVE_DEFAULT))
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        sys.exit(INTERRUPTED)
    except OsdagError as e:  # raised outside a command (the group handles the rest)
        report(e)
        sys.exit(1)
    except Exception as e:  # noqa: BLE001 — the last line of defence for users
        if os.environ.get("OSDAG_DEBUG"):
            raise
        typer.echo(f"osdag: internal error: {type(e).__name__}: {e} "
                   "(set OSDAG_DEBUG=1 for the traceback, and please report it)", err=True)
        sys.exit(INTERNAL)
