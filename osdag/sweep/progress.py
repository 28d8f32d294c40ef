"""Progress of a long sweep, on stderr: runs done, failures, time left.

On a terminal a bar (rich) redrawn in place; otherwise — a log, CI — one plain line
about every 10 % of the runs (and at least every 30 s), so a log shows that a sweep
lives without filling up. `quiet` shows nothing.
"""

from __future__ import annotations

import sys
import time


def _eta(seconds: float) -> str:
    """
    >>> _eta(42.4), _eta(75), _eta(7300)
    ('42 s', '1 min 15 s', '2 h 1 min')
    """
    s = int(round(seconds))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60} s"
    return f"{s // 3600} h {s % 3600 // 60} min"


class Progress:
    def __init__(self, total: int, label: str, *, quiet: bool = False, stream=None):
        self.total, self.label = total, label
        self.done = self.failed = 0
        self.stream = stream or sys.stderr
        self.t0 = time.monotonic()
        self._last_line = (0, self.t0)
        self._bar = None
        if quiet or total == 0:
            self.mode = "quiet"
        elif getattr(self.stream, "isatty", lambda: False)():
            self.mode = "bar"
        else:
            self.mode = "lines"

    def __enter__(self) -> "Progress":
        if self.mode == "bar":
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress as Bar, TextColumn, TimeRemainingColumn

            self._bar = Bar(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                            TextColumn("[red]{task.fields[failed]} failed"), TextColumn("left"),
                            TimeRemainingColumn(), console=Console(file=self.stream), transient=False)
            self._bar.__enter__()
            self._job = self._bar.add_task(self.label, total=self.total, failed=0)
        return self

    def left(self) -> float | None:
        if not self.done:
            return None
        return (time.monotonic() - self.t0) / self.done * (self.total - self.done)

    def line(self) -> str:
        left = self.left()
        return (f"{self.label}: {self.done}/{self.total} runs, {self.failed} failed"
                + ("" if left is None or self.done == self.total else f", about {_eta(left)} left"))

    def update(self, ok: bool) -> None:
        self.done += 1
        self.failed += not ok
        if self.mode == "bar":
            self._bar.update(self._job, completed=self.done, failed=self.failed)
        elif self.mode == "lines":
            now = time.monotonic()
            step = max(1, self.total // 10)
            if self.done - self._last_line[0] >= step or now - self._last_line[1] >= 30 or self.done == self.total:
                self._last_line = (self.done, now)
                print(self.line(), file=self.stream, flush=True)

    def __exit__(self, *exc) -> None:
        if self._bar is not None:
            self._bar.__exit__(*exc)
