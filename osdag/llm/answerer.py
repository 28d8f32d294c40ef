"""Who answers: the one object `make_plan` is given instead of fifteen options.

The reading settles what the words say; what they leave open — which objects "the
fruit" means, where every object goes, the whole meaning or the whole task list — is
answered by one of five answerers:

    Answerer.reader()                     # the instruction reader alone, no model
    Answerer.model(backend)               # the reader; the model answers the word questions
    Answerer.choosing(RandomChooser(3))   # a chooser says, object by object, where it goes
    Answerer.json(backend)                # the model writes the meaning as JSON
    Answerer.tasks(backend)               # the model writes the task list (the paper's way)

`Answerer.of(backend, mode=..., method=..., ...)` makes one from the options of `osdag
plan` (the CLI, the public API and the old keyword form of `make_plan` go through it).
Choosers — the model's (`osdag.llm.ask.ModelChooser`) and the controls — share one
protocol, `osdag.llm.ask.Chooser`: `where(item)` (where an object goes, or that it
stays), `members(scene, phrase, options, many)` (which options a phrase means; None:
unsure), with their `name`, `log` and `seconds`.

>>> a = Answerer.of(None)
>>> a.method, a.mode, a.attempts
('read', 'goals', 3)
>>> Answerer.tasks(None, repair=False).mode
'tasks'
>>> Answerer.reader(checks=False).checks, Answerer.reader(checks=["order"]).checks
((), ('order',))
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Union

from osdag.llm.backends import LLMError

if TYPE_CHECKING:
    from osdag.llm.ask import Chooser
    from osdag.llm.backends import Backend

#: how the open part is answered: read (reader + model for word knowledge), ask
#: (a chooser for every object), json (the model writes the MR), tasks (the task list)
METHODS = ("read", "ask", "json", "tasks")
#: the instruction checks (`osdag.llm.reading.Reading.check`)
CHECKS = ("named", "negated", "place", "order", "state", "extra")


@dataclass(frozen=True)
class Answerer:
    """How `make_plan` gets what the words leave open (module doc).

    `backend`: the model (None: none is asked). `chooser` (ask: required; read: who
    answers the word questions — None: the model when there is a backend, else no one;
    "none": no one even with a backend). `attempts`: answers tried, each told the last
    one's problems. `checks`: the instruction checks run on a candidate plan (True:
    all). The rest shape a model's written answer (json, tasks): `repair` (add what
    the words settle / the dependencies a task list implies), `grounded` (schemas and
    prompt from the scene's reach), `flat` (tasks: a chain, no dependencies),
    `constrained` (decode under the answer schema), `refine` (json: the next answer's
    schema narrowed by the failed checks)."""

    method: str = "read"
    backend: "Backend | None" = None
    chooser: "Chooser | str | None" = None
    attempts: int = 3
    checks: tuple[str, ...] = CHECKS
    repair: bool = True
    grounded: bool = True
    flat: bool = False
    constrained: bool = True
    refine: bool = True

    def __post_init__(self):
        if not isinstance(self.checks, tuple):  # True: all of them; False or None: none
            object.__setattr__(self, "checks", CHECKS if self.checks is True else tuple(self.checks or ()))
        if self.method not in METHODS:
            raise LLMError(f"unknown method {self.method!r} (read, ask, json or tasks)")
        if self.attempts < 1:
            raise LLMError("attempts must be at least 1")
        if self.method == "ask" and self.chooser is None and self.backend is None:
            raise LLMError("the ask method needs a chooser or a model backend")

    @property
    def mode(self) -> str:
        """The answer's shape as `osdag plan --mode` names it: goals or tasks."""
        return "tasks" if self.method == "tasks" else "goals"

    # -- the five ----------------------------------------------------------------------

    @classmethod
    def reader(cls, **kw) -> "Answerer":
        return cls("read", None, "none", **kw)

    @classmethod
    def model(cls, backend: "Backend", **kw) -> "Answerer":
        return cls("read", backend, **kw)

    @classmethod
    def choosing(cls, chooser: "Chooser", backend: "Backend | None" = None, **kw) -> "Answerer":
        return cls("ask", backend, chooser, **kw)

    @classmethod
    def json(cls, backend: "Backend", **kw) -> "Answerer":
        return cls("json", backend, **kw)

    @classmethod
    def tasks(cls, backend: "Backend", **kw) -> "Answerer":
        return cls("tasks", backend, **kw)

    @classmethod
    def of(cls, backend: "Backend | None", *, mode: str = "goals", method: str | None = None,
           checks: Union[tuple[str, ...], bool] = True, **kw) -> "Answerer":
        """The answerer `osdag plan`'s options name: `mode` goals or tasks; `method`
        (goals) read, ask or json — by default read for the embedded llamacpp backend
        or none (the small model answers small questions), json for the others (they
        write the whole MR); `checks` True (all), False (none) or their names."""
        if mode not in ("tasks", "goals"):
            raise LLMError(f"unknown mode {mode!r} (tasks or goals)")
        if mode == "tasks":
            method = "tasks"
        elif method is None:
            method = "read" if getattr(backend, "name", None) in ("llamacpp", None) else "json"
        elif method not in ("read", "ask", "json"):
            raise LLMError(f"unknown method {method!r} (read, ask or json)")
        return cls(method, backend, checks=checks, **kw)

    def but(self, **kw) -> "Answerer":
        """This answerer with some fields changed."""
        return replace(self, **kw)
