"""`osdag sweep SWEEP.yaml`: a grid of runs, on local workers or on Ray.

`register(app)` adds the command to the main typer app. The grid file is read and
checked by `osdag.sweep.spec` (problems with file, line and key; exit 1), expanded by
`osdag.sweep.grid`, run by `osdag.sweep.engine` on a backend of
`osdag.sweep.backends`, each row by its job in `osdag.analysis.jobs`.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Optional

import typer
from typer.core import TyperCommand

from osdag.cli.exits import INPUT, INTERRUPTED, SHORT, USAGE, fail, report
from osdag.errors import OsdagError, counted

#: `--ray` alone: start a local Ray cluster (`ray.init()`)
LOCAL = "local"
_FILE = re.compile(r".*\.(ya?ml|json)\Z", re.IGNORECASE)


def ray_value(argv: list[str]) -> list[str]:
    """`--ray` not followed by an address means `--ray=local`.

    >>> ray_value(["s.yaml", "--ray"]), ray_value(["--ray", "s.yaml"]), ray_value(["--ray", "10.0.0.5:6379"])
    (['s.yaml', '--ray=local'], ['--ray=local', 's.yaml'], ['--ray', '10.0.0.5:6379'])
    """
    out = list(argv)
    for i, a in enumerate(out):
        if a == "--":
            break
        if a == "--ray":
            nxt = out[i + 1] if i + 1 < len(out) else None
            if nxt is None or nxt.startswith("-") or _FILE.match(nxt):
                out[i] = f"--ray={LOCAL}"
    return out


class _SweepCommand(TyperCommand):
    def parse_args(self, ctx, args):
        return super().parse_args(ctx, ray_value(args))


def _backend(workers: Optional[int], ray: Optional[str], root: Path, folder: Path):
    from osdag.errors import OsdagError
    from osdag.sweep.backends import Ray, local

    if ray is not None:
        try:
            return Ray(None if ray == LOCAL else ray, workers, root=str(root), exclude=[str(folder.resolve())])
        except OsdagError as e:
            fail(e, USAGE)
    return local(workers or os.cpu_count() or 1)


def _cases(sweep) -> tuple[list[str], dict]:
    """The eval sweep's case ids, and what its workers need to find them."""
    from osdag.errors import OsdagError, Problem
    from osdag.llm.bench import default_folder, load_cases

    folder = default_folder()
    cases = load_cases(folder, split=None if sweep.split == "all" else sweep.split)
    want = list(sweep.cases)
    if want:
        unknown = [w for w in want if not any(c.id == w or c.category == w for c in cases)]
        if unknown:
            raise OsdagError(Problem(str(sweep.source), f"cases: no case or category {', '.join(map(repr, unknown))} "
                                                        f"in the {sweep.split} split of {folder}"))
        cases = [c for c in cases if c.id in want or c.category in want]
    return [c.id for c in cases], {"cases_folder": str(folder), "split": sweep.split}


