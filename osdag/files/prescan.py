"""Refusing a text whose size alone is the problem, before a parser sees it.

libyaml and JSON's reader take time and memory in proportion to what they build; a
60 MB key, a 5 MB robot id or a flow list of 3.2M scalars is refused from the text
itself, in a few passes of C string code, naming the line where it can:

* a YAML line over `MAX_LINE_CHARS` (`long_line`), or more nodes than `MAX_YAML_NODES`
  by a lower bound from the separators (`yaml_nodes_at_least`);
* more JSON values than `MAX_JSON_VALUES` (commas and brackets bound them), or a JSON
  string longer than `MAX_LINE_CHARS` (a long list of numbers is not a string: a
  100,000-task plan's fan-in of 99,998 dependencies is read).

`osdag.files.document` calls `prescan_yaml` / `prescan_json` before parsing.
"""

from __future__ import annotations

import re

from osdag.errors import FileError as OsdagError, Problem
from osdag.files import limits


def long_line(text: str, limit: int | None = None) -> int | None:
    """The 1-based number of a line of `text` longer than `limit` characters, or None.

    A line that long spans a multiple of `limit`, so only the lines around each multiple
    are measured (with C string search): `len(text) / limit` look-ups, whatever the
    number of lines."""
    limit = limits.MAX_LINE_CHARS if limit is None else limit
    for i in range(limit, len(text), limit):
        a = text.rfind("\n", 0, i)
        b = text.find("\n", i)
        if (b if b >= 0 else len(text)) - a - 1 > limit:
            return text.count("\n", 0, a + 1) + 1
    return None


_QUOTED = re.compile(r'"(?:[^"\\]|\\.)*"|\'(?:[^\']|\'\')*\'')
_COMMENT = re.compile(r"(?m)(^|[ \t])#[^\n]*")
_FLOW_BRACKET = re.compile(r"[\[\]{}]")


def _flow_commas(s: str) -> int:
    """Commas inside flow collections (`[a, b]`, `{a: 1, b: 2}`) of quote-free YAML text:
    each separates two nodes. A bracket opens a flow collection only where a node may
    start (after `:`, `-`, `,`, `?`, `[`, `{` or at a line's start), as in YAML."""
    total, depth, start = 0, 0, 0
    for m in _FLOW_BRACKET.finditer(s):
        i, c = m.start(), m.group()
        if depth == 0:
            if c in "[{":
                j = i - 1
                while j >= 0 and s[j] in " \t":
                    j -= 1
                if j < 0 or s[j] in ":-,?[{\n":
                    depth, start = 1, i
        elif c in "[{":
            depth += 1
        else:
            depth -= 1
            if depth == 0:
                total += s.count(",", start, i)
    if depth:
        total += s.count(",", start)
    return total


def yaml_nodes_at_least(text: str) -> int:
    """A lower bound on the YAML nodes of `text`, from its separators, in a few passes of
    C string code (well under a second for 60 MB): every comma in a flow collection,
    every `key: ` (a key and its value) and every `- ` item at a line's start stands for
    nodes of its own. Quoted text and comments are left out first. 0 when even an upper
    bound (twice the separators, and the brackets) is under limits.MAX_YAML_NODES — every
    ordinary file; a part is counted only when it could pass the limit."""
    commas, colons, dashes = text.count(","), text.count(":"), text.count("-")
    if 2 * (commas + colons + dashes) + text.count("[") + text.count("{") + 1 <= limits.MAX_YAML_NODES:
        return 0
    s = _QUOTED.sub("''", text) if ('"' in text or "'" in text) else text
    s = _COMMENT.sub(r"\1", s) if "#" in s else s
    if commas > limits.MAX_YAML_NODES and ("[" in s or "{" in s):
        flow = _flow_commas(s)  # (in a flow mapping these separate pairs: max with those, not sum)
        if flow > limits.MAX_YAML_NODES:
            return flow
    if 2 * colons + dashes <= limits.MAX_YAML_NODES:
        return 0
    pairs = items = 0  # a key and its value are two nodes; an item at a line's start one

    def count_pairs() -> int:
        return s.count(": ") + s.count(":\n") + s.count(":\t")

    if 2 * colons > limits.MAX_YAML_NODES:  # the part that may pass the limit alone goes first
        pairs = count_pairs()
        if 2 * pairs > limits.MAX_YAML_NODES:
            return 2 * pairs
    for w in (2, 0, 4, 6, 8, 10, 12, 14, 16):  # block items at the usual indents, likeliest first
        if 2 * pairs + items > limits.MAX_YAML_NODES or 2 * pairs + dashes <= limits.MAX_YAML_NODES:
            break
        items += s.count("\n" + " " * w + "- ")
    if 2 * colons <= limits.MAX_YAML_NODES and 2 * pairs + items <= limits.MAX_YAML_NODES < 2 * colons + items:
        pairs = count_pairs()
    return 2 * pairs + items


