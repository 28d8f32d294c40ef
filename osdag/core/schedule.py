"""A schedule: what every executor returns — who did which task, from when to when.

`Schedule.to_json()` is the `--json` object of FORMATS.md:
`{"plan", "policy", "makespan", "tasks": [{"id", "robot", "start", "end"}, ...]}`,
tasks sorted by id, with extra keys (status, blocked tasks, …) added, never renamed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class ScheduledTask:
    id: int
    robot: str
    start: float
    end: float
    status: str = "done"  # done | failed | retried (a failed attempt that was tried again)
    attempts: int = 1
    note: str | None = None

    @property
    def duration(self) -> float:
        return self.end - self.start


@dataclass
class Schedule:
    plan: str
    policy: str
    tasks: list[ScheduledTask]
    blocked: list[dict[str, Any]] = field(default_factory=list)  # {"id", "reason"}
    unmet_goals: list[str] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)
    retried: list[ScheduledTask] = field(default_factory=list)  # failed attempts tried again

    @property
    def makespan(self) -> float:
        return max((t.end for t in self.tasks), default=0.0)

    @property
    def complete(self) -> bool:
        """Every task of the plan finished (none failed, none left blocked)."""
        return not self.blocked and all(t.status == "done" for t in self.tasks)

    def robots(self) -> list[str]:
        seen: dict[str, None] = {}
        for t in self.tasks:
            seen.setdefault(t.robot)
        return list(seen)

    def busy_time(self, robot: str) -> float:
        """Time `robot` spent on tasks, failed attempts included."""
        return sum(t.duration for t in self.tasks + self.retried if t.robot == robot)

    def idle_time(self, robot: str) -> float:
        """Time within the makespan that `robot` spent not working."""
        return self.makespan - self.busy_time(robot)

    def by_id(self) -> dict[int, ScheduledTask]:
        return {t.id: t for t in self.tasks}

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "plan": self.plan,
            "policy": self.policy,
            "makespan": round(float(self.makespan), 9),
            "tasks": [
                {
                    "id": t.id,
                    "robot": t.robot,
                    "start": round(float(t.start), 9),
                    "end": round(float(t.end), 9),
                    **({"status": t.status} if t.status != "done" else {}),
                }
                for t in sorted(self.tasks, key=lambda t: t.id)
            ],
        }
        if self.retried:
            out["retried"] = [
                {"id": t.id, "robot": t.robot, "start": round(float(t.start), 9),
                 "end": round(float(t.end), 9), "reason": t.note}
                for t in sorted(self.retried, key=lambda t: (t.start, t.id))
            ]
        out["complete"] = self.complete
        if self.blocked:
            out["blocked"] = self.blocked
        out["goal_reached"] = not self.unmet_goals
        out["unmet_goals"] = list(self.unmet_goals)  # always there, empty when the goal holds
        out.update(self.extra)
        return out
