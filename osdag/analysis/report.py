"""Reports: what a schedule looks like to a person — Gantt charts, a histogram, a summary.

* `schedule_critical_path` finds the chain of tasks that set the makespan of a schedule
  (each starts the moment the one before it ends: a dependency, the same robot's
  previous task, or the task whose end freed it); the longest *dependency* chain of the
  plan (`osdag.core.graph.critical_path`) is only a lower bound on that;
* `terminal_gantt` draws one lane per robot in plain characters (any terminal, any log),
  each bar labelled `id action object`, as wide as the terminal, with a legend;
* `save_gantt` writes a PNG, SVG or PDF with matplotlib (imported only here, only then):
  one panel per schedule, bars coloured by robot with a key, the critical path outlined;
* `save_histogram` draws a Monte Carlo makespan distribution;
* `summary_rows` gives tasks, busy and idle time per robot;
* `save_figure` writes any figure through `osdag.files.atomic` (whole files only, the
  mode kept, never over an input, a link or a device).

Robot ids and names come from files the loader has already refused control
characters in; `terminal_gantt` escapes them once more, so nothing printed from a
schedule can act on the terminal.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import TYPE_CHECKING, Iterable, Mapping, Sequence

from osdag.core.schedule import Schedule, ScheduledTask
from osdag.errors import printable

if TYPE_CHECKING:
    from osdag.model import Task

_EPS = 1e-6
PICTURE_SUFFIXES = (".png", ".svg", ".pdf")


def one_line(text: str) -> str:
    """`text` as it may appear in a table cell: printable, and on one line."""
    return printable(text).replace("\n", "\\n").replace("\t", "\\t")


def schedule_critical_path(s: Schedule, dependencies: Mapping[int, Sequence[int]]) -> list[ScheduledTask]:
    """The tasks (attempts) that set this schedule's makespan, first to last.

    Starting from the task that ends last, step back to what it waited for: a dependency
    that ended when it started, else the same robot's previous attempt that did, else
    any task that ended at that instant (a handoff, a freed object). The durations on
    the chain add up to the makespan whenever tasks start at completion instants, as
    every executor here starts them. `dependencies` maps a task id to its dependencies.
    Linear in the number of tasks.
    """
    items = s.tasks + s.retried
    if not items:
        return []
    ends: dict[float, list[ScheduledTask]] = {}
    for t in items:
        ends.setdefault(round(t.end, 6), []).append(t)
    last = max(items, key=lambda t: (t.end, -t.id))
    chain = [last]
    seen = {id(last)}
    node = last
    while node.start > _EPS:
        now = [c for c in ends.get(round(node.start, 6), ()) if id(c) not in seen]
        deps = set(dependencies.get(node.id, ()))
        nxt = None
        for ok in (lambda c: c.id in deps, lambda c: c.robot == node.robot, lambda c: True):
            hits = [c for c in now if ok(c)]
            if hits:
                nxt = min(hits, key=lambda c: c.id)
                break
        if nxt is None:  # it waited on something outside the schedule (a person, a clock)
            break
        chain.append(nxt)
        seen.add(id(nxt))
        node = nxt
    return chain[::-1]


class TaskLabels(Mapping):
    """id → `action object` of each task, made when asked (a Gantt of 100,000 tasks
    shows a few hundred)."""

    def __init__(self, tasks: Mapping[int, "Task"]):
        self.tasks = tasks

    def __getitem__(self, tid: int) -> str:
        return self.tasks[tid].label()

    def __contains__(self, tid: object) -> bool:
        return tid in self.tasks

    def __iter__(self):
        return iter(self.tasks)

    def __len__(self) -> int:
        return len(self.tasks)


def _robot_order(s: Schedule, robots: Sequence[str] | None) -> list[str]:
    present = {t.robot for t in s.tasks} | {t.robot for t in s.retried}
    order = [r for r in (robots or ()) if r in present]
    return order + sorted(present - set(order))


def _lanes(s: Schedule) -> dict[str, list[ScheduledTask]]:
    """Each robot's tasks and failed attempts, by start (one pass over the schedule)."""
    out: dict[str, list[ScheduledTask]] = {}
    for t in s.tasks + s.retried:
        out.setdefault(t.robot, []).append(t)
    for ts in out.values():
        ts.sort(key=lambda t: (t.start, t.id))
    return out


