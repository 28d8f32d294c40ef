"""Problems and errors: what is wrong with an input, as values, until the CLI prints them.

Validators return lists of `Problem`; whatever cannot go on raises an `OsdagError`,
which carries the same list. The CLI prints each problem on one line,
`plans/p.yaml:12: task 7: robot arm_b cannot reach red_cube (0.93 m > 0.85 m)`,
and exits non-zero (`osdag.cli.exits` maps each kind to its exit status).

Every error OSDAG raises on purpose is an `OsdagError`; catch that one to catch them all:

* `FileError` — a file cannot be read, parsed or written, or does not follow its schema;
* `PlanError` — a plan (with its scene and manifests) that cannot be run as written:
  an unknown robot, object or skill, a dependency cycle, a task that can never start;
  `ValidationError` is the one `validate` found, before anything ran;
* `SchedulingError` — an unknown policy, one this installation cannot run (a missing
  extra), or a solver that found no schedule;
* `PhysicsError` — the physics simulator cannot run this plan (no sapien, a robot model
  that does not load);
* `LLMError` — a model could not be asked, or answered nothing usable. It lives with
  the backends, `osdag.llm.backends.LLMError`, and is also `osdag.LLMError`;
* `NeedsAnswer` — the planner cannot resolve a phrase of the instruction and asks
  instead of guessing: `questions` holds `osdag.llm.questions.Question`s (exit 5).

No other exception type should reach a user.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "Problem", "OsdagError", "FileError", "PlanError", "ValidationError", "SchedulingError",
    "PhysicsError", "NeedsAnswer", "printable",
]

# C0/C1 controls (tab and newline aside), DEL, and the bidirectional overrides that make
# text read differently from what it is ("Trojan source")
_UNPRINTABLE = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u202a-\u202e\u2066-\u2069]")


def counted(n: int, noun: str, plural: str | None = None) -> str:
    """`n` and the noun in its number, for messages: "1 robot", "3 robots", "2 handoff points".

    >>> counted(1, "task"), counted(3_000, "task"), counted(2, "child", "children")
    ('1 task', '3,000 tasks', '2 children')
    """
    return f"{n:,} {noun if n == 1 else plural or noun + 's'}"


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


#: the longest run of characters without a space a printed problem keeps (a 1 MB id
#: is cut to its start and how much was left out)
MAX_SHOWN_TOKEN = 400
_LONG_TOKEN = re.compile(r"\S{%d,}" % (MAX_SHOWN_TOKEN + 1))


def short_id(text: str, n: int = MAX_SHOWN_TOKEN) -> str:
    """`text`, or its first characters and how many were left out when it is longer than `n`.

    >>> short_id("r" * 500, 8)
    'rrrrrrrr…(492 more characters)'
    """
    return text if len(text) <= n else f"{text[:n]}…({len(text) - n:,} more characters)"


def _cut_long_tokens(text: str) -> str:
    if len(text) <= MAX_SHOWN_TOKEN:
        return text
    return _LONG_TOKEN.sub(lambda m: short_id(m.group()), text)


def shown_path(file: str | None) -> str | None:
    """A file OSDAG found itself (a skill manifest beside the robots, by its real path), as
    people read it: relative to the working folder when inside it, as the files the user
    named are; any other path as it is."""
    if not file or not os.path.isabs(file):
        return file
    try:
        rel = os.path.relpath(file)
    except ValueError:  # another drive (Windows)
        return file
    return file if rel.startswith("..") else rel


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
        return printable(f"{where}:{task} {_cut_long_tokens(self.message)}{_cut_long_tokens(hint)}")

    def to_json(self) -> dict:
        return {"file": self.file, "line": self.line, "column": self.column, "task": self.task,
                "message": self.message, "hint": self.hint, "code": self.code}


class OsdagError(Exception):
    """An input OSDAG cannot use, or work it cannot do; `problems` says every reason found.

    >>> e = PlanError(Problem("p.yaml", "unknown robot 'arm_z'", line=4, task=2))
    >>> isinstance(e, OsdagError), str(e)
    (True, "p.yaml:4: task 2: unknown robot 'arm_z'")
    """

    def __init__(self, problems: list[Problem] | Problem | str, file: str | Path | None = None):
        if isinstance(problems, str):
            problems = [Problem(str(file) if file else None, problems)]
        elif isinstance(problems, Problem):
            problems = [problems]
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


class FileError(OsdagError):
    """A file cannot be read, parsed or written, or does not follow its schema."""


class PlanError(OsdagError):
    """A plan that cannot be run as written (unknown robot, object or skill, a cycle, …)."""


class ValidationError(PlanError):
    """`validate` found these problems in the plan before anything ran."""


class SchedulingError(OsdagError):
    """An unknown policy, one this installation cannot run, or no schedule was found."""


class PhysicsError(OsdagError):
    """The physics simulator cannot run this plan here."""


class NeedsAnswer(OsdagError):
    """The planner cannot resolve a phrase and asks rather than guess; nothing is written.

    `questions` is a list of `osdag.llm.questions.Question` (phrase, kind, candidates,
    text); each is also a problem, so a caller that only knows `OsdagError` prints them.
    """

    def __init__(self, questions: list, file: str | Path | None = None):
        self.questions = list(questions)
        super().__init__([Problem(str(file) if file else None, str(q), code=f"question-{q.kind}")
                          for q in self.questions] or [Problem(None, "the planner needs an answer")])
