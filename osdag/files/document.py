"""Documents: the bytes of a YAML or JSON file → plain JSON-typed data, or a refusal.

What comes out holds only what JSON holds — null, true/false, integers, finite floats,
text, lists and text-keyed mappings — so that a plan means the same to every reader:

* **YAML 1.1 quirks are refused, with a hint**, not silently read: `010` (octal 8 in
  YAML 1.1, 10 in YAML 1.2), `0x1F`, `0o17`, `0b101`, `1:30` (base 60, i.e. 90),
  `1_000`, and the booleans `yes/no/on/off`. Write `10`, `"010"`, `true`, `"on"`.
* **Tags beyond the JSON types are refused**: `!!binary`, `!!set`, `!!omap`, `!!pairs`,
  `!!timestamp`, python tags and any custom tag. An unquoted date stays the text it is.
* **Every number is finite and exact**: `.nan`, `.inf`, `1e400`, JSON's `NaN` and
  `Infinity`, and integers beyond ±(2**53 − 1) are refused.
* **No control characters** in text (tab and newline aside): an ESC in a robot id
  would reach the terminal of whoever validates the plan.
* **Bounded**: the file is read with `paths.read_bytes` (regular files only, size cap
  while reading); YAML nodes and nesting are counted while the document is composed,
  aliases once more after, so a bomb costs nothing; JSON values are bounded from the
  text before parsing. See `osdag.files.limits`.
* **Only OSDAG files**: a file with no `osdag:` key is refused before it is parsed, so
  nothing of a file that is not OSDAG's (a link to `/etc/shadow`) is ever echoed.

Every mapping read from YAML is a `LineDict` that knows its line; JSON plans get the
line of each task from `json_task_lines`, in one pass over the text.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path
from typing import Any

import yaml

from osdag.errors import FileError as OsdagError, Problem  # every error raised here is a FileError
from osdag.files.limits import MAX_DEPTH, MAX_INT, MAX_YAML_NODES
from osdag.files.paths import read_text
from osdag.files.prescan import long_line, prescan_json, prescan_yaml, yaml_nodes_at_least  # noqa: F401

EXTENSIONS = (".yaml", ".yml", ".json")


class LineDict(dict):
    """A mapping that remembers the line (1-based) it started on in its file, and the
    line of each of its keys (`key_line`)."""

    line: int | None = None
    key_lines: dict | None = None

    def key_line(self, key) -> int | None:
        """The line of `key` in the file, else the mapping's own."""
        return (self.key_lines or {}).get(key, self.line)


class _Refused(Exception):
    """A scalar or a structure the loader will not accept; becomes a Problem."""

    def __init__(self, message: str, line: int | None = None, task: int | None = None,
                 needle: str | None = None):
        super().__init__(message)
        self.message, self.line, self.task = message, line, task
        self.needle = needle  # JSON: text to search for, to find the line


# -- safe YAML: a JSON-types resolver and constructors -----------------------------------

_T = "tag:yaml.org,2002:"
NULL, BOOL, INT, FLOAT, STR, SEQ, MAP, MERGE = (
    _T + k for k in ("null", "bool", "int", "float", "str", "seq", "map", "merge"))
QUIRK = "tag:osdag.dev,2026:yaml11"  # a plain scalar YAML 1.1 reads as something else

_INT = re.compile(r"[-+]?(?:0|[1-9][0-9]*)\Z")
_FLOAT = re.compile(r"[-+]?(?:(?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?|[0-9]+[eE][-+]?[0-9]+)\Z")
_SPECIAL = {s + v for s in ("", "+", "-") for v in (".inf", ".Inf", ".INF")} | {".nan", ".NaN", ".NAN"}
_NUMBERISH = re.compile(
    r"[-+]?(?:0[0-9_]+(?:\.[0-9_]*)?|0[xX][0-9a-fA-F_]+|0[oO][0-7_]+|0[bB][01_]+"
    r"|[0-9][0-9_]*(?::[0-5]?[0-9])+(?:\.[0-9_]*)?|[0-9][0-9_]*_[0-9_]*(?:\.[0-9_]*)?)\Z")
