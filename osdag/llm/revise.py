"""Corrections and retractions: the words after "no wait", "sorry", "actually" take back what came before.

"…, no wait, the yellow bowl", "the blue cube, sorry, the red cube", "no, in the orange
one", "Actually no, put the apple in instead", "Never mind, put it in …", "scratch
that", "I mean the green one": the words after the marker replace the last constituent
of their kind — a place when they start with a preposition or share the place's head, a
thing when they share the thing's head, a whole command when they start with a verb
("one" takes the replaced head, "it" the replaced thing). A correction that adds ("…
too") takes nothing back; one that leaves or negates a thing ("Actually, leave the
banana", "Oh, not the cup") takes that thing out of the last command.

Also the token classes the clause passes (`osdag.llm.parse`) share.
"""

from __future__ import annotations

from osdag.llm.lexicon import COLOURS, DETERMINERS, SPATIAL, VERBS_MOVE, Lexicon, _sing

PUNCT = frozenset(",;:.!?")
ENDS = frozenset(".;!?")
#: words that take a correction back: what follows replaces what came before
MARKERS = (("on", "second", "thought"), ("second", "thought"), ("change", "of", "plan"),
           ("i", "changed", "my", "mind"), ("no", "wait"), ("wait", "no"), ("oh", "no"), ("no", "sorry"),
           ("sorry",), ("i", "mean"), ("er",), ("erm",), ("um",), ("uh",), ("oh",),
           ("actually", "no"), ("actually",), ("or", "rather"), ("or", "no"), ("or", "actually"), ("rather",), ("make", "that"),
           ("oops",), ("whoops",), ("pardon",), ("apologies",), ("my", "apologies"), ("excuse", "me"),
           ("that", "is"), ("i", "e"), ("oh", "wait"), ("no",), ("wait",), ("correction",))
VERBS = VERBS_MOVE | {"close", "shut", "open", "leave", "keep", "stash", "stow", "drop", "toss", "throw",
                      "chuck", "pop", "stick", "transfer", "relocate", "return", "swap"}
PREPS = frozenset(SPATIAL - {"to"}) | {"inside"}
FILLERS = frozenset("instead too also as well please".split())
#: markers that take back what came before wherever they stand
#: a verb of taking back and what it takes back ("scratch that", "forget what I said",
#: "ignore that last part"): every pair is a marker
RETRACT_VERBS = ("scratch", "forget", "cancel", "strike", "ignore", "disregard", "undo", "erase")
RETRACT_WHAT = (("that",), ("it",), ("this",), ("what", "i", "said"), ("what", "i", "just", "said"),
                ("all", "that"), ("everything", "i", "said"), ("that", "last", "part"), ("the", "last", "part"),
                ("that", "last", "bit"), ("my", "last", "instruction"), ("the", "above"), ("all", "of", "that"))
ANYWHERE = tuple(sorted({(v,) + o for v in RETRACT_VERBS for o in RETRACT_WHAT} | {
    ("never", "mind"), ("no", "wait"), ("correction",), ("wait",), ("i", "meant"), ("i", "mean"),
    ("change", "that", "to"), ("change", "it", "to"), ("make", "that"), ("make", "it"), ("on", "second", "thought"),
    ("on", "second", "thoughts"), ("second", "thought"), ("change", "of", "plan"), ("hold", "on"), ("my", "mistake"), ("my", "bad"),
    ("on", "reflection")}, key=lambda m: -len(m)))
#: markers that take back the last command when nothing follows them ("Forget it.")
BARE = frozenset({(v,) + o for v in RETRACT_VERBS for o in RETRACT_WHAT if "part" not in o and "bit" not in o}
                 | {("never", "mind")})
#: markers that follow another with no comma: "wait, actually the blue bowl"
CHAINED = (("actually",), ("rather",), ("sorry",), ("no",), ("i", "mean"))
#: words after a marker that only introduce the correction ("sorry, I meant the blue bowl")
LEAD_INS = (("i", "want", "it"), ("i", "want", "them"), ("i", "would", "like", "it"), ("i", "d", "like", "it"),
            ("i", "meant"), ("i", "mean"), ("make", "it"), ("make", "that"), ("it", "should", "be"),
            ("it", "is"), ("use",), ("just",), ("simply",))


def _clause_start(w: list[str], i: int) -> bool:
    return i == 0 or w[i - 1] in PUNCT


