"""Questions the planner asks instead of guessing: what a phrase could mean, in words.

When a phrase of the instruction cannot be resolved to the scene's objects, places,
states or agents — it could mean several things, it names nothing here, it asks for a
count it does not say — the planner raises `osdag.errors.NeedsAnswer` carrying one
`Question` per open phrase, and writes nothing. `osdag plan` asks them in a terminal and
goes on with the answers (recorded in the plan's provenance as `answers`), or exits 5
with `--no-input` / no terminal; `--json` prints them as data.

>>> q = Question("the cube", "ambiguous", ["red_cube", "blue_cube"],
...              "'the cube' could be red_cube or blue_cube: which?")
>>> q.to_json()["kind"], q.candidates
('ambiguous', ['red_cube', 'blue_cube'])
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

__all__ = ["Question", "KINDS", "either"]

#: ambiguous: several scene things fit; missing: nothing here fits (the words name a
#: kind or colour the scene lacks); count: a number of things without saying which;
#: unknown: words the reader cannot place at all
KINDS = ("ambiguous", "missing", "count", "unknown")


@dataclass(frozen=True)
class Question:
    """One open phrase: the words verbatim, why it is open, what it could mean, the question."""

    phrase: str
    kind: str
    candidates: list[str] = field(default_factory=list)
    text: str = ""

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"question kind {self.kind!r} is not one of {', '.join(KINDS)}")

    def to_json(self) -> dict:
        return asdict(self)

    def __str__(self) -> str:
        return self.text or f"what does '{self.phrase}' mean?"


def either(names: list[str], word: str = "or") -> str:
    """'a', 'a or b', 'a, b or c'.

    >>> either(["red_cube", "blue_cube", "green_cube"])
    'red_cube, blue_cube or green_cube'
    """
    names = list(names)
    if not names:
        return "nothing"
    if len(names) == 1:
        return names[0]
    return ", ".join(names[:-1]) + f" {word} " + names[-1]
