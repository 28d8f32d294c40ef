"""Structured output with servers that each take a different part of JSON Schema.

OpenAI-compatible servers differ in how they let a client constrain the answer:
OpenAI, vLLM, llama.cpp's `llama-server`, LM Studio and Ollama's `/v1` take
`response_format: {"type": "json_schema", ...}` (OpenAI also `"strict": true`);
llama-cpp-python's server takes only `{"type": "json_object", "schema": ...}`; some take
neither. And those that take a schema turn only part of it into a grammar: a `contains`,
a `uniqueItems`, a `not` is silently dropped. So:

1. **What is sent** is the schema's *portable core* (`portable_schema`): `type`, `enum`
   (a `const` becomes a one-value `enum`), `properties`, `required`,
   `additionalProperties`, `items`, `anyOf`, and the array bounds `minItems`/`maxItems`
   — what each of those servers turns into a grammar (the bounds included: without
   `maxItems` a small model on llama-cpp-python's server wrote the four moves of task1
   and then repeated them until the token limit). Everything else (`allOf`/`contains`,
   `not`, `uniqueItems`, `minimum`/`maximum`, patterns, the choice decoder's `x-`
   keywords) is left out of the request.
2. **What is accepted** is checked here against the *full* schema (`schema_problems`):
   every standard keyword, and the `x-` keywords that say what an answer means —
   `x-distinct` (each object moved once), `x-exclude-sibling` (a move does not wait for
   itself), `x-order` (the instruction's "then": b's `after` names a); `x-must`,
   `x-must-cover` and `x-forbid` through their standard twins in the same schema
   (`allOf`/`contains` and `not`). The `x-` keywords that only steer how the embedded
   decoder walks or spells an answer are not checked, since an answer that ignores them
   means the same plan: `x-cover-all`, `x-drop-null`, `x-or-null` (the walk),
   `x-sequential-id`, `x-before-id`, `x-from-earlier` (ids 1, 2, 3 in order,
   dependencies and `after` naming only earlier items: the plan format and the goals
   compiler take any order). A violation is a problem in words, sent back with the next
   request like any other (`planner.make_plan`).
3. **How it is asked** is negotiated (`negotiate`), down the `LADDER`:
   `json_schema_strict` (when the schema meets strict mode's rules: every object closed,
   every property required), `json_schema`, `json_object_schema`, then `prompt` (no
   `response_format`: the prompt already asks for one JSON object and shows its shape).
   A server that refuses a rung (an HTTP error that names the response format or the
   schema) is asked again on the next one; what worked is remembered per endpoint (the
   base URL and the model), in memory and in a small file in the user's cache
   (`memory_file()`), and named in the plan's provenance as `structured_output`.

>>> portable_schema({"type": "array", "items": {"const": "a"}, "uniqueItems": True, "x-distinct": "id"})
{'type': 'array', 'items': {'type': 'string', 'enum': ['a']}}
"""

from __future__ import annotations

import json
import os
import re
import tempfile
import time
from pathlib import Path
from typing import Any, Callable, TypeVar

__all__ = ["LADDER", "PORTABLE", "portable_schema", "strict_ready", "response_format",
           "is_refusal", "Memory", "memory", "memory_file", "negotiate", "schema_problems"]

#: the keywords every server that takes a schema turns into a grammar
PORTABLE = ("type", "enum", "properties", "required", "additionalProperties", "items", "anyOf",
            "minItems", "maxItems")

#: the ways to ask for structured output, best first
LADDER = ("json_schema_strict", "json_schema", "json_object_schema", "prompt")

#: a remembered rung older than this is negotiated again (a server may have been upgraded)
MEMORY_DAYS = 30


# -- what is sent ---------------------------------------------------------------------