_NULLS = {"", "~", "null", "Null", "NULL"}
_BOOLS = {"true": True, "True": True, "TRUE": True, "false": False, "False": False, "FALSE": False}
_BOOLS11 = {"yes", "Yes", "YES", "no", "No", "NO", "on", "On", "ON", "off", "Off", "OFF"}
_CTRL = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f]")


def plain_tag(v: str) -> str:
    """The tag of a plain (unquoted) YAML scalar under OSDAG's JSON-types rules.

    >>> [plain_tag(s).rsplit(":", 1)[1] for s in ("12", "1.5", "1e3", "true", "~", "abc")]
    ['int', 'float', 'float', 'bool', 'null', 'str']
    >>> [plain_tag(s) == QUIRK for s in ("010", "0x1F", "1:30", "on", "2026-12-12")]
    [True, True, True, True, False]
    """
    if not v:
        return NULL
    if v[0] in "0123456789+-.":
        if _INT.match(v):
            return INT
        if _FLOAT.match(v) or v in _SPECIAL:
            return FLOAT
        if _NUMBERISH.match(v):
            return QUIRK
        return STR
    if v in _NULLS:
        return NULL
    if v in _BOOLS:
        return BOOL
    if v in _BOOLS11:
        return QUIRK
    if v == "<<":
        return MERGE
    return STR


def quirk_hint(v: str) -> str:
    """Why a YAML 1.1 scalar is refused, and what to write instead."""
    if v in _BOOLS11:
        return (f"{v!r} is a YAML 1.1 boolean (yes/no/on/off): write true or false, "
                f"or \"{v}\" in quotes for the text")
    s = v.lstrip("+-")
    if ":" in s:
        return (f"{v!r} is a base-60 number in YAML 1.1 (1:30 reads as 90): "
                f"write the number, or \"{v}\" in quotes for the text")
    if s[:2].lower() in ("0x", "0o", "0b"):
        base = {"0x": "hexadecimal", "0o": "octal", "0b": "binary"}[s[:2].lower()]
        return f"{v!r} is a {base} number: write it in decimal, or \"{v}\" in quotes for the text"
    if "_" in s:
        return f"{v!r} has digit separators, which YAML readers disagree on: write {v.replace('_', '')}"
    return (f"{v!r} has a leading zero: YAML 1.1 reads it as an octal number, YAML 1.2 as a "
            f"decimal one; write {s.lstrip('0') or '0'}, or \"{v}\" in quotes for the text")


def _line(node) -> int:
    return node.start_mark.line + 1


def _check_text(s: str, node) -> str:
    if not s.isprintable():
        m = _CTRL.search(s)
        if m:
            raise _Refused(f"text contains the control character U+{ord(m.group()):04X}; "
                           "only tab and newline are allowed", _line(node))
    return s


_Base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _Loader(_Base):  # type: ignore[misc, valid-type]
    """libyaml's parser and composer, OSDAG's resolver, counting nodes and depth."""

    def __init__(self, stream):
        super().__init__(stream)
        self.nodes = 0
        self.depth = 0
        self.tags: dict[str, str] = {}  # plain scalar → tag: ids and keys repeat a lot

    # the composer calls these for every node it builds (tagged or not) ...
    def descend_resolver(self, current_node, current_index):
        self.nodes += 1
        self.depth += 1
        if self.nodes > MAX_YAML_NODES:
            raise _Refused(f"more than {MAX_YAML_NODES:,} YAML nodes; refused while reading "
                           "(big plans read faster, and up to the task limit, as .json)")
        if self.depth > MAX_DEPTH:
            raise _Refused(f"lists and mappings nest more than {MAX_DEPTH} levels deep; refused")

    def ascend_resolver(self):
        self.depth -= 1

    # ... and this for every node without an explicit tag
    def resolve(self, kind, value, implicit):
        if kind is yaml.ScalarNode:
            if not implicit[0]:
                return STR
            tag = self.tags.get(value)
            if tag is None:
                tag = plain_tag(value)
                if len(self.tags) < 65536:
                    self.tags[value] = tag
            return tag
        return SEQ if kind is yaml.SequenceNode else MAP


def _c_null(loader, node):
    return None