def prescan_yaml(text: str, file: str) -> None:
    """Refuse, before libyaml sees it, a YAML text whose size alone is the problem: a line
    over limits.MAX_LINE_CHARS (a 60 MB key, a 5 MB robot id), or more nodes than
    limits.MAX_YAML_NODES by `yaml_nodes_at_least` (a flow list of 3.2M scalars)."""
    if (line := long_line(text)) is not None:
        raise OsdagError(Problem(file, f"the line is longer than {limits.MAX_LINE_CHARS:,} characters (no id, "
                                       "label or key is that long); refused before parsing (a long list "
                                       "reads as one item per line, or as .json)", line=line))
    n = yaml_nodes_at_least(text)
    if n > limits.MAX_YAML_NODES:
        raise OsdagError(Problem(file, f"more than {limits.MAX_YAML_NODES:,} YAML nodes (at least {n:,} from its "
                                       "separators); refused before parsing (big plans read faster, and up "
                                       "to the task limit, as .json)"))


#: a JSON string, escapes and all (JSON strings hold no raw newline); one character per
#: step, the two alternatives disjoint, so a string left open fails in linear time (a
#: `+` inside the `*` made that exponential)
_JSON_STRING = re.compile(r'"(?:[^"\\\n]|\\.)*"')


def long_json_string(text: str, limit: int | None = None) -> int | None:
    """The offset of a JSON string in `text` longer than `limit` characters (default
    MAX_LINE_CHARS), or None. The gaps between quotes around each multiple of `limit`
    first; only a text with escapes and a gap that long has its strings matched, from
    the start, to tell an opening quote from a closing one (linear either way).

    >>> long_json_string('{"k": "' + "x" * 20 + '"}', 10), long_json_string('{"k": [' + "1, " * 9 + '1]}', 10)
    (6, None)
    """
    limit = limits.MAX_LINE_CHARS if limit is None else limit
    if len(text) <= limit:
        return None
    # a string that long spans a multiple of `limit` with no quote around it: only the
    # gaps between quotes around each multiple are measured (C string search)
    plain = "\\" not in text  # no escapes: a quote opens a string when an odd number lead to it
    for i in range(limit, len(text), limit):
        a = text.rfind('"', 0, i)
        b = text.find('"', i)
        b = len(text) if b < 0 else b  # (a string left open runs to the end)
        if a >= 0 and b > a + limit + 1:
            if not plain:
                break  # escapes: match the strings themselves, below
            if text.count('"', 0, a + 1) % 2 == 1 and text.find("\n", a, b) < 0:
                return a
    else:
        return None
    for m in _JSON_STRING.finditer(text):
        if m.end() - m.start() - 2 > limit:
            return m.start()
    return None


def prescan_json(text: str, file: str) -> None:
    """Refuse, before JSON's reader sees it, a text of more than MAX_JSON_VALUES values
    (bounded by its commas and brackets) or with a string over MAX_LINE_CHARS."""
    bound = text.count(",") + text.count("[") + text.count("{") + 1
    if bound > limits.MAX_JSON_VALUES:
        raise OsdagError(Problem(file, f"more than {limits.MAX_JSON_VALUES:,} JSON values; refused before parsing"))
    at = long_json_string(text)
    if at is not None:
        raise OsdagError(Problem(file, f"a text is longer than {limits.MAX_LINE_CHARS:,} characters (no id, label "
                                       "or key is that long); refused before parsing",
                                 line=text.count("\n", 0, at) + 1))
