"""Exports: a schedule in formats other tools read.

* `chrome_trace` — the Trace Event Format of Chrome's `about://tracing` and Perfetto
  (ui.perfetto.dev opens it): one complete ("X") event per task attempt, one track
  (thread) per robot, times in microseconds;
* `schedule_csv` — one row per task attempt, for a spreadsheet or pandas;

both name each task by id, action, object and destination, and say whether it lies on
the schedule's critical path; and problems (`osdag validate --format`) for CI:

* `github_annotation` — a GitHub Actions workflow command per problem;
* `sarif` — SARIF 2.1.0, for GitHub code scanning and other tools.

Writing the text to a file is the caller's business.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Collection, Sequence

from osdag.core.schedule import Schedule, ScheduledTask
from osdag.errors import Problem
from osdag.model import Plan

CSV_COLUMNS = ("id", "robot", "action", "object", "destination", "start", "end", "duration",
               "status", "attempt", "critical")


def _attempts(s: Schedule) -> list[ScheduledTask]:
    return sorted(s.tasks + s.retried, key=lambda t: (t.start, t.id))


def chrome_trace(s: Schedule, plan: Plan, critical: Collection[int] = (),
                 robots: Sequence[str] | None = None) -> dict:
    """The schedule as a Trace Event Format object (`{"traceEvents": [...]}`)."""
    order = [r for r in (robots or plan.scene.robot_ids)]
    order += sorted({t.robot for t in s.tasks + s.retried} - set(order))
    tid = {r: i + 1 for i, r in enumerate(order)}
    events: list[dict] = [{"name": "process_name", "ph": "M", "pid": 1, "tid": 0,
                           "args": {"name": f"{plan.name} — {s.policy}"}}]
    for r in order:
        events.append({"name": "thread_name", "ph": "M", "pid": 1, "tid": tid[r], "args": {"name": r}})
        events.append({"name": "thread_sort_index", "ph": "M", "pid": 1, "tid": tid[r],
                       "args": {"sort_index": tid[r]}})
    tasks = plan.by_id
    for t in _attempts(s):
        task = tasks.get(t.id)
        name = f"{t.id} {task.label()}" if task else str(t.id)
        args = {"id": t.id, "status": t.status, "attempt": t.attempts,
                "critical": t.id in critical and t.status == "done"}
        if task is not None:
            args.update(action=task.action, object=task.object, destination=task.destination,
                        dependencies=list(task.dependencies))
        if t.note:
            args["note"] = t.note
        events.append({"name": name, "cat": "critical" if args["critical"] else t.status, "ph": "X",
                       "pid": 1, "tid": tid[t.robot], "ts": round(t.start * 1e6, 3),
                       "dur": round(t.duration * 1e6, 3), "args": args})
    return {"traceEvents": events, "displayTimeUnit": "ms",
            "otherData": {"plan": plan.name, "policy": s.policy, "makespan_s": round(s.makespan, 9)}}


def _num(x: float) -> str:
    return repr(round(float(x), 6))


#: what a spreadsheet reads as the start of a formula (OWASP, "CSV injection")
FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def cell(text) -> str:
    """A text cell a spreadsheet shows as text: one that starts like a formula (`=`, `+`,
    `-`, `@`, a tab or a carriage return) gets a leading `'`, as OWASP's guidance on CSV
    injection says (the csv module then quotes it where needed).

    >>> [cell(x) for x in ("arm_a", "=HYPERLINK(1)", "-2+3", "@SUM(A1)")]
    ['arm_a', "'=HYPERLINK(1)", "'-2+3", "'@SUM(A1)"]
    """
    text = "" if text is None else str(text)
    return "'" + text if text.startswith(FORMULA_START) else text


def schedule_csv(s: Schedule, plan: Plan, critical: Collection[int] = ()) -> str:
    """The schedule as CSV text, one row per task attempt, in start order (seconds). Text
    cells (robot, action, object, destination) that start like a formula are neutralised
    (`cell`); numbers are written as numbers."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    tasks = plan.by_id
    for t in _attempts(s):
        task = tasks.get(t.id)
        w.writerow([t.id, cell(t.robot), cell(task.action) if task else "", cell(task.object) if task else "",
                    cell(task.destination or "") if task else "", _num(t.start), _num(t.end),
                    _num(t.duration), t.status, t.attempts,
                    "yes" if t.id in critical and t.status == "done" else "no"])
    return buf.getvalue()


# -- problems, for CI -------------------------------------------------------------------


def github_annotation(p: Problem, level: str = "error") -> str:
    """A GitHub Actions workflow command (`::error` or `::warning`): the problem shows on
    its line in the diff."""
    def prop(v) -> str:
        return str(v).replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A").replace(
            ":", "%3A").replace(",", "%2C")

    def data(v) -> str:
        return str(v).replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")

    props = [f"file={prop(relative_path(p.file))}"] if p.file else []
    if p.line is not None:
        props.append(f"line={p.line}")
        if p.column is not None:
            props.append(f"col={p.column}")
    props.append(f"title={prop('osdag ' + (p.code or 'problem'))}")
    task = f"task {p.task}: " if p.task is not None else ""
    hint = f"; {p.hint}" if p.hint else ""
    return f"::{level} {','.join(props)}::{data(task + p.message + hint)}"


def relative_path(file: str) -> str:
    """A path as CI tools want it: relative to the working folder when inside it."""
    try:
        return Path(file).resolve().relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return Path(file).as_posix()


def sarif(problems: list[Problem], version: str, warnings: Collection[int] = ()) -> dict:
    """SARIF 2.1.0 (GitHub code scanning and other tools read it) from OSDAG `version`;
    the problems at the indexes in `warnings` are of level "warning", the others "error"."""
    rules = sorted({p.code or "problem" for p in problems})
    results = []
    for i, p in enumerate(problems):
        task = f"task {p.task}: " if p.task is not None else ""
        r: dict = {"ruleId": p.code or "problem", "level": "warning" if i in warnings else "error",
                   "message": {"text": task + p.message + (f"; {p.hint}" if p.hint else "")}}
        if p.file:
            loc: dict = {"artifactLocation": {"uri": relative_path(p.file)}}
            if p.line is not None:
                loc["region"] = {"startLine": p.line, **({"startColumn": p.column} if p.column else {})}
            r["locations"] = [{"physicalLocation": loc}]
        results.append(r)
    return {"$schema": "https://json.schemastore.org/sarif-2.1.0.json", "version": "2.1.0",
            "runs": [{"tool": {"driver": {"name": "osdag", "version": version,
                                          "informationUri": "https://osdag.dev",
                                          "rules": [{"id": r} for r in rules]}},
                      "results": results}]}
