"""Choice decoding: schema-constrained generation for an embedded model, fast on a CPU.

llama.cpp's grammar sampler checks every token of the vocabulary against the grammar at
every step; with Gemma 3's 262 144 tokens that is about 0.3 s a token on two cores. The
answer schemas here are small, though: JSON punctuation and keys that are fixed, and at
a few points a choice among known strings (an object id, a robot, "end of list"). So
the decoder writes the fixed text itself and, at each choice point, asks the model only
for the next-token logits of the alternatives still possible (a token trie): one model
call per branching token instead of a vocabulary scan per token. The output is exactly
JSON the schema accepts, with the keys in the schema's order.

Beyond JSON Schema the decoder honours a few `x-` annotations the answer schemas carry
(backends that take a plain schema get them stripped by `public_schema`):

* `x-distinct: KEY` on an array of objects — no two items have the same value at KEY
  (a goals answer moves each object once);
* `x-exclude-sibling: KEY` on an array of strings — the item's own value at KEY is not
  offered (a move does not wait for itself); with `uniqueItems`, no value twice;
* `x-cover-all: KEY` on such an array — the list goes on until every value of KEY has
  had its item (the model decides for each object where it goes, instead of deciding
  when to stop: small models stop early);
* `x-or-null: true` on an enum — null is offered too (the object stays where it is),
  except for the values the array lists in `x-must`, and except for the last object
  when every earlier one was left (an array with `minItems` ≥ 1 never comes out empty); `x-drop-null: KEY` on the array
  drops the items whose KEY came out null from the answer;
* `x-not-sibling: KEY` on an enum — not the value the item already has at KEY (a
  cup does not go into itself);
* `x-order: [[a, b], ...]` on the array — b is not offered before a has its item, and
  b's `after` list starts with a (a refinement: the instruction's "then");
* `x-forbid: [[object, destination], ...]` on the array — pairs not offered again (a
  refinement after a rejected answer);
* `x-dest-of: {object: [destinations]}` (with `x-robots`) on an array of tasks — a
  task's destination is one its object may go to, or a robot (a handoff): the
  instruction's places, as constraints;
* `x-hands: {...}` on an array of tasks — the symbolic state as the list is written
  (`osdag.llm.hands.Hands`): every task feasible where it stands, the list done when the work is;
* `x-must-cover: {"key": K, "values": [...]}` on an array of objects — the list does
  not end before every value has appeared at K (a refinement: the objects a rejected
  task list left out);
* `x-sequential-id: true` on an integer — the item's position, 1, 2, 3, …;
* `x-before-id: true` on an array of integers — ids smaller than the item's own id;
* `x-from-earlier: KEY` on an array of strings — only values that earlier items of the
  enclosing array have at KEY (a move waits only for moves listed before it: any order
  of moves can be listed that way, and a small model cannot dump the objects it has yet
  to mention into `after`).

Sampling: greedy at temperature 0, else softmax over the alternatives' logits at the
given temperature with a seeded generator (one seed, one answer).
"""

from __future__ import annotations

import json
import math
import random
from typing import Any

from osdag.llm.hands import Hands


def _drop_nulls(schema: dict, value: Any) -> Any:
    """Remove the array items whose `x-drop-null` key came out null (and their ids
    from sibling lists that name them), e.g. objects the model chose to leave."""
    if not isinstance(schema, dict) or not isinstance(value, dict):
        return value
    out = dict(value)
    for k, sub in (schema.get("properties") or {}).items():
        key = sub.get("x-drop-null") if isinstance(sub, dict) else None
        if key and isinstance(out.get(k), list):
            ident = sub.get("x-distinct")
            gone = {it.get(ident) for it in out[k] if isinstance(it, dict) and it.get(key) is None}
            kept = []
            for it in out[k]:
                if isinstance(it, dict) and it.get(key) is None:
                    continue
                it = dict(it)
                for kk, vv in it.items():
                    if isinstance(vv, list):
                        it[kk] = [x for x in vv if x not in gone]
                kept.append(it)
            out[k] = kept
    return out


def public_schema(schema: Any) -> Any:
    """The schema without the decoder's `x-` annotations."""
    if isinstance(schema, dict):
        return {k: public_schema(v) for k, v in schema.items() if not str(k).startswith("x-")}
    if isinstance(schema, list):
        return [public_schema(v) for v in schema]
    return schema


