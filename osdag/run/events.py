"""The event feed: what a run looks like right now, for the live view and the people in it.

An executor (the SimPy dry run, SAPIEN physics) publishes to a `Feed` as it goes —

* `started(start, attempt, expected_end)` — a task began (one bar of the Gantt);
* `ended(task_id, now, status)` — that attempt ended: "done", "retried" or "failed";
* `sync(dispatcher, now)` — after every instant's decisions: each task's state
  (waiting, ready, running, done, failed, cancelled) and the blocked list, read from the
  dispatcher (which stays free of I/O: the feed reads it, it never calls the feed);
* `tick(now)`, `frame(png)` — the clock moved on, the latest rendered picture;
* `finish(result)` — the run is over; `result` is the object `--json` prints.

People are asked through the same feed: `ask(start)` puts a task on its person's screen,
`await_answer(start, now)` waits (in the executor's thread) until the person answers, and
`answer(robot, task, attempt, verdict, reason)` (from any thread, e.g. a web request)
records that answer once. Answers are keyed by task id and attempt: a second "done" for
the same attempt changes nothing, and an answer for an attempt that is no longer the
person's current one is refused (`Stale`), so a stale page can never complete a task.
An answer given before the task is due is kept as a **pending early answer** (`pending`
true, shown on every page) until the run books it when the task is due; until then
`withdraw(robot, task, attempt)` takes it back, and the task waits for a new answer.

Readers take `snapshot()` (a JSON-ready dict with a `version` that grows with every
change) and may `listen(callback)` to be told, in the publisher's thread, that something
changed. The feed does no I/O and imports no web framework: `osdag.live` serves it.
"""

from __future__ import annotations

import threading
import time
from typing import Any, Callable

from osdag.model import Plan

__all__ = ["Feed", "Stale", "Conflict", "STATES"]

#: every state a task can be in, in the order a task goes through them
STATES = ("waiting", "ready", "running", "done", "failed", "cancelled")
VERDICTS = ("done", "failed")
#: the longest failure reason kept (characters)
MAX_REASON = 500


class Stale(Exception):
    """The answer is for a task or attempt that is not the person's current one."""


class Conflict(Exception):
    """That attempt was already answered otherwise."""


def robot_label(robot: Any) -> str:
    """A task's `robot` field as shown: an id, `a|b` for a pool, or `any`."""
    return robot if isinstance(robot, str) else "|".join(robot)


def layers(plan: Plan) -> dict[int, int]:
    """Each task's column in a left-to-right drawing of the DAG: its longest chain of
    dependencies (0 for a task with none)."""
    from osdag.core.graph import topological_order

    ids = set(plan.by_id)
    col: dict[int, int] = {}
    for tid in topological_order(plan.tasks):
        deps = [d for d in plan.by_id[tid].dependencies if d in ids]
        col[tid] = 1 + max((col[d] for d in deps), default=-1)
    return col


