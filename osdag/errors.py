"""Problems: what is wrong with an input, as values, until the CLI prints them.

Validators return lists of `Problem`; loaders raise `OsdagError`, which carries the
same list. The CLI prints each problem on one line,
`plans/p.yaml:12: task 7: robot arm_b cannot reach red_cube (0.93 m > 0.85 m)`,
and exits non-zero. No other exception type should reach a user.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Problem:
    """One thing wrong: where (file, line, column, task), what, and how to fix it.

    `hint` is the fix in a few words ("did you mean arm_b?", "the scene has: …");
    `code` a short stable name of the check (for SARIF rules and scripts).
    """

    file: str | None
    message: str
    line: int | None = None
    task: int | None = None
    column: int | None = None
    hint: str | None = None
    code: str | None = None

    def __str__(self) -> str:
        where = self.file or ("<input>" if self.line is not None or self.task is not None else "osdag")
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        task = f" task {self.task}:" if self.task is not None else ""
        hint = f"; {self.hint}" if self.hint else ""
        return f"{where}:{task} {self.message}{hint}"

    def to_json(self) -> dict:
        return {"file": self.file, "line": self.line, "column": self.column, "task": self.task,
                "message": self.message, "hint": self.hint, "code": self.code}


class OsdagError(Exception):
    """An input OSDAG cannot use; `problems` says every reason found."""

    def __init__(self, problems: list[Problem] | Problem | str, file: str | Path | None = None):
        if isinstance(problems, str):
            problems = [Problem(str(file) if file else None, problems)]
        elif isinstance(problems, Problem):
            problems = [problems]
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))