#: The llama-cpp-python releases whose internals the decoder is checked against.
SUPPORTED = ((0, 3, 0), (0, 4, 0))  # from, up to (not including)


def _version(mod) -> tuple[int, ...]:
    parts = []
    for p in str(getattr(mod, "__version__", "0")).split(".")[:3]:
        digits = "".join(ch for ch in p if ch.isdigit())
        parts.append(int(digits or 0))
    return tuple(parts)


class UnsupportedLlama(RuntimeError):
    """The installed llama-cpp-python lacks an internal the decoder reads."""


def check_llama(llm) -> None:
    """Make sure `llm` has what the decoder uses beyond llama-cpp-python's public API:
    `n_tokens` (read and set: how much of `input_ids` the model's cache holds),
    `input_ids` (the tokens evaluated so far) and `_ctx.get_logits()` (the logits of
    the last evaluated token). They exist, with these meanings, in the releases named in
    `SUPPORTED` (0.3.x); another release is refused with a clear sentence
    rather than decoded wrongly. Raises UnsupportedLlama."""
    import sys

    mod = sys.modules.get("llama_cpp")
    if mod is not None and getattr(type(llm), "__module__", "").startswith("llama_cpp"):
        v = _version(mod)
        lo, hi = SUPPORTED
        if not lo <= v < hi:
            raise UnsupportedLlama(
                f"the choice decoder supports llama-cpp-python {'.'.join(map(str, lo))} up to (not "
                f"including) {'.'.join(map(str, hi))}, not {mod.__version__}: install a release in "
                f"that range, or set OSDAG_LLM_DECODER=grammar (slower, public API only)")
    missing = [name for name, ok in (
        ("Llama.n_tokens", isinstance(getattr(llm, "n_tokens", None), int)),
        ("Llama.input_ids", hasattr(getattr(llm, "input_ids", None), "__getitem__")),
        ("Llama._ctx.get_logits", callable(getattr(getattr(llm, "_ctx", None), "get_logits", None))),
        ("Llama.eval", callable(getattr(llm, "eval", None))),
    ) if not ok]
    if missing:
        where = getattr(mod, "__version__", "?") if mod is not None else "?"
        raise UnsupportedLlama(
            f"llama-cpp-python {where} has no {', '.join(missing)}, which the choice decoder "
            f"reads: install a 0.3.x release, or set OSDAG_LLM_DECODER=grammar")


class _Item:
    """What the decoder knows about the array item being written (for x- constraints)."""

    def __init__(self, index: int, parent: "_Item | None" = None):
        self.index = index
        self.values: dict[str, Any] = {}
        self.parent = parent


