"""Sweeps: a grid of runs, run anywhere, tabulated.

`spec` reads and checks a sweep file (`schemas/sweep.schema.json`); `grid` expands it
into rows, one per run, each a pure function of its row; `backends` runs rows in this
process, on a pool of local workers or on Ray (`ray` imported only there);
`engine` ties them to the journal, progress, Ctrl-C and `--resume`; `table` writes
the results table and every run's JSON; `summary` the per-axis summary and its plot.
Nothing here knows what a run is: `osdag.analysis.jobs` does (the CLI passes it in),
so the loops of `run`, `physics`, `llm` and `analysis` may use the engine too.
"""
