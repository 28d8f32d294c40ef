"""The live view: a small local web server that shows a run as it happens.

`osdag simulate PLAN --serve` and `osdag execute PLAN --serve` start it. The run page (`/`)
draws the plan's DAG with each task's state, the Gantt chart growing one lane per robot,
the blocked list with reasons, the makespan so far against the lower bound, the final
`--json` figures and, in physics with a renderer, the latest frame. Each person
(`kind: human` robot) gets a worker page (`/worker/ROBOT_ID`): their current task in large
type, what comes next, and Done / Failed buttons.

`server` is the web app (Starlette, server-sent events, pages from `static/`); `session`
runs it beside a run. Both read and answer an `osdag.run.events.Feed`; nothing in the
core imports this package (extra `web`: `pip install 'osdag[web]'`).
"""
