"""People in the loop: tasks of `kind: human` robots are shown to a person and answered.

The paper's human–robot experiment gives some subtasks to a person. Here the person
gets each of their dispatched tasks as a line ("Human worker: task 5 — pick
green_cube") and, when the task is due, answers `done` or `failed`; robots' tasks go
on meanwhile on the dry-run clock. A failed answer is handled like any failed skill:
retried up to the retry limit, then dropped with what depends on it.

`TerminalHumans` asks on a terminal; `FeedHumans` asks through the event feed
(`osdag.run.events`), which the live view's worker page (`/worker/ROBOT_ID`) shows and
answers. Both plug into `osdag.run.sim.simulate` and `osdag.physics.execute.execute` as
their `on_start` / `outcome` hooks, so the same dispatcher decides what the person is asked
to do, and when.
"""

from __future__ import annotations

from typing import TextIO

from osdag.core.dispatch import Start
from osdag.errors import printable
from osdag.model import Plan

DONE = {"done", "d", "y", "yes", "ok"}
FAILED = {"failed", "fail", "f", "n", "no"}


def announce(s: Start) -> str:
    """The line that gives a person a task: "Human worker: task 5 — pick green_cube ..."."""
    return printable(f"Human {s.robot}: task {s.task.id} — {s.task.label()}  (due at t={s.time + s.duration:.1f} s)")


class TerminalHumans:
    """Asks a person at (`ask`, `tell`) streams about the tasks of human robots."""

    def __init__(self, plan: Plan, ask: TextIO, tell: TextIO):
        self.humans = {r.id for r in plan.scene.robots if r.kind == "human"}
        self.ask, self.tell = ask, tell
        self.answers: list[tuple[int, str]] = []
        self.ended = False  # the input ended: nobody is there to ask again

    def on_start(self, s: Start) -> None:
        if s.robot in self.humans:
            self.tell.write(announce(s) + "\n")
            self.tell.flush()

    def outcome(self, s: Start, now: float) -> str | None:
        if s.robot not in self.humans:
            return None
        if self.ended:  # asked once after the end: the next attempts are not asked again
            self.answers.append((s.task.id, "<end of input>"))
            return "no answer from the person (input ended)"
        while True:
            self.tell.write(printable(f"[t={now:.1f} s] {s.robot}, is task {s.task.id} ({s.task.label()}) "
                                      "done? [done/failed]: "))
            self.tell.flush()
            line = self.ask.readline()
            if not line:
                self.ended = True
                self.tell.write("\n  (input ended: no further task of a person is asked; each counts as "
                                "not done)\n")
                self.answers.append((s.task.id, "<end of input>"))
                return "no answer from the person (input ended)"
            word = line.strip().lower()
            if word in DONE:
                self.answers.append((s.task.id, "done"))
                return None
            if word in FAILED:
                self.answers.append((s.task.id, "failed"))
                return f"{s.robot} reported the task failed"
            self.tell.write(f"  please answer 'done' or 'failed' (got {line.strip()!r})\n")


class FeedHumans:
    """Asks the people through a `Feed` (their worker pages answer it).

    `on_start` puts a person's task on their screen (and, with `tell`, prints the line
    for whoever watches the terminal); `outcome`, when the task is due, waits for the
    person's answer — given early or late, it counts once for that task and attempt.
    """

    def __init__(self, plan: Plan, feed, tell: TextIO | None = None, where: str = ""):
        self.humans = {r.id for r in plan.scene.robots if r.kind == "human"}
        self.feed, self.tell, self.where = feed, tell, where
        self.answers: list[tuple[int, str]] = []

    def on_start(self, s: Start) -> None:
        if s.robot in self.humans:
            self.feed.ask(s)
            if self.tell is not None:
                self.tell.write(announce(s) + printable(f" — answer on {self.where}{s.robot}" if self.where else "")
                                + "\n")
                self.tell.flush()

    def outcome(self, s: Start, now: float) -> str | None:
        if s.robot not in self.humans:
            return None
        why = self.feed.await_answer(s, now)
        self.answers.append((s.task.id, "done" if why is None else "failed"))
        if self.tell is not None:
            self.tell.write(printable(f"[t={now:.1f} s] {s.robot}: task {s.task.id} "
                                      + ("done" if why is None else f"failed ({why})")) + "\n")
            self.tell.flush()
        return why
