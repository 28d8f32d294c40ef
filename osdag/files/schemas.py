"""The JSON Schemas of the file kinds, and a file's problems against them, in its words.

`schema(kind)` is the draft 2020-12 schema of a plan, scene, robot or skill manifest
(`schemas/*.schema.json`, shipped with the package); `schema_problems(data, kind, …)`
says everything wrong with parsed data against it, each problem with its line (where
the parser kept one: `osdag.files.document.LineDict`) and its task. A document that
conforms costs one fast check (`osdag.files.conform`); only what fails is explained by
jsonschema, and the big lists (a plan's tasks, a scene's robots, objects, handoffs,
goal) item by item, so a 100,000-task plan with one bad task is explained by looking
at that task. `osdag.files.load` reads files with these checks.
"""

from __future__ import annotations

import copy
import json
import re
from functools import lru_cache
from pathlib import Path
from typing import Any

from osdag.errors import Problem
from osdag.files.conform import compile_schema, conforms
from osdag.files.document import LineDict, with_task_lines
from osdag.shipped import shipped

__all__ = ["FORMAT_VERSION", "schema", "schema_dir", "shipped_skills_dir", "validator", "schema_problems"]

FORMAT_VERSION = 1


# -- schemas ----------------------------------------------------------------------------


def schema_dir() -> Path:
    """Where the JSON Schemas are: inside the installed wheel, or the source tree."""
    return shipped("schemas")


def shipped_skills_dir() -> Path:
    return shipped("skills")


@lru_cache(maxsize=None)
def schema(kind: str) -> dict:
    """The JSON Schema of a kind of file: plan, scene, robot or skill."""
    return json.loads((schema_dir() / f"{kind}.schema.json").read_text())


@lru_cache(maxsize=None)
def validator(kind: str):
    import jsonschema

    return jsonschema.Draft202012Validator(schema(kind))


# -- schema problems, in time linear in the file --------------------------------------

# the top-level lists whose items are checked one by one: a 100,000-task plan with one
# bad task is explained by looking at that task, not by running jsonschema on all
_ITEM_LISTS = {"plan": ("tasks",), "scene": ("robots", "objects", "handoffs", "goal")}
_MAX_EXPLAINED = 100  # items explained in full; the rest are counted


@lru_cache(maxsize=None)
def _shallow_validator(kind: str):
    """The kind's schema without the items of its big lists (those are checked apart)."""
    import jsonschema

    s = copy.deepcopy(schema(kind))
    for prop in _ITEM_LISTS.get(kind, ()):
        s["properties"][prop].pop("items", None)
    return jsonschema.Draft202012Validator(s)


@lru_cache(maxsize=None)
def _item_schema(kind: str, prop: str) -> dict:
    s = schema(kind)
    return {**s["properties"][prop]["items"], "$defs": s.get("$defs", {})}


@lru_cache(maxsize=None)
def _item_validator(kind: str, prop: str):
    import jsonschema

    return jsonschema.Draft202012Validator(_item_schema(kind, prop))


def _brief(v: Any) -> str:
    """A value as a message shows it: short, whatever its size."""
    if isinstance(v, dict):
        return "a mapping"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, str):
        return json.dumps(v[:40] + ("…" if len(v) > 40 else ""), ensure_ascii=False)
    return json.dumps(v)


def _extra_keys(err) -> list:
    """The keys an `additionalProperties` error is about: those its schema does not name."""
    allowed = set(err.schema.get("properties", {}))
    patterns = list(err.schema.get("patternProperties", {}))
    return sorted(k for k in err.instance if k not in allowed and not any(re.search(p, str(k)) for p in patterns))


def _unknown_key_hint(err) -> str | None:
    """'did you mean per_depth_metre?' for one unknown key close to a known one."""
    import difflib

    extra = _extra_keys(err)
    if len(extra) != 1:
        return None
    close = difflib.get_close_matches(str(extra[0]), sorted(err.schema.get("properties", {})), n=1, cutoff=0.6)
    return f"did you mean {close[0]}?" if close else None


