"""Core: the world, the task graph, validation and the dispatcher — no I/O, no clock.

`world` is the symbolic world state σ and the precondition/effect vocabulary, `graph`
the plan's DAG algorithms, `pools` who may take a pooled task, `validate` the static
checks and roll-forward, `dispatch` the paper's Algorithm 1, and `schedule` the result
value every executor returns.
"""