def _marker_at(w: list[str], i: int) -> int:
    """The length of the correction marker at `i` (0: none)."""
    if w[i:i + 2] == ["i", "got"] and i and "wrong" in w[i + 2:i + 6]:
        return w.index("wrong", i) - i + 1  # "Ah, I got the colour wrong: the yellow bowl"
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
                    and nxt not in PUNCT | VERBS | DETERMINERS | PREPS | {"not", "just", "simply"} \
                    and not any(tuple(w[k:k + len(x)]) == x for x in LEAD_INS):  # "actually make it the apple"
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
            if objs and all(o in lex.containers for o in objs):
                return "place"  # "…, no, the box": a container is where things go
            if objs and all(o in lex.holders and o not in lex.movables for o in objs):
                return "place"
            return "thing"
    return "thing"


def _head(words: list[str]) -> str:
    return _sing(next((x for x in reversed(words) if x.isalpha() and x not in ("one", "ones")), ""))


def _contrast(w: list[str], new: list[str], end: int) -> tuple[list[str], int] | None:
    """'not X, (but) Y' after a marker, Y a noun phrase: Y (its "one" as X's head) and
    where it ends; None when the words are no such contrast."""
    if new[0] != "not" or len(new) < 2 or end >= len(w) or w[end] != ",":
        return None
    k = end + 1 + (w[end + 1:end + 2] == ["but"])
    stop = _span_end(w, k)
    alt = w[k:stop]
    if not alt or alt[0] not in DETERMINERS | COLOURS or any(x in VERBS for x in alt):
        return None
    if alt[-1] in ("one", "ones") and _head(new[1:]):
        alt = alt[:-1] + [_head(new[1:])]
    return alt, stop


_PART = ("part", "bit", "half", "one")


def _conjuncts(w: list[str], a: int, b: int) -> list[int]:
    """Where the commands of w[a:b] start: after ", then", "then", ";", or "and" before a verb
    or a thing ("put the banana on the plate and the cup in the box")."""
    starts = [a]
    for k in range(a + 1, b):
        if w[k] == "then" or (w[k] in (";", ",") and w[k + 1:k + 2] and (w[k + 1] in VERBS or (
                w[k + 1] in ("the", "a", "an") and any(x in PREPS for x in w[starts[-1]:k])))) or (
                w[k] == "and" and w[k + 1:k + 2] and (w[k + 1] in VERBS or w[k + 1] in ("the", "a", "an"))
                and any(x in PREPS for x in w[starts[-1]:k])):
            starts.append(k)
    return starts


def _parts(w: list[str], notes: list[str]) -> list[str]:
    """'Scratch the second part.' / 'Actually, only do the first part.': the last command of
    the sentence before taken back, or all but its first."""
    for i in range(1, len(w) - 3):
        last = w[i:i + 4] in ([v, "the", n, p] for v in RETRACT_VERBS for n in ("second", "last") for p in _PART)
        first = w[i:i + 5] in (["only", "do", "the", "first", p] for p in _PART) or \
            w[i:i + 5] in (["just", "do", "the", "first", p] for p in _PART)
        if not (last or first) or w[i - 1] not in PUNCT | {"actually", "no"}:
            continue
        s1 = i
        while s1 > 0 and w[s1 - 1] not in ENDS:
            s1 -= 1
        e0 = s1 - 1
        while e0 > 0 and w[e0 - 1] in PUNCT:
            e0 -= 1
        s0 = e0
        while s0 > 0 and w[s0 - 1] not in ENDS:
            s0 -= 1
        starts = _conjuncts(w, s0, e0)
        if len(starts) < 2 or (len(starts) > 2 and w[i + 2] == "second"):
            continue  # one command, or "the second part" of three: the residue asks
        keep = w[s0:starts[-1]] if last else w[s0:starts[1]]
        end = next((k for k in range(i, len(w)) if w[k] in ENDS), len(w))
        notes.append(f"'{' '.join(w[s1:end])}' keeps '{' '.join(keep)}'")
        return w[:s0] + keep + w[e0:s1] + w[end + 1:]
    return w


