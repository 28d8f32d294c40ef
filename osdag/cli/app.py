"""The `osdag` command line: parse, call, print. No logic of its own lives here.

Human-readable output goes to stdout (tables, Gantt charts); problems go to stderr as
`file:line: task N: what is wrong`, with a non-zero exit and no traceback. `--json`
prints the machine-readable object of FORMATS.md instead.

Other parts of OSDAG add their commands through a `register(app)` function in their own
module (see `_EXTENSIONS`), so heavy dependencies are imported only by the command
that needs them.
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

from osdag.errors import OsdagError, Problem

app = typer.Typer(
    name="osdag",
    help=(
        "OSDAG — declarative multi-robot workflows.\n\n"
        "A plan file lists robot subtasks and their dependencies; OSDAG checks it, "
        "schedules it online (a free robot starts its next dependency-ready task at once), "
        "and runs it as a dry run or in physics.\n\n"
        "Start with:  osdag simulate plans/task1.yaml"
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def fail(problems: list[Problem] | OsdagError, code: int = 1) -> None:
    """Print problems to stderr, one per line, and exit non-zero."""
    if isinstance(problems, OsdagError):
        problems = problems.problems
    for p in problems:
        typer.echo(str(p), err=True)
    raise typer.Exit(code)


def load_valid_plan(path: Path):
    """Load and validate a plan, or print every problem and exit 1."""
    from osdag.files.load import load_plan
    from osdag.core.validate import validate

    try:
        plan = load_plan(path)
    except OsdagError as e:
        fail(e)
    problems = validate(plan)
    if problems:
        fail(problems)
    return plan


def policy_names() -> list[str]:
    from osdag.core.dispatch import POLICIES

    return sorted(POLICIES)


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

    Exit status 0 when the plan is valid, 1 otherwise. Checks the schema, that robots,
    skills, objects and destinations exist and fit, reachability, dependency ids and
    cycles, and rolls the plan forward symbolically to find tasks that can never run.
    """
    p = load_valid_plan(plan)
    from osdag.physics.footprint import scene_check

    problems = scene_check(p.scene)  # pure geometry: runs without the physics extra
    if problems:
        fail(problems)
    how = _ik_reach(p)
    if reach:
        typer.echo(_reach_table(p.scene))
    if not quiet:
        n_robots = len({t.robot if isinstance(t.robot, str) else tuple(t.robot) for t in p.tasks})
        typer.echo(f"{plan}: valid — {len(p.tasks)} tasks, {n_robots} robot assignment(s), scene {p.scene.name}")
        typer.echo(f"checks: schema, references, dependencies, roll-forward, scene geometry (no overlaps, "
                   f"nothing in a drawer's travel); reach {how}")


