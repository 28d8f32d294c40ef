"""The clause structure of an instruction: corrections, ellipses, relative clauses, verbs made of nouns.

Before the reader (`osdag.llm.instruction`) chunks noun phrases and gives them roles, the
token list is put in its plain order, by rules over the lexicon's word classes (never
over the scene's goal):

* **corrections and retractions** — "…, no wait, the yellow bowl", "…, sorry, the red
  cube, …", "…, no, in the orange one", "Actually no, put the apple in instead": the
  words after the marker replace the last constituent of their kind before it (a place
  when they start with a preposition or name a holder, a thing otherwise; a whole
  command when they start with a verb), "one" taking the head of what it replaces;
* **ellipses** — a preposition with nothing after it ("put the apple in too", "… in
  instead") takes the last place named;
* **relative clauses** — "the cube that is green", "the bowl which is purple": the
  colour goes before its head ("the green cube");
* **nouns as verbs** — "Box the apple and the pear": put them into the box (only when
  the scene has exactly one thing of that kind);
* **exception and order words** — "all but" / "everything but" / "save for" / "aside
  from" / "forget" / "never mind" / "skip" read as "except"; "once that's done", "when
  that is done", "after that's done", "afterwards" before a command read as "then";
  "starting with X" as "X first", "finishing/ending with Y" as "Y last".

`restructure(words, lex)` returns the new words and a note per change (for provenance:
the reading lists them as `rewrites`).

>>> from osdag.model import Scene, SceneObject
>>> objs = [SceneObject(i, k, (0.0, 0.0, 0.0), c) for i, k, c in
...         (("green_cube", "cube", "green"), ("red_bowl", "bowl", "red"), ("yellow_bowl", "bowl", "yellow"))]
>>> from osdag.llm.lexicon import Lexicon
>>> lex = Lexicon(Scene("s", (), tuple(objs), {}))
>>> w, notes = restructure("put the green cube in the red bowl , no wait , the yellow bowl .".split(), lex)
>>> " ".join(w)
'put the green cube in the yellow bowl .'
"""

from __future__ import annotations

from osdag.llm.lexicon import COLOURS, DETERMINERS, SPATIAL, VERBS_MOVE, Lexicon, _sing

__all__ = ["restructure"]

PUNCT = frozenset(",;:.!?")
ENDS = frozenset(".;!?")
#: words that take a correction back: what follows replaces what came before
MARKERS = (("on", "second", "thought"), ("second", "thought"), ("change", "of", "plan"),
           ("i", "changed", "my", "mind"), ("no", "wait"), ("wait", "no"), ("oh", "no"), ("no", "sorry"),
           ("sorry",), ("i", "mean"), ("er",), ("erm",), ("um",), ("uh",), ("oh",),
           ("actually", "no"), ("actually",), ("or", "rather"), ("rather",), ("make", "that"),
           ("oops",), ("no",), ("wait",), ("correction",))
VERBS = VERBS_MOVE | {"close", "shut", "open", "leave", "keep", "stash", "stow", "drop", "toss", "throw",
                      "chuck", "pop", "stick", "transfer", "relocate", "return", "swap"}
PREPS = frozenset(SPATIAL - {"to"}) | {"inside"}
FILLERS = frozenset("instead too also as well please".split())
NEGATING = {("all", "but"): ["everything", "except"], ("everything", "but"): ["everything", "except"],
            ("anything", "but"): ["everything", "except"], ("save", "for"): ["except"],
            ("aside", "from"): ["except"], ("forget", "about"): ["except"],
            ("with", "the", "exception", "of"): ["except"], ("prior", "to"): ["before"],
            ("ahead", "of"): ["before"], ("followed", "by"): ["then"], ("after", "which"): ["then"],
            ("subsequently",): ["then"], ("lastly",): ["finally"], ("ajar",): ["open"],
            ("in", "this", "sequence"): ["in", "that", "order"], ("in", "that", "sequence"): ["in", "that", "order"],
            ("in", "sequence"): ["in", "that", "order"], ("in", "the", "order", "given"): ["in", "that", "order"],
            ("in", "the", "order", "listed"): ["in", "that", "order"], ("last", "of", "all"): ["last"],
            ("first", "of", "all"): ["first"], ("after", "all"): [], ("at", "the", "end"): ["last"]}
