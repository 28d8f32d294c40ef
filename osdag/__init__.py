"""OSDAG: declarative multi-robot workflows with online DAG scheduling.

A plan (YAML/JSON) lists robot subtasks with dependencies. From Python:

    >>> import osdag
    >>> sched = osdag.simulate("plans/task5.yaml")          # doctest: +SKIP
    >>> round(sched.makespan, 2), sched.complete             # doctest: +SKIP
    (22.64, True)

`load_plan`, `validate`, `simulate`, `execute` and `plan` are the API (`osdag.api`,
`docs/api.md`); `Plan`, `Schedule` and `Problem` the values they take and give; every
error they raise on purpose is an `OsdagError` (`osdag.errors` lists the kinds).
Nothing heavy is imported until it is used: `import osdag` loads no YAML parser, no
SimPy, no Typer.
"""

import typing as _typing


#: public name → (module, attribute), imported on first use
_LAZY = {
    "__version__": ("osdag.shipped", "VERSION"),  # the release, where the CLI reads it too
    "load_plan": ("osdag.api", "load_plan"),
    "load_scene": ("osdag.api", "load_scene"),
    "validate": ("osdag.api", "validate"),
    "simulate": ("osdag.api", "simulate"),
    "execute": ("osdag.api", "execute"),
    "plan": ("osdag.api", "plan"),
    "Plan": ("osdag.model", "Plan"),
    "Scene": ("osdag.model", "Scene"),
    "Task": ("osdag.model", "Task"),
    "Schedule": ("osdag.core.schedule", "Schedule"),
    "Problem": ("osdag.errors", "Problem"),
    "OsdagError": ("osdag.errors", "OsdagError"),
    "FileError": ("osdag.errors", "FileError"),
    "PlanError": ("osdag.errors", "PlanError"),
    "ValidationError": ("osdag.errors", "ValidationError"),
    "SchedulingError": ("osdag.errors", "SchedulingError"),
    "PhysicsError": ("osdag.errors", "PhysicsError"),
    "NeedsAnswer": ("osdag.errors", "NeedsAnswer"),
    "LLMError": ("osdag.llm.backends", "LLMError"),
}

__all__ = [*_LAZY]

if _typing.TYPE_CHECKING:  # for type checkers and editors; at run time, __getattr__ below
    from osdag.api import execute, load_plan, load_scene, plan, simulate, validate  # noqa: F401
    from osdag.core.schedule import Schedule  # noqa: F401
    from osdag.errors import (  # noqa: F401
        FileError, NeedsAnswer, OsdagError, PhysicsError, PlanError, Problem, SchedulingError, ValidationError,
    )
    from osdag.llm.backends import LLMError  # noqa: F401
    from osdag.model import Plan, Scene, Task  # noqa: F401


def __getattr__(name: str) -> _typing.Any:
    try:
        module, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'osdag' has no attribute {name!r}") from None
    import importlib

    value = getattr(importlib.import_module(module), attr)
    globals()[name] = value  # the next access is a plain lookup
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
