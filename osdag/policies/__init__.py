"""Policies: how a free robot chooses its next task, and what the best could be.

`registry` names every policy (`make_policy("critical-path")`); `basic` holds the three
FORMATS.md defines (online, fixed, sequential), `heuristics` critical-path and rollout,
`optimal` OR-Tools CP-SAT (offline, replayed through the dispatcher), and `bounds` lower
bounds on the makespan. Importing this package imports only the registry.
"""

from osdag.policies.registry import POLICIES, make_policy, names

__all__ = ["POLICIES", "make_policy", "names"]
