"""The scheduling commands: `osdag import jssp|stg` and `osdag compare`.

`register(app)` adds them to the main Typer app (osdag/cli.py calls it). Importing this
module also registers the `critical-path`, `rollout` and `optimal` policies.

    osdag import jssp ft06.jss -o bench/ft06
    osdag import stg rand0000.stg --robots 4 -o bench/rand0000
    osdag compare bench/ft06/plans/ft06.yaml --gantt ft06.png --time-limit 10
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from osdag.policies import heuristics as _policies  # noqa: F401  (registers the policies)
from osdag.errors import OsdagError
from osdag.files.limits import MAX_ROBOTS, MAX_TIME_LIMIT

import_app = typer.Typer(help="Write public scheduling benchmarks as OSDAG plan, scene, robot and skill files.",
                         no_args_is_help=True)


def _fail(e: OsdagError | str, file: Path | None = None) -> None:
    if isinstance(e, str):
        e = OsdagError(e, file)
    for p in e.problems:
        typer.echo(str(p), err=True)
    raise typer.Exit(1)


@import_app.command("jssp")
def import_jssp_cmd(
    file: Path = typer.Argument(..., help="A job-shop instance (`jobs machines`, then `machine duration` pairs)."),
    out: Path = typer.Option(..., "-o", "--out", help="Folder to write plans/, scenes/, robots/, skills/ into."),
) -> None:
    """Import a job-shop instance: machine k → robot m{k}, job j → object job{j}."""
    from osdag.files.importers import import_jssp

    try:
        path = import_jssp(file, out)
    except OsdagError as e:
        _fail(e)
    except OSError as e:
        _fail(f"cannot write: {e.strerror or e}", out)
    typer.echo(f"{file}: wrote {path}")


@import_app.command("stg")
def import_stg_cmd(
    file: Path = typer.Argument(..., help="A Standard Task Graph Set file."),
    robots: int = typer.Option(..., "--robots", "-m", min=1, max=MAX_ROBOTS,
                               help="Number of identical robots (a pool)."),
    out: Path = typer.Option(..., "-o", "--out", help="Folder to write plans/, scenes/, robots/, skills/ into."),
) -> None:
    """Import an STG graph on M identical robots (every task `robot: any`)."""
    from osdag.files.importers import import_stg

    try:
        path = import_stg(file, robots, out)
    except OsdagError as e:
        _fail(e)
    except OSError as e:
        _fail(f"cannot write: {e.strerror or e}", out)
    typer.echo(f"{file}: wrote {path}")


def compare_cmd(
    plan: Path = typer.Argument(..., help="The plan file."),
    policy: Optional[list[str]] = typer.Option(None, "--policy", "-p", help="Policies to compare (default: all)."),
    gantt: Optional[Path] = typer.Option(None, "--gantt", help="Write the Gantt charts, stacked (.png/.svg/.pdf)."),
    time_limit: float = typer.Option(10.0, "--time-limit", min=0.0, max=MAX_TIME_LIMIT,
                                     help="Seconds the optimal policy may search."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
    allow_outside: bool = typer.Option(False, "--allow-outside", help="Read files the plan names "
                                       "outside its workspace."),
) -> None:
    """Makespan of each policy on PLAN, with the best lower bound and the gap to it."""
    import math

    from osdag.cli.app import load_valid_plan
    from osdag.files.atomic import inputs_of
    from osdag.files.save import json_text
    from osdag.analysis.compare import DEFAULT_POLICIES, compare, gantt_stack
    from osdag.core.dispatch import POLICIES

    names = list(policy) if policy else [p for p in DEFAULT_POLICIES if p in POLICIES]
    if not policy:  # by default, leave out what this installation cannot run, and say so
        for n in [n for n in names if not POLICIES[n]().available()]:
            names.remove(n)
            typer.echo(f"note: policy {n} left out: pip install 'osdag[{POLICIES[n]().needs[1]}]'", err=True)
    unknown = [n for n in names if n not in POLICIES]
    if unknown:
        _fail(f"unknown policy {unknown[0]!r}; choose from: {', '.join(sorted(POLICIES))}")
    if not math.isfinite(time_limit):
        _fail(f"--time-limit must be a finite number of seconds, not {time_limit}")
    p = load_valid_plan(plan, allow_outside)
    try:
        comp = compare(p, names, time_limit=time_limit)
    except OsdagError as e:
        _fail(e)
    except ImportError as e:
        _fail(f"{plan}: {e.name or e} is needed (pip install 'osdag[opt]')")
    except RuntimeError as e:
        _fail(f"{plan}: {e}")
    if gantt is not None:
        try:
            gantt_stack(comp, gantt, inputs_of(p))
        except OsdagError as e:
            _fail(e)
        except ImportError:
            _fail(f"{gantt}: matplotlib is needed for --gantt (pip install 'osdag[plot]')")
        except (OSError, ValueError) as e:
            _fail(f"{gantt}: cannot write the chart: {e}")
    if as_json:
        typer.echo(json_text(comp.to_json()))
    else:
        from rich.console import Console
        from rich.table import Table

        t = Table(title=f"{comp.plan}: lower bound {comp.lower_bound:g}"
                        + (" (optimum proven)" if comp.optimal else ""))
        for col in ("policy", "makespan", "gap", "time (s)", "note"):
            t.add_column(col, justify="left" if col in ("policy", "note") else "right")
        for r in comp.rows:
            note = []
            if r.extra.get("optimal"):
                note.append("optimal")
            if not r.complete:
                note.append("INCOMPLETE")
            t.add_row(r.policy, f"{r.makespan:g}", f"{100 * r.gap:.1f}%", f"{r.seconds:.3f}", ", ".join(note))
        Console().print(t)
        if gantt is not None:
            typer.echo(f"Gantt charts written to {gantt}")


def register(app: typer.Typer) -> None:
    """Add `import` (jssp, stg) and `compare` to the main app."""
    app.add_typer(import_app, name="import")
    app.command("compare")(compare_cmd)
