"""Reports: what a schedule looks like to a person — a Gantt chart and a summary.

* `terminal_gantt` draws one lane per robot in plain characters (any terminal, any log);
* `save_gantt` writes a PNG or SVG with matplotlib (imported only here, only then),
  one panel per schedule, so policies can be stacked and compared;
* `summary_rows` gives makespan, busy and idle time per robot;
* `save_figure` writes any figure through `osdag.files.atomic` (whole files only, the
  mode kept, never over an input, a link or a device).

Robot ids and names come from files the loader has already refused control
characters in; `terminal_gantt` escapes them once more, so nothing printed from a
schedule can act on the terminal.
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterable, Sequence

from osdag.core.schedule import Schedule
from osdag.errors import printable

_GLYPHS = "0123456789abcdefghijklmnopqrstuvwxyz"


def one_line(text: str) -> str:
    """`text` as it may appear in a table cell: printable, and on one line."""
    return printable(text).replace("\n", "\\n").replace("\t", "\\t")


def terminal_gantt(s: Schedule, width: int = 64, critical: Sequence[int] = ()) -> str:
    """One text lane per robot; each task drawn as a bar labelled with its id.

    Tasks on the critical path are drawn with '=' instead of '-', failed attempts with 'x'.
    """
    span = s.makespan or 1.0
    crit = set(critical)
    scale = width / span
    lines = []
    robots = s.robots()
    shown = {r: one_line(r) for r in robots}
    name_w = max((len(x) for x in shown.values()), default=5)
    for r in robots:
        lane = [" "] * width
        for t in sorted((t for t in s.tasks + s.retried if t.robot == r), key=lambda t: t.start):
            a = min(width - 1, int(round(t.start * scale)))
            b = max(a + 1, min(width, int(round(t.end * scale))))
            fill = "x" if t.status != "done" else ("=" if t.id in crit else "-")
            label = str(t.id)
            for i in range(a, b):
                lane[i] = fill
            lane[a] = "|"
            if b - a - 1 >= len(label):
                for j, ch in enumerate(label):
                    lane[a + 1 + j] = ch
        lines.append(f"{shown[r]:>{name_w}} {''.join(lane)}|")
    ticks = f"{'':>{name_w}} 0{'':{max(0, width - len(f'{span:.1f}') - 1)}}{span:.1f} s"
    lines.append(ticks)
    return "\n".join(lines)


def summary_rows(s: Schedule) -> list[tuple[str, float, float, float]]:
    """(robot, tasks, busy s, idle s) per robot."""
    return [
        (r, sum(1 for t in s.tasks if t.robot == r and t.status == "done"), s.busy_time(r), s.idle_time(r))
        for r in s.robots()
    ]


def save_figure(fig, path: Path | str, inputs: Iterable[Path | str] = (), dpi: int = 120) -> Path:
    """Write a matplotlib figure as .png/.svg/.pdf (by the extension), atomically."""
    from osdag.files.atomic import write_file

    path = Path(path)
    fmt = path.suffix.lower().lstrip(".")
    return write_file(path, lambda f: fig.savefig(f, format=fmt, dpi=dpi), inputs=inputs,
                      what="chart")


def save_gantt(
    schedules: Sequence[Schedule],
    path: Path | str,
    titles: Sequence[str] | None = None,
    labels: dict[int, str] | None = None,
    inputs: Iterable[Path | str] = (),
) -> Path:
    """Write the schedules' Gantt charts, stacked, to PNG/SVG/PDF (by the extension)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    if path.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise ValueError(f"{path}: a Gantt chart is written as .png, .svg or .pdf")
    robots: list[str] = []
    for s in schedules:
        robots += [r for r in s.robots() if r not in robots]
    span = max((s.makespan for s in schedules), default=1.0) or 1.0
    cmap = plt.get_cmap("tab10")
    colour = {r: cmap(i % 10) for i, r in enumerate(robots)}
    fig, axes = plt.subplots(
        len(schedules), 1, figsize=(10, 0.5 + 0.55 * len(robots) * len(schedules) + 0.6 * len(schedules)),
        squeeze=False, sharex=True,
    )
    for ax, s, title in zip(axes[:, 0], schedules, titles or [None] * len(schedules)):
        for t in s.tasks + s.retried:
            y = robots.index(t.robot)
            ax.barh(y, t.duration, left=t.start, color=colour[t.robot],
                    edgecolor="black", hatch="//" if t.status != "done" else None, height=0.6)
            text = labels.get(t.id, str(t.id)) if labels else str(t.id)
            if t.duration > span * 0.02:
                ax.text(t.start + t.duration / 2, y, text, ha="center", va="center", fontsize=7)
        ax.set_yticks(range(len(robots)), robots)
        ax.invert_yaxis()
        ax.set_xlim(0, span * 1.02)
        ax.axvline(s.makespan, color="crimson", linestyle="--", linewidth=1)
        ax.set_title(title or f"{s.plan} — {s.policy}: makespan {s.makespan:.1f} s", fontsize=10)
        ax.grid(axis="x", alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    try:
        save_figure(fig, path, inputs)
    finally:
        plt.close(fig)
    return path
