"""The scheduling commands: `osdag import jssp|stg` and `osdag compare`.

`register(app)` adds them to the main Typer app (`osdag.cli.app` calls it).

    osdag import jssp ft06.jss -o bench/ft06
    osdag import stg rand0000.stg --robots 4 -o bench/rand0000
    osdag compare bench/ft06/plans/ft06.yaml --gantt ft06.png --time-limit 10
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

from osdag.cli.exits import USAGE, fail as _fail
from osdag.errors import OsdagError

import_app = typer.Typer(help="Write public scheduling benchmarks as OSDAG plan, scene, robot and skill files.",
                         no_args_is_help=True)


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
    robots: int = typer.Option(..., "--robots", "-m", min=1, help="Number of identical robots (a pool)."),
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
    time_limit: float = typer.Option(10.0, "--time-limit", min=0.0, help="Seconds the optimal policy may search."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
) -> None:
    """Makespan of each policy on PLAN, with the best lower bound and the gap to it."""
    from osdag.cli.app import load_valid_plan
    from osdag.analysis.compare import DEFAULT_POLICIES, compare, gantt_stack
    from osdag.policies.registry import POLICIES, available, names as all_names, needs_hint

    names = list(policy) if policy else [p for p in DEFAULT_POLICIES if p in POLICIES]
    if not policy:  # by default, leave out what this installation cannot run, and say so
        for n in [n for n in names if not available(n)]:
            names.remove(n)
            typer.echo(f"note: policy {n} left out: {needs_hint(n)}", err=True)
    unknown = [n for n in names if n not in POLICIES]
    if unknown:
        _fail(f"unknown policy {unknown[0]!r}; choose from: {', '.join(all_names())}", USAGE)
    p = load_valid_plan(plan)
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
            gantt_stack(comp, gantt)
        except ImportError:
            _fail(f"{gantt}: matplotlib is needed for --gantt (pip install 'osdag[plot]')")
        except (OSError, ValueError) as e:
            _fail(f"{gantt}: cannot write the chart: {e}")
    if as_json:
        typer.echo(json.dumps(comp.to_json(), indent=1))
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