class ChoiceDecoder:
    """Write one JSON answer for `schema` with `llm` (a llama_cpp.Llama) after `prompt`."""

    def __init__(self, llm, *, temperature: float = 0.0, seed: int = 0, max_tokens: int = 1024):
        import numpy as np

        self.np = np
        self.llm = llm
        self.temperature = temperature
        self.rng = random.Random(seed)
        self.max_tokens = max_tokens
        self.n_vocab = llm.n_vocab()
        self._tok_cache: dict[str, list[int]] = {}
        self.prompt: list[int] = []
        self.text = ""
        self.evaluated = 0
        self.generated = 0
        self.cached = 0

    # -- model access --------------------------------------------------------------------

    def tok(self, s: str) -> list[int]:
        t = self._tok_cache.get(s)
        if t is None:
            t = self.llm.tokenize(s.encode("utf-8"), add_bos=False, special=False)
            if len(self._tok_cache) < 20_000:
                self._tok_cache[s] = t
        return t

    def _logits_after(self, answer_tokens: list[int]):
        """Logits for the next token after prompt + `answer_tokens`, reusing whatever
        the model's cache already holds of that sequence."""
        np = self.np
        llm = self.llm
        full = self.prompt + answer_tokens
        if len(full) >= llm.n_ctx() - 1:
            raise ValueError(f"the answer outgrew the context of {llm.n_ctx()} tokens")
        if len(answer_tokens) > self.max_tokens:
            raise ValueError(f"the answer grew past {self.max_tokens} tokens")
        n = llm.n_tokens
        m = min(n, len(full))
        cur = llm.input_ids[:m]
        diff = np.nonzero(cur != np.asarray(full[:m], dtype=cur.dtype))[0]
        c = int(diff[0]) if len(diff) else m
        if c == len(full) == n and self._logits_len == n:
            return self._logits_cache
        c = min(c, len(full) - 1)  # at least one token to evaluate, for its logits
        llm.n_tokens = c
        self.evaluated += len(full) - c
        llm.eval(full[c:])
        ptr = llm._ctx.get_logits()
        self._logits_cache = np.ctypeslib.as_array(ptr, shape=(self.n_vocab,)).copy()
        self._logits_len = len(full)
        return self._logits_cache

    def force(self, s: str) -> None:
        self.text += s

    def choose(self, options: list[str]) -> int:
        """Index of the option the model prefers, token by token over the options'
        tokenizations in context (so the text is tokenized as the model would)."""
        if not options:
            raise ValueError("no option left to choose from")
        if len(options) == 1:
            self.text += options[0]
            return 0
        seqs = [self.tok(self.text + o) for o in options]
        alive = list(range(len(options)))
        depth = 0
        shortest = min(len(q) for q in seqs)
        while depth < shortest and len({seqs[i][depth] for i in alive}) == 1:
            depth += 1
        while len(alive) > 1:
            ended = [i for i in alive if len(seqs[i]) == depth]
            cont = [i for i in alive if len(seqs[i]) > depth]
            if ended:  # an option is a prefix of another: rare; prefer the shorter
                alive = ended[:1]
                break
            nxt = sorted({seqs[i][depth] for i in cont})
            if len(nxt) > 1:
                logits = self._logits_after(seqs[cont[0]][:depth])
                t = self._sample(nxt, [float(logits[x]) for x in nxt])
                alive = [i for i in cont if seqs[i][depth] == t]
            depth += 1
        pick = alive[0]
        self.text += options[pick]
        return pick

    def _sample(self, toks: list[int], scores: list[float]) -> int:
        if self.temperature <= 0:
            return toks[max(range(len(toks)), key=lambda i: scores[i])]
        m = max(scores)
        w = [math.exp((s - m) / self.temperature) for s in scores]
        return self.rng.choices(toks, weights=w)[0]

    # -- the schema walk -----------------------------------------------------------------

    def run(self, prompt_tokens: list[int], schema: dict, *, reuse: bool = True) -> str:
        """The answer for `schema` after `prompt_tokens`. With `reuse`, the model's
        state for the longest prefix this prompt shares with what it read last is kept
        (prompt caching, as llama.cpp's server does): a retry only reads its feedback,
        and a second trial on the same prompt reads nothing again."""
        if not reuse:
            self.llm.reset()
        self.prompt = list(prompt_tokens)
        self.text = ""
        self.evaluated = 0
        self._logits_len = -1
        self._logits_cache = None
        v = self.value(schema, None, None)
        self.generated = len(self.tok(self.text))
        return json.dumps(_drop_nulls(schema, v))

    def value(self, s: dict, item: _Item | None, key: str | None, opened: bool = False) -> Any:
        if "anyOf" in s or "oneOf" in s:
            return self.union(s.get("anyOf") or s.get("oneOf"), item, opened)
        if "const" in s:
            self.force(json.dumps(s["const"]))
            return s["const"]
        if "enum" in s:
            vals = list(s["enum"])
            i = self.choose([json.dumps(v) for v in vals])
            return vals[i]
        t = s.get("type")
        if t == "object":
            return self.union([s], item, opened)
        if t == "array":
            return self.array(s, item)
        if t == "integer":
            if s.get("x-sequential-id") and item is not None:
                v = item.index + 1
                self.force(str(v))
                return v
            lo = int(s.get("minimum", 0))
            hi = int(s.get("maximum", lo + 9))
            vals = list(range(lo, hi + 1))
            i = self.choose([str(v) for v in vals])
            return vals[i]
        if t == "null":
            self.force("null")
            return None
        if t == "boolean":
            return self.choose(["true", "false"]) == 0
        raise ValueError(f"the choice decoder cannot write {s}")

    def union(self, branches: list[dict], item: _Item | None, opened: bool = False) -> dict:
        """An object from one of `branches` (objects with the same keys in the same
        order): at each key the values any live branch allows, then keep only the
        branches that allow the value chosen."""
        alive = [b for b in branches if b.get("type") == "object"]
        keys = [k for k in alive[0]["properties"] if k in alive[0].get("required", alive[0]["properties"])]
        here = item if item is not None else _Item(0, None)
        out: dict[str, Any] = {}
        if not opened:
            self.force("{")
        for n, k in enumerate(keys):
            self.force(("" if n == 0 else ",") + json.dumps(k) + ":")
            props = [b["properties"].get(k, {}) for b in alive]
            simple = all(("const" in p or "enum" in p or p.get("type") == "null") for p in props)
            if simple and len(alive) > 1:
                opts: dict[str, Any] = {}
                for p in props:
                    for v in ([p["const"]] if "const" in p else p.get("enum", [None])):
                        opts.setdefault(json.dumps(v), v)
                opts = self._dest_of(opts, k, here)
                hands = here.parent.values.get("__hands__") if here.parent is not None else None
                if hands is not None:
                    opts = {t: x for t, x in opts.items() if hands.allowed(k, here.values, x)} or opts
                texts = list(opts)
                i = self.choose(texts)
                v = opts[texts[i]]
                alive = [b for b, p in zip(alive, props)
                         if ("const" in p and p["const"] == v) or v in p.get("enum", [])
                         or (p.get("type") == "null" and v is None)]
            else:
                sub = self._restrict(props[0], k, here)
                v = self.value(sub, here, k)
            out[k] = v
            here.values[k] = v
        self.force("}")
        return out

    def _dest_of(self, opts: dict, key: str, item: _Item) -> dict:
        """`x-dest-of: {object: [destinations]}` on the array: the item's destination is
        one of its object's (or a robot id, for a handoff); unrestricted objects and
        empty results keep every option."""
        arr = item.parent.values.get("__array__", {}) if item.parent is not None else {}
        allowed = (arr.get("x-dest-of") or {}).get(item.values.get("object"))
        if key != "destination" or not allowed:
            return opts
        robots = set(arr.get("x-robots") or ())
        kept = {t: v for t, v in opts.items() if v in allowed or v in robots}
        return kept or opts

    def _restrict(self, p: dict, key: str, item: _Item) -> dict:
        """Apply the x- constraints that depend on what was written already."""
        parent = item.parent.values if item.parent is not None else {}
        arr = parent.get("__array__", {})
        if "enum" not in p:
            return p
        vals = list(p["enum"])
        if key == "destination":
            vals = list(self._dest_of({json.dumps(v): v for v in vals}, key, item).values())
        hands = parent.get("__hands__")
        if hands is not None:
            vals = [v for v in vals if hands.allowed(key, item.values, v)] or vals
        used = parent.get("__distinct__", {}).get(key)
        if used:
            vals = [v for v in vals if v not in used] or vals
        if key == arr.get("x-distinct") and arr.get("x-order"):
            done = used or set()
            blocked = {b for a, b in arr["x-order"] if a not in done and a in vals}
            vals = [v for v in vals if v not in blocked] or vals
        obj = item.values.get(arr.get("x-distinct", ""))
        sib = p.get("x-not-sibling")
        if sib and item.values.get(sib) is not None:
            vals = [v for v in vals if v != item.values[sib]] or vals
        if obj is not None:
            bad = {d for o, d in arr.get("x-forbid", []) if o == obj}
            vals = [v for v in vals if v not in bad] or vals
            if p.get("x-or-null") and obj not in set(arr.get("x-must", [])) \
                    and not self._last_chance(item, key):
                vals.append(None)
        elif p.get("x-or-null"):
            vals.append(None)
        return dict(p, enum=vals)

    def _last_chance(self, item: _Item, key: str) -> bool:
        """Whether leaving this item out (null at the array's `x-drop-null` key) would
        leave the array empty: it is the last object still to decide and every earlier
        one was left. The answer schemas have `minItems: 1`, so then it must go somewhere."""
        parent = item.parent.values if item.parent is not None else {}
        arr = parent.get("__array__", {})
        if arr.get("x-drop-null") != key or int(arr.get("minItems", 0)) < 1:
            return False
        if parent.get("__kept__", 0) > 0:
            return False
        ident = arr.get("x-distinct")
        enum = arr.get("items", {}).get("properties", {}).get(ident, {}).get("enum")
        if not ident or enum is None:
            return False
        used = parent.get("__distinct__", {}).get(ident, set())
        left = [v for v in enum if v not in used and v != item.values.get(ident)]
        return not left or len(used) + 1 >= int(arr.get("maxItems", len(enum)))

    def array(self, s: dict, item: _Item | None) -> list:
        items = s.get("items", {})
        lo, hi = int(s.get("minItems", 0)), s.get("maxItems")
        hi = int(hi) if hi is not None else 10_000
        out: list = []
        # enum/integer items: each option carries its delimiter, so ids never collide
        if "enum" in items or items.get("type") == "integer" and not items.get("x-sequential-id"):
            if "enum" in items:
                vals = list(items["enum"])
            else:
                vmax = int(items.get("maximum", 64))
                if s.get("x-before-id") and item is not None:
                    vmax = min(vmax, item.index)
                vals = list(range(int(items.get("minimum", 0)), vmax + 1))
            excl = s.get("x-exclude-sibling")
            if excl and item is not None and excl in item.values:
                vals = [v for v in vals if v != item.values[excl]]
            early = s.get("x-from-earlier")
            req: list = []
            if early and item is not None and item.parent is not None:
                before = item.parent.values.get("__distinct__", {}).get(early, set())
                vals = [v for v in vals if v in before]
                me = item.values.get(early)
                arr = item.parent.values.get("__array__", {})
                req = [a for a, b in arr.get("x-order", []) if b == me and a in vals]
            self.force("[")
            while True:
                left = [v for v in vals if not (s.get("uniqueItems") and v in out)]
                if not left and not out:
                    self.force("]")
                    return out
                avail = list(left)
                todo = [r for r in req if r not in out]
                if todo:  # required first; the list may end only once they are in
                    left = todo
                opts: list[tuple[str, Any, bool]] = []
                if len(out) >= lo and not out and not todo:
                    opts.append(("]", None, True))
                if len(out) < hi:
                    for v in left:
                        more = len(avail) > 1 if s.get("uniqueItems") else bool(avail)
                        if len(out) + 1 < hi and more:
                            opts.append((json.dumps(v) + ",", v, False))
                        if len(out) + 1 >= lo and len(todo) <= 1:
                            opts.append((json.dumps(v) + "]", v, True))
                if not opts:
                    # nothing more may be added: close (a comma was written: drop it)
                    if self.text.endswith(","):
                        raise ValueError("list ended without an item after a comma")
                    self.force("]")
                    return out
                i = self.choose([o[0] for o in opts])
                _, v, end = opts[i]
                if v is not None:
                    out.append(v)
                if end:
                    return out
        # object items
        distinct = s.get("x-distinct")
        holder = _Item(0, None)
        holder.values["__distinct__"] = {distinct: set()} if distinct else {}
        holder.values["__array__"] = s
        cover = s.get("x-cover-all")
        self.force("[")
        enum = items.get("properties", {}).get(distinct, {}).get("enum") if distinct else None
        need = s.get("x-must-cover") or {}
        hands = Hands(s["x-hands"]) if s.get("x-hands") else None
        holder.values["__hands__"] = hands
        while True:
            used = holder.values["__distinct__"].get(distinct, set())
            if len(out) >= hi or (enum is not None and all(v in used for v in enum)) \
                    or (hands is not None and out and hands.done()):
                self.force("]")
                return out
            seen = {it.get(need.get("key")) for it in out if isinstance(it, dict)}
            covered = all(v in seen for v in need.get("values", []))
            if hands is not None:
                covered = covered and hands.done()
            if len(out) >= lo and not cover and covered:
                if self.choose(["]", "{"] if not out else ["]", ",{"]) == 0:
                    return out
            else:
                self.force("{" if not out else ",{")
            it = _Item(len(out), holder)
            v = self.value(items, it, None, opened=True)
            out.append(v)
            if hands is not None and isinstance(v, dict):
                hands.apply(v)
            if distinct:
                holder.values["__distinct__"][distinct].add(v.get(distinct))
            drop = s.get("x-drop-null")
            if drop and isinstance(v, dict) and v.get(drop) is not None:
                holder.values["__kept__"] = holder.values.get("__kept__", 0) + 1