#: markers that take back what came before wherever they stand
ANYWHERE = (("scratch", "that"), ("forget", "that"), ("never", "mind"), ("no", "wait"))


def restructure(words: list[str], lex: Lexicon) -> tuple[list[str], list[str]]:
    """The words in plain order (see the module's docstring), and a note per change."""
    w = list(words)
    notes: list[str] = []
    w = _phrases(w, notes)
    w = _corrections(w, lex, notes)
    w = _relative(w, lex, notes)
    w = _colon_pairs(w, lex, notes)
    w = _vice_versa(w, lex, notes)
    w = _ellipsis(w, lex, notes)
    w = _noun_verbs(w, lex, notes)
    w = _pack_alone(w, lex, notes)
    w = _condition(w, notes)
    w = _ordinals(w, notes)
    w = _holder_subject(w, lex, notes)
    w = _order_words(w, notes)
    return w, notes


def _phrases(w: list[str], notes: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(w):
        for key, rep in NEGATING.items():
            if tuple(w[i:i + len(key)]) == key:
                if key[0] == "all" and i + 2 < len(w) and w[i + 2] not in DETERMINERS and w[i + 2] not in COLOURS:
                    continue
                notes.append(f"'{' '.join(key)}' read as '{' '.join(rep)}'")
                if rep[0] == "everything" and out and out[-1] == "put":
                    pass
                out += rep
                i += len(key)
                break
        else:
            if (w[i] in ("forget", "skip") and i + 1 < len(w) and w[i + 1] in DETERMINERS) or (
                    w[i:i + 2] == ["never", "mind"] and w[i + 2:i + 3] and w[i + 2] in ("the", "a", "an")):
                if w[i] == "never":
                    i += 1
                notes.append(f"'{w[i]}' read as 'except'")
                out.append("except")
            else:
                out.append(w[i])
            i += 1
    return out


def _clause_start(w: list[str], i: int) -> bool:
    return i == 0 or w[i - 1] in PUNCT


def _marker_at(w: list[str], i: int) -> int:
    """The length of the correction marker at `i` (0: none)."""
    for m in ANYWHERE:
        if tuple(w[i:i + len(m)]) == m and i > 0 and (i + len(m) == len(w) or w[i + len(m)] in PUNCT | VERBS | PREPS
                                                      | {"the", "a", "an"}):
            if m == ("never", "mind") and w[i + 2:i + 3] and w[i + 2] in ("the", "a", "an"):
                return 0  # "never mind the cup": an exception
            return len(m)
    if not _clause_start(w, i):
        return 0
    for m in MARKERS:
        if tuple(w[i:i + len(m)]) == m:
            k = i + len(m)
            nxt = w[k] if k < len(w) else ""
            if m in (("no",), ("wait",), ("actually",), ("rather",), ("oh",)) \
                    and nxt not in PUNCT | VERBS | DETERMINERS | PREPS | {"not"}:
                return 0
            if m == ("no",) and nxt in DETERMINERS and nxt not in ("the", "a", "an"):
                return 0  # "no other cube"
            return len(m)
    return 0


def _span_end(w: list[str], k: int) -> int:
    j = k
    while j < len(w) and w[j] not in PUNCT:
        j += 1
    return j


def _kind_of(lex: Lexicon, phrase: list[str]) -> str:
    """'place' when the phrase starts with a preposition or its head is a holder that
    does not move, 'thing' otherwise."""
    if phrase and phrase[0] in PREPS:
        return "place"
    for x in reversed(phrase):
        s = _sing(x)
        found = lex.by_kind((s,))
        if found:
            objs = found[0]
            if objs and all(o in lex.holders and o not in lex.movables for o in objs):
                return "place"
            if objs and all(o in lex.holders for o in objs) and not any(o in lex.movables for o in objs):
                return "place"
            return "thing"
    return "thing"


#: words after a marker that only introduce the correction ("sorry, I meant the blue bowl")
LEAD_INS = (("i", "meant"), ("i", "mean"), ("make", "it"), ("make", "that"), ("it", "should", "be"),
            ("it", "is"), ("use",))


def _head(words: list[str]) -> str:
    return _sing(next((x for x in reversed(words) if x.isalpha() and x not in ("one", "ones")), ""))


def _corrections(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    i = 0
    while i < len(w):
        m = _marker_at(w, i)
        if not m and w[i] in VERBS and i > 0 and w[i - 1] in ENDS and "instead" in w[i:_span_end(w, i)]:
            m = 0  # "… . Put the banana in the box instead.": a command that replaces the last
        elif not m:
            i += 1
            continue
        k = i + m
        while True:  # "Wait, no: …": one marker after another
            while k < len(w) and w[k] in (",", ":"):
                k += 1
            more = next((len(x) for x in MARKERS + ANYWHERE if tuple(w[k:k + len(x)]) == x
                         and k + len(x) < len(w) and w[k + len(x)] in (",", ":")), 0)
            if not more:
                break
            k += more
        for lead in LEAD_INS:
            if tuple(w[k:k + len(lead)]) == lead:
                k += len(lead)
                break
        end = _span_end(w, k)
        new = [x for x in w[k:end] if x not in ("instead",)]
        if not new:
            i += 1
            continue
        # what came before the marker: the clause or sentence it corrects
        j = i
        while j > 0 and w[j - 1] in PUNCT:
            j -= 1
        if j == 0:
            i += 1
            continue
        if new[0] in VERBS or new[0] == "not" or new[:2] == ["do", "not"]:
            s0 = j
            while s0 > 0 and not (w[s0 - 1] in ENDS or (w[s0 - 1] == "," and s0 < len(w) and w[s0] in VERBS)):
                s0 -= 1
            old = w[s0:j]
            if any(x in ("too", "also") for x in new) or "as well" in " ".join(new):
                # "Wait, put the apple in the box too": more, not instead — the marker goes
                notes.append(f"'{' '.join(w[i:k])}' before an addition: nothing taken back")
                w = w[:i] + w[k:]
                continue
            if new[0] in ("leave", "keep", "not") or new[:2] == ["do", "not"]:
                # "Actually, leave the banana." / "Oh, not the cup.": take that thing back out
                thing = _np_after(new)
                old2 = _without(old, thing)
                notes.append(f"'{' '.join(w[i:end])}' takes '{' '.join(thing)}' out of '{' '.join(old)}'")
                w = w[:s0] + old2 + w[j:i] + (new if new[0] != "not" else ["leave"] + new[1:]) + w[end:]
                i = s0 + len(old2) + (i - j) + len(new) + 1
                continue
            # a whole command again: it replaces the last one
            new = _fill_place(new, old, lex)
            new = _fill_pronoun(new, old)
            notes.append(f"'{' '.join(w[i:end])}' replaces '{' '.join(old)}'")
            w = w[:s0] + new + w[end:]
            i = s0 + len(new)
            continue
        # the last place phrase (a preposition and what follows it) and the thing before it
        pp = j - 1
        while pp >= 0 and w[pp] not in PREPS and w[pp] not in ENDS:
            pp -= 1
        has_place = pp >= 0 and w[pp] in PREPS
        head = _head(new)
        headless = new[-1] in ("one", "ones") or not lex.by_kind((head,))
        if new[0] in PREPS:
            kind = "place"
        elif headless and has_place:
            kind = "place"  # "…, I mean the green one": what was said last, the place
        elif has_place and head and head == _head(w[pp + 1:j]):
            kind = "place"  # "the yellow bowl" after "in the red bowl"
        elif has_place and head and head == _head(w[:pp]):
            kind = "thing"
        else:
            kind = _kind_of(lex, new)
        if kind == "place":
            if not has_place:
                i += 1
                continue
            p = pp
            old = w[p:j]
            rep = (new if new[0] in PREPS else [w[p]] + new)
            stop = j
        else:
            t_end = pp if has_place else j  # skip the place phrase: the thing is before it
            p = t_end
            while p > 0 and w[p - 1] not in PUNCT and w[p - 1] not in VERBS and w[p - 1] not in PREPS:
                p -= 1
            old = w[p:t_end]
            rep = new
            stop = t_end
        if not old:
            i += 1
            continue
        if rep[-1] in ("one", "ones") and old[-1] not in ("one", "ones"):
            rep = rep[:-1] + [old[-1]]
        notes.append(f"'{' '.join(rep)}' replaces '{' '.join(old)}'")
        w = w[:p] + rep + w[stop:j] + w[end:]
        i = p + len(rep)
    return w


def _fill_place(new: list[str], old: list[str], lex: Lexicon) -> list[str]:
    """A command's missing place from the command it replaces ("put the apple in instead")."""
    p = next((k for k in range(len(old)) if old[k] in PREPS), None)
    if p is None:
        return new
    place = old[p:]
    q = next((k for k in range(len(new)) if new[k] in PREPS), None)
    if q is None:
        return new + place
    if q + 1 >= len(new) or new[q + 1] in FILLERS or new[q + 1] in PUNCT:
        return new[:q] + place + [x for x in new[q + 1:] if x not in FILLERS]
    return new


def _fill_pronoun(new: list[str], old: list[str]) -> list[str]:
    """'Never mind, put it in the green bowl': "it" is the thing of the command replaced."""
    if not any(x in ("it", "them") for x in new) or not old or old[0] not in VERBS:
        return new
    p = next((k for k in range(1, len(old)) if old[k] in PREPS), len(old))
    thing = [x for x in old[1:p] if x not in PUNCT]
    if not thing:
        return new
    k = next((k for k, x in enumerate(new) if x in ("it", "them") and k and new[k - 1] in VERBS), None)
    if k is None:  # "… where it is": not the thing the verb takes
        return new
    return new[:k] + thing + new[k + 1:]


def _np_after(new: list[str]) -> list[str]:
    """The thing a 'leave' / 'not' correction names: "leave the banana (where it is)"."""
    k = 2 if new[:2] == ["do", "not"] else 1
    if new[k:k + 1] and new[k] in VERBS:
        k += 1
    out = []
    for x in new[k:]:
        if x in ("where", "alone", "there", "out", "as", "in", "on", "untouched") or x in PUNCT:
            break
        out.append(x)
    return out


def _without(old: list[str], thing: list[str]) -> list[str]:
    """`old` with the phrase `thing` (and the "and" or comma joining it) taken out."""
    n = len(thing)
    for k in range(len(old) - n + 1):
        if n and old[k:k + n] == thing:
            a, b = k, k + n
            if b < len(old) and old[b] in ("and", ","):
                b += 1
            elif a > 0 and old[a - 1] in ("and", ","):
                a -= 1
            return old[:a] + old[b:]
    return old


def _relative(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'the cube that is green' → 'the green cube'."""
    out = list(w)
    i = 0
    while i < len(out) - 2:
        head = out[i]
        if lex.by_kind((_sing(head),)) and out[i + 1] in ("that", "which", "who"):
            k = i + 2
            if k < len(out) and out[k] in ("is", "are"):
                k += 1
            cols = []
            while k < len(out) and (out[k] in COLOURS or (out[k] in ("and", "or") and cols)):
                if out[k] in COLOURS:
                    cols.append(out[k])
                k += 1
            if cols:
                notes.append(f"'{' '.join(out[i:k])}' read as '{' '.join(cols + [head])}'")
                out = out[:i] + cols + [head] + out[k:]
                i += len(cols) + 1
                continue
        i += 1
    return out


def _ellipsis(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'put the apple in too': the last place named."""
    out: list[str] = []
    last_place: list[str] | None = None
    i = 0
    while i < len(w):
        x = w[i]
        if x in ("open", "opened") and i + 2 < len(w) and w[i + 1] in ("the", "a"):
            j = i + 2
            while j < len(w) and w[j] not in PUNCT and w[j] not in ("and", "then"):
                j += 1
            last_place = ["into"] + w[i + 1:j]  # "open the drawer, put the cup in"
        if x in PREPS:
            j = i + 1
            while j < len(w) and w[j] not in PUNCT and w[j] not in PREPS and w[j] not in ("and", "then", "but") \
                    and w[j] not in FILLERS:
                j += 1
            if j == i + 1 and last_place and (j == len(w) or w[j] in PUNCT or w[j] in FILLERS or w[j] in ("and", "then")):
                notes.append(f"'{x}' with nothing after it: '{' '.join(last_place)}'")
                out += last_place
                i += 1
                while i < len(w) and w[i] in FILLERS:
                    i += 1
                continue
            if j > i + 1:
                last_place = w[i:j]
        out.append(x)
        i += 1
    return out


def _colon_pairs(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'Green cube: yellow bowl.': a thing, a colon, a holder, and nothing else — put it there."""
    out = list(w)
    for k in range(1, len(out) - 1):
        if out[k] != ":":
            continue
        s0 = k
        while s0 > 0 and out[s0 - 1] not in PUNCT:
            s0 -= 1
        e = k + 1
        while e < len(out) and out[e] not in PUNCT:
            e += 1
        left, right = out[s0:k], out[k + 1:e]
        if not left or not right or len(left) > 4 or len(right) > 4 or any(x in VERBS for x in left + right):
            continue
        lk, rk = lex.by_kind((_sing(left[-1]),)), lex.by_kind((_sing(right[-1]),))
        if lk and rk and not all(o in lex.holders for o in lk[0]) and all(o in lex.holders for o in rk[0]):
            notes.append(f"'{' '.join(out[s0:e])}' read as 'put {' '.join(left)} into {' '.join(right)}'")
            out = out[:s0] + ["put"] + left + ["into"] + right + out[e:]
    return out


def _vice_versa(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'Put the red cube in the blue bowl and vice versa': the blue cube into the red bowl too."""
    for i in range(len(w) - 1):
        if w[i:i + 2] != ["vice", "versa"]:
            continue
        s0 = i
        while s0 > 0 and w[s0 - 1] not in ENDS:
            s0 -= 1
        cmd = w[s0:i]
        cols = [(k, x) for k, x in enumerate(cmd) if x in COLOURS and k + 1 < len(cmd) and cmd[k + 1].isalpha()]
        if len(cols) == 2:
            (a, c1), (b, c2) = cols
            k1, k2 = cmd[a + 1], cmd[b + 1]
            p = next((x for x in cmd[a + 2:b] if x in PREPS), None)
            if p is not None and cmd[a - 1:a] == ["the"] and cmd[b - 1:b] == ["the"]:
                extra = ["the", c2, k1, p, "the", c1, k2]
                notes.append(f"'vice versa' read as '{' '.join(extra)}'")
                return w[:i] + extra + w[i + 2:]
    return w


def _noun_verbs(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'Box the apple and the pear.': put them into the box (a kind with one object)."""
    out = list(w)
    i = 0
    while i < len(out) - 1:
        x = out[i]
        starts = _clause_start(out, i) or out[i - 1] in ("then", "and")
        if starts and out[i + 1] in DETERMINERS and x not in VERBS:
            found = lex.by_kind((x,))
            if found and len(found[0]) == 1 and found[0][0] in lex.holders:
                end = _span_end(out, i + 1)
                notes.append(f"'{x}' as a verb: put … into the {x}")
                out = out[:i] + ["put"] + out[i + 1:end] + ["into", "the", x] + out[end:]
                i = end + 3
                continue
        i += 1
    return out


def _pack_alone(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'Pack the box, starting with …' — a clause that names only the holder to fill:
    everything goes into it."""
    out = list(w)
    for i in range(len(out) - 2):
        if out[i] in ("pack", "fill", "load") and _clause_start(out, i) and out[i + 1] == "the":
            k = i + 2
            while k < len(out) and out[k] not in PUNCT:
                k += 1
            head = out[k - 1] if k - 1 > i + 1 else ""
            found = lex.by_kind((_sing(head),)) if head else None
            if k - i <= 4 and found and all(o in lex.holders for o in found[0]) and \
                    (k == len(out) or out[k] in PUNCT):
                notes.append(f"'{' '.join(out[i:k])}' read as 'put everything into {' '.join(out[i + 1:k])}'")
                return out[:i] + ["put", "everything", "into"] + out[i + 1:k] + out[k:]
    return out


def _condition(w: list[str], notes: list[str]) -> list[str]:
    """'Put the blue cube in the blue bowl once the red cube is in the red bowl': the
    condition is a step of its own, first."""
    for i, x in enumerate(w):
        if x not in ("once", "when", "after") or i == 0:
            continue
        k = i + 1
        while k < len(w) and w[k] not in ("is", "are", "has", "have") and w[k] not in PUNCT:
            k += 1
        if k >= len(w) or w[k] not in ("is", "are") or k == i + 1:
            continue
        m = k + 1
        if m < len(w) and w[m] in ("already", "safely", "now"):
            m += 1
        if m >= len(w) or w[m] not in PREPS:
            continue
        end = _span_end(w, m)
        s0 = i
        while s0 > 0 and w[s0 - 1] not in ENDS:
            s0 -= 1
        main = w[s0:i]
        cond = ["put"] + w[i + 1:k] + w[m:end]
        if not main or main[0] not in VERBS:
            continue
        notes.append(f"'{' '.join(w[i:end])}' read as a step before '{' '.join(main)}'")
        return w[:s0] + cond + [",", "then"] + [x for x in main if x != ","] + w[end:]
    return w


_ENDS_WITH = {"starting": "first", "beginning": "first", "start": "first", "begin": "first",
              "finishing": "last", "ending": "last", "finish": "last", "end": "last"}


ORDINALS = ("second", "third", "fourth", "fifth", "sixth")


def _ordinals(w: list[str], notes: list[str]) -> list[str]:
    """'the banana first, the cup second, the apple third': each ranked clause a step."""
    out = list(w)
    k = 0
    while k < len(out):
        if out[k] in ORDINALS and (k + 1 == len(out) or out[k + 1] in PUNCT) and k > 0:
            s0 = k
            while s0 > 0 and out[s0 - 1] not in PUNCT:
                s0 -= 1
            if s0 > 0:
                notes.append(f"'{' '.join(out[s0:k + 1])}' read as 'then {' '.join(out[s0:k])}'")
                out = out[:s0] + ["then"] + out[s0:k] + out[k + 1:]
                k += 1
                continue
        k += 1
    return out


def _holder_subject(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'The box should hold the apple and the cup': put them into the box."""
    for i in range(len(w) - 3):
        if not _clause_start(w, i) or w[i] != "the":
            continue
        c = 1 if w[i + 1] in COLOURS else 0  # "the blue bowl gets the red cube"
        head = w[i + 1 + c]
        found = lex.by_kind((_sing(head),))
        if not found or not all(o in lex.holders for o in found[0]):
            continue
        k = i + 2 + c
        if k < len(w) and w[k] in ("should", "must", "will", "can", "has", "needs"):
            k += 1
            if k < len(w) and w[k] == "to":
                k += 1
        if k < len(w) and w[k] in ("hold", "holds", "contain", "contains", "get", "gets", "receive",
                                   "receives", "take", "takes"):
            end = _span_end(w, k + 1)
            notes.append(f"'{' '.join(w[i:end])}' read as 'put … into {' '.join(w[i:i + 2 + c])}'")
            return w[:i] + ["put"] + w[k + 1:end] + ["into"] + w[i:i + 2 + c] + w[end:]
    return w


def _order_words(w: list[str], notes: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    n = len(w)
    while i < n:
        x = w[i]
        # when you have done that / once you are done / after you've finished
        if x in ("once", "when", "after") and i + 1 < n and w[i + 1] == "you":
            k = i + 2
            while k < n and w[k] in ("have", "ve", "are", "re", "had"):
                k += 1
            if k < n and w[k] in ("done", "finished", "completed"):
                k += 1
                if k < n and w[k] in ("that", "this", "it", "so", "with"):
                    k += 1
                notes.append(f"'{' '.join(w[i:k])}' read as 'then'")
                out.append("then")
                i = k
                continue
        # once that's done / once that is done / when that is done / after that is done
        if x in ("once", "when", "after") and i + 1 < n and w[i + 1] in ("that", "this", "it"):
            k = i + 2
            if k < n and w[k] in ("is", "has", "been"):
                k += 1
            if k < n and w[k] == "been":
                k += 1
            if k < n and w[k] in ("done", "finished", "over", "complete", "there", "in"):
                notes.append(f"'{' '.join(w[i:k + 1])}' read as 'then'")
                out.append("then")
                i = k + 1
                continue
        mark = _ENDS_WITH.get(x) if i + 1 < n and w[i + 1] == "with" else None
        if mark:  # "starting with the banana": the banana first; "finishing with …": last
            end = _span_end_word(w, i + 2)
            notes.append(f"'{' '.join(w[i:end])}' read as '{' '.join(w[i + 2:end])} {mark}'")
            out += w[i + 2:end] + [mark]
            i = end
            continue
        out.append(x)
        i += 1
    return out


def _span_end_word(w: list[str], k: int) -> int:
    j = k
    while j < len(w) and w[j] not in PUNCT and w[j] not in ("and", "then"):
        j += 1
    return j
