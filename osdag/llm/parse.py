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
  "starting with X" as "X first", "finishing/ending with Y" as "Y last" (the phrase
  table is `osdag.llm.phrases`);
* **repeats and references to what was said** — "do the same with the banana" (the last
  command again), "in the same bowl" (the place said last), "the things with the same
  colour as the apple" (its colour); a condition said first ("Once the banana is on the
  plate, put the apple on it") is a step of its own, first.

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

from osdag.llm.lexicon import COLOURS, DETERMINERS, Lexicon, _sing
from osdag.llm.statewords import _by_state, _states  # noqa: F401
from osdag.llm.phrases import ORDINALS, _ordinals, _phrases, _same_as_before  # noqa: F401
from osdag.llm.revise import (
    ENDS, FILLERS, PREPS, PUNCT, VERBS, _clause_start, _corrections, _span_end,
)

__all__ = ["restructure"]

def restructure(words: list[str], lex: Lexicon) -> tuple[list[str], list[str]]:
    """The words in plain order (see the module's docstring), and a note per change."""
    w = list(words)
    notes: list[str] = []
    w = _phrases(w, notes)
    w = _corrections(w, lex, notes)
    w = _relative(w, lex, notes)
    w = _by_state(w, lex, notes)
    w = _their_holder(w, lex, notes)
    w = _same_colour_as(w, lex, notes)
    w = _former_latter(w, lex, notes)
    w = _states(w, lex, notes)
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


