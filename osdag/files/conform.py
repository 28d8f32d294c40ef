"""A fast yes/no check of data against OSDAG's own JSON Schemas.

`jsonschema` words problems well but costs about half a millisecond per plan task and
80 ms to import. Almost every file a user loads is valid, so the loader first asks
this module, and runs jsonschema only when the answer is no, to say why.

The schema is compiled once into plain Python source — one small function per
subschema, with the type tests, bounds and property loops written out inline, the way
fastjsonschema does — and that source is `exec`uted. Only OSDAG's own schema files
are ever compiled, never user input. The subset of draft 2020-12 understood is what
`schemas/` uses: type, const, enum, pattern, minLength, minimum, exclusiveMinimum,
required, properties, patternProperties, additionalProperties, items, minItems,
maxItems, uniqueItems, oneOf, anyOf, and $ref to #/$defs; `unsupported_keywords` finds
anything else, and a property test holds the answers equal to jsonschema's.
"""

from __future__ import annotations

import os
import re
from typing import Any, Callable

_HANDLED = {
    "$schema", "$id", "$defs", "title", "description", "type", "const", "enum", "pattern",
    "minLength", "minimum", "exclusiveMinimum", "maximum", "required", "properties", "patternProperties",
    "additionalProperties", "items", "minItems", "maxItems", "uniqueItems", "oneOf", "anyOf", "$ref",
}

# JSON Schema types as Python tests on `v` (bool is not a number; 1.0 is an integer)
_TYPE_EXPR = {
    "object": "type(v) is dict or isinstance(v, dict)",
    "array": "type(v) is list or isinstance(v, list)",
    "string": "type(v) is str or isinstance(v, str)",
    "null": "v is None",
    "boolean": "v is True or v is False",
    "integer": "(type(v) is int or (isinstance(v, int) and not isinstance(v, bool))"
               " or (type(v) is float and v.is_integer()))",
    "number": "(type(v) is int or type(v) is float or (isinstance(v, (int, float))"
              " and not isinstance(v, bool)))",
}
_IS_NUM = "(isinstance(v, (int, float)) and not isinstance(v, bool))"
_LITERAL_PREFIX = re.compile(r"^\^[A-Za-z0-9_\-]+$")


def _equal(a: Any, b: Any) -> bool:
    """JSON equality: true is not 1, but 1 is 1.0."""
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    return a == b