def _ik_reach(p) -> str:
    """Reach by the arms' kinematics where the physics extra is installed (exit 1 on a
    problem); which check ran, in words."""
    try:
        import sapien  # noqa: F401
        import pybullet_data  # noqa: F401
    except ImportError:
        return "by radius only (the IK check needs the physics extra: pip install 'osdag[sapien]')"
    from osdag.physics.reach import reach_problems

    try:
        problems = reach_problems(p)
    except OsdagError as e:  # a robot model that cannot be loaded
        fail(e)
    if problems:
        fail(problems)
    return "by IK for every grasp and set-down the plan asks for (physics extra)"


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
    noise: str = typer.Option("0", "--noise", help="Monte Carlo: duration noise, % (σ) of every task; "
                              "or 'calibrated': each skill's σ as physics showed it (`duration.noise_pct`, "
                              "from `osdag calibrate`; use with --skills DIR)."),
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
    Example:  osdag simulate plans/task4.yaml --policy fixed --gantt task4.png
    """
    from osdag.core.dispatch import make_policy
    from osdag.run.sim import simulate as run

    noise_v = _noise(noise)
    p = load_valid_plan(plan)
    if skills is not None:
        from osdag.files.load import override_skills

        try:
            p = override_skills(p, skills)
        except OsdagError as e:
            fail(e)
    hooks = {}
    if ask_humans:
        from osdag.run.human import TerminalHumans

        people = TerminalHumans(p, sys.stdin, sys.stderr if as_json else sys.stdout)
        if not people.humans:
            fail([Problem(str(plan), "--ask-humans: the scene has no robot of kind human")])
        hooks = dict(on_start=people.on_start, outcome=people.outcome, max_retries=max_retries)
    try:
        pol = make_policy(policy, time_limit=time_limit)
        sched = run(p, pol, **hooks)
    except OsdagError as e:
        fail(e)
    if sched.complete:  # how far above the best lower bound (issue: bounds for every plan)
        from osdag.policies.bounds import best_bound, gap

        lb, g = gap(sched.makespan, p, max(best_bound(p), sched.extra.get("lower_bound", 0.0)))
        sched.extra["lower_bound"] = round(lb, 9)
        sched.extra["gap"] = round(g, 6) if g > 1e-9 else 0.0
    dist = None
    if runs > 0:
        try:
            dist = _monte_carlo(p, policy, noise_v, runs, seed, quiet=as_json)
        except OsdagError as e:
            fail(e)
    if gantt is not None:
        _write_gantt([sched], gantt)
    if as_json:
        out = sched.to_json()
        if dist is not None:
            out["monte_carlo"] = {"noise_pct": noise_v, "seed": seed, **dist.__dict__}
        typer.echo(json.dumps(out, indent=1))
    else:
        _print_schedule(p, sched, dist, noise_v, seed)
        if gantt is not None:
            typer.echo(f"Gantt chart written to {gantt}")
    if not sched.complete:
        if not as_json:
            for t in sched.tasks:
                if t.status != "done":
                    typer.echo(f"{plan}: task {t.id}: {t.status}: {t.note}", err=True)
            for b in sched.blocked:
                typer.echo(f"{plan}: task {b['id']}: blocked: {b['reason']}", err=True)
        raise typer.Exit(1)


def _noise(text: str) -> float | str:
    """`--noise`: a σ in % (>= 0), or `calibrated`."""
    from osdag.run.sim import CALIBRATED

    if text.strip().lower() == CALIBRATED:
        return CALIBRATED
    try:
        v = float(text)
    except ValueError:
        v = -1.0
    if not v >= 0.0 or v == float("inf"):
        fail([Problem("--noise", f"must be a percentage >= 0 or 'calibrated', not {text!r}")])
    return v


def _noise_label(noise: float | str) -> str:
    return f"{noise:g}%" if isinstance(noise, float) else "calibrated per skill"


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
    from osdag.core.validate import roll_forward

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
            f"Monte Carlo, {dist.runs} runs, noise {_noise_label(noise)} (seed {seed}): mean {dist.mean:.2f} s, "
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
    from osdag.core.validate import roll_forward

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
    from osdag.core.dispatch import make_policy

    for name in policy_names():
        pol = make_policy(name)
        note = "" if pol.available() else f"  [needs: pip install 'osdag[{pol.needs[1]}]']"
        typer.echo(f"{name:<14} {pol.description}{note}")


# Commands from other parts of OSDAG: module → its register(app) function.
_EXTENSIONS = ("osdag.cli.sched", "osdag.llm.cli", "osdag.physics.cli")
for _mod in _EXTENSIONS:
    try:
        _m = importlib.import_module(_mod)
    except ModuleNotFoundError as _e:
        if _e.name != _mod and not _mod.startswith(str(_e.name)):
            raise
        continue
    if hasattr(_m, "register"):
        _m.register(app)


def main() -> None:
    """Entry point: run the app; an unexpected error is one line, not a traceback."""
    try:
        app()
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        sys.exit(130)
    except OsdagError as e:
        for p in e.problems:
            typer.echo(str(p), err=True)
        sys.exit(1)
    except Exception as e:  # noqa: BLE001 — the last line of defence for users
        if os.environ.get("OSDAG_DEBUG"):
            raise
        typer.echo(f"osdag: internal error: {type(e).__name__}: {e} "
                   "(set OSDAG_DEBUG=1 for the traceback, and please report it)", err=True)
        sys.exit(2)
