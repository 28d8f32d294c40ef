"""Exit statuses: what `osdag`'s exit code means, the same for every command.

    0  done: the input is valid, the run finished every task and reached the goal
    1  a problem in an input file (each printed as `file:line: task N: reason`)
    2  a usage error: an unknown option or value, or options that conflict or do nothing
    3  a run (simulate, execute) that ended short: a task never finished, or the
       scene's goal does not hold at the end (`--json` is still printed in full)

`EPILOG` is that table for `osdag --help`; `UsageError` is what a command raises for 2.
"""

from __future__ import annotations

import typer

# typer's own UsageError (typer may vendor click): raised in a command, it prints
# "Usage: …  Error: <message>" and exits 2
UsageError = typer.BadParameter.__mro__[1]

OK = 0
INPUT = 1
USAGE = 2
SHORT = 3

EPILOG = (
    "Exit status: 0 ok (valid; a run that finished every task and reached the goal); "
    "1 problems in an input file, each printed as file:line: task N: reason; "
    "2 usage (unknown option or value, options that conflict or do nothing); "
    "3 a run that ended short of its goal (a task never finished or the scene's goal "
    "does not hold; --json is still printed)."
)