def _corrections(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    w = _parts(w, notes)
    i = 0
    while i < len(w):
        m = _marker_at(w, i)
        if not m and w[i] in VERBS and i > 0 and w[i - 1] in ENDS and "instead" in w[i:_span_end(w, i)]:
            m = 0  # "… . Put the banana in the box instead.": a command that replaces the last
        elif not m and w[i] == "not" and i > 0 and w[i - 1] == "," and w[i + 1:i + 2] and w[i + 1] in PREPS \
                and any(x in PREPS for x in w[max(0, i - 8):i - 1]) and _span_end(w, i) == len(w) - (w[-1] in PUNCT):
            notes.append(f"'{' '.join(w[i:_span_end(w, i)])}' says where not: dropped")
            w = w[:i - 1] + w[_span_end(w, i):]
            continue
        elif not m and w[i] == "not" and i > 0 and w[i - 1] == "," and _contrast(w, w[i:_span_end(w, i)],
                                                                               _span_end(w, i)) is not None:
            m = 0  # "Put the spoon in the box, not the box, the basket.": no marker, the same correction
        elif not m:
            i += 1
            continue
        k = i + m
        while True:  # "Wait, no: …": one marker after another
            while k < len(w) and (w[k] in (",", ":") or (w[k] in ("!", ".") and k == i + m)):  # "No! The green bowl."
                k += 1
            more = next((len(x) for x in MARKERS + ANYWHERE if tuple(w[k:k + len(x)]) == x
                         and k + len(x) < len(w) and (w[k + len(x)] in (",", ":") or (
                             x in CHAINED and w[k + len(x)] in DETERMINERS | PREPS))), 0)
            if not more:
                break
            k += more
        for lead in LEAD_INS:
            if tuple(w[k:k + len(lead)]) == lead:
                k += len(lead)
                break
        end = _span_end(w, k)
        new = [x for x in w[k:end] if x not in ("instead",)]
        if not new and k >= len(w) and tuple(w[i:i + m]) in BARE and i and w[i - 1] in PUNCT:
            # "Put the red cube in the red bowl. Scratch that.": nothing new, the last command
            # (what "Scratch that, put …" would replace) is taken back
            j = i
            while j > 0 and w[j - 1] in PUNCT:
                j -= 1
            s0 = j
            while s0 > 0 and not (w[s0 - 1] in ENDS or (w[s0 - 1] == "," and w[s0] in VERBS)):
                s0 -= 1
            if s0 < j:
                notes.append(f"'{' '.join(w[i:i + m])}' takes back '{' '.join(w[s0:j])}'")
                w = w[:s0]
                while w and w[-1] in PUNCT:
                    w = w[:-1]
                break
        if not new:
            i += 1
            continue
        alt = _contrast(w, new, end)
        if alt is not None:  # "No, not the red bowl, the blue one": the second replaces the first
            new, end = alt
        # what came before the marker: the clause or sentence it corrects
        j = i
        while j > 0 and w[j - 1] in PUNCT:
            j -= 1
        if j == 0:
            i += 1
            continue
        if new[0] in ("except", "excluding") and len(new) > 1:  # "Oh, except the yellow one": as "not"
            new = ["not"] + new[1:]
            if k < end and w[end:end + 3] in ([",", "leave", "that"], [",", "leave", "it"], [",", "leave", "those"]):
                end += 3  # "…, leave that": the same thing again
        if new[0] not in VERBS and (any(x in ("too", "also") for x in new) or "as well" in " ".join(new)):
            # "Oh, and the apple as well": more, not instead — the marker goes
            notes.append(f"'{' '.join(w[i:k])}' before an addition: nothing taken back")
            w = w[:i] + w[k:]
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
                if thing in (["it"], ["that"], ["them"], ["this"]) and old and old[0] in VERBS:
                    # "Never mind, leave it": the thing of the command taken back
                    thing = old[1:next((q for q in range(1, len(old)) if old[q] in PREPS or old[q] in PUNCT), len(old))]
                old2 = _without(old, thing)
                notes.append(f"'{' '.join(w[i:end])}' takes '{' '.join(thing)}' out of '{' '.join(old)}'")
                w = w[:s0] + old2 + w[j:i] + (new if new[0] != "not" else ["leave"] + new[1:]) + w[end:]
                i = s0 + len(old2) + (i - j) + len(new) + 1
                continue
            st = next((q for q in range(len(old)) if old[q] in ("leave", "keep") and "and" in old[:q]), None)
            if new[0] in ("close", "shut", "open") and st is not None:
                # "… and leave it open. Actually, close it": only how it is left is taken back
                kept = old[:max(q for q in range(st) if old[q] == "and")]
                notes.append(f"'{' '.join(w[i:end])}' replaces '{' '.join(old[len(kept):])}'")
                w = w[:s0] + kept + w[j:i] + new + w[end:]
                i = s0 + len(kept) + (i - j) + len(new)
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
        while pp >= 0 and w[pp] not in PREPS and w[pp] not in ENDS and not (
                w[pp] == "to" and w[pp + 1:pp + 2] and w[pp + 1] in DETERMINERS):  # "… to the red bowl"
            pp -= 1
        has_place = pp >= 0 and (w[pp] in PREPS or w[pp] == "to")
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
        else:  # the correction's own noun phrase decides, not a place said after it
            kind = _kind_of(lex, next((new[:q] for q in range(1, len(new)) if new[q] in PREPS), new))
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
    if not any(x in ("it", "them") for x in new) or not old:
        return new
    v = 1 if old[0] in VERBS else 0  # "Blue block on the red tray.": a command with no verb
    p = next((k for k in range(1, len(old)) if old[k] in PREPS), len(old))
    thing = [x for x in old[v:p] if x not in PUNCT]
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
