"""The policy registry: every policy by name, what it does, and where its class lives.

One explicit table (`POLICIES`), read by the CLI (`osdag policies`, `--policy`), the
dry run, physics and `osdag compare`. Looking a name up imports nothing; `make_policy`
imports the policy's module only when it builds one, so `--policy online` never loads
the CP-SAT glue and `osdag policies` lists `optimal` without OR-Tools installed.

>>> names()
['critical-path', 'fixed', 'online', 'optimal', 'rollout', 'sequential']
>>> make_policy("fixed").name
'fixed'
>>> make_policy("rollout", width=2, time_limit=5.0).width   # options a policy lacks are dropped
2

A policy of your own is one more entry (or pass the `Policy` object itself wherever a
name is taken):

>>> register(Entry("mine", "osdag.policies.basic:Online", "the online rule, renamed"))
>>> make_policy("mine").name, "mine" in names()
('online', True)
>>> del POLICIES["mine"]
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
from dataclasses import dataclass
from typing import Any

from osdag.core.dispatch import Policy
from osdag.errors import SchedulingError

__all__ = ["Entry", "POLICIES", "names", "make_policy", "register", "available", "needs_hint"]


@dataclass(frozen=True)
class Entry:
    """One policy: its name, `module:Class` (any callable returning a `Policy`), a line
    saying what a free robot does under it, and the (module, extra) it cannot run without."""

    name: str
    target: str
    description: str
    needs: tuple[str, str] | None = None


POLICIES: dict[str, Entry] = {e.name: e for e in (
    Entry("online", "osdag.policies.basic:Online",
          "a free robot starts its smallest-id ready task (the paper's Algorithm 1)"),
    Entry("fixed", "osdag.policies.basic:Fixed",
          "each robot runs its tasks in the plan's Kahn order (smallest ready id first)"),
    Entry("sequential", "osdag.policies.basic:Sequential",
          "one task at a time, in the plan's Kahn order"),
    Entry("critical-path", "osdag.policies.heuristics:CriticalPath",
          "a free robot starts its ready task with the longest remaining path to the end"),
    Entry("rollout", "osdag.policies.heuristics:Rollout",
          "tries its best few ready tasks in a simulated run of the rest; starts the best"),
    Entry("optimal", "osdag.policies.optimal:Optimal",
          "OR-Tools CP-SAT schedule (proven optimal within the time limit), replayed",
          needs=("ortools", "opt")),
)}


def names() -> list[str]:
    """Every registered policy name, sorted."""
    return sorted(POLICIES)


def register(entry: Entry) -> None:
    """Add (or replace) a policy; an explicit call, never a side effect of an import."""
    POLICIES[entry.name] = entry


def available(name: str) -> bool:
    """Whether this installation has what the policy needs (e.g. OR-Tools for optimal)."""
    needs = _entry(name).needs
    return needs is None or importlib.util.find_spec(needs[0]) is not None


def needs_hint(name: str) -> str | None:
    """`pip install 'osdag[EXTRA]'` for a policy that needs an extra, else None."""
    needs = _entry(name).needs
    return None if needs is None else f"pip install 'osdag[{needs[1]}]'"


def _entry(name: str) -> Entry:
    try:
        return POLICIES[name]
    except KeyError:
        raise SchedulingError(f"unknown policy {name!r} (known: {', '.join(names())})") from None


def make_policy(policy: str | Policy, **options: Any) -> Policy:
    """A policy by name, built with the `options` its class takes (`time_limit=` for
    optimal, `width=` for rollout; None values and options it does not take are left
    out). A `Policy` object is returned as it is. Raises `SchedulingError` for an
    unknown name."""
    if isinstance(policy, Policy):
        return policy
    module, _, attr = _entry(policy).target.partition(":")
    factory = getattr(importlib.import_module(module), attr)
    if options:
        try:
            params = inspect.signature(factory).parameters
        except (TypeError, ValueError):
            params = {}
        options = {k: v for k, v in options.items() if k in params and v is not None}
    return factory(**options)
