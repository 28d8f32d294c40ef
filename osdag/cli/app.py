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
from enum import Enum
from pathlib import Path
from typing import Optional

import typer

from osdag.cli.exits import INTERNAL, INTERRUPTED, SHORT, OsdagGroup, fail, report
from osdag.errors import OsdagError, Problem, ValidationError

#: command → the module whose `register(app)` adds it (with its siblings)
EXTENSIONS = {
    "import": "osdag.cli.sched", "compare": "osdag.cli.sched",
    "plan": "osdag.llm.cli", "eval": "osdag.llm.cli",
    "execute": "osdag.physics.cli", "calibrate": "osdag.physics.cli",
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


app = typer.Typer(
    name="osdag",
    cls=_Group,
    help=(
        "OSDAG — declarative multi-robot workflows.\n\n"
        "A plan file lists robot subtasks and their dependencies; OSDAG checks it, "
        "schedules it online (a free robot starts its next dependency-ready task at once), "
        "and runs it as a dry run or in physics.\n\n"
        "Start with:  osdag simulate plans/task1.yaml"
    ),
    epilog="Exit status: 0 done, 1 problems in the input, 2 usage, 3 a run that ended short "
           "of every task or of the goal, 4 internal error.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def load_valid_plan(path: Path):
    """Load and validate a plan; raises `FileError` / `ValidationError` (exit 1)."""
    from osdag.core.validate import validate
    from osdag.files.load import load_plan

    try:
        plan = load_plan(path)
    except OsdagError as e:  # printed here too, for apps built without OsdagGroup
        fail(e)
    problems = validate(plan)
    if problems:
        fail(ValidationError(problems))
    return plan


def policy_names() -> list[str]:
    from osdag.policies.registry import names

    return names()


def _check_policy(name: str) -> str:
    names = policy_names()
    if name not in names:
        raise typer.BadParameter(f"unknown policy {name!r}; choose one of: {', '.join(names)}")
    return name


@app.command()
def validate(
    plan: Path = typer.Argument(..., help="The plan file (.yaml, .yml or .json)."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing when valid."),
    reach: bool = typer.Option(False, "--reach", help="Also print the reachability matrix R "
                               "(distance from each robot base to each object and handoff point)."),
) -> None:
    """Check a plan: every problem is printed, named by file, line and task.

    Exit status 0 when the plan is valid, 1 otherwise (2: a bad option). Checks the schema, that robots,
    skills, objects and destinations exist and fit, reachability, dependency ids and
    cycles, and rolls the plan forward symbolically to find tasks that can never run.
    """
    p = load_valid_plan(plan)
    if reach:
        typer.echo(_reach_table(p.scene))
    if not quiet:
        n_robots = len({t.robot if isinstance(t.robot, str) else tuple(t.robot) for t in p.tasks})
        typer.echo(f"{plan}: valid — {len(p.tasks)} tasks, {n_robots} robot assignment(s), scene {p.scene.name}")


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
    return "\n".join(lines)


@app.command()
def simulate(
    plan: Path = typer.Argument(..., help="The plan file to dry-run."),
    policy: str = typer.Option(
        "online", "--policy", "-p", callback=_check_policy,
        help="Scheduling policy: online (the paper's Algorithm 1), fixed, sequential, and any "
        "added ones (osdag policies lists them).",
    ),
    as_json: bool = typer.Option(False, "--json", help="Print the FORMATS.md JSON object."),
    gantt: Optional[Path] = typer.Option(None, "--gantt", help="Also write a Gantt chart (.png/.svg)."),
    noise: float = typer.Option(0.0, "--noise", min=0.0, help="Monte Carlo: duration noise, % (σ)."),
    runs: int = typer.Option(0, "--runs", min=0, help="Monte Carlo: number of noisy runs."),
    seed: int = typer.Option(0, "--seed", help="Monte Carlo: random seed."),
    time_limit: Optional[float] = typer.Option(
        None, "--time-limit", min=0.01, help="Seconds the optimal policy may search."
    ),
    skills: Optional[Path] = typer.Option(
        None, "--skills", help="A folder of skill manifests (e.g. from `osdag calibrate`) "
        "that replace the scene's duration models.",
    ),
    ask_humans: bool = typer.Option(
        False, "--ask-humans", help="Show the tasks of `kind: human` robots on the terminal "
        "and ask the person done/failed when each is due.",
    ),
    max_retries: int = typer.Option(1, "--max-retries", min=0, help="With --ask-humans: retries of a failed task."),
) -> None:
    """Dry-run a plan on a discrete-event clock: makespan, schedule, Gantt.

    Durations are each task's `duration`, else its skill's model × the robot's speed.
    Exit status 0 when every task finished and the goal holds, 3 when the run ended
    short of either (the schedule is still printed), 1 for problems in the plan.
    Example:  osdag simulate plans/task4.yaml --policy fixed --gantt task4.png
    """
    from osdag.policies.registry import make_policy
    from osdag.run.sim import simulate as run

    p = load_valid_plan(plan)
    if skills is not None:
        from osdag.files.load import override_skills

        p = override_skills(p, skills)
    hooks = {}
    if ask_humans:
        from osdag.run.human import TerminalHumans

        people = TerminalHumans(p, sys.stdin, sys.stderr if as_json else sys.stdout)
        if not people.humans:
            fail([Problem(str(plan), "--ask-humans: the scene has no robot of kind human")])
        hooks = dict(on_start=people.on_start, outcome=people.outcome, max_retries=max_retries)
    sched = run(p, make_policy(policy, time_limit=time_limit), **hooks)
    if sched.complete:  # how far above the best lower bound (issue: bounds for every plan)
        from osdag.policies.bounds import best_bound, gap

        lb, g = gap(sched.makespan, p, max(best_bound(p), sched.extra.get("lower_bound", 0.0)))
        sched.extra["lower_bound"] = round(lb, 9)
        sched.extra["gap"] = round(g, 6) if g > 1e-9 else 0.0
    dist = None
    if runs > 0:
        dist = _monte_carlo(p, policy, noise, runs, seed, quiet=as_json)
    if gantt is not None:
        _write_gantt([sched], gantt)
    if as_json:
        out = sched.to_json()
        if dist is not None:
            out["monte_carlo"] = {"noise_pct": noise, "seed": seed, **dist.__dict__}
        typer.echo(json.dumps(out, indent=1))
    else:
        _print_schedule(p, sched, dist, noise, seed)
        if gantt is not None:
            typer.echo(f"Gantt chart written to {gantt}")
    if not sched.complete or sched.unmet_goals:
        if not as_json:
            for t in sched.tasks:
                if t.status != "done":
                    typer.echo(f"{plan}: task {t.id}: {t.status}: {t.note}", err=True)
            for b in sched.blocked:
                typer.echo(f"{plan}: task {b['id']}: blocked: {b['reason']}", err=True)
            for u in sched.unmet_goals:
                typer.echo(f"{plan}: goal not reached: {u}", err=True)
        raise typer.Exit(SHORT)


def _monte_carlo(plan, policy, noise, runs, seed, quiet):
    from rich.progress import Progress

    from osdag.run.sim import monte_carlo

    with Progress(transient=True, disable=quiet or not sys.stderr.isatty()) as bar:
        job = bar.add_task(f"{runs} noisy runs", total=runs)
        return monte_carlo(
            plan, policy, noise_pct=noise, runs=runs, seed=seed,
            progress=lambda i: bar.update(job, completed=i),
        )


def _write_gantt(schedules, path: Path) -> None:
    try:
        from osdag.analysis.report import save_gantt

        save_gantt(schedules, path)
    except ImportError:
        fail([Problem(str(path), "writing a Gantt chart needs matplotlib: pip install 'osdag[plot]'")])
    except (ValueError, OSError) as e:
        fail([Problem(str(path), str(e))])


def _print_schedule(plan, sched, dist, noise, seed) -> None:
    from osdag.core.graph import critical_path
    from osdag.analysis.report import summary_rows, terminal_gantt
    from osdag.core.rollforward import roll_forward

    est = {t.id: t.duration for t in sched.tasks}  # what this schedule really took
    if len(est) < len(plan.tasks):  # tasks that never ran: their estimated durations
        est = {**roll_forward(plan).durations, **est}
    crit = critical_path(plan.tasks, est)
    typer.echo(f"{plan.name} — policy {sched.policy}: makespan {sched.makespan:.2f} s")
    typer.echo("")
    typer.echo(terminal_gantt(sched, critical=crit))
    typer.echo("")
    typer.echo(f"{'robot':<12} {'tasks':>5} {'busy':>8} {'idle':>8}")
    for robot, n, busy, idle in summary_rows(sched):
        typer.echo(f"{robot:<12} {n:>5} {busy:>7.2f}s {idle:>7.2f}s")
    cp_len = sum(est[i] for i in crit)
    typer.echo(f"critical path ({cp_len:.2f} s): " + " → ".join(map(str, crit)))
    if "lower_bound" in sched.extra:
        proven = " (proven optimal)" if sched.extra.get("optimal") else ""
        typer.echo(f"lower bound {sched.extra['lower_bound']:.2f} s; makespan is "
                   f"{sched.extra.get('gap', 0.0):.1%} above it{proven}")
    if sched.unmet_goals:
        typer.echo("goal not reached: " + "; ".join(sched.unmet_goals))
    if dist is not None:
        typer.echo(
            f"Monte Carlo, {dist.runs} runs, noise {noise:g}% (seed {seed}): mean {dist.mean:.2f} s, "
            f"p50 {dist.p50:.2f} s, p95 {dist.p95:.2f} s, min {dist.minimum:.2f} s, max {dist.maximum:.2f} s"
            + (f", {dist.incomplete} incomplete" if dist.incomplete else "")
        )


class GraphFormat(str, Enum):
    mermaid = "mermaid"
    dot = "dot"


@app.command()
def graph(
    plan: Path = typer.Argument(..., help="The plan file."),
    fmt: GraphFormat = typer.Option(GraphFormat.mermaid, "--format", "-f", help="mermaid or dot."),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="Write here instead of stdout."),
) -> None:
    """Draw the task graph: one colour per robot, the critical path marked.

    Mermaid pastes into a pull request or an issue (GitHub renders it); DOT goes to
    Graphviz:  osdag graph plans/task5.yaml -f dot | dot -Tsvg > task5.svg
    """
    from osdag.core.graph import critical_path, to_dot, to_mermaid
    from osdag.core.rollforward import roll_forward

    p = load_valid_plan(plan)
    crit = critical_path(p.tasks, roll_forward(p).durations)
    text = (to_mermaid if fmt == GraphFormat.mermaid else to_dot)(p, crit)
    if output is None:
        typer.echo(text)
    else:
        from osdag.files.save import write_text

        write_text(text + "\n", output)
        typer.echo(f"{fmt.value} graph written to {output}")


@app.command()
def bench(
    plans: Path = typer.Option(Path("plans"), "--plans", help="Folder with task*.yaml scenario plans."),
    as_json: bool = typer.Option(False, "--json", help="Print the rows as JSON."),
) -> None:
    """The paper's makespan table: online vs fixed vs sequential on each scenario."""
    from osdag.analysis.bench import bench as run, format_table, scenario_files

    files = scenario_files(plans)
    if not files:
        fail([Problem(str(plans), "no task*.yaml scenario plans in this folder")])
    for f in files:
        load_valid_plan(f)
    rows = run(files)
    if as_json:
        typer.echo(json.dumps([
            {"plan": r.plan, "file": r.file, **r.makespans, "reduction": r.reduction,
             "paper": r.paper} for r in rows], indent=1))
    else:
        typer.echo(format_table(rows))


@app.command()
def policies() -> None:
    """List the scheduling policies and what each does."""
    from osdag.policies.registry import POLICIES, available, needs_hint

    for name in policy_names():
        note = "" if available(name) else f"  [needs: {needs_hint(name)}]"
        typer.echo(f"{name:<14} {POLICIES[name].description}{note}")


def main() -> None:
    """Entry point: run the app; an unexpected error is one line, not a traceback."""
    try:
        app()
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