def _describe(err, path: tuple) -> str:
    """A jsonschema error in a user's words."""
    names = [str(p) for p in path if not isinstance(p, int)]
    where = names[-1] if names else ""
    v = err.validator
    if v == "required":
        missing = re.search(r"'([^']+)' is a required property", err.message)
        return f"missing required field '{missing.group(1) if missing else err.message}'"
    if v == "additionalProperties":
        extra = _extra_keys(err)
        shown = ", ".join(f"'{x[:40]}'" for x in extra[:10]) + (" …" if len(extra) > 10 else "")
        return f"unknown field{'s' if len(extra) > 1 else ''} " + shown
    if v == "type":
        want = err.validator_value
        want = " or ".join(want) if isinstance(want, list) else want
        hint = ""
        if isinstance(err.instance, bool) and "string" in str(want):
            hint = " (put it in quotes: true and false are booleans)"
        elif isinstance(err.instance, (int, float)) and "string" in str(want):
            hint = " (put it in quotes to make it text)"
        return f"'{where or 'value'}' must be {want}, not {_brief(err.instance)}{hint}"
    if v == "const" and where.endswith("osdag"):
        return (
            f"unsupported format version osdag: {_brief(err.instance)} "
            f"(this release reads osdag: {FORMAT_VERSION})"
        )
    if v == "minItems" and err.validator_value == 1:
        return f"'{where}' must not be empty"
    if v == "minimum":
        return f"'{where}' must be ≥ {err.validator_value}, not {err.instance}"
    if v == "exclusiveMinimum":  # "≥ 0, not 0" said nothing
        return f"'{where}' must be > {err.validator_value}, not {err.instance}"
    if v == "anyOf" and where == "goal":
        return ("a goal entry needs 'in' (the container the object ends up in) or 'state' (the state it "
                f"ends up in), not only {_brief(err.instance)}")
    if v == "oneOf" and where == "noise":
        return f"'noise' values must be numbers ≥ 0 (σ in %) or 'calibrated', not {_brief(err.instance)}"
    if v == "oneOf" and where == "seed":
        return f"'seed' must be a list of whole numbers ≥ 0 or {{from: N ≥ 0, count: N ≥ 1}}, not {_brief(err.instance)}"
    if v == "maximum":
        return f"'{where}' must be ≤ {err.validator_value}, not {err.instance}"
    if v == "pattern" and where == "name":
        return f"name {_brief(err.instance)} must use only a-z, 0-9 and '-'"
    if v == "oneOf" and where == "zone":
        return ("'duration.zone' must be true, false, or {from: SHARE, to: SHARE} with shares from 0 to 1, "
                f"not {_brief(err.instance)}")
    if v == "oneOf" and where == "robot":
        return f"'robot' must be a robot id, a list of robot ids, or 'any', not {_brief(err.instance)}"
    return f"'{where or 'document'}': {err.message[:200]}"


def _schema_errors(data: Any, kind: str) -> list[tuple[tuple, Any]]:
    """(path, jsonschema error) for everything wrong with `data`, explained item by item."""
    out = [(tuple(e.absolute_path), e) for e in _shallow_validator(kind).iter_errors(data)]
    if not isinstance(data, dict):
        return out
    for prop in _ITEM_LISTS.get(kind, ()):
        items = data.get(prop)
        if not isinstance(items, list):
            continue
        ok = compile_schema(_item_schema(kind, prop))[0]
        bad = [i for i, x in enumerate(items) if not ok(x)]
        for i in bad[:_MAX_EXPLAINED]:
            out += [((prop, i, *e.absolute_path), e) for e in _item_validator(kind, prop).iter_errors(items[i])]
        if len(bad) > _MAX_EXPLAINED:
            out.append(((prop, bad[_MAX_EXPLAINED]), f"{len(bad) - _MAX_EXPLAINED:,} more item(s) of "
                                                     f"'{prop}' do not match the format either"))
    return out


def _path_key(path: tuple) -> list:
    return [(0, p, "") if isinstance(p, int) else (1, 0, str(p)) for p in path]


def schema_problems(data: dict, kind: str, file: str, path: Path | None = None) -> list[Problem]:
    """Problems of `data` against the `kind` schema, each with its task id and line."""
    if conforms(schema(kind), data):  # the fast path: no jsonschema needed
        return []
    out = []
    for where, err in sorted(_schema_errors(data, kind), key=lambda e: _path_key(e[0])):
        line = getattr(data, "line", None)
        task = None
        obj: Any = data
        for p in where:
            if isinstance(obj, LineDict):  # the line of the key that holds what is wrong
                line = obj.key_line(p)
            try:
                obj = obj[p]
            except (KeyError, IndexError, TypeError):
                break
            if isinstance(obj, LineDict):
                line = obj.line
            if kind == "plan" and isinstance(p, int) and isinstance(obj, dict):
                tid = obj.get("id")
                task = tid if isinstance(tid, int) and not isinstance(tid, bool) else None
        msg = err if isinstance(err, str) else _describe(err, where)
        hint = None
        if not isinstance(err, str) and err.validator == "additionalProperties" and isinstance(err.instance, dict):
            extra = _extra_keys(err)
            if extra and isinstance(obj, LineDict) and obj is err.instance:
                line = min(obj.key_line(k) or 0 for k in extra) or line  # the first unknown key's line
            hint = _unknown_key_hint(err)
        out.append(Problem(file, msg, line=line, task=task, hint=hint))
    return with_task_lines(out, path) if kind == "plan" else out