def portable_schema(schema: Any) -> Any:
    """The schema cut down to its portable core (see the module's docstring)."""
    if isinstance(schema, list):
        return [portable_schema(s) for s in schema]
    if not isinstance(schema, dict):
        return schema
    out: dict[str, Any] = {}
    if "const" in schema:
        c = schema["const"]
        kind = {str: "string", bool: "boolean", int: "integer", float: "number", type(None): "null"}.get(type(c))
        if kind and "type" not in schema:
            out["type"] = kind
        out["enum"] = [c]
    for k in PORTABLE:
        if k not in schema:
            continue
        v = schema[k]
        if k == "properties":
            out[k] = {name: portable_schema(sub) for name, sub in v.items()}
        elif k in ("items", "anyOf") or (k == "additionalProperties" and isinstance(v, dict)):
            out[k] = portable_schema(v)
        else:
            out[k] = v
    return out


def strict_ready(schema: Any) -> bool:
    """Whether OpenAI's strict mode takes the schema as it is: every object lists
    `additionalProperties: false` and requires every property it has."""
    if isinstance(schema, list):
        return all(strict_ready(s) for s in schema)
    if not isinstance(schema, dict):
        return True
    if schema.get("type") == "object" or "properties" in schema:
        props = schema.get("properties", {})
        if schema.get("additionalProperties") is not False or set(schema.get("required", [])) != set(props):
            return False
    return all(strict_ready(v) for k, v in schema.items()
               if k in ("properties", "items", "anyOf")) and all(
        strict_ready(v) for v in schema.get("properties", {}).values())


def response_format(mode: str, schema: dict) -> dict | None:
    """The `response_format` of a chat request on rung `mode` (None: send none), with
    the portable core of `schema`."""
    core = portable_schema(schema)
    if mode == "json_schema_strict":
        return {"type": "json_schema", "json_schema": {"name": "answer", "schema": core, "strict": True}}
    if mode == "json_schema":
        return {"type": "json_schema", "json_schema": {"name": "answer", "schema": core}}
    if mode == "json_object_schema":
        return {"type": "json_object", "schema": core}
    if mode == "prompt":
        return None
    raise ValueError(f"unknown structured-output mode {mode!r} (one of {', '.join(LADDER)})")


_REFUSAL = re.compile(r"response_format|json_schema|json_object|schema|strict|grammar", re.I)


def is_refusal(status: int | None, message: str) -> bool:
    """Whether an HTTP error says the server does not take this way of asking (rather
    than that something else went wrong): a 400, 422, 500 or 501 naming the response
    format, the schema or a grammar. (llama-cpp-python's server answers `json_schema`
    with a 500 whose message says `Input should be 'text' or 'json_object'`.)"""
    return status in (400, 422, 500, 501) and bool(_REFUSAL.search(message or ""))


# -- what worked, per endpoint --------------------------------------------------------


def memory_file() -> Path:
    """Where the rungs that worked are kept: `$XDG_CACHE_HOME/osdag/structured-output.json`,
    else `~/.cache/osdag/structured-output.json`. Delete it to negotiate afresh."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "osdag" / "structured-output.json"


class Memory:
    """The rung each endpoint took last, in this process and in `path` (a JSON object
    `{"endpoints": {KEY: {"mode": RUNG, "at": UNIX_SECONDS}}}`). The file is a
    convenience: unreadable, it counts as empty; unwritable, it is left alone."""

    def __init__(self, path: Path | None = None):
        self.path = path
        self.seen: dict[str, str] = {}

    def _load(self) -> dict:
        if self.path is None:
            return {}
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
            ends = data.get("endpoints")
            return ends if isinstance(ends, dict) else {}
        except (OSError, ValueError, AttributeError):
            return {}

    def get(self, key: str) -> str | None:
        if key in self.seen:
            return self.seen[key]
        row = self._load().get(key)
        if not isinstance(row, dict) or row.get("mode") not in LADDER:
            return None
        at = row.get("at")
        if not isinstance(at, (int, float)) or time.time() - at > MEMORY_DAYS * 86400:
            return None
        self.seen[key] = row["mode"]
        return row["mode"]

    def put(self, key: str, mode: str) -> None:
        if self.seen.get(key) == mode:
            return
        self.seen[key] = mode
        if self.path is None:
            return
        ends = self._load()
        ends[key] = {"mode": mode, "at": int(time.time())}
        tmp = None
        try:  # written whole, then renamed: a reader never sees half a file
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=".structured-", suffix=".json")
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump({"endpoints": ends}, f, indent=1, sort_keys=True)
            os.replace(tmp, self.path)
        except OSError:
            if tmp is not None:
                try:
                    os.unlink(tmp)
                except OSError:
                    pass


_MEMORY: Memory | None = None


def memory() -> Memory:
    """This process's memory, kept in `memory_file()` (looked up once per process)."""
    global _MEMORY
    if _MEMORY is None or _MEMORY.path != memory_file():
        _MEMORY = Memory(memory_file())
    return _MEMORY


