"""Core: the world, the task graph, validation and the dispatcher — no I/O, no clock.

`world` is the symbolic world state σ, the precondition/effect vocabulary and the one
duration formula; `graph` the plan's DAG algorithms; `pools` who may take a pooled
task; `dispatch` the paper's Algorithm 1 (ready sets, the policy's read-only view);
`rollforward` the dispatcher driven without a clock (how a plan would go); `validate`
the static checks on top of it; `schedule` the result value every executor returns.
Nothing here imports a policy, an executor or a heavy library (tests/test_architecture.py).
"""
