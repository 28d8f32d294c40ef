"""Policies: how a free robot chooses its next task, and what the best could be.

`heuristics` (critical-path, rollout), `optimal` (OR-Tools CP-SAT, offline, replayed
through the dispatcher) and `bounds` (lower bounds on the makespan).
"""