def terminal_gantt(
    s: Schedule,
    width: int | None = None,
    critical: Sequence[int] = (),
    labels: Mapping[int, str] | None = None,
    robots: Sequence[str] | None = None,
    legend: bool = True,
) -> str:
    """One text lane per robot; each task a bar `|id action object---|`.

    `width` is the number of columns for the time axis (default: what the terminal
    leaves after the robot names). Tasks whose ids are in `critical` open with '#'
    instead of '|' and are filled with '=' instead of '-'; failed attempts with 'x'. A bar too short for its id keeps the
    id on a line below its lane, under the bar's start (up to three such lines, and
    only while a lane has few such bars; the legend says how many ids did not fit). Rows follow `robots` (the
    scene's order), then any other robot by name.
    """
    order = _robot_order(s, robots)
    shown = {r: one_line(r) for r in order}
    name_w = max((len(x) for x in shown.values()), default=5)
    if width is None:
        cols = shutil.get_terminal_size((100, 24)).columns
        width = max(30, min(cols, 240) - name_w - 2)
    span = s.makespan or 1.0
    crit = set(critical)
    scale = width / span
    lines = []
    shorts = failed = False
    dropped = 0  # ids of short bars that did not fit under their lane
    lanes = _lanes(s)
    for r in order:
        lane = [" "] * width
        below: list[tuple[int, str]] = []
        for t in lanes.get(r, ()):
            a = min(width - 1, int(round(t.start * scale)))
            b = max(a + 1, min(width, int(round(t.end * scale))))
            fill = "x" if t.status != "done" else ("=" if t.id in crit else "-")
            for i in range(a, b):
                lane[i] = fill
            lane[a] = "#" if fill == "=" else "|"
            room = b - a - 1
            tid = str(t.id)
            if room >= len(tid):  # (a label is made one line only for a bar it may go in)
                text = f"{tid} {one_line(labels[t.id])}" if labels is not None and t.id in labels else tid
                for j, ch in enumerate(_fit(text, room)):
                    lane[a + 1 + j] = ch
            else:
                below.append((a, tid))
            failed = failed or t.status != "done"
        lines.append(f"{shown[r]:>{name_w}} {''.join(lane)}|")
        rows: list[list[str]] = []
        if len(below) > width // 4:  # a lane of slivers: their ids would be noise
            dropped += len(below)
            below = []
        for a, tid in below:  # ids of short bars, on as few lines as they fit (at most 3)
            for row in rows:
                if all(c == " " for c in row[max(0, a - 1):a + len(tid) + 1]):
                    break
            else:
                if len(rows) == 3:
                    dropped += 1
                    continue
                row = [" "] * (width + 1)
                rows.append(row)
            row[a:a + len(tid)] = list(tid)
        lines += [f"{'':>{name_w}} {''.join(row).rstrip()}" for row in rows]
        shorts = shorts or bool(rows)
    lines.append(f"{'':>{name_w}} " + _axis(span, width))
    if legend:
        key = ["|id action object---| a task"]
        if crit:
            key.append("#id ...===| on the critical path")
        if failed:
            key.append("|xxx| a failed attempt")
        if shorts:
            key.append("an id under a lane: a task too short to hold it")
        if dropped:
            key.append(f"({dropped} ids of short tasks left out: a wider terminal shows more)")
        lines.append(f"{'':>{name_w}} " + "   ".join(key))
    return "\n".join(lines)


def _fit(text: str, room: int) -> str:
    """`text` (`id action object`) in `room` characters: whole, else cut and marked with
    '…' (so 'place red_cube → red' is never read as a whole destination), never ending on
    a space or a bare arrow; the id alone when no more of it fits (`room` ≥ its length)."""
    if len(text) <= room:
        return text
    tid = text.split(" ", 1)[0]
    cut = text[:room - 1].rstrip(" →")
    return cut + "…" if len(cut) > len(tid) else tid  # the id is never cut


