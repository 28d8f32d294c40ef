"""Compare policies on one plan: makespan by policy, the lower bound, the gap.

`compare(plan)` runs each policy through the same dry run (`osdag.run.sim.simulate`) and
returns one `Row` per policy; the `optimal` row also carries the solver's proven bound,
which then tightens the bound every row is measured against. `gantt_stack` draws the
policies' Gantt charts one above the other on a shared time axis (matplotlib, imported
only there).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from osdag.policies.bounds import gap, lower_bounds
from osdag.model import Plan

DEFAULT_POLICIES = ("online", "fixed", "sequential", "critical-path", "rollout", "optimal")


@dataclass
class Row:
    """One policy's run. `gap` is None for a run that did not complete (a makespan of
    the tasks that ran is no makespan of the plan); `why` then says what stopped it."""

    policy: str
    makespan: float
    seconds: float
    complete: bool
    schedule: object = None
    gap: float | None = None
    extra: dict = field(default_factory=dict)
    why: str | None = None


def incomplete_reason(sched) -> str:
    """Why a run ended short, in one line: its first blocked or failed task."""
    if sched.blocked:
        b = sched.blocked[0]
        more = f" (and {len(sched.blocked) - 1} more)" if len(sched.blocked) > 1 else ""
        return f"task {b['id']}: {b['reason']}{more}"
    bad = [t for t in sched.tasks if t.status != "done"]
    if bad:
        return f"task {bad[0].id}: {bad[0].status}" + (f": {bad[0].note}" if bad[0].note else "")
    return "not every task finished"


def percent(g: float | None) -> str:
    """A gap as the tables print it: one decimal, never `-0.0%`; `—` for none."""
    if g is None:
        return "—"
    return f"{round(100 * g, 1) + 0.0:.1f}%"


@dataclass
class Comparison:
    plan: str
    lower_bound: float
    bounds: dict
    rows: list[Row]
    optimal: bool = False  # some row's makespan is proven optimal

    def to_json(self) -> dict:
        return {
            "plan": self.plan,
            "lower_bound": round(self.lower_bound, 9),
            "bounds": {k: round(v, 9) for k, v in self.bounds.items()},
            "optimal_known": self.optimal,
            "policies": [
                {"policy": r.policy, "makespan": round(r.makespan, 9),
                 "gap": None if r.gap is None else round(r.gap, 6) + 0.0,
                 "complete": r.complete, "seconds": round(r.seconds, 4), **r.extra,
                 **({} if r.why is None else {"incomplete": r.why})}
                for r in self.rows
            ],
        }


def compare(plan: Plan, policies=DEFAULT_POLICIES, *, time_limit: float | None = None,
            deterministic: bool = False) -> Comparison:
    """Run every policy in `policies` on `plan`; gaps against the best bound known.
    `deterministic`: `optimal` searches by work done, not wall time (`osdag sweep`)."""
    from osdag.policies.registry import make_policy
    from osdag.run.sim import simulate

    bounds = lower_bounds(plan)
    lb = max(bounds.values(), default=0.0)
    rows = []
    proven = False
    for name in policies:
        pol = make_policy(name, time_limit=time_limit, deterministic=deterministic or None)
        t0 = time.perf_counter()
        sched = simulate(plan, pol)  # `optimal` puts its proven bound into sched.extra
        secs = time.perf_counter() - t0
        extra = {}
        if "optimal" in sched.extra:
            extra = {k: sched.extra[k] for k in ("lower_bound", "optimal") if k in sched.extra}
            lb = max(lb, extra.get("lower_bound", 0.0))
            proven = proven or bool(extra.get("optimal"))
        rows.append(Row(name, sched.makespan, secs, sched.complete, sched, extra=extra,
                        why=None if sched.complete else incomplete_reason(sched)))
    for r in rows:  # no gap for a run that did not finish: it has no makespan of the plan
        r.gap = gap(r.makespan, plan, lb)[1] if r.complete else None
    return Comparison(plan.name, lb, bounds, rows, proven)


def gantt_stack(comp: Comparison, path: Path | str, plan: Plan | None = None, inputs=()) -> Path:
    """One Gantt chart per policy, stacked on one time axis, coloured by robot, with a
    key; the lower bound dashed; with `plan`, bars say action and object and each
    panel's critical path is outlined (`osdag.analysis.report.save_gantt`)."""
    from osdag.analysis.report import save_gantt, schedule_critical_path

    rows = [r for r in comp.rows if r.schedule is not None]
    titles = [f"{r.policy}: makespan {r.makespan:.2f} s" + (", INCOMPLETE" if not r.complete else
                                                           f", gap {percent(r.gap)}") for r in rows]
    labels = robots = None
    critical = None
    if plan is not None:
        labels = {t.id: t.label() for t in plan.tasks}
        robots = list(plan.scene.robot_ids)
        deps = {t.id: t.dependencies for t in plan.tasks}
        critical = [[t.id for t in schedule_critical_path(r.schedule, deps)] for r in rows]
    return save_gantt([r.schedule for r in rows], path, titles=titles, labels=labels,
                      critical=critical, robots=robots, lower_bound=comp.lower_bound, inputs=inputs)
