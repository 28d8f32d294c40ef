"""The `osdag` command line: parse, call, print. No logic of its own lives here.

Human-readable output goes to stdout (tables, Gantt charts); problems go to stderr as
`file:line: task N: what is wrong`, with a non-zero exit and no traceback. `--json`
prints the machine-readable object of FORMATS.md instead.

Exit status: `osdag.cli.exits.CODES` (one table, one path for every command).

This module holds the app, the options several commands share, and the small commands
(graph, bench, examples, policies, schema). The others live in their own modules with a
`register(app)` function (`EXTENSIONS`: `osdag.cli.validate`, `osdag.cli.simulate`,
`osdag.cli.sched`, `osdag.cli.llm`, `osdag.cli.physics`); such a module is imported only
when one of its commands runs or `--help` lists them, so `osdag simulate` loads none of
the others. `main` is the entry point (it rewrites `--serve` alone into `--serve=ADDRESS`).
"""

from __future__ import annotations

import importlib
import json
import os
import sys
from pathlib import Path
from typing import Optional

import typer

from osdag.cli import exits, lazy
from osdag.cli.exits import INTERNAL, INTERRUPTED, OsdagGroup, fail, report
from osdag.errors import OsdagError, Problem, printable

#: command → the module whose `register(app)` adds it (with its siblings)
EXTENSIONS = {
    "validate": "osdag.cli.validate", "simulate": "osdag.cli.simulate",
    "import": "osdag.cli.sched", "compare": "osdag.cli.sched",
    "plan": "osdag.cli.llm", "eval": "osdag.cli.llm",
    "execute": "osdag.cli.physics", "calibrate": "osdag.cli.physics",
    "sweep": "osdag.cli.sweep",
}

#: the order `osdag --help` lists the commands in (a new one goes after these)
ORDER = ("validate", "simulate", "graph", "bench", "examples", "policies", "schema", "import", "compare",
         "plan", "eval", "execute", "calibrate")