T = TypeVar("T")


def negotiate(key: str, schema: dict, send: Callable[[dict | None], T],
              refused: Callable[[Exception], bool], mem: Memory | None = None) -> tuple[T, str]:
    """`send(response_format)` on the best rung the endpoint `key` takes: the remembered
    one, else the top of the ladder; on each refusal (`refused(error)` is true) the next
    rung down. Returns (what `send` returned, the rung). Errors that are not refusals,
    and a refusal on the last rung, propagate."""
    mem = mem or memory()
    rungs = [m for m in LADDER if m != "json_schema_strict" or strict_ready(portable_schema(schema))]
    known = mem.get(key)
    if known in rungs:
        rungs = rungs[rungs.index(known):]
    for i, mode in enumerate(rungs):
        try:
            out = send(response_format(mode, schema))
        except Exception as e:
            if i + 1 < len(rungs) and refused(e):
                continue
            raise
        mem.put(key, mode)
        return out, mode
    raise AssertionError("unreachable: the last rung either answers or raises")


# -- what is accepted -----------------------------------------------------------------


def _strip_x(schema: Any) -> Any:
    if isinstance(schema, dict):
        return {k: _strip_x(v) for k, v in schema.items() if not str(k).startswith("x-")}
    if isinstance(schema, list):
        return [_strip_x(v) for v in schema]
    return schema


def _j(v: Any) -> str:
    return v if isinstance(v, str) else json.dumps(v)


def _kind(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, int):
        return "an integer"
    if isinstance(v, float):
        return "a number"
    if isinstance(v, str):
        return "a string"
    return "a list" if isinstance(v, list) else "an object"


_KINDS = {"string": "a string", "integer": "an integer", "number": "a number", "array": "a list",
          "object": "an object", "boolean": "a boolean", "null": "null"}


def _item_label(key: Any, index: int, item: Any) -> str:
    """`move 2 (red_cube)`, `task 3`: an array item as the planner's messages name it."""
    name = str(key)[:-1] if isinstance(key, str) and key.endswith("s") else f"item of {key}"
    if isinstance(item, dict) and isinstance(item.get("id"), int) and not isinstance(item.get("id"), bool):
        label = f"{name} {item['id']}"
    else:
        label = f"{name} {index + 1}"
    if isinstance(item, dict) and isinstance(item.get("object"), str):
        label += f" ({item['object']})"
    return label


def _where(path, data) -> str:
    """The place in the answer that a path names, in words."""
    parts: list[str] = []
    cur, prev = data, None
    for p in path:
        nxt = cur[p] if isinstance(cur, (dict, list)) else None
        if isinstance(p, int):
            if parts and parts[-1] == f'"{prev}"':
                parts.pop()
            parts.append(_item_label(prev, p, nxt))
        else:
            parts.append(f'"{p}"')
        cur, prev = nxt, p
    out = ""
    for i, part in enumerate(parts):  # move 2 (c): "after"
        out += part if i == 0 else (": " + part if not parts[i - 1].startswith('"') else " " + part)
    return out or "the answer"


