"""Start-up: build only the command that runs, and coerce its plain values without pydantic.

Typer (0.29) turns every function into a click command when the app starts, and
coerces every value it parses — `None` aside — through a pydantic `TypeAdapter` built on
first use: importing pydantic and building those adapters was most of the 0.3 s that
`osdag simulate plans/task1.yaml` took to start. Two things keep that cost where it is
used, and the CLI in Typer:

* `defer(app)` takes the app's registered commands out of Typer's hands at import;
  `build(info)` makes one click command from its registration when that command is
  asked for (the app's group calls it: `osdag simulate` builds `simulate` alone, and
  `osdag --help` builds them all to list them);
* `cheap(command)` gives the command's parameters a coercion that leaves an option not
  given (`None`) as it is — Typer would build an adapter to say so — and makes text and
  paths (str, Path, a list of Paths, with no path checks asked of Typer) what Typer's
  adapter makes them: the text as given, `Path(text)`. A number, a choice or anything
  else that is given goes to Typer's own coercion (and its messages), built then.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, get_args, get_origin

import typer
from typer._coercion import RuntimeParam, build_runtime_param  # typer is pinned (constraints.txt)

__all__ = ["defer", "build", "cheap"]


def defer(app: typer.Typer) -> dict[str, Any]:
    """The app's command registrations by name, removed from the app (so Typer builds
    none of them when it starts); in the order they were registered."""
    from typer.main import get_command_name

    infos = {(i.name or get_command_name(i.callback.__name__)): i for i in app.registered_commands}
    app.registered_commands = []
    return infos


def build(info, app: typer.Typer):
    """The click command of one registration, as Typer would have built it in `app`."""
    from typer.main import get_command_from_info

    return cheap(get_command_from_info(info, pretty_exceptions_short=app.pretty_exceptions_short,
                                       rich_markup_mode=app.rich_markup_mode))


# the path checks Typer can be asked for; when all are at these defaults, a path is Path(text)
_PATH_DEFAULTS = {"exists": False, "file_okay": True, "dir_okay": True, "writable": False, "readable": True,
                  "resolve_path": False, "allow_dash": False, "path_type": None}


def _plain(annotation, info) -> type | None:
    """str or Path when values of `annotation` (or of its list) need no more than that."""
    if get_origin(annotation) is list:
        args = get_args(annotation)
        return _plain(args[0], info) if len(args) == 1 else None
    if annotation is str and getattr(info, "parser", None) is None and getattr(info, "click_type", None) is None:
        return str
    if annotation is Path and all(getattr(info, k, v) == v for k, v in _PATH_DEFAULTS.items()):
        return Path
    return None


@dataclass(frozen=True)
class _Plain(RuntimeParam):
    """A text or path value as Typer's adapter makes it (`None` is `RuntimeParam.coerce`'s)."""

    kind: type | None  # None: every value that is given goes to Typer's coercion

    def _coerce_value(self, value: Any, param, ctx) -> Any:
        if self.kind is not None and isinstance(value, (list, tuple)):
            return [self._one(v, param, ctx) for v in value]
        return self._one(value, param, ctx)

    def _one(self, value, param, ctx):
        if self.kind is not None and isinstance(value, str):
            return value if self.kind is str else Path(value)
        if self.kind is Path and isinstance(value, Path):
            return value
        return build_runtime_param(param.type_descriptor)._coerce_value(value, param=param, ctx=ctx)


def _cheapen(p) -> None:
    d = getattr(p, "type_descriptor", None)
    if d is None or getattr(p, "_runtime_param", "") is not None or d.file_annotation is not None:
        return
    p._runtime_param = _Plain(parameter_info=d.parameter_info, annotation=d.annotation,
                              kind=_plain(d.annotation, d.parameter_info))


def cheap(command):
    """`command` with its parameters coerced without pydantic where they may be (see the
    module doc), its --help option too (which Typer makes when a line is parsed)."""
    for p in getattr(command, "params", ()):
        _cheapen(p)
    made = getattr(command, "get_help_option", None)
    if made is not None and not getattr(made, "cheap", False):
        def get_help_option(ctx):
            opt = made(ctx)
            if opt is not None:
                _cheapen(opt)
            return opt

        get_help_option.cheap = True
        command.get_help_option = get_help_option
    return command