def _former_latter(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'the apple and the banana …, the latter first': the second of the last two things
    named (not places); the former, the first."""
    out = list(w)
    for i in range(1, len(out)):
        if out[i] not in ("former", "latter") or out[i - 1] != "the":
            continue
        things = []  # (start, end) of noun phrases that are no place, before i
        for j in range(i - 1):
            x = out[j]
            if (lex.by_kind((_sing(x),)) or x in lex.ids) and not (j + 1 < len(out) and lex.by_kind((_sing(out[j + 1]),))):
                a = j
                while a > 0 and (out[a - 1] in DETERMINERS or out[a - 1] in COLOURS):
                    a -= 1
                if not (a > 0 and out[a - 1] in PREPS):
                    things.append((a, j + 1))
        if len(things) < 2:
            continue
        pair = {"former": out[things[-2][0]:things[-2][1]], "latter": out[things[-1][0]:things[-1][1]]}
        for k in range(len(out) - 1, i - 1, -1):  # both, named by the things before the first of them
            if out[k] in pair and out[k - 1] == "the":
                notes.append(f"'the {out[k]}' read as '{' '.join(pair[out[k]])}'")
                out = out[:k - 1] + pair[out[k]] + out[k + 1:]
        return out
    return out


def _same_colour_as(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'all objects with the same colour as the red bowl into it' → 'all red objects into
    the red bowl': the colour of the thing named (said, or the one thing of that kind)."""
    for k in range(2, len(w) - 3):
        if w[k:k + 3] != ["same", "colour", "as"] or w[k - 1] != "the":
            continue
        if w[k - 2] in ("with", "of", "in", "having"):
            head = k - 3
        elif k >= 4 and w[k - 3] in ("that", "which") and w[k - 2] in ("has", "have", "is", "are"):
            head = k - 4  # "the bowl that has the same colour as the green cube"
        else:
            continue
        e = k + 3
        while e < len(w) and w[e] not in PUNCT and w[e] not in PREPS and w[e] not in VERBS and w[e] != "and":
            e += 1
        np = w[k + 3:e]
        said = [x for x in np if x in COLOURS]
        found = lex.by_kind((_sing(np[-1]),)) if np else None
        objs = found[0] if found else [lex.ids[x] for x in np if x in lex.ids]
        if said:
            objs = [o for o in objs if lex.colour[o] in said]
        else:
            said = [lex.colour[objs[0]]] if len(objs) == 1 and lex.colour[objs[0]] else []
        if head < 0 or len(set(said)) != 1:
            continue
        rest = list(w[e:])
        for j in range(len(rest) - 1):
            if rest[j] in PREPS and rest[j + 1] in ("it", "that"):  # "… into it": the thing named
                rest = rest[:j + 1] + np + rest[j + 2:]
                break
        if len(objs) == 1 and objs[0] in lex.movables and objs[0] not in lex.containers:
            rest = ["except"] + np + rest  # the things like the banana, not the banana itself
        notes.append(f"'{' '.join(w[head:e])}' read as '{said[0]} {w[head]}'")
        return w[:head] + [said[0], w[head]] + rest
    return w


def _relative(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'the cube that is green' → 'the green cube'."""
    out = list(w)
    i = 0
    while i < len(out) - 2:
        head = out[i]
        if lex.by_kind((_sing(head),)) and (out[i + 1] in ("that", "which", "who", "whose", "of", "coloured")):
            k = i + 2
            if out[i + 1] == "whose" and out[k:k + 2] in (["colour", "is"], ["colours", "are"]):
                k += 2  # "the cube whose colour is green"
            elif out[i + 1] == "of" and out[k:k + 1] == ["colour"]:
                k += 1  # "the cube of colour green"
            elif out[i + 1] in ("whose", "of"):
                i += 1
                continue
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


def _their_holder(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'the blue cube's bowl' (tokens 'blue cube bowl'), 'the bowl of the blue cube' → 'the
    blue bowl': the holder of that thing's colour, when the scene has one."""
    out = list(w)
    for i in range(len(out) - 2):
        c, a, b = out[i], _sing(out[i + 1]), _sing(out[i + 2])
        if c in COLOURS and (lex.by_kind((a,)) or ([], ""))[0] and (lex.by_kind((b,)) or ([], ""))[0]:
            things, holders = lex.by_kind((a,))[0], lex.by_kind((b,))[0]
            if all(o in lex.movables for o in things) and all(o in lex.holders for o in holders) \
                    and any(lex.colour[h] == c for h in holders) and a != b:
                notes.append(f"'{' '.join(out[i:i + 3])}' read as '{c} {out[i + 2]}'")
                return out[:i] + [c, out[i + 2]] + out[i + 3:]
    for i in range(len(out) - 4):
        b = _sing(out[i])
        if out[i + 1:i + 3] == ["of", "the"] and out[i + 3] in COLOURS and i + 4 < len(out):
            found, things = lex.by_kind((b,)), lex.by_kind((_sing(out[i + 4]),))
            if found and things and all(o in lex.holders for o in found[0]) \
                    and all(o in lex.movables for o in things[0]) and any(lex.colour[h] == out[i + 3] for h in found[0]):
                notes.append(f"'{' '.join(out[i:i + 5])}' read as '{out[i + 3]} {out[i]}'")
                return out[:i] + [out[i + 3], out[i]] + out[i + 5:]
    return out


#: words that end a place phrase: "… goes in after the apple" names no place after "in"
_AFTER_PLACE = frozenset("and then but after before once until first last next".split())


def _ellipsis(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'put the apple in too': the last place named."""
    out: list[str] = []
    last_place: list[str] | None = None
    i = 0
    last_verb, verb_at, theme_colours = "", 0, set()
    while i < len(w):
        x = w[i]
        same = _same_as_before(w, i)
        # "the red cube in the red bowl, then the same for the others": the same bowl or
        # each its own colour's? asked (left to the questions)
        if same and last_place and last_verb not in ("open", "close", "shut", "leave", "keep") \
                and not (set(last_place) & COLOURS & theme_colours):
            j = i + same
            while j < len(w) and w[j] not in PUNCT and w[j] != "then" and not (w[j] == "and" and w[j + 1:j + 2]
                                                                              and w[j + 1] in VERBS):
                j += 1
            if j > i + same:  # "do the same with the banana": the last command, for the banana
                notes.append(f"'{' '.join(w[i:j])}' read as 'put {' '.join(w[i + same:j] + last_place)}'")
                out += ["put"] + w[i + same:j] + last_place
                i = j
                continue
        if x in VERBS:
            last_verb, verb_at = x, len(out)
        if x in ("open", "opened") and i + 2 < len(w) and w[i + 1] in ("the", "a"):
            j = i + 2
            while j < len(w) and w[j] not in PUNCT and w[j] not in ("and", "then"):
                j += 1
            last_place = ["into"] + w[i + 1:j]  # "open the drawer, put the cup in"
        if x in PREPS and last_place and w[i + 1:i + 3] == ["the", "same"] and i + 3 < len(w) \
                and w[i + 3] not in ("colour", "way", "time") and (i + 4 >= len(w) or w[i + 4] not in ("as", "colour")):
            # "…, and the green cube in the same bowl": the place said last
            notes.append(f"'{' '.join(w[i:i + 4])}' read as '{' '.join(last_place)}'")
            out += last_place
            i += 4
            continue
        if x in PREPS:
            j = i + 1
            while j < len(w) and w[j] not in PUNCT and w[j] not in PREPS and w[j] not in _AFTER_PLACE \
                    and w[j] not in FILLERS:
                j += 1
            if j == i + 1 and last_place and (j == len(w) or w[j] in PUNCT or w[j] in FILLERS or w[j] in _AFTER_PLACE):
                notes.append(f"'{x}' with nothing after it: '{' '.join(last_place)}'")
                out += last_place
                i += 1
                while i < len(w) and w[i] in FILLERS:
                    i += 1
                continue
            if j > i + 1:
                last_place, theme_colours = w[i:j], set(out[verb_at:]) & COLOURS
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
        if not left or not right or len(left) > 4 or len(right) > 4 or any(x in VERBS for x in left + right) \
                or right[0] in ("all", "both", "everything", "each"):  # "…, then the banana: all into the box"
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
        if starts and (out[i + 1] in DETERMINERS or out[i + 1] in ("everything", "it", "them")) and x not in VERBS:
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
            listed = out[k:k + 1] == [","] and out[k + 1:k + 2] in (["then"], ["and"]) and any(
                x in PREPS for x in out[k:next((q for q in range(k + 1, len(out)) if out[q] in ENDS), len(out))])
            if k - i <= 4 and found and all(o in lex.holders for o in found[0]) and not listed and \
                    (k == len(out) or out[k] in PUNCT):  # "load the cup, then the apple into the box": a list
                notes.append(f"'{' '.join(out[i:k])}' read as 'put everything into {' '.join(out[i + 1:k])}'")
                return out[:i] + ["put", "everything", "into"] + out[i + 1:k] + out[k:]
    return out


def _condition(w: list[str], notes: list[str]) -> list[str]:
    """'Put the blue cube in the blue bowl once the red cube is in the red bowl': the
    condition is a step of its own, first."""
    for i, x in enumerate(w):
        if x not in ("once", "when", "after"):
            continue
        if i == 0 or w[i - 1] in ENDS:  # "Once the banana is on the plate, put the apple on it."
            fronted = _fronted_condition(w, i)
            if fronted is not None:
                notes.append(f"'{' '.join(w[i:i + 6])}…' read as a step first")
                return fronted
            continue
        km = _is_in(w, i)
        if km is None:
            continue
        k, m = km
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


def _is_in(w: list[str], i: int) -> tuple[int, int] | None:
    """After 'once' at `i`: 'A is (already) in B' — the positions of 'is' and of 'in'."""
    k = i + 1
    while k < len(w) and w[k] not in ("is", "are", "has", "have") and w[k] not in PUNCT:
        k += 1
    m = k + 1
    if m < len(w) and w[m] in ("already", "safely", "now"):
        m += 1
    if k >= len(w) or w[k] not in ("is", "are") or k == i + 1 or m >= len(w) or w[m] not in PREPS:
        return None
    return k, m


def _fronted_condition(w: list[str], i: int) -> list[str] | None:
    """'once A is in B, put C …' → 'put A in B, then put C …' (None: not that shape)."""
    km = _is_in(w, i)
    if km is None:
        return None
    k, m = km
    comma = _span_end(w, m)
    if comma >= len(w) or w[comma] != "," or comma + 1 >= len(w) or w[comma + 1] not in VERBS:
        return None
    return w[:i] + ["put"] + w[i + 1:k] + w[m:comma] + [",", "then"] + w[comma + 1:]


_ENDS_WITH = {"starting": "first", "beginning": "first", "start": "first", "begin": "first",
              "finishing": "last", "ending": "last", "finish": "last", "end": "last"}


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