def _c_bool(loader, node):
    v = node.value
    if v in _BOOLS:
        return _BOOLS[v]
    raise _Refused(quirk_hint(v) if v in _BOOLS11 else f"{v!r} is not true or false", _line(node))


def _c_int(loader, node):
    v = node.value
    if not _INT.match(v):
        raise _Refused(quirk_hint(v) if _NUMBERISH.match(v) else f"{v[:40]!r} is not an integer",
                       _line(node))
    if len(v) > 17:
        raise _Refused(f"the integer {v[:24]}… is out of range (at most ±{MAX_INT:,})", _line(node))
    n = int(v)
    if abs(n) > MAX_INT:
        raise _Refused(f"the integer {v} is out of range (at most ±{MAX_INT:,})", _line(node))
    return n


def _c_float(loader, node):
    v = node.value
    if v in _SPECIAL:
        f = float(v.replace(".", "").lower())
    elif _FLOAT.match(v) or _INT.match(v):
        f = float(v)
    else:
        raise _Refused(quirk_hint(v) if _NUMBERISH.match(v) else f"{v[:40]!r} is not a number",
                       _line(node))
    if not math.isfinite(f):
        raise _NotFinite(v, f, _line(node))
    return f


class _NotFinite(_Refused):
    def __init__(self, text: str, value: float, line: int):
        super().__init__(f"{text[:40]} is not a finite number", line)
        self.value = value


def _c_str(loader, node):
    return _check_text(node.value, node)


def _c_seq(loader, node):
    out: list = []
    yield out
    out.extend(loader.construct_object(child, deep=False) for child in node.value)


def _c_map(loader, node):
    for knode, _v in node.value:  # PyYAML's merge takes a `<<` key as text: a `? !!merge {}` crashes it
        if knode.tag == "tag:yaml.org,2002:merge" and not isinstance(knode, yaml.ScalarNode):
            raise _Refused(f"a merge key (<<) must be plain text, not a {knode.id}", _line(knode))
    own = {id(k) for k, _v in node.value if k.tag != MERGE}  # keys written here, not merged in
    loader.flatten_mapping(node)
    out = LineDict()
    out.line = _line(node)
    out.key_lines = {}
    written: set[str] = set()
    for knode, vnode in node.value:
        if knode.tag != STR or not isinstance(knode, yaml.ScalarNode):
            if knode.tag == QUIRK:
                raise _Refused(f"key {quirk_hint(knode.value)}", _line(knode))
            if isinstance(knode, yaml.ScalarNode):
                raise _Refused(f"key {knode.value[:40]!r} must be text (put it in quotes)", _line(knode))
            raise _Refused(f"a key must be text, not a {knode.id}", _line(knode))
        key = _check_text(knode.value, knode)
        # a key written twice is refused; one written here overrides one merged in (`<<`,
        # which flatten_mapping puts first), as YAML's merge says
        if key in written and id(knode) in own:
            raise _Refused(f"duplicate key {key!r}", _line(knode))
        if id(knode) in own:
            written.add(key)
        out.key_lines[key] = _line(knode)
        try:
            out[key] = loader.construct_object(vnode, deep=False)
        except _NotFinite as e:
            tid = out.get("id")
            tid = tid if isinstance(tid, int) and not isinstance(tid, bool) else None
            raise _Refused(f"{key!r} must be a finite number, not {e.value}", e.line, tid) from None
    return out


def _c_merge_text(loader, node):
    return _check_text(node.value, node)  # `<<` as a value, not a merge key


def _c_refuse(loader, node):
    tag = node.tag
    if tag == QUIRK and isinstance(node, yaml.ScalarNode):
        raise _Refused(quirk_hint(node.value), _line(node))
    short = "!!" + tag[len(_T):] if tag.startswith(_T) else tag
    raise _Refused(f"tag {short} is not allowed: only JSON types (null, true/false, numbers, "
                   "text, lists, mappings; python tags are refused)", _line(node))


def _of_kind(kind, f):
    """`f`, refusing an explicit tag on the wrong kind of node (`!!map [1, 2]`)."""
    def construct(loader, node):
        if not isinstance(node, kind):
            short = "!!" + node.tag[len(_T):] if node.tag.startswith(_T) else node.tag
            raise _Refused(f"tag {short} does not fit a {node.id}", _line(node))
        return f(loader, node)
    return construct