def _axis(span: float, width: int) -> str:
    """Tick labels under the chart: 0, a few evenly spaced times, the makespan (s)."""
    axis = [" "] * (width + 8)
    n = max(1, width // 16)
    for k in range(n + 1):
        num = f"{span * k / n:.1f}"
        if k == 0:
            col, label = 0, "0"
        elif k == n:
            col, label = width + 1 - len(num), num + " s"  # under the closing '|'
        else:
            col, label = int(round(k / n * width)) - len(num) // 2, num
        if col >= 0 and all(c == " " for c in axis[max(0, col - 1):col + len(label) + 1]):
            axis[col:col + len(label)] = list(label)
    return "".join(axis).rstrip()


def summary_rows(s: Schedule, robots: Sequence[str] | None = None) -> list[tuple[str, int, float, float]]:
    """(robot, tasks done, busy s, idle s) per robot, in `robots` order."""
    done: dict[str, int] = {}
    busy: dict[str, float] = {}
    for t in s.tasks:
        done[t.robot] = done.get(t.robot, 0) + (t.status == "done")
    for t in s.tasks + s.retried:  # as `Schedule.busy_time`: failed attempts included
        busy[t.robot] = busy.get(t.robot, 0.0) + t.duration
    span = s.makespan
    return [(r, done.get(r, 0), busy.get(r, 0.0), span - busy.get(r, 0.0)) for r in _robot_order(s, robots)]


def _check_suffix(path: Path, what: str) -> None:
    if path.suffix.lower() not in PICTURE_SUFFIXES:
        got = f"'{path.suffix}'" if path.suffix else "no extension"
        raise ValueError(f"{what} is written as .png, .svg or .pdf (the name has {got})")


def save_figure(fig, path: Path | str, inputs: Iterable[Path | str] = (), dpi: int = 120,
                close: bool = False) -> Path:
    """Write a matplotlib figure as .png/.svg/.pdf (by the extension), atomically; SVG
    text stays text (selectable, searchable). `close`: close the figure afterwards,
    written or not."""
    import matplotlib

    from osdag.files.atomic import write_file

    path = Path(path)
    fmt = path.suffix.lower().lstrip(".")

    def draw(f) -> None:
        with matplotlib.rc_context({"svg.fonttype": "none"}):
            fig.savefig(f, format=fmt, dpi=dpi)

    try:
        return write_file(path, draw, inputs=inputs, what="chart")
    finally:
        if close:
            import matplotlib.pyplot as plt

            plt.close(fig)


def save_gantt(
    schedules: Sequence[Schedule],
    path: Path | str,
    titles: Sequence[str] | None = None,
    labels: Mapping[int, str] | None = None,
    critical: Sequence[Sequence[int]] | None = None,
    robots: Sequence[str] | None = None,
    lower_bound: float | None = None,
    inputs: Iterable[Path | str] = (),
) -> Path:
    """Write the schedules' Gantt charts, stacked on one time axis, to PNG/SVG/PDF.

    Bars are coloured by robot (the key names them), labelled `id action object` where
    the bar is wide enough (`labels`: id → `action object`), else with the id; the
    tasks of `critical[i]` are outlined in red on panel i; failed attempts hatched; the
    makespan (and `lower_bound`, when given) drawn as dashed lines.
    """
    path = Path(path)
    _check_suffix(path, "a Gantt chart")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    order: list[str] = []
    for s in schedules:
        order += [r for r in _robot_order(s, robots) if r not in order]
    span = max((s.makespan for s in schedules), default=1.0) or 1.0
    cmap = plt.get_cmap("tab10")
    colour = {r: cmap(i % 10) for i, r in enumerate(order)}
    height = 0.6 + 0.5 * len(order)
    fig, axes = plt.subplots(len(schedules), 1, figsize=(12, 0.6 + height * len(schedules)),
                             squeeze=False, sharex=True)
    char = span / 150  # the width of one 7-pt character on this axis, roughly (12-inch figure)
    for i, (ax, s) in enumerate(zip(axes[:, 0], schedules)):
        crit = set(critical[i]) if critical and i < len(critical) else set()
        many = len(s.tasks) > 80
        for t in s.tasks + s.retried:
            y = order.index(t.robot)
            on_path = t.id in crit and t.status == "done"
            ax.barh(y, t.duration, left=t.start, color=colour[t.robot], height=0.6,
                    edgecolor="crimson" if on_path else "black", linewidth=2.2 if on_path else 0.5,
                    hatch="//" if t.status != "done" else None)
            text = _bar_label(t.id, labels.get(t.id) if labels else None, t.duration / char)
            if not many and text:
                ax.text(t.start + t.duration / 2, y, text, ha="center", va="center", fontsize=7)
        ax.set_yticks(range(len(order)), order)
        ax.invert_yaxis()
        ax.set_xlim(0, span * 1.02)
        ax.axvline(s.makespan, color="crimson", linestyle="--", linewidth=1)
        if lower_bound is not None:
            ax.axvline(lower_bound, color="grey", linestyle=":", linewidth=1.2)
        title = titles[i] if titles and i < len(titles) else f"{s.plan} — {s.policy}: makespan {s.makespan:.2f} s"
        ax.set_title(title, fontsize=10, loc="left")
        ax.grid(axis="x", alpha=0.3)
    key = [Patch(facecolor=colour[r], edgecolor="black", label=r) for r in order]
    key.append(Patch(facecolor="white", edgecolor="crimson", linewidth=2.2, label="critical path"))
    if any(t.status != "done" for s in schedules for t in s.tasks + s.retried):
        key.append(Patch(facecolor="white", edgecolor="black", hatch="//", label="failed attempt"))
    key.append(Line2D([], [], color="crimson", linestyle="--", label="makespan"))
    if lower_bound is not None:
        key.append(Line2D([], [], color="grey", linestyle=":", label=f"lower bound {lower_bound:.2f} s"))
    axes[0, 0].legend(handles=key, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    return save_figure(fig, path, inputs, close=True)


def _bar_label(tid: int, label: str | None, room: float) -> str:
    """The text that fits a bar `room` characters wide: `id action object` on one line,
    else `id action` over `object` (over `→ destination`), else `id action` over
    `object…` (the destination left out), else `id` over `object`, else the id alone
    (or nothing)."""
    one = f"{tid} {label}" if label else str(tid)
    if len(one) <= room:
        return one
    if label and " " in label:
        action, rest = label.split(" ", 1)
        obj = rest.split(" → ", 1)[0]
        for lines in ([f"{tid} {action}", rest], [f"{tid} {action}", *rest.replace(" → ", " \n→ ").split(" \n")],
                      [f"{tid} {action}", obj + ("…" if obj != rest else "")], [str(tid), obj]):
            if max(map(len, lines)) <= room:
                return "\n".join(lines)
    return str(tid) if len(str(tid)) <= room * 1.2 else ""


def save_histogram(
    makespans: Sequence[float],
    path: Path | str,
    title: str = "",
    dry_run: float | None = None,
    inputs: Iterable[Path | str] = (),
) -> Path:
    """Draw a Monte Carlo makespan distribution: bars, mean, p50, p95, the dry run."""
    path = Path(path)
    _check_suffix(path, "a histogram")
    if not makespans:
        raise ValueError("no runs to draw")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from osdag.run.sim import percentile

    xs = sorted(makespans)
    fig, ax = plt.subplots(figsize=(8, 4))
    bins = min(60, max(5, int(len(xs) ** 0.5)))
    ax.hist(xs, bins=bins, color="#4e79a7", edgecolor="white")
    marks = [("mean", sum(xs) / len(xs), "black", "-"), ("p50", percentile(xs, 50), "#59a14f", "--"),
             ("p95", percentile(xs, 95), "#e15759", "--")]
    if dry_run is not None:
        marks.append(("dry run (no noise)", dry_run, "grey", ":"))
    for name, x, c, ls in marks:
        ax.axvline(x, color=c, linestyle=ls, linewidth=1.4, label=f"{name} {x:.2f} s")
    ax.set_xlabel("makespan (s)")
    ax.set_ylabel("runs")
    import textwrap

    ax.set_title(textwrap.fill(title or f"makespan over {len(xs)} runs", 95), fontsize=10, loc="left")
    ax.legend(fontsize=8, frameon=False)
    fig.tight_layout()
    return save_figure(fig, path, inputs, close=True)
