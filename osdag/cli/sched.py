"""The scheduling commands: `osdag import jssp|stg` and `osdag compare`.

`register(app)` adds them to the main Typer app (`osdag.cli.app` calls it).

    osdag import jssp ft06.jss -o bench/ft06
    osdag import stg rand0000.stg --robots 4 -o bench/rand0000
    osdag compare bench/ft06/plans/ft06.yaml --gantt ft06.png --time-limit 10
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from osdag.cli.exits import SHORT, USAGE, fail as _fail
from osdag.errors import OsdagError, printable
from osdag.cli.exits import UsageError
from osdag.cli.simulate import in_range
from osdag.files.limits import MAX_ROBOTS

import_app = typer.Typer(help="Write public scheduling benchmarks as OSDAG plan, scene, robot and skill files.",
                         no_args_is_help=True)


def _output(output: Optional[Path], out: Optional[Path]) -> Path:
    """`-o/--output`, or the old spelling `--out` (hidden, kept so scripts do not break)."""
    if output is not None and out is not None and output != out:
        raise UsageError("give the folder once: --output (or its old spelling --out)")
    if output is None and out is None:
        raise UsageError("Missing option '--output' / '-o': the folder to write into.")
    return output or out


@import_app.command("jssp")
def import_jssp_cmd(
    file: Path = typer.Argument(..., help="A job-shop instance (`jobs machines`, then `machine duration` pairs)."),
    output: Optional[Path] = typer.Option(None, "--output", "-o",
                                          help="Folder to write plans/, scenes/, robots/, skills/ into."),
    out_old: Optional[Path] = typer.Option(None, "--out", hidden=True, help="Old spelling of --output."),
    force: bool = typer.Option(False, "--force", help="Replace an instance's files that are already there with other contents."),
) -> None:
    """Import a job-shop instance: machine k → robot m{k}, job j → object job{j}."""
    from osdag.files.importers import import_jssp

    out = _output(output, out_old)
    try:
        path = import_jssp(file, out, force=force)
    except OsdagError as e:
        _fail(e)
    except OSError as e:
        _fail(f"cannot write: {e.strerror or e}", file=out)
    typer.echo(printable(f"{file}: wrote {path}"))


@import_app.command("stg")
def import_stg_cmd(
    file: Path = typer.Argument(..., help="A Standard Task Graph Set file."),
    robots: Optional[int] = typer.Option(None, "--robots", "-r", min=1, max=MAX_ROBOTS, help="Number of identical robots (a pool)."),
    robots_old: Optional[int] = typer.Option(None, "-m", min=1, max=MAX_ROBOTS, hidden=True, help="Old spelling of --robots."),
    output: Optional[Path] = typer.Option(None, "--output", "-o",
                                          help="Folder to write plans/, scenes/, robots/, skills/ into."),
    out_old: Optional[Path] = typer.Option(None, "--out", hidden=True, help="Old spelling of --output."),
    force: bool = typer.Option(False, "--force", help="Replace an instance's files that are already there with other contents."),
) -> None:
    """Import an STG graph on N identical robots (every task `robot: any`).

    Example:  osdag import stg rand0000.stg --robots 4 -o bench/rand0000
    """
    from osdag.files.importers import import_stg

    out = _output(output, out_old)
    if robots is not None and robots_old is not None and robots != robots_old:
        raise UsageError("give the number of robots once: --robots/-r")
    robots = robots or robots_old
    if robots is None:
        raise UsageError("Missing option '--robots' / '-r': how many identical robots.")
    try:
        path = import_stg(file, robots, out, force=force)
    except OsdagError as e:
        _fail(e)
    except OSError as e:
        _fail(f"cannot write: {e.strerror or e}", file=out)
    typer.echo(printable(f"{file}: wrote {path}"))


def _check_policies(value):
    from osdag.cli.app import check_policy

    return check_policy(value)


def _picture(value):
    from osdag.cli.app import picture_path

    return picture_path(value)


def compare_cmd(
    plan: Path = typer.Argument(..., help="The plan file."),
    policy: Optional[list[str]] = typer.Option(None, "--policy", "-p", callback=_check_policies,
                                               help="A policy to compare; repeat for more (default: all installed)."),
    gantt: Optional[Path] = typer.Option(None, "--gantt", callback=_picture,
                                         help="Draw the policies' Gantt charts, stacked, to this .png, .svg or .pdf."),
    time_limit: Optional[float] = typer.Option(None, "--time-limit", callback=in_range("time_limit", "--time-limit"),
                                               help="Seconds the optimal policy may search [default 10]."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
    allow_outside: bool = typer.Option(False, "--allow-outside", help="Read files the plan names "
                                       "outside its workspace."),
    no_goal: bool = typer.Option(False, "--no-goal", help="Do not judge the runs by the scene's goal "
                                 "(a plan made for another instruction than the scene's goal): a run "
                                 "that finished every task counts although the goal does not hold."),
) -> None:
    """Makespan of each policy on PLAN, with the best lower bound and the gap to it.

    A run that did not finish every task has no gap (its note says why); a run that
    misses the scene's goal is noted (not with --no-goal). Exit 0 when some policy
    finished (and reached the goal, unless --no-goal), else 3.

    Example:  osdag compare plans/task5.yaml -p online -p fixed --gantt cmp.png
    """
    from osdag.cli.app import load_valid_plan
    from osdag.files.atomic import inputs_of
    from osdag.files.save import json_text
    from osdag.analysis.compare import DEFAULT_POLICIES, compare, gantt_stack, percent
    from osdag.policies.registry import POLICIES, available, names as all_names, needs_hint

    if time_limit is not None and policy and "optimal" not in policy:
        raise UsageError("--time-limit applies to the optimal policy only: add -p optimal")
    time_limit = 10.0 if time_limit is None else time_limit
    names = list(policy) if policy else [p for p in DEFAULT_POLICIES if p in POLICIES]
    if not policy:  # by default, leave out what this installation cannot run, and say so
        for n in [n for n in names if not available(n)]:
            names.remove(n)
            typer.echo(f"note: policy {n} left out: {needs_hint(n)}", err=True)
    unknown = [n for n in names if n not in POLICIES]
    if unknown:
        _fail(f"unknown policy {unknown[0]!r}; choose from: {', '.join(all_names())}", USAGE)
    p = load_valid_plan(plan, allow_outside=allow_outside)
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
            gantt_stack(comp, gantt, p, inputs_of(p))
        except OsdagError as e:
            _fail(e)
        except ImportError:
            _fail(f"{gantt}: matplotlib is needed for --gantt (pip install 'osdag[plot]')")
        except ValueError as e:
            _fail(f"{gantt}: {e}")
        except OSError as e:
            _fail(f"{gantt}: cannot write the chart: {e.strerror or e}")
    goal_of = {r.policy: ([] if no_goal else list(getattr(r.schedule, "unmet_goals", None) or []))
               for r in comp.rows}
    if as_json:
        out = comp.to_json()
        for row in out["policies"]:  # (added keys: the contract's stay as they were)
            if goal_of[row["policy"]]:
                row["unmet_goals"] = goal_of[row["policy"]]
        typer.echo(json_text(out))
    else:
        from rich.console import Console
        from rich.table import Table

        t = Table(title=f"{comp.plan}: lower bound {comp.lower_bound:.2f} s"
                        + (" (optimum proven)" if comp.optimal else ""))
        for col in ("policy", "makespan", "gap", "seconds", "note"):
            t.add_column(col, justify="left" if col in ("policy", "note") else "right")
        for r in comp.rows:
            note = []
            if r.extra.get("optimal"):
                note.append("optimal")
            if not r.complete:
                note.append(f"INCOMPLETE: {r.why}")
            elif goal_of[r.policy]:
                miss = goal_of[r.policy]
                note.append(f"goal not reached: {miss[0]}" + (f" (and {len(miss) - 1} more)" if len(miss) > 1 else ""))
            t.add_row(r.policy, f"{r.makespan:.2f} s", percent(r.gap), f"{r.seconds:.3f}",
                      printable(", ".join(note)))
        Console().print(t)
        if gantt is not None:
            typer.echo(printable(f"Gantt charts written to {gantt}"))
    if not any(r.complete and not goal_of[r.policy] for r in comp.rows):
        why = ("no policy finished every task" if not any(r.complete for r in comp.rows)
               else "no policy reached the scene's goal (--no-goal: do not judge it)")
        _fail(f"{plan}: {why}", SHORT)


def register(app: typer.Typer) -> None:
    """Add `import` (jssp, stg) and `compare` to the main app."""
    app.add_typer(import_app, name="import")
    app.command("compare")(compare_cmd)