for _tag, _kind, _f in ((NULL, yaml.ScalarNode, _c_null), (BOOL, yaml.ScalarNode, _c_bool),
                        (INT, yaml.ScalarNode, _c_int), (FLOAT, yaml.ScalarNode, _c_float),
                        (STR, yaml.ScalarNode, _c_str), (SEQ, yaml.SequenceNode, _c_seq),
                        (MAP, yaml.MappingNode, _c_map), (MERGE, yaml.ScalarNode, _c_merge_text)):
    _Loader.add_constructor(_tag, _of_kind(_kind, _f))
_Loader.add_constructor(None, _c_refuse)
for _tag in ("binary", "timestamp", "set", "omap", "pairs", "value"):
    _Loader.add_constructor(_T + _tag, _c_refuse)


def _expanded_size(node, memo: dict[int, int], limit: int) -> int:
    """Nodes the document has once every alias is expanded (memoised, so bombs are cheap)."""
    key = id(node)
    if key in memo:
        return memo[key]
    memo[key] = 1  # a recursive alias counts once; the constructor refuses it later
    if isinstance(node, yaml.MappingNode):
        n = 1 + sum(_expanded_size(k, memo, limit) + _expanded_size(v, memo, limit) for k, v in node.value)
    elif isinstance(node, yaml.SequenceNode):
        n = 1 + sum(_expanded_size(v, memo, limit) for v in node.value)
    else:
        n = 1
    memo[key] = n
    if n > limit:
        raise _Refused(f"aliases expand to more than {limit:,} nodes (an alias-expansion bomb?); refused")
    return n


def parse_yaml(text: str, file: str) -> Any:
    """Plain data from YAML text, under the rules of this module; OsdagError otherwise."""
    prescan_yaml(text, file)
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        if "*" in text:  # there may be aliases: count the document as they expand it
            _expanded_size(node, {}, MAX_YAML_NODES)
        return loader.construct_document(node)
    except _Refused as e:
        raise OsdagError(Problem(file, e.message, line=e.line, task=e.task)) from None
    except yaml.constructor.ConstructorError as e:
        mark = e.problem_mark or e.context_mark
        msg = e.problem or str(e)
        if "found unconstructable recursive node" in msg:
            msg = "a recursive alias is not allowed"
        raise OsdagError(Problem(file, msg, line=mark.line + 1 if mark else None)) from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        what = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise OsdagError(Problem(file, f"YAML syntax error: {what}",
                                 line=mark.line + 1 if mark else None)) from None
    except RecursionError:
        raise OsdagError(Problem(file, "the document nests too deeply; refused")) from None
    finally:
        loader.dispose()



class _Lenient(_Loader):
    """`_Loader`, but a YAML 1.1 value (`on`, `010`) is noted where it stands and read on
    (`010` as 10, `0x1F` as 31, `on` and `1:30` as text), so the checks after it still run."""

    def __init__(self, stream):
        super().__init__(stream)
        self.quirks: list[tuple[str, int, int]] = []  # (hint, line, column)


def _c_quirk(loader, node):
    if node.tag != QUIRK or not isinstance(node, yaml.ScalarNode):
        return _c_refuse(loader, node)
    v = node.value
    loader.quirks.append((quirk_hint(v), _line(node), node.start_mark.column + 1))
    if re.fullmatch(r"[-+]?[0-9]+", v):
        return int(v)  # 010 is 10
    try:  # 0x1F, 0o17, 0b101: the number (its id or dependency is then still seen)
        return int(v, 0) if v.lstrip("+-")[:2].lower() in ("0x", "0o", "0b") else v
    except ValueError:
        return v


_Lenient.add_constructor(None, _c_quirk)


