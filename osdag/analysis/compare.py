"""Compare policies on one plan: makespan by policy, the lower bound, the gap.

`compare(plan)` runs each policy through the same dry run (`osdag.sim.simulate`) and
returns one `Row` per policy; the `optimal` row also carries the solver's proven bound,
which then tightens the bound every row is measured against. `gantt_stack` draws the
policies' Gantt charts one above the other on a shared time axis (matplotlib, imported
only there).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from osdag.policies.bounds import lower_bounds
from osdag.model import Plan

DEFAULT_POLICIES = ("online", "fixed", "sequential", "critical-path", "rollout", "optimal")


@dataclass
class Row:
    policy: str
    makespan: float
    seconds: float
    complete: bool
    schedule: object = None
    gap: float | None = None
    extra: dict = field(default_factory=dict)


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
                {"policy": r.policy, "makespan": round(r.makespan, 9), "gap": None if r.gap is None else round(r.gap, 6),
                 "complete": r.complete, "seconds": round(r.seconds, 4), **r.extra}
                for r in self.rows
            ],
        }


def compare(plan: Plan, policies=DEFAULT_POLICIES, *, time_limit: float | None = None) -> Comparison:
    """Run every policy in `policies` on `plan`; gaps against the best bound known."""
    from osdag.policies.optimal import Optimal, finish_extra
    from osdag.policies.heuristics import make
    from osdag.run.sim import simulate

    bounds = lower_bounds(plan)
    lb = max(bounds.values(), default=0.0)
    rows = []
    proven = False
    for name in policies:
        pol = make(name, time_limit=time_limit)
        t0 = time.perf_counter()
        sched = simulate(plan, pol)
        secs = time.perf_counter() - t0
        extra = {}
        if isinstance(pol, Optimal):
            finish_extra(sched, pol)
            extra = {k: sched.extra[k] for k in ("lower_bound", "optimal") if k in sched.extra}
            lb = max(lb, extra.get("lower_bound", 0.0))
            proven = proven or bool(extra.get("optimal"))
        rows.append(Row(name, sched.makespan, secs, sched.complete, sched, extra=extra))
    for r in rows:
        r.gap = (r.makespan - lb) / lb if lb > 0 else 0.0
    return Comparison(plan.name, lb, bounds, rows, proven)


def gantt_stack(comp: Comparison, path: Path | str, inputs=()) -> None:
    """One Gantt chart per policy, stacked, sharing the time axis; written to `path`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in comp.rows if r.schedule is not None]
    robots: list[str] = []
    for r in rows:
        for rb in r.schedule.robots():
            if rb not in robots:
                robots.append(rb)
    robots.sort()
    height = max(1.2, 0.32 * len(robots) + 0.6)
    fig, axes = plt.subplots(len(rows), 1, figsize=(10, height * len(rows)), sharex=True, squeeze=False)
    cmap = plt.get_cmap("tab20")
    for ax, row in zip(axes[:, 0], rows):
        lane = {rb: i for i, rb in enumerate(robots)}
        for t in row.schedule.tasks:
            ax.broken_barh([(t.start, t.end - t.start)], (lane[t.robot] - 0.4, 0.8),
                           facecolors=cmap(t.id % 20), edgecolor="black", linewidth=0.3)
            if len(row.schedule.tasks) <= 60:
                ax.text(t.start + (t.end - t.start) / 2, lane[t.robot], str(t.id), ha="center",
                        va="center", fontsize=6)
        ax.set_yticks(range(len(robots)))
        ax.set_yticklabels(robots, fontsize=7)
        ax.invert_yaxis()
        gap = "" if row.gap is None else f", gap {100 * row.gap:.1f}%"
        ax.set_title(f"{row.policy}: makespan {row.makespan:g}{gap}", fontsize=9, loc="left")
        ax.axvline(comp.lower_bound, color="red", linestyle="--", linewidth=0.8)
    axes[-1, 0].set_xlabel("time (s); dashed: lower bound")
    fig.suptitle(f"{comp.plan}: lower bound {comp.lower_bound:g}", fontsize=10)
    fig.tight_layout()
    from osdag.analysis.report import save_figure

    try:
        save_figure(fig, path, inputs)
    finally:
        plt.close(fig)