def _consts(schema: Any) -> dict[str, Any]:
    """The properties a schema pins to one value (`const` or a one-value `enum`)."""
    out = {}
    for k, sub in (schema.get("properties") or {}).items() if isinstance(schema, dict) else ():
        if isinstance(sub, dict) and "const" in sub:
            out[k] = sub["const"]
        elif isinstance(sub, dict) and isinstance(sub.get("enum"), list) and len(sub["enum"]) == 1:
            out[k] = sub["enum"][0]
    return out


def _pinned(schema: Any, value: Any) -> bool:
    c = _consts(schema)
    return bool(c) and isinstance(value, dict) and all(value.get(k) == v for k, v in c.items())


def _say(e, data) -> list[str]:
    """Sentences for one jsonschema error."""
    where, v, inst = _where(e.absolute_path, data), e.validator, e.instance
    if v == "anyOf":
        branches = e.validator_value
        hits = [i for i, b in enumerate(branches) if _pinned(b, inst)]
        if len(hits) == 1:  # the branch of this robot and skill: what is wrong inside it
            sub = [c for c in e.context if c.relative_schema_path and c.relative_schema_path[0] == hits[0]]
            out = [s for c in sub for s in _say(c, data)]
            if out:
                return out
        keys = sorted({k for b in branches for k in _consts(b)})
        if keys and isinstance(inst, dict):
            said = " with ".join(f'"{k}" {_j(inst.get(k))}' for k in keys)
            combos = sorted({" with ".join(_j(_consts(b).get(k)) for k in keys) for b in branches})
            shown = ", ".join(combos[:12]) + (" …" if len(combos) > 12 else "")
            return [f"{where}: {said} is not one of the allowed combinations ({shown})"]
        return [f"{where} matches none of the allowed shapes"]
    if v == "enum":
        shown = ", ".join(_j(x) for x in e.validator_value[:16]) + (" …" if len(e.validator_value) > 16 else "")
        return [f"{where} is {_j(inst)}, not one of {shown}"]
    if v == "const":
        return [f"{where} must be {_j(e.validator_value)}, not {_j(inst)}"]
    if v == "type":
        want = e.validator_value
        want = " or ".join(_KINDS.get(t, t) for t in want) if isinstance(want, list) else _KINDS.get(want, want)
        return [f"{where} must be {want}, not {_kind(inst)}"]
    if v == "required":
        missing = [k for k in e.validator_value if isinstance(inst, dict) and k not in inst]
        return [f'{where}: "{k}" missing' for k in missing] or [f"{where}: {e.message}"]
    if v == "additionalProperties":
        allowed = set((e.schema.get("properties") or {}))
        extra = sorted(k for k in inst if k not in allowed) if isinstance(inst, dict) else []
        return [f"{where}: unexpected key(s) {', '.join(extra)} (allowed: {', '.join(sorted(allowed))})"]
    if v == "minItems":
        return [f"{where} must have at least {e.validator_value} item(s), not {len(inst)}"]
    if v == "maxItems":
        return [f"{where} has {len(inst)} items, more than {e.validator_value}"]
    if v == "uniqueItems":
        seen, dup = [], None
        for x in inst:
            if x in seen:
                dup = x
                break
            seen.append(x)
        return [f"{where} names {_j(dup)} more than once"]
    if v in ("minimum", "maximum"):
        return [f"{where}: {_j(inst)} is {'below' if v == 'minimum' else 'above'} {e.validator_value}"]
    if v == "contains":
        want = _consts(e.validator_value)
        said = " and ".join(f'"{k}" {_j(x)}' for k, x in want.items()) or "the required shape"
        return [f"{where} must include one with {said}"]
    if v == "not":
        ruled = e.validator_value
        branches = ruled.get("anyOf", [ruled]) if isinstance(ruled, dict) else []
        for b in branches:
            if _pinned(b, inst):
                said = " with ".join(f'"{k}" {_j(x)}' for k, x in _consts(b).items())
                return [f"{where}: {said} is ruled out (an earlier answer was rejected for it)"]
        return [f"{where} is ruled out"]
    return [f"{where}: {e.message}"]