def parse_yaml_quirks(text: str, file: str) -> tuple[Any, list[Problem]]:
    """Plain data from YAML text as `parse_yaml` reads it, except that each YAML 1.1 value
    is a problem (line and column) and is read on as `_Lenient` says; OsdagError for the rest.
    For `osdag validate`, to go on past such a value (the loader refuses the file)."""
    prescan_yaml(text, file)
    loader = _Lenient(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None, []
        if "*" in text:
            _expanded_size(node, {}, MAX_YAML_NODES)
        data = loader.construct_document(node)
    except (_Refused, yaml.YAMLError, RecursionError):
        raise OsdagError(Problem(file, "not readable past its YAML 1.1 values")) from None
    finally:
        loader.dispose()
    return data, [Problem(file, h, line=ln, column=col, code="yaml11") for h, ln, col in loader.quirks]

# -- JSON -------------------------------------------------------------------------------


_DIGITS_AS_0 = bytes.maketrans(b"123456789", b"000000000")


def _numbers_to_check(text: str) -> tuple[bool, bool]:
    """Whether `text` may hold an integer past MAX_INT (a run of 16 digits) and a float
    that overflows (a 3-digit exponent, or 300 digits), found with C string search over
    the text with every digit made 0 (a regular expression takes 10× longer)."""
    b = text.encode("utf-8", "surrogatepass").translate(_DIGITS_AS_0)
    big_float = b"0" * 300 in b or any(e in b for e in (b"0e000", b"0E000", b"0e+000", b"0E+000"))
    return b"0" * 16 in b, big_float


def _json_int(s: str) -> int:
    if len(s) > 17 or abs(n := int(s)) > MAX_INT:
        raise _Refused(f"the integer {s[:24]}{'…' if len(s) > 24 else ''} is out of range "
                       f"(at most ±{MAX_INT:,})", needle=s[:24])
    return n


def _json_float(s: str) -> float:
    f = float(s)
    if not math.isfinite(f):
        raise _Refused(f"{s[:40]} is not a finite number", needle=s[:40])
    return f


def _json_constant(s: str):
    raise _Refused(f"{s} is not a number JSON allows (every number must be finite)", needle=s)


class _DuplicateKey(_Refused):
    pass


def _pairs(pairs):
    d = dict(pairs)
    if len(d) != len(pairs):
        seen = set()
        for k, _ in pairs:
            if k in seen:
                raise _DuplicateKey(f"duplicate key {k!r}", needle=json.dumps(k))
            seen.add(k)
    return d


_RAW_C1 = re.compile("[\x7f-\x9f]")
_JSON_CTRL_ESCAPE = re.compile(r"\\u00(?:[01][0-9a-fA-F]|7[fF]|[89][0-9a-fA-F])|\\[bf]")


def _walk_strings(data: Any):
    """Every text (keys included) of plain data, without recursion."""
    stack = [data]
    while stack:
        v = stack.pop()
        if isinstance(v, str):
            yield v
        elif isinstance(v, dict):
            stack.extend(v.keys())
            stack.extend(v.values())
        elif isinstance(v, list):
            stack.extend(v)


def depth_exceeds(data: Any, limit: int = MAX_DEPTH) -> bool:
    """Do lists and mappings in `data` nest deeper than `limit`? (no recursion)"""
    if not isinstance(data, (dict, list)):
        return False
    stack = [(data, 1)]
    while stack:  # only containers go on the stack (a scene's 200,000 objects' numbers do not)
        v, d = stack.pop()
        if d > limit:
            return True
        for x in (v.values() if isinstance(v, dict) else v):
            if isinstance(x, (dict, list)):
                stack.append((x, d + 1))
    return False


def _line_of(text: str, needle: str) -> int | None:
    i = text.find(needle) if needle else -1
    return text.count("\n", 0, i) + 1 if i >= 0 else None


def parse_json(text: str, file: str) -> Any:
    """Plain data from JSON text, under the rules of this module; OsdagError otherwise."""
    prescan_json(text, file)
    try:
        # the number checks only where a number could fail them: an integer needs 16
        # digits to pass MAX_INT, a float a 3-digit exponent or 300 digits to overflow
        # (a plan of 100,000 tasks has neither: its numbers are read at C speed)
        ints, floats = _numbers_to_check(text)
        data = json.loads(text, object_pairs_hook=_pairs, parse_int=_json_int if ints else None,
                          parse_float=_json_float if floats else None, parse_constant=_json_constant)
    except _DuplicateKey as e:  # the line of the key's second occurrence
        hits = re.finditer(re.escape(e.needle or "") + r"\s*:", text)
        second = next(hits, None) and next(hits, None)
        line = text.count("\n", 0, second.start()) + 1 if second else None
        raise OsdagError(Problem(file, e.message, line=line)) from None
    except _Refused as e:
        raise OsdagError(Problem(file, e.message, line=_line_of(text, e.needle or ""))) from None
    except json.JSONDecodeError as e:
        raise OsdagError(Problem(file, f"JSON syntax error: {e.msg}", line=e.lineno)) from None
    except RecursionError:
        raise OsdagError(Problem(file, "lists and mappings nest too deeply to read; refused")) from None
    except ValueError as e:  # e.g. an integer literal of more than 4,300 digits
        raise OsdagError(Problem(file, f"JSON value refused: {str(e)[:80]}")) from None
    if _JSON_CTRL_ESCAPE.search(text) or _RAW_C1.search(text):  # JSON's reader lets DEL and C1 through
        for s in _walk_strings(data):
            m = _CTRL.search(s)
            if m:
                raise OsdagError(Problem(file, f"text contains the control character "
                                               f"U+{ord(m.group()):04X}; only tab and newline are allowed"))
    return data


# -- files ------------------------------------------------------------------------------

_OSDAG_KEY = re.compile(r"""(?:^|[\s{,])["']?osdag["']?\s*:""")


def read_document(path: Path | str, kind: str = "file") -> dict:
    """Read one OSDAG YAML/JSON file into plain data; refuse unsafe or unreadable input."""
    path = Path(path)
    file = str(path)
    if path.suffix.lower() not in EXTENSIONS:
        if path.is_dir():  # not "must be a .yaml file": say what it is and what to give
            raise OsdagError(Problem(file, f"is a directory, not a {kind}", hint=f"give the files in it: {file}/*.yaml"))
        raise OsdagError(Problem(file, f"a {kind} must be a .yaml, .yml or .json file"))
    text = read_text(path, kind)
    if not text or text.isspace():  # (no copy of a 60 MB text)
        raise OsdagError(Problem(file, f"the {kind} is empty"))
    if not _OSDAG_KEY.search(text):
        raise OsdagError(Problem(file, f"not an OSDAG {kind}: it has no `osdag:` key "
                                       "(the format version every OSDAG file carries); not read further"))
    if path.suffix.lower() == ".json":
        data = parse_json(text, file)
        # YAML counts depth while composing; JSON's reader stops only near Python's
        # recursion limit: look at what OSDAG keeps (a plan's tasks hold no nesting)
        if isinstance(data, dict) and depth_exceeds({k: v for k, v in data.items() if k != "tasks"}):
            raise OsdagError(Problem(file, f"lists and mappings nest more than {MAX_DEPTH} levels deep; refused"))
    else:
        data = parse_yaml(text, file)
    if data is None:
        raise OsdagError(Problem(file, f"the {kind} is empty"))
    if not isinstance(data, dict):
        raise OsdagError(Problem(file, f"a {kind} must be a mapping (key: value), "
                                       f"not a {type(data).__name__}", line=1))
    if "osdag" not in data:
        raise OsdagError(Problem(file, f"not an OSDAG {kind}: it has no `osdag:` key at its top level "
                                       "(the format version every OSDAG file carries)", line=1))
    return data


def json_task_lines(path: Path | str) -> dict[int, int]:
    """For JSON plans: the line of each task's `"id": N`, in one pass over the text."""
    lines: dict[int, int] = {}
    path = Path(path)
    if path.suffix.lower() != ".json":
        return lines
    try:
        text = read_text(path, "plan")
    except OsdagError:
        return lines
    line, pos = 1, 0
    for m in re.finditer(r'"id"\s*:\s*(\d{1,17})\b', text):
        line += text.count("\n", pos, m.start())
        pos = m.start()
        lines.setdefault(int(m.group(1)), line)
    return lines


def with_task_lines(problems: list[Problem], path: Path | str | None) -> list[Problem]:
    """Problems of a JSON plan that name a task but no line get the line of its `"id"`."""
    if path is None or not any(p.line is None and p.task is not None for p in problems):
        return problems
    lines = json_task_lines(path)
    return [dataclasses.replace(p, line=lines.get(p.task))
            if p.line is None and p.task is not None else p for p in problems]
