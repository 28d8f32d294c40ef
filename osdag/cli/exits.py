"""Exit statuses of `osdag`, and the one path from an error to one.

`CODES` is the one table of them: `osdag --help` prints it (`EPILOG`), the README and
docs/formats.md say the same (tests/test_cli_ux.py and tests/test_formats_doc.py check):

| status | meaning |
| ---: | --- |
| 0 | done: the plan is valid; the run finished every task and the goal holds |
| 1 | problems in the input: a file, a plan, a scene, a policy or an extra that cannot run here, a model that cannot be asked — each printed on stderr as `file:line: task N: what is wrong` |
| 2 | usage: an unknown command or option, a bad option value, options that conflict or do nothing (Typer's own status) |
| 3 | the run ended short: a task failed or stayed blocked, or the scene's goal does not hold at the end (`--json` is still printed in full) |
| 4 | an internal error: a bug in OSDAG (`OSDAG_DEBUG=1` shows the traceback) |
| 5 | the planner needs an answer: a phrase of the instruction could mean several things or nothing here; each question on stderr (`--json`: `{"questions": [...]}`); nothing written |
| 130 | interrupted (Ctrl-C) |

Commands raise `OsdagError` or call `fail` (the one way to print problems and exit);
`OsdagGroup`, the app's command group, turns every `OsdagError` into its problems on
stderr and status 1, under `osdag` and under Typer's `CliRunner` alike;
`osdag.cli.app.main` adds 4 and 130.

`UsageError` is what a command raises for 2.
"""

from __future__ import annotations

from pathlib import Path
from typing import NoReturn

import typer
from typer.core import TyperGroup

from osdag.errors import OsdagError, Problem

OK, INPUT, USAGE, SHORT, INTERNAL, NEEDS_ANSWER, INTERRUPTED = 0, 1, 2, 3, 4, 5, 130

#: status → what it means, in the words `osdag --help` prints
CODES: dict[int, str] = {
    OK: "done (valid; a run that finished every task and reached the goal; the file was written)",
    INPUT: "problems in an input file, each printed as file:line: task N: reason (also a policy "
           "or an extra that is not installed here, a model that cannot be asked)",
    USAGE: "usage (unknown option or value, options that conflict or do nothing)",
    SHORT: "a run that ended short of its goal (a task never finished or the scene's goal does not "
           "hold; --json is still printed)",
    INTERNAL: "an internal error (a bug: OSDAG_DEBUG=1 shows the traceback)",
    NEEDS_ANSWER: "the planner needs an answer (osdag plan prints each question; --json gives them as data); nothing written",
    INTERRUPTED: "interrupted",
}
QUESTION = NEEDS_ANSWER  # the name osdag.cli.llm uses

# typer's own UsageError (typer may vendor click): raised in a command, it prints
# "Usage: …  Error: <message>" and exits 2
UsageError = typer.BadParameter.__mro__[1]

EPILOG = "Exit status: " + "; ".join(f"{code} {text}" for code, text in CODES.items()) + "."

__all__ = ["OK", "INPUT", "USAGE", "SHORT", "INTERNAL", "NEEDS_ANSWER", "QUESTION", "INTERRUPTED", "CODES", "EPILOG",
           "UsageError", "report", "fail", "OsdagGroup"]


def report(problems: list[Problem] | OsdagError) -> None:
    """Print problems to stderr, one per line."""
    if isinstance(problems, OsdagError):
        problems = problems.problems
    for p in problems:
        typer.echo(str(p), err=True)


def fail(problems: list[Problem] | OsdagError | str, code: int = INPUT,
         file: str | Path | None = None) -> NoReturn:
    """Print problems (or one message about `file`) to stderr and exit with `code`."""
    if isinstance(problems, str):
        problems = OsdagError(problems, file)
    report(problems)
    raise typer.Exit(code)


class OsdagGroup(TyperGroup):
    """The `osdag` command group: an `OsdagError` from any command is its problems on
    stderr and exit status 1, never a traceback."""

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except OsdagError as e:
            report(e)
            raise typer.Exit(INPUT) from None