class _Compiler:
    def __init__(self, root: dict):
        self.root = root
        self.lines: list[str] = []
        self.consts: dict[str, Any] = {"_equal": _equal, "re": re}
        self.names: dict[int, str] = {}
        self.defs: dict[str, str] = {}
        self.tables: list[str] = []
        self.bodies: dict[tuple[str, ...], str] = {}  # a function's body → its name  # constants mapping a key to the name of its function
        self.count = 0

    def fresh(self) -> str:
        self.count += 1
        return f"_f{self.count}"

    def const(self, value: Any) -> str:
        name = f"_c{len(self.consts)}"
        self.consts[name] = value
        return name

    def ref(self, ref: str) -> str:
        if not ref.startswith("#/$defs/"):
            raise ValueError(f"unsupported $ref {ref!r}")
        key = ref[len("#/$defs/"):]
        if key not in self.defs:
            self.defs[key] = self.fresh()
            self.function(self.root["$defs"][key], name=self.defs[key])
        return self.defs[key]

    def function(self, s: dict, name: str | None = None) -> str:
        """Emit `def NAME(v)` for subschema `s`; return NAME."""
        explicit = name is not None  # the entry point and each $def keep their own name
        if name is None:
            if id(s) in self.names:
                return self.names[id(s)]
            name = self.fresh()
            self.names[id(s)] = name
        body: list[str] = []
        emit = body.append
        if "$ref" in s:
            emit(f"if not {self.ref(s['$ref'])}(v): return False")
        t = s.get("type")
        if t is not None:
            ts = t if isinstance(t, list) else [t]
            emit("if not (" + " or ".join(f"({_TYPE_EXPR[x]})" for x in ts) + "): return False")
        if "const" in s:
            emit(f"if not _equal({self.const(s['const'])}, v): return False")
        if "enum" in s:
            emit(f"if not any(_equal(e, v) for e in {self.const(s['enum'])}): return False")
        if "minLength" in s or "pattern" in s:
            cond = []
            if "minLength" in s:
                cond.append(f"len(v) < {int(s['minLength'])}")
            if "pattern" in s:
                cond.append(f"{self.const(re.compile(s['pattern']))}.search(v) is None")
            emit(f"if isinstance(v, str) and ({' or '.join(cond)}): return False")
        if "minimum" in s:
            emit(f"if {_IS_NUM} and v < {s['minimum']!r}: return False")
        if "exclusiveMinimum" in s:
            emit(f"if {_IS_NUM} and v <= {s['exclusiveMinimum']!r}: return False")
        if "maximum" in s:
            emit(f"if {_IS_NUM} and v > {s['maximum']!r}: return False")
        if any(k in s for k in ("required", "properties", "patternProperties", "additionalProperties")):
            self._object(s, emit)
        if any(k in s for k in ("items", "minItems", "maxItems", "uniqueItems")):
            self._array(s, emit)
        if "oneOf" in s:
            subs = [self.function(x) for x in s["oneOf"]]
            count = " + ".join(f"(1 if {f}(v) else 0)" for f in subs)
            emit(f"if {count} != 1: return False")
        if "anyOf" in s:
            subs = [self.function(x) for x in s["anyOf"]]
            emit(f"if not ({' or '.join(f'{f}(v)' for f in subs)}): return False")
        if not explicit:  # a subschema that checks what another does shares its function
            same = self.bodies.get(tuple(body))
            if same is not None:
                self.names[id(s)] = same
                return same
            self.bodies[tuple(body)] = name
        self.lines.append(f"def {name}(v):")
        self.lines.extend("    " + b for b in body)
        self.lines.append("    return True")
        self.lines.append("")
        return name

    def _object(self, s: dict, emit) -> None:
        emit("if isinstance(v, dict):")
        required = list(s.get("required", ()))
        if len(required) > 1:  # one set comparison at C speed
            emit(f"    if not v.keys() >= {self.const(frozenset(required))}: return False")
        for k in required if len(required) == 1 else ():
            emit(f"    if {k!r} not in v: return False")
        props = {k: self.function(sub) for k, sub in s.get("properties", {}).items()}
        pats = [(p, self.function(sub)) for p, sub in s.get("patternProperties", {}).items()]
        extra = s.get("additionalProperties", True)
        extra_f = self.function(extra) if isinstance(extra, dict) else None
        if len(props) > 2 and not any(re.search(p, k) for p, _f in pats for k in props):
            self._object_by_table(props, pats, extra, extra_f, emit)
            return
        emit("    for k, x in v.items():")
        emit("        matched = False")
        first = True
        for k, f in props.items():
            emit(f"        {'if' if first else 'elif'} k == {k!r}:")
            emit(f"            if not {f}(x): return False")
            emit("            matched = True")
            first = False
        self._unnamed_keys(pats, extra, extra_f, emit)

    def _object_by_table(self, props: dict, pats: list, extra, extra_f, emit) -> None:
        """The property loop when no pattern matches a named property: each key's check
        found in a table (one dict look-up, not a chain of comparisons); the patterns
        and `additionalProperties` only for the keys it does not name."""
        table = self.const(props)  # filled with the functions once they exist (see `source`)
        self.tables.append(table)
        emit("    for k, x in v.items():")
        emit(f"        f = {table}.get(k)")
        emit("        if f is not None:")
        emit("            if not f(x): return False")
        emit("            continue")
        if pats:
            emit("        matched = False")
        self._unnamed_keys(pats, extra, extra_f, emit, "not matched" if pats else "True")

    def _unnamed_keys(self, pats: list, extra, extra_f, emit, unmatched: str = "not matched") -> None:
        """Inside the property loop: `patternProperties`, then `additionalProperties`
        for a key `unmatched` (an expression) says nothing checked."""
        for p, f in pats:
            if _LITERAL_PREFIX.match(p):
                test = f"k.startswith({p[1:]!r})"
            else:
                test = f"{self.const(re.compile(p))}.search(k) is not None"
            emit(f"        if isinstance(k, str) and {test}:")
            emit(f"            if not {f}(x): return False")
            emit("            matched = True")
        if extra is False:
            emit(f"        if {unmatched}: return False")
        elif extra_f is not None:
            emit(f"        if {unmatched} and not {extra_f}(x): return False")

    def _array(self, s: dict, emit) -> None:
        emit("if isinstance(v, list):")
        if s.get("minItems", 0):
            emit(f"    if len(v) < {int(s['minItems'])}: return False")
        if "maxItems" in s:
            emit(f"    if len(v) > {int(s['maxItems'])}: return False")
        if "items" in s:
            f = self.function(s["items"])
            emit("    for x in v:")
            emit(f"        if not {f}(x): return False")
        if s.get("uniqueItems"):
            emit("    for i in range(len(v)):")
            emit("        for j in range(i):")
            emit("            if _equal(v[i], v[j]): return False")


