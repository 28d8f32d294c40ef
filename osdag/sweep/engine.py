"""The sweep engine: rows in, a results folder out, whatever runs them.

`run_sweep` sends the rows still to run to a backend (`backends`), writes each
outcome to the journal as it comes back, shows progress, and at the end — also after
Ctrl-C, which stops the backend at once — writes the results table, the summary and
its plot (`table`, `summary`), keeping every run that finished. `resume` skips the
rows the journal already has a result for (a row recorded as an error runs again).
A run that fails is recorded with its message and the sweep goes on.

The engine knows nothing of what a run is: the caller gives the job (a function
`job(context, row)`, importable by name so a worker process can run it), `measures`
(the table's columns of one result) and which columns to show.
"""

from __future__ import annotations

import time
from functools import partial
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from osdag.errors import FileError, Problem
from osdag.files.atomic import write_files
from osdag.sweep import summary as summ
from osdag.sweep.progress import Progress
from osdag.sweep.table import (
    JOURNAL,
    Journal,
    columns,
    read_journal,
    record_from_journal,
    record_of,
    table_rows,
    write_tables,
)


@dataclass
class SweepResult:
    folder: Path
    total: int  # rows of the grid
    ran: int = 0  # run now (ok or failed)
    skipped: int = 0  # already in the table (--resume)
    failed: int = 0  # rows recorded as errors, of all rows in the table
    interrupted: bool = False
    seconds: float = 0.0  # wall time of the runs done now
    rows: list[dict] = field(default_factory=list)  # the table's rows
    summary: list[dict] = field(default_factory=list)
    written: list[Path] = field(default_factory=list)


def check_folder(folder: Path, *, resume: bool, force: bool) -> None:
    """Refuse to start over a folder that holds a sweep's results, unless told how."""
    if Path(folder).exists() and not Path(folder).is_dir():
        raise FileError(Problem(str(folder), "is a file, not a folder: the results folder of a sweep holds "
                                             "results.csv, runs.jsonl and the summary"))
    journal = Path(folder) / JOURNAL
    if journal.exists() and not resume and not force:
        raise FileError(Problem(str(folder), "already holds a sweep's results (runs.jsonl): --resume goes on "
                                             "with it, --force starts afresh"))
    if journal.exists() and force and not resume:
        journal.unlink()


def run_sweep(
    rows: list[dict], job: Callable[[dict, dict], dict], backend, folder: Path | str, *,
    context: dict | None = None, target: str = "plan", axes: tuple[str, ...] = (),
    measures: Callable[[str, dict], dict], extra: tuple[str, ...] = (), slow: bool = False,
    resume: bool = False, quiet: bool = False, label: str = "sweep", title: str = "",
    cost: Callable[[dict], float] | None = None,
) -> SweepResult:
    """Run `rows` on `backend` into `folder` (see the module docstring). `cost(row)`:
    an estimate of a run's time; the runs go out longest first (the workers finish
    together instead of one waiting on the last long run), the table is in row order
    all the same."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    known = read_journal(folder) if resume else {}
    by_key = {r["key"]: r for r in rows}
    records: dict[int, dict] = {}
    for key, rec in known.items():
        if key in by_key and "json" in rec:
            i = by_key[key]["row"]
            records[i] = record_from_journal(measures, rec, i)
    kept = [record_from_journal(measures, rec)["line"] for key, rec in known.items() if key not in by_key]
    todo = [r for r in rows if r["row"] not in records]
    if cost is not None:
        todo.sort(key=lambda r: -cost(r))  # stable: equal estimates keep the grid's order
    res = SweepResult(folder, len(rows), skipped=len(records))
    journal = Journal(folder)
    t0 = time.perf_counter()
    try:
        with Progress(len(todo), label, quiet=quiet) as bar:
            for i, rec in backend.map(job, dict(context or {}), todo, slow=slow, finish=partial(record_of, measures)):
                journal.add(rec["line"])
                records[i] = rec
                res.ran += 1
                bar.update(rec["ok"])
    except KeyboardInterrupt:
        res.interrupted = True
    finally:
        backend.close()
        journal.close()
        res.seconds = time.perf_counter() - t0
    cols = columns(target, axes, extra)
    ordered = [records[i] for i in sorted(records)]
    res.rows = table_rows(ordered, cols)
    res.failed = sum(r["status"] == "error" for r in res.rows)
    res.summary = summ.summarise(res.rows, [target, *axes])
    res.written = write_tables(folder, ordered, res.rows, cols, kept)
    res.written += write_files(summ.outputs(folder, res.summary, title or label), what="sweep summary")
    return res
