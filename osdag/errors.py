"""Problems: what is wrong with an input, as values, until the CLI prints them.

Validators return lists of `Problem`; loaders raise `OsdagError`, which carries the
same list. The CLI prints each problem on one line,
`plans/p.yaml:12: task 7: robot arm_b cannot reach red_cube (0.93 m > 0.85 m)`,
and exits non-zero. No other exception type should reach a user.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

# C0/C1 controls (tab and newline aside), DEL, and the bidirectional overrides that make
# text read differently from what it is ("Trojan source")
_UNPRINTABLE = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u202a-\u202e\u2066-\u2069]")


def printable(text: str) -> str:
    """`text` with every character that would act on a terminal written as an escape.

    Anything printed from a file (an id, a name, a path) goes through this, so an ESC or
    a BEL in a plan cannot clear a screen or set a window title.

    >>> print(printable("arm\x1b]0;owned\x07 ok"))
    arm\\x1b]0;owned\\x07 ok
    """
    if text.isprintable():
        return text
    return _UNPRINTABLE.sub(lambda m: f"\\x{ord(m.group()):02x}" if ord(m.group()) < 0x100
                            else f"\\u{ord(m.group()):04x}", text)


@dataclass(frozen=True)
class Problem:
    file: str | None
    message: str
    line: int | None = None
    task: int | None = None

    def __str__(self) -> str:
        where = self.file or ("<input>" if self.line is not None or self.task is not None else "osdag")
        if self.line is not None:
            where += f":{self.line}"
        task = f" task {self.task}:" if self.task is not None else ""
        return printable(f"{where}:{task} {self.message}")


class OsdagError(Exception):
    """An input OSDAG cannot use; `problems` says every reason found."""

    def __init__(self, problems: list[Problem] | Problem | str, file: str | Path | None = None):
        if isinstance(problems, str):
            problems = [Problem(str(file) if file else None, problems)]
        elif isinstance(problems, Problem):
            problems = [problems]
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))