def _cache_folder() -> str:
    from importlib.util import cache_from_source

    return os.path.dirname(cache_from_source(__file__))


_PATTERN = "\0re"  # marks a compiled pattern among the constants kept on disk


def _build(schema: dict) -> tuple[str, str, Any, dict[str, Any], list[str]]:
    """The compiler's output for `schema`: entry name, source, code, constants, tables."""
    c = _Compiler(schema)
    entry = c.function(schema, name="check")
    source = "\n".join(c.lines)
    code = compile(source, f"<osdag schema {schema.get('$id', '')}>", "exec")
    return entry, source, code, c.consts, c.tables


def _kept(schema: dict) -> tuple[str, str, Any, dict[str, Any], list[str]]:
    """`_build(schema)`, kept between runs as Python keeps a module's bytecode.

    Writing and compiling the four schemas' checks was most of a small plan's load
    (~10 ms of `osdag simulate plans/task1.yaml`). The output is marshalled next to
    this module's own `.pyc` (`__pycache__`; `sys.pycache_prefix` honoured), named by
    the schema's CRC and the interpreter's cache tag; it holds the schema's text and
    this module's size and time, and is used only when both are the same (a changed
    schema or compiler builds it again). A folder that cannot be written (a read-only
    install, PYTHONDONTWRITEBYTECODE) just builds it each time.
    """
    import marshal
    import sys
    import zlib

    text = repr(schema)
    own = os.stat(__file__)
    stamp = (text, own.st_size, own.st_mtime_ns)
    folder = _cache_folder()
    path = os.path.join(folder, f"conform-{zlib.crc32(text.encode()):08x}.{sys.implementation.cache_tag}.marshal")
    try:
        with open(path, "rb") as f:
            kept, entry, source, code, plain, tables = marshal.load(f)
        if kept == stamp:
            consts = {"_equal": _equal, "re": re}
            for k, v in plain.items():
                consts[k] = re.compile(v[1]) if isinstance(v, tuple) and v[:1] == (_PATTERN,) else v
            return entry, source, code, consts, tables
    except (OSError, EOFError, ValueError, TypeError):
        pass
    built = _build(schema)
    entry, source, code, consts, tables = built
    if not sys.dont_write_bytecode:
        plain = {k: (_PATTERN, v.pattern) if isinstance(v, re.Pattern) else v
                 for k, v in consts.items() if k not in ("_equal", "re")}
        tmp = f"{path}.{os.getpid()}.tmp"
        try:
            os.makedirs(folder, exist_ok=True)
            with open(tmp, "wb") as f:
                marshal.dump((stamp, entry, source, code, plain, tables), f)
            os.replace(tmp, path)  # whole or not at all: another process may read it now
        except (OSError, ValueError):  # ValueError: a constant marshal cannot write
            try:
                os.unlink(tmp)
            except OSError:
                pass
    return built


_CACHE: dict[int, tuple[dict, Callable[[Any], bool], str]] = {}


def compile_schema(schema: dict) -> tuple[Callable[[Any], bool], str]:
    """The checking function for `schema` and its generated source (for the curious)."""
    hit = _CACHE.get(id(schema))
    if hit is None or hit[0] is not schema:
        entry, source, code, consts, tables = _kept(schema)
        namespace = dict(consts)
        exec(code, namespace)
        for t in tables:  # key → function name, now key → the function
            namespace[t] = {k: namespace[f] for k, f in namespace[t].items()}
        hit = (schema, namespace[entry], source)
        _CACHE[id(schema)] = hit
    return hit[1], hit[2]


def conforms(schema: dict, data: Any) -> bool:
    """True exactly when `data` is valid against `schema` (within the supported subset).

    >>> conforms({"type": "integer", "minimum": 1}, 3), conforms({"type": "integer"}, True)
    (True, False)
    """
    return compile_schema(schema)[0](data)


def unsupported_keywords(schema: Any) -> set[str]:
    """Keywords in `schema` this module does not interpret (a test keeps this empty)."""
    out: set[str] = set()
    if isinstance(schema, dict):
        for k, v in schema.items():
            if k not in _HANDLED:
                out.add(k)
            if k in ("properties", "patternProperties", "$defs"):
                for sub in v.values():
                    out |= unsupported_keywords(sub)
            elif k in ("items", "additionalProperties") and isinstance(v, dict):
                out |= unsupported_keywords(v)
            elif k in ("oneOf", "anyOf"):
                for sub in v:
                    out |= unsupported_keywords(sub)
    return out