def sweep_cmd(
    file: Path = typer.Argument(..., help="The sweep file (YAML or JSON; osdag schema sweep prints its format)."),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="The results folder [default: the file's "
                                          "`output`, else sweep-NAME in the current folder]."),
    workers: Optional[int] = typer.Option(None, "--workers", "-w", min=1, max=4096,
                                          help="Local worker processes [default: the number of cores; 1: "
                                          "one run after the other, in this process]."),
    ray: Optional[str] = typer.Option(None, "--ray", metavar="[ADDRESS]",
                                      help="Run on Ray: alone, a local Ray cluster; with HOST:PORT, the cluster "
                                      "that `ray start --head` started there (needs the ray extra)."),
    resume: bool = typer.Option(False, "--resume", help="Go on with the results folder: skip the runs its table "
                                "already has (a run recorded as failed runs again)."),
    force: bool = typer.Option(False, "--force", help="Start afresh over the results folder's earlier results."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress on stderr."),
    as_json: bool = typer.Option(False, "--json", help="Print the outcome and the summary as one JSON object."),
    list_rows: bool = typer.Option(False, "--list", help="Print the grid's rows (one JSON a line) and run nothing."),
    allow_outside: bool = typer.Option(False, "--allow-outside", help="Read plans the sweep names outside its "
                                       "workspace (the folder holding .git or osdag.toml above it)."),
) -> None:
    """Run a grid of simulate / execute / compare / eval runs and tabulate them.

    The file names what each run is (`run:`), the plans (or benchmark cases) and the
    axes to cross (policy, seed, noise, faults, drops, durations, layout, arm,
    backend); every combination is one run, a pure function of its row. Results go
    to the folder: results.csv (one row per run), runs.jsonl (each run's JSON, as the
    command prints it), summary.csv and summary.png (per axis: runs, failures, success
    rate, mean makespan, spread, gap to the lower bound). A failing run is recorded
    with its message and the sweep goes on; Ctrl-C stops at once and keeps what
    finished; --resume goes on from there. Many machines: docs/sweep.md.

    \b
    Example:  osdag sweep examples/sweeps/policies.yaml --workers 2
    Ray:      ray start --head --port 6379            (on the head)
              ray start --address HEAD:6379           (on each other machine)
              osdag sweep big.yaml --ray HEAD:6379

    Exit status: 0 every run ran; 3 some runs failed (their messages are in the
    table); 130 interrupted (what finished is written).
    """
    from osdag.analysis.jobs import EXTRA, JOBS, SLOW, cost, inputs, measures
    from osdag.files.save import json_text
    from osdag.sweep import grid
    from osdag.sweep.engine import check_folder, run_sweep
    from osdag.sweep.spec import load_sweep
    from osdag.sweep.summary import text_table

    try:
        sweep = load_sweep(file, allow_outside=allow_outside)
    except OsdagError as e:  # every problem of the file, in line order, and how many
        report(e)
        if len(e.problems) > 1:
            typer.echo(counted(len(e.problems), "problem"), err=True)
        raise typer.Exit(INPUT) from None
    context: dict = {"root": str(sweep.root)}
    cases = None
    if sweep.run == "eval":
        cases, more = _cases(sweep)
        context.update(more)
    rows = grid.rows(sweep, cases, inputs(context))
    if list_rows:
        for r in rows:
            typer.echo(json_text(r, indent=None))
        return
    if resume and force:
        fail("--resume and --force contradict each other: go on with the results, or start afresh", USAGE)
    folder = output or sweep.output or Path(f"sweep-{sweep.name}")
    backend = _backend(workers, ray, sweep.root, folder)  # a missing extra stops here, before the folder
    check_folder(folder, resume=resume, force=force)
    where = {"serial": "in this process", "pool": f"on {counted(backend.workers, 'local worker')}",
             "ray": "on Ray" + ("" if ray == LOCAL else f" at {ray}")}[backend.name]
    if not quiet and not as_json:
        typer.echo(f"{sweep.name}: {counted(len(rows), sweep.run + ' run')} {where} → {folder}/", err=True)
    target = "case" if sweep.run == "eval" else "plan"
    res = run_sweep(rows, JOBS[sweep.run], backend, folder, context=context, target=target, axes=sweep.crossed,
                    measures=measures, extra=EXTRA[sweep.run], slow=sweep.run in SLOW, resume=resume,
                    quiet=quiet or as_json, label=sweep.name, title=f"{sweep.name}: {sweep.run}, {len(rows)} runs",
                    cost=cost(context) if sweep.run == "execute" else None)
    if as_json:
        typer.echo(json_text({"sweep": sweep.name, "run": sweep.run, "folder": str(folder), "runs": res.total,
                              "ran": res.ran, "skipped": res.skipped, "failed": res.failed,
                              "interrupted": res.interrupted, "backend": backend.name,
                              "workers": backend.workers, "seconds": round(res.seconds, 3),
                              "summary": res.summary}))
    else:
        typer.echo(text_table(res.summary))
        typer.echo(f"{res.ran} runs in {res.seconds:.1f} s" + (f", {res.skipped} already done" if res.skipped else "")
                   + (f", {res.failed} failed (see the error column)" if res.failed else "")
                   + f"; written: {', '.join(p.name for p in res.written)} in {folder}/")
    if res.interrupted:
        typer.echo(f"interrupted: {len(res.rows)} of {res.total} runs in the table; --resume goes on", err=True)
        raise typer.Exit(INTERRUPTED)
    if res.failed:
        for r in res.rows:
            if r["status"] == "error":
                typer.echo(f"{file}: row {r['row']} ({r[target]}): {r['error']}", err=True)
                break
        raise typer.Exit(SHORT)


def register(app: typer.Typer) -> None:
    """Add `sweep` to the `osdag` app."""
    app.command("sweep", cls=_SweepCommand)(sweep_cmd)