class _Group(OsdagGroup):
    """The app's commands, and those of `EXTENSIONS`, each built when first asked for
    (`osdag.cli.lazy`: `osdag simulate` builds no other command)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        lazy.cheap(self)  # the group's own options (--version)

    def list_commands(self, ctx) -> list[str]:
        names = list(dict.fromkeys([*super().list_commands(ctx), *_DEFERRED, *EXTENSIONS]))
        return sorted(names, key=lambda n: ORDER.index(n) if n in ORDER else len(ORDER))

    def get_command(self, ctx, name: str):
        cmd = super().get_command(ctx, name)
        if cmd is None and name in _DEFERRED:
            cmd = self.commands[name] = lazy.build(_DEFERRED[name], app)
        if cmd is None and name in EXTENSIONS:
            for n, c in _extension_commands(EXTENSIONS[name]).items():
                self.commands.setdefault(n, lazy.cheap(c))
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
    built = typer.main.get_command(part)  # a group, or the command itself when it is alone
    return dict(built.commands) if hasattr(built, "commands") else {built.name: built}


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
        "in that folder. Exit codes: at the end of this help."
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

        from osdag.shipped import VERSION as __version__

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


def serve_address(value: Optional[str]) -> Optional[str]:
    """Option callback of --serve: a [HOST:]PORT the live view can parse, else a usage error
    (exit 2, as any bad option value), before the plan is read."""
    if value is not None:
        from osdag.live.session import parse_address

        try:
            parse_address(value)
        except ValueError as e:
            raise typer.BadParameter(str(e)) from None
    return value


def usage_error(message: str) -> None:
    """Options that conflict or would do nothing: a usage error, exit 2."""
    raise exits.UsageError(message)


def picture_path(value: Optional[Path]) -> Optional[Path]:
    """Option callback: a picture is written as .png, .svg or .pdf."""
    if value is None:
        return None
    from osdag.analysis.report import PICTURE_SUFFIXES

    if value.suffix.lower() not in PICTURE_SUFFIXES:
        got = f"'{value.suffix}'" if value.suffix else "no extension"
        raise typer.BadParameter(f"{value}: pictures are written as .png, .svg or .pdf (this name has {got})")
    return value


def _one_of(what: str, choices: tuple[str, ...]):
    """An option callback: the value must be one of `choices` (a usage error names them)."""
    def check(value: str) -> str:
        if value not in choices:
            raise typer.BadParameter(f"unknown {what} {value!r}; choose one of: {', '.join(choices)}")
        return value

    return check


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

    A plan that follows the file format but is invalid is drawn too, with the tasks
    that have problems and the wrong dependency edges (cycles, missing tasks) in
    dashed red; its problems go to stderr and the exit status is 1. A file that breaks
    the format (a misspelt field, a bad name) is not drawn: its problems are printed.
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
    if not plans.is_dir():
        fail([Problem(str(plans), "no such folder" if not plans.exists() else "not a folder: --plans takes "
                                  "the folder of task*.yaml scenario plans")])
    files = scenario_files(plans)
    if not files:
        fail([Problem(str(plans), "no task*.yaml scenario plans in this folder")])
    loaded = [load_valid_plan(f, allow_outside) for f in files]
    rows = run(files, plans=loaded)
    if as_json:
        typer.echo(json_text([
            {"plan": r.plan, "file": r.file, **r.makespans, "reduction": r.reduction,
             "paper": r.paper, **({"incomplete": r.incomplete} if r.incomplete else {})} for r in rows]))
    else:
        typer.echo(format_table(rows))


@app.command()
def examples(
    folder: Path = typer.Argument(..., help="Where to write them (made when missing)."),
    force: bool = typer.Option(False, "--force", help="Overwrite files that are already there."),
) -> None:
    """Write the shipped scenarios into FOLDER, ready to edit and run.

    plans/ (the paper's five tasks and a human–robot one), examples/scenes/, robots/,
    skills/, formats.md (the reference of every file kind) and osdag.toml (which makes
    the folder one workspace), with the relative paths between them intact. Nothing is overwritten without --force.
    Example:  osdag examples my-cell && cd my-cell && osdag simulate plans/task5.yaml
    """
    import os

    from osdag.files.atomic import write_files
    from osdag.shipped import example_files, shipped

    files = example_files()
    if not files:
        fail([Problem(str(shipped("plans")), "this installation of OSDAG ships no example files")])
    if not force:  # a link counts as there, even one that points nowhere
        there = [str(folder / rel) for _src, rel in files if os.path.lexists(folder / rel)]
        if there:
            more = f" (and {len(there) - 1} more)" if len(there) > 1 else ""
            fail([Problem(there[0], f"already exists{more}; nothing was written (--force overwrites)")])
    try:  # atomic, never through a link (a planted file or a linked folder), all or none
        written = write_files([(folder / rel, src.read_bytes()) for src, rel in files],
                              what="example file", base=folder)
    except OsdagError as e:
        fail(e.problems)
    except OSError as e:
        fail([Problem(str(folder), f"cannot write: {e.strerror or e}")])
    typer.echo(printable(f"wrote {len(written)} files into {folder}/: plans/, examples/scenes/, robots/, "
                         f"skills/, formats.md, osdag.toml (the folder is one workspace)"))
    typer.echo(printable(f"next:  cd {folder} && osdag simulate plans/task1.yaml"))


@app.command()
def policies() -> None:
    """List the scheduling policies and what each does."""
    from osdag.policies.registry import POLICIES, available, needs_hint

    for name in policy_names():
        note = "" if available(name) else f"  [needs: {needs_hint(name)}]"
        typer.echo(f"{name:<14} {POLICIES[name].description}{note}")


SCHEMA_KINDS = ("plan", "scene", "robot", "skill", "sweep")


_schema_kind = _one_of("kind", SCHEMA_KINDS)


@app.command()
def schema(
    kind: str = typer.Argument(..., callback=_schema_kind, help="plan, scene, robot, skill or sweep."),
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
        typer.echo(printable(f"{kind} schema written to {output}"))



#: the commands above, built when asked for (`_Group.get_command`)
_DEFERRED = lazy.defer(app)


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
