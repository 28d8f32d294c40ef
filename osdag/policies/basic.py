"""The three policies FORMATS.md defines exactly: `online`, `fixed`, `sequential`.

* `online` (the paper's Algorithm 1) — a free robot starts the smallest-id task among
  its own whose dependencies are done and whose preconditions hold: the base
  `Policy`'s rule, with per-robot heaps keyed by id;
* `fixed` (the paper's "w/o online scheduling") — each robot runs its own tasks in the
  plan's Kahn order (smallest ready id first), waiting when the next one is not ready;
* `sequential` (a flat plan) — one task at a time, in that same order.

`spec/vectors/` holds plans with the exact schedules these rules give; `tests/` checks
every start time of them, and the dispatcher against a second, naive implementation.
"""

from __future__ import annotations

from osdag.core.dispatch import OneAtATime, PerRobotOrder, Policy
from osdag.core.graph import topological_order

__all__ = ["Online", "Fixed", "Sequential"]


class Online(Policy):
    """A free robot starts its smallest-id ready task (the base policy's rule)."""

    name = "online"


class Fixed(Policy):
    """Each robot runs its tasks in the plan's Kahn order, waiting when the next is not ready."""

    name = "fixed"

    def ready_set(self, view):
        return PerRobotOrder(order=topological_order(view.plan.tasks))


class Sequential(Policy):
    """One task at a time, in the plan's Kahn order."""

    name = "sequential"

    def ready_set(self, view):
        return OneAtATime(topological_order(view.plan.tasks))