class Feed:
    """The live state of one run of `plan`: thread-safe, no I/O.

    `mode` names the executor ("dry run", "physics"), `speed` the pacing of the clock
    (simulated seconds per wall second; None when not paced) and `lower_bound` the best
    bound on the makespan, shown against the makespan so far.
    """

    def __init__(self, plan: Plan, *, mode: str = "dry run", policy: str = "online",
                 speed: float | None = None, lower_bound: float | None = None):
        self.plan = plan
        self._cv = threading.Condition()
        self._listeners: list[Callable[[], None]] = []
        self.version = 0
        self.mode, self.policy, self.speed, self.lower_bound = mode, policy, speed, lower_bound
        self.humans = [r.id for r in plan.scene.robots if r.kind == "human"]
        col = layers(plan)
        self.tasks: dict[int, dict[str, Any]] = {
            t.id: {"id": t.id, "label": t.label(), "robot": robot_label(t.robot),
                   "deps": [d for d in t.dependencies if d in plan.by_id],
                   "layer": col.get(t.id, 0), "state": "waiting", "attempt": 0, "by": None}
            for t in sorted(plan.tasks, key=lambda t: t.id)
        }
        for t in self.tasks.values():
            if not t["deps"]:
                t["state"] = "ready"
        self.bars: list[dict[str, Any]] = []
        self._open: dict[int, dict[str, Any]] = {}  # task id → its running bar
        self.blocked: list[dict[str, Any]] = []
        self.now = 0.0
        self.status = "starting"  # running | waiting for a person | finished | stopped
        self.result: dict[str, Any] | None = None
        self.prompts: dict[str, dict[str, Any]] = {}  # person → their current task
        self.answers: dict[tuple[int, int], dict[str, Any]] = {}  # (task, attempt) → answer
        self._asked: dict[int, int] = {}  # task → attempts put to a person
        self.png: bytes | None = None
        self.frames = 0
        self._last_notice = 0.0

    # -- for readers ------------------------------------------------------------------

    def listen(self, callback: Callable[[], None]) -> None:
        """Call `callback()` (in the publisher's thread) after every change."""
        with self._cv:
            self._listeners.append(callback)

    def unlisten(self, callback: Callable[[], None]) -> None:
        with self._cv:
            if callback in self._listeners:
                self._listeners.remove(callback)

    def snapshot(self) -> dict[str, Any]:
        """Everything a page shows, as plain JSON-ready data (a copy)."""
        with self._cv:
            done_ends = [b["end"] for b in self.bars if b["end"] is not None]
            return {
                "version": self.version,
                "plan": self.plan.name,
                "instruction": self.plan.instruction,
                "mode": self.mode,
                "policy": self.policy,
                "speed": self.speed,
                "status": self.status,
                "now": self.now,
                "makespan_so_far": max(done_ends, default=0.0),
                "lower_bound": self.lower_bound,
                "robots": [{"id": r.id, "kind": r.kind} for r in self.plan.scene.robots],
                "humans": list(self.humans),
                "tasks": [dict(t, deps=list(t["deps"])) for t in self.tasks.values()],
                "bars": [dict(b) for b in self.bars],
                "blocked": [dict(b) for b in self.blocked],
                "prompts": {r: dict(p) for r, p in self.prompts.items()},
                "answers": [dict(a) for a in self.answers.values()],
                "result": self.result,
                "frame": self.frames if self.png is not None else None,
            }

    def wait_change(self, version: int, timeout: float | None = None) -> int:
        """Block until the version passes `version` (or `timeout` s); the version now."""
        with self._cv:
            self._cv.wait_for(lambda: self.version > version, timeout)
            return self.version

    # -- for executors ----------------------------------------------------------------

    def _changed(self) -> None:
        """Call with the lock held: a new version; wake waiters and listeners."""
        self.version += 1
        self._last_notice = time.monotonic()
        self._cv.notify_all()
        for f in list(self._listeners):
            f()

    def started(self, start: Any, attempt: int, expected_end: float | None = None) -> None:
        """`start` (a dispatcher `Start`) began its `attempt`-th attempt."""
        tid = start.task.id
        with self._cv:
            if self.status == "starting":
                self.status = "running"
            bar = {"id": tid, "robot": start.robot, "attempt": attempt, "start": start.time,
                   "end": None, "expected_end": expected_end if expected_end is not None
                   else start.time + start.duration, "status": "running", "note": None}
            self.bars.append(bar)
            self._open[tid] = bar
            t = self.tasks[tid]
            t.update(state="running", attempt=attempt, by=start.robot)
            self.now = max(self.now, start.time)
            self._changed()

    def ended(self, tid: int, now: float, status: str, note: str | None = None) -> None:
        """The running attempt of `tid` ended at `now`: done, retried or failed."""
        with self._cv:
            bar = self._open.pop(tid, None)
            if bar is not None:
                bar.update(end=now, status=status, note=note)
            self.now = max(self.now, now)
            self._changed()

    def sync(self, d: Any, now: float) -> None:
        """Read every task's state and the blocked list from dispatcher `d` at `now`."""
        busy = {s.robot: tid for tid, s in d.running.items()}
        states = {}
        for tid, t in self.tasks.items():
            if tid in d.done:
                states[tid] = "done"
            elif tid in d.running:
                states[tid] = "running"
            elif tid in d.failed:
                states[tid] = "failed"
            elif tid in d.cancelled:
                states[tid] = "cancelled"
            elif all(x in d.done for x in t["deps"]):
                states[tid] = "ready"
            else:
                states[tid] = "waiting"
        blocked = []
        for b in d.blocked():
            reason = b.reason
            r = b.task.robot
            if (states[b.task.id] == "ready" and isinstance(r, str) and r in busy
                    and reason.startswith("no robot of its pool")):
                reason = f"{r} is busy with task {busy[r]}"
            blocked.append({"id": b.task.id, "reason": reason})
        with self._cv:
            for tid, st in states.items():
                self.tasks[tid]["state"] = st
            self.blocked = blocked
            self.now = max(self.now, now)
            if self.status == "starting":
                self.status = "running"
            self._changed()

    def tick(self, now: float, every: float = 0.25) -> None:
        """The clock reached `now`; readers hear of it at most every `every` wall seconds."""
        with self._cv:
            self.now = max(self.now, now)
            if time.monotonic() - self._last_notice >= every:
                self._changed()

    def frame(self, png: bytes) -> None:
        """The latest rendered picture of the run (PNG bytes)."""
        with self._cv:
            self.png = png
            self.frames += 1
            self._changed()

    def finish(self, result: dict[str, Any]) -> None:
        """The run is over: `result` is what `--json` prints."""
        with self._cv:
            self.result = result
            self.status = "finished"
            self.now = max(self.now, float(result.get("makespan", 0.0)))
            self._changed()

    def stop(self, why: str = "stopped") -> None:
        """The run ended without a result (interrupted); a person waiting is let go."""
        with self._cv:
            if self.status != "finished":
                self.status = why
            self._changed()

    # -- people -----------------------------------------------------------------------

    def ask(self, start: Any) -> int:
        """Put `start`'s task on its person's screen; returns the attempt number."""
        tid = start.task.id
        with self._cv:
            attempt = self._asked[tid] = self._asked.get(tid, 0) + 1
            self.prompts[start.robot] = {
                "task": tid, "attempt": attempt, "label": start.task.label(),
                "since": start.time, "due": start.time + start.duration, "due_now": False,
                "answer": None}
            self._changed()
            return attempt

    def await_answer(self, start: Any, now: float, poll: float = 0.5) -> str | None:
        """Wait until the person answers `start`'s current attempt: None for done, else
        the reason it failed. Called by the executor when the task is due."""
        robot, tid = start.robot, start.task.id
        with self._cv:
            p = self.prompts.get(robot)
            if p is None or p["task"] != tid:  # never shown: show it now (the lock is an RLock)
                self.ask(start)
                p = self.prompts[robot]
            key = (tid, p["attempt"])
            self.now = max(self.now, now)
            if key not in self.answers:
                p["due_now"] = True
                self.status = "waiting for a person"
                self._changed()
            # a short timeout, so that Ctrl-C reaches a main thread waiting here
            while key not in self.answers and self.status == "waiting for a person":
                self._cv.wait(poll)
            if key not in self.answers:
                raise Stale(f"the run {self.status} while {robot} had task {tid} to answer")
            a = self.answers[key]
            a["pending"] = False  # booked: it can no longer be withdrawn
            del self.prompts[robot]
            self.status = "running"
            self._changed()
        if a["verdict"] == "done":
            return None
        return f"{robot} reported the task failed: {a['reason']}"

    def answer(self, robot: str, task: int, attempt: int, verdict: str,
               reason: str | None = None) -> tuple[bool, dict[str, Any]]:
        """Record a person's answer once. Returns (new, the answer kept).

        Raises ValueError for a malformed answer, Conflict when that attempt was already
        answered otherwise, Stale when it is not the person's current task and attempt.
        """
        if verdict not in VERDICTS:
            raise ValueError(f"verdict must be one of {', '.join(VERDICTS)}, not {verdict!r}")
        reason = (reason or "").strip()[:MAX_REASON]
        if verdict == "failed" and not reason:
            raise ValueError("a failed task needs a reason")
        key = (int(task), int(attempt))
        with self._cv:
            old = self.answers.get(key)
            if old is not None:
                if old["robot"] == robot and old["verdict"] == verdict:
                    return False, dict(old)
                raise Conflict(f"task {task} (attempt {attempt}) was already answered "
                               f"{old['verdict']} by {old['robot']}")
            p = self.prompts.get(robot)
            if p is None or (p["task"], p["attempt"]) != key:
                now = (f"task {p['task']} (attempt {p['attempt']})" if p else "nothing")
                raise Stale(f"task {task} (attempt {attempt}) is not {robot}'s current task; "
                            f"{robot} has {now} to answer")
            a = {"robot": robot, "task": key[0], "attempt": key[1], "verdict": verdict,
                 "reason": reason or None, "at": self.now, "early": not p["due_now"],
                 "pending": not p["due_now"]}  # due now: the run books it at once
            self.answers[key] = a
            p["answer"] = dict(a)
            self._changed()
            return True, dict(a)

    def withdraw(self, robot: str, task: int, attempt: int) -> dict[str, Any]:
        """Take back `robot`'s answer to (task, attempt) before the run books it; returns
        the answer taken back. Raises Stale when there is none or it is already booked."""
        key = (int(task), int(attempt))
        with self._cv:
            a = self.answers.get(key)
            p = self.prompts.get(robot)
            if a is None or a["robot"] != robot:
                raise Stale(f"{robot} has no answer to task {task} (attempt {attempt}) to withdraw")
            if not a.get("pending") or p is None or (p["task"], p["attempt"]) != key:
                raise Stale(f"task {task} (attempt {attempt}) is already booked "
                            f"{a['verdict']}: it cannot be withdrawn")
            del self.answers[key]
            p["answer"] = None
            self._changed()
            return dict(a, pending=False)