def _x_problems(schema: Any, value: Any, path: list, data: Any, ctx: tuple | None = None) -> list[str]:
    """Sentences for the answer-meaning `x-` keywords (see the module's docstring).
    `ctx` is (item, key of this value inside it) while walking an array item."""
    out: list[str] = []
    if not isinstance(schema, dict):
        return out
    if isinstance(value, list):
        key = schema.get("x-distinct")
        if key:
            first: dict[str, int] = {}
            for i, it in enumerate(value):
                x = it.get(key) if isinstance(it, dict) else None
                if isinstance(x, (str, int)) and not isinstance(x, bool):
                    if x in first:
                        name = path[-1] if path else "items"
                        out.append(f"{_item_label(name, first[x], value[first[x]])} and "
                                   f'{_item_label(name, i, it)} have the same "{key}" {_j(x)} (one each)')
                    else:
                        first[x] = i
        sib = schema.get("x-exclude-sibling")
        if sib and ctx is not None and isinstance(ctx[0], dict):
            own = ctx[0].get(sib)
            if own is not None and own in value:
                out.append(f'{_where(path, data)} names its own "{sib}" {_j(own)}')
        order = schema.get("x-order") or []
        if order and all(isinstance(it, dict) for it in value):
            ident = schema.get("x-distinct") or "object"
            at = {it.get(ident): i for i, it in enumerate(value)}
            for pair in order:
                if not (isinstance(pair, list) and len(pair) == 2):
                    continue
                a, b = pair
                if a in at and b in at:
                    after = value[at[b]].get("after")
                    if not isinstance(after, list) or a not in after:
                        out.append(f'{_where(path + [at[b]], data)}: "after" must name {_j(a)} '
                                   f"(the instruction puts {_j(a)} before {_j(b)})")
        items = schema.get("items")
        if isinstance(items, dict):
            for i, it in enumerate(value):
                branch = items
                if "anyOf" in items:
                    hits = [b for b in items["anyOf"] if _pinned(b, it)]
                    branch = hits[0] if len(hits) == 1 else None
                if branch is not None:
                    out += _x_problems(branch, it, path + [i], data, (it, None))
        return out
    if isinstance(value, dict):
        for k, sub in (schema.get("properties") or {}).items():
            if k in value:
                out += _x_problems(sub, value[k], path + [k], data, (value, k))
    return out


def schema_problems(data: Any, schema: dict) -> list[str]:
    """Sentences for everything in `data` (a parsed answer) that the full `schema` does
    not allow: its standard keywords (by jsonschema) and the answer-meaning `x-` keywords.

    >>> s = {"type": "object", "properties": {"moves": {"type": "array", "x-distinct": "object",
    ...      "items": {"type": "object", "properties": {"object": {"enum": ["a", "b"]}}}}}}
    >>> schema_problems({"moves": [{"object": "a"}, {"object": "c"}, {"object": "a"}]}, s)
    ['move 2 (c): "object" is c, not one of a, b', 'move 1 (a) and move 3 (a) have the same "object" a (one each)']
    """
    import jsonschema

    validator = jsonschema.Draft202012Validator(_strip_x(schema))
    errors = sorted(validator.iter_errors(data), key=lambda e: [str(p) for p in e.absolute_path])
    out: list[str] = []
    for e in errors:
        for s in _say(e, data):
            if s not in out:
                out.append(s)
    for s in _x_problems(schema, data, [], data):
        if s not in out:
            out.append(s)
    return out
