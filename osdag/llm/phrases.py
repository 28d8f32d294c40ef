"""Words said other ways: fixed phrases the reader reads as the words it knows.

"all but" and "save for" are "except", "prior to" is "before", "in this sequence" is "in
that order", "once you've" is "after you have", "if you can" is nothing at all; "forget
the cup" at a clause's start takes the cup out; "do the same with the banana" repeats the
last command (`osdag.llm.parse` does the repeating). One table, read left to right, the
longest phrase at each word first.
"""

from __future__ import annotations

from osdag.llm.lexicon import COLOURS, DETERMINERS
from osdag.llm.revise import PUNCT

NEGATING = {("all", "but"): ["everything", "except"], ("everything", "but"): ["everything", "except"],
            ("anything", "but"): ["everything", "except"], ("save", "for"): ["except"],
            ("aside", "from"): ["except"], ("forget", "about"): ["except"],
            ("with", "the", "exception", "of"): ["except"], ("prior", "to"): ["before"],
            ("ahead", "of"): ["before"], ("followed", "by"): ["then"], ("after", "which"): ["then"],
            ("subsequently",): ["then"], ("lastly",): ["finally"], ("ajar",): ["open"],
            ("in", "this", "sequence"): ["in", "that", "order"], ("in", "that", "sequence"): ["in", "that", "order"],
            ("in", "sequence"): ["in", "that", "order"], ("in", "the", "order", "given"): ["in", "that", "order"],
            ("in", "the", "order", "listed"): ["in", "that", "order"], ("last", "of", "all"): ["last"],
            ("first", "of", "all"): ["first"], ("after", "all"): [], ("at", "the", "end"): ["last"],
            # other exception and order words for the same readings
            ("barring",): ["except"], ("excepting",): ["except"], ("leaving", "out"): ["except"],
            ("not", "including"): ["except"], ("omitting",): ["except"], ("exclusive", "of"): ["except"],
            ("initially",): ["first"], ("to", "begin", "with"): ["first"], ("to", "start", "with"): ["first"],
            ("at", "first"): ["first"], ("later",): ["then"], ("later", "on"): ["then"],
            ("once", "you", "have"): ["after", "you", "have"], ("once", "you", "ve"): ["after", "you", "have"],
            ("when", "you", "have"): ["after", "you", "have"], ("when", "you", "ve"): ["after", "you", "have"],
            ("as", "soon", "as", "you", "have"): ["after", "you", "have"],
            ("when", "you", "re", "done"): ["then"], ("when", "you", "are", "done"): ["then"],
            ("once", "you", "re", "done"): ["then"], ("once", "you", "are", "done"): ["then"],
            ("when", "you", "re", "finished"): ["then"], ("when", "you", "are", "finished"): ["then"],
            ("when", "done"): ["then"], ("once", "done"): ["then"], ("then", ",", "then"): ["then"],
            # politeness that conditions nothing
            ("if", "you", "can"): [], ("if", "you", "could"): [], ("if", "possible"): [],
            ("if", "you", "would"): [], ("if", "you", "please"): [], ("if", "you", "do", "not", "mind"): [],
            ("when", "you", "get", "a", "chance"): [], ("when", "you", "can"): [], ("whenever", "you", "can"): [],
            ("real", "quick"): [], ("for", "me"): [],
            ("before", "anything", "else"): ["first"], ("before", "everything", "else"): ["first"],
            ("first", "and", "foremost"): ["first"], ("above", "all"): ["first"],
            ("as", "soon", "as"): ["once"],
            ("instead", "of"): ["except"], ("rather", "than"): ["except"], ("in", "place", "of"): ["except"],
            ("neither",): ["not"], ("nor",): ["and", "not"],
            ("the", "rest", "of", "them"): ["the", "rest"], ("the", "rest", "of", "it"): ["the", "rest"],
            ("whatever", "is", "left"): ["everything", "else"], ("whatever", "remains"): ["everything", "else"],
            ("what", "is", "left"): ["everything", "else"], ("what", "remains"): ["everything", "else"],
            ("everything", "that", "is", "left"): ["everything", "else"], ("all", "that", "is", "left"): ["everything", "else"],
            ("all", "that", "remains"): ["everything", "else"], ("everything", "left"): ["everything", "else"],
            ("what", "left"): ["everything", "else"], ("whatever", "left"): ["everything", "else"],
            ("on", "top", "of"): ["onto"], ("hmm",): [], ("hm",): [], ("ah",): [],
            ("once", "it", "in"): ["then"], ("once", "it", "is", "in"): ["then"], ("when", "it", "in"): ["then"],
            ("when", "it", "is", "in"): ["then"], ("once", "they", "are", "in"): ["then"],
            ("when", "they", "are", "in"): ["then"],
            ("not", "before"): ["after"], ("not", "until"): ["after"], ("only", "after"): ["after"],
            # more of the same (round 3)
            ("afterward",): ["then"], ("thereafter",): ["then"], ("following", "that"): ["then"],
            ("following", "this"): ["then"], ("after", "this"): ["after", "that"], ("in", "the", "end"): ["finally"],
            ("eventually",): ["finally"], ("ultimately",): ["finally"], ("at", "the", "very", "end"): ["last"],
            ("to", "finish"): ["finally"], ("to", "begin"): ["first"], ("to", "start"): ["first"],
            ("everything", "bar"): ["everything", "except"], ("all", "bar"): ["everything", "except"],
            ("not", "counting"): ["except"], ("leaving", "aside"): ["except"], ("setting", "aside"): ["except"],
            ("minus",): ["except"], ("before", "this"): ["before", "that"],
            ("if", "you", "must"): [], ("if", "that", "s", "ok"): [], ("if", "that", "is", "ok"): [],
            ("if", "that", "s", "okay"): [], ("if", "that", "is", "okay"): [], ("if", "that", "s", "alright"): [],
            ("if", "that", "is", "alright"): [], ("if", "that", "works"): [], ("if", "you", "like"): [],
            **{("that", d, "be", g): [] for d in ("d", "would") for g in ("great", "lovely", "nice", "helpful", "perfect")},
            ("if", "that", "ok"): [], ("if", "that", "okay"): [], ("a", "home", "in"): ["in"],
            ("a", "home", "on"): ["onto"], ("in", "the", "opposite", "order"): ["in", "reverse", "order"],
            ("in", "the", "reverse", "order"): ["in", "reverse", "order"], ("in", "opposite", "order"): ["in", "reverse", "order"],
            ("beforehand",): ["before", "that"], ("follows", "it"): ["after", "it"], ("follows",): ["after"],
            ("can", "follow", "it"): ["after", "it"], ("comes", "after"): ["after"], ("comes", "before"): ["before"],
            ("precedes",): ["before"], ("should", "follow"): ["after"],
            ("only", "once"): ["once"], ("the", "moment"): ["once"], ("the", "instant"): ["once"], ("atop",): ["onto"], ("upon",): ["onto"]}


#: politeness dropped only where it ends a clause ("…, if you can." — not "if you can reach …")
POLITE = frozenset(k for k, v in NEGATING.items() if not v and k[0] in ("if", "when", "whenever", "for", "real", "that"))
#: phrases read only where a clause starts ("The moment the cup is in …")
AT_START = frozenset({("the", "moment"), ("the", "instant"), ("to", "finish"), ("to", "begin"), ("to", "start")})

_LONGEST_FIRST = sorted(NEGATING.items(), key=lambda kv: -len(kv[0]))


def _phrases(w: list[str], notes: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(w):
        for key, rep in _LONGEST_FIRST:
            if tuple(w[i:i + len(key)]) == key:
                if key in POLITE and i + len(key) < len(w) and w[i + len(key)] not in PUNCT:
                    continue  # "… if you can't reach the bowl": a condition, not politeness
                if key in AT_START and i and w[i - 1] not in PUNCT:
                    continue
                if key[0] == "all" and i + 2 < len(w) and w[i + 2] not in DETERMINERS and w[i + 2] not in COLOURS:
                    continue
                notes.append(f"'{' '.join(key)}' read as '{' '.join(rep)}'")
                if rep[:1] == ["everything"] and out and out[-1] == "put":
                    pass
                out += rep
                i += len(key)
                break
        else:
            if w[i] in ("forget", "skip", "omit") and w[i + 1:i + 2] and w[i + 1] in DETERMINERS and (
                    i == 0 or w[i - 1] in PUNCT | {"actually", "oh", "and", "just", "but"}):
                notes.append(f"'{w[i]}' read as 'leave'")  # "…. Actually, forget the cup.": taken out
                out.append("leave")
            elif w[i] == "but" and w[i + 1:i + 2] and (w[i + 1] in DETERMINERS | COLOURS) \
                    and _universal_in_clause(out):
                notes.append("'but' read as 'except'")  # "all the fruit but the pear", "every cube but the blue one"
                out.append("except")
            elif w[i] == "besides" and any(x in ("everything", "all", "every", "each", "anything") for x in out[-8:]):
                notes.append("'besides' read as 'except'")  # "everything … besides the cup"
                out.append("except")
            elif (w[i] in ("forget", "skip") and i + 1 < len(w) and w[i + 1] in DETERMINERS) or (
                    w[i:i + 2] == ["never", "mind"] and w[i + 2:i + 3] and w[i + 2] in ("the", "a", "an")):
                if w[i] == "never":
                    i += 1
                notes.append(f"'{w[i]}' read as 'except'")
                out.append("except")
            else:
                out.append(w[i])
            i += 1
    for step in (_for_last, _not_before, _final_then, _order_list, _fill_with, _of_colour, _which, _better,
                 _topic, _dont_but, _inverted, _must_not_move, _respectively, _nearest_holder, _there_is):
        out = step(out, notes)  # the constructions a table cannot say, in this order
    return out


def _universal_in_clause(out: list[str]) -> bool:
    """Whether the clause so far (since the last punctuation) has a universal quantifier:
    then 'but the X' takes X out of it ("put every cube but the blue one …"), where after a
    comma 'but' starts a clause of its own ("…, but the red one goes in the box")."""
    for x in reversed(out):
        if x in PUNCT:
            return False
        if x in ("all", "every", "each", "everything", "anything", "any"):
            return True
    return False


_BETTER = (("would", "be", "better"), ("would", "be", "best"), ("is", "better"), ("works", "better"),
           ("would", "work", "better"), ("is", "the", "one"))


def _better(w: list[str], notes: list[str]) -> list[str]:
    """'Hmm, the bottom one would be better.' → 'actually, the bottom one': a correction."""
    for j in range(1, len(w)):
        tail = next((t for t in _BETTER if tuple(w[j:j + len(t)]) == t), None)
        if tail is None or not (j + len(tail) == len(w) or w[j + len(tail)] in PUNCT):
            continue
        s0 = j
        while s0 > 0 and w[s0 - 1] not in ".!?;":
            s0 -= 1
        while s0 < j and w[s0] in PUNCT:
            s0 += 1
        if s0 == 0 or w[s0] not in DETERMINERS | COLOURS or any(x in PUNCT for x in w[s0:j]):
            continue
        notes.append(f"'{' '.join(w[s0:j + len(tail)])}' read as 'actually, {' '.join(w[s0:j])}'")
        return w[:s0] + ["actually", ","] + w[s0:j] + w[j + len(tail):]
    return w


def _topic(w: list[str], notes: list[str]) -> list[str]:
    """'The top drawer: put the apple in it.' → 'put the apple in the top drawer.'"""
    for c, x in enumerate(w):
        if x != ":" or c < 2:
            continue
        s0 = c
        while s0 > 0 and w[s0 - 1] not in ".!?;":
            s0 -= 1
        e = next((e for e in range(c + 1, len(w)) if w[e] in ".!?;"), len(w))
        it = next((k for k in range(c + 1, e) if w[k] == "it" and w[k - 1] in ("in", "into", "on", "onto", "inside")), None)
        if w[s0] not in DETERMINERS or any(y in PUNCT for y in w[s0:c]) or it is None:
            continue
        np = w[s0:c]
        notes.append(f"'{' '.join(np)} :' read as the 'it' after it")
        return w[:s0] + w[c + 1:it] + np + w[it + 1:]
    return w


def _dont_but(w: list[str], notes: list[str]) -> list[str]:
    """"Don't put the red cube in the blue bowl; put it in the green bowl." → "put the red
    cube in the green bowl": the second command says where instead."""
    for i in range(len(w) - 4):
        if w[i:i + 3] != ["do", "not", "put"] or (i and w[i - 1] not in PUNCT):
            continue
        c = next((c for c in range(i + 3, len(w)) if w[c] in PUNCT), None)
        if c is None or c + 3 >= len(w) or w[c + 1] not in ("put", "place", "move") or w[c + 2] != "it":
            continue
        p = next((p for p in range(i + 3, c) if w[p] in ("in", "into", "on", "onto", "inside")), None)
        if p is None:
            continue
        notes.append(f"'{' '.join(w[i:c + 3])}' read as 'put {' '.join(w[i + 3:p])}'")
        return w[:i] + ["put"] + w[i + 3:p] + w[c + 3:]
    return w


def _inverted(w: list[str], notes: list[str]) -> list[str]:
    """'Only once the cup is in the box should you put the apple in.' → '… box , put the apple
    in': the condition said first, the command after its inverted verb."""
    for i in range(1, len(w) - 1):
        if w[i] in ("should", "can", "do", "will", "may") and w[i + 1] == "you":
            s0 = i
            while s0 > 0 and w[s0 - 1] not in ".!?;":
                s0 -= 1
            first = w[s0 + (w[s0:s0 + 1] == ["only"])]
            if first in ("once", "after", "when", "until") and not any(x in PUNCT for x in w[s0:i]):
                notes.append(f"'{w[i]} you' after '{first} …' read as ','")
                return w[:i] + [","] + w[i + 2:]
    return w


def _items(np: list[str]) -> list[list[str]]:
    """'the apple, the pear and the cup' → three phrases; 'the red and blue cubes' → 'the red
    cube', 'the blue cube' (a colour list before one plural head)."""
    parts, cur = [], []
    for x in np:
        if x in (",", "and"):
            if cur:
                parts.append(cur)
            cur = []
        else:
            cur.append(x)
    if cur:
        parts.append(cur)
    if len(parts) > 1 and all(len(p) <= 2 and p[-1] in COLOURS for p in parts[:-1]) and len(parts[-1]) >= 2 \
            and parts[-1][-2] in COLOURS:  # "the red and blue cubes"
        head = parts[-1][-1][:-1] if parts[-1][-1].endswith("s") else parts[-1][-1]
        cols = [p[-1] for p in parts[:-1]] + [parts[-1][-2]]
        return [["the", c, head] for c in cols]
    return parts


def _respectively(w: list[str], notes: list[str]) -> list[str]:
    """'Put A and B in X and Y respectively' → 'put A in X , put B in Y' (as many of each;
    else "respectively" is left unread, and asked)."""
    for r in range(3, len(w)):
        if w[r] != "respectively":
            continue
        s0 = r
        while s0 > 0 and w[s0 - 1] not in ".;!?":
            s0 -= 1
        seg = list(w[s0:r])
        while seg and seg[-1] == ",":
            seg = seg[:-1]
        p = next((k for k in range(len(seg)) if seg[k] in ("in", "into", "on", "onto", "to")), None)
        if p is None or p < 2:
            continue
        if seg[0] in DETERMINERS | COLOURS:  # "The green and yellow blocks go on …": the subject first
            v = next((k for k in range(p) if seg[k] in ("go", "goes", "belong", "belongs", "should", "must", "get")), p)
            verb, things = "put", _items(seg[:v])
        else:
            verb, things = seg[0], _items(seg[1:p])
        places = _items(seg[p + 1:])
        if len(things) != len(places) or len(things) < 2:
            continue
        out = []
        for a, b in zip(things, places):
            out += ([","] if out else []) + [verb] + a + [seg[p]] + b
        notes.append(f"'{' '.join(w[s0:r + 1])}' read as '{' '.join(out)}'")
        return w[:s0] + out + w[r + 1:]
    return w


def _nearest_holder(w: list[str], notes: list[str]) -> list[str]:
    """'Put the green cube in the nearest bowl' → '… in the bowl nearest to it'."""
    for i in range(1, len(w) - 2):
        if w[i] == "the" and w[i - 1] in ("in", "into", "on", "onto") and w[i + 1] in ("nearest", "closest") \
                and w[i + 2].isalpha() and w[i + 3:i + 4] not in (["to"], ["of"]):
            notes.append(f"'the {w[i + 1]} {w[i + 2]}' read as 'the {w[i + 2]} nearest to it'")
            return w[:i] + ["the", w[i + 2], "nearest", "to", "it"] + w[i + 3:]
    return w


def _there_is(w: list[str], notes: list[str]) -> list[str]:
    """'There is a cube right beside the yellow bowl. Put that cube into the blue bowl.' →
    'Put the cube right beside the yellow bowl into the blue bowl.'"""
    for i in range(len(w) - 4):
        if w[i:i + 2] not in (["there", "is"], ["there", "s"]) or w[i + 2] not in ("a", "an", "one") \
                or (i and w[i - 1] not in ".!?;"):
            continue
        e = next((e for e in range(i + 3, len(w)) if w[e] in ".!?;"), None)
        if e is None:
            continue
        head, rest = w[i + 3], w[i + 4:e]
        k = next((k for k in range(e + 1, len(w) - 1) if w[k] in ("that", "this") and w[k + 1] == head), None)
        if k is None:
            continue
        notes.append(f"'{' '.join(w[i:e])}' names what '{w[k]} {head}' means")
        return w[:i] + w[e + 1:k] + ["the", head] + rest + w[k + 2:]
    return w


def _fill_with(w: list[str], notes: list[str]) -> list[str]:
    """'Fill the box with everything on the table' → 'put everything on the table in the box'."""
    for i, x in enumerate(w):
        if x != "fill" or not w[i + 1:i + 2] or w[i + 1] not in DETERMINERS:
            continue
        j = next((j for j in range(i + 2, min(i + 6, len(w))) if w[j] == "with" or w[j] in PUNCT), None)
        if j is None or w[j] != "with":
            continue
        e = j + 1
        while e < len(w) and w[e] not in PUNCT:
            e += 1
        notes.append(f"'{' '.join(w[i:e])}' read as 'put {' '.join(w[j + 1:e])} in {' '.join(w[i + 1:j])}'")
        return w[:i] + ["put"] + w[j + 1:e] + ["in"] + w[i + 1:j] + w[e:]
    return w


def _of_colour(w: list[str], notes: list[str]) -> list[str]:
    """'the bowl of green colour', 'cube of yellow colour' → 'the green bowl', 'yellow cube'."""
    for i in range(len(w) - 3):
        if w[i].isalpha() and w[i + 1] == "of" and w[i + 2] in COLOURS and w[i + 3] in ("colour", "color"):
            notes.append(f"'{' '.join(w[i:i + 4])}' read as '{w[i + 2]} {w[i]}'")
            return _of_colour(w[:i] + [w[i + 2], w[i]] + w[i + 4:], notes)
    return w


def _which(w: list[str], notes: list[str]) -> list[str]:
    """'The spoon goes into the cup, which then goes into the box' → '…, then the cup goes
    into the box': "which" after a comma is the thing said just before it."""
    for i in range(2, len(w) - 1):
        if w[i] != "which" or w[i - 1] != "," or w[i + 1] not in ("then", "goes", "go", "gets", "should", "must", "is"):
            continue
        a = i - 1
        while a > 0 and w[a - 1] not in PUNCT and w[a - 1] not in DETERMINERS:
            a -= 1
        if a == 0 or w[a - 1] not in DETERMINERS:
            continue
        np = w[a - 1:i - 1]
        rest = w[i + 1:]
        if rest[:1] == ["then"]:
            rest = rest[1:]
        notes.append(f"'which' read as 'then {' '.join(np)}'")
        return w[:i] + ["then"] + np + rest
    return w


_NOT_MOVED = (("not", "be", "moved"), ("not", "be", "touched"), ("not", "move"), ("not", "be", "taken"))


def _must_not_move(w: list[str], notes: list[str]) -> list[str]:
    """'…, but the banana must not be moved' → '…, but leave the banana': it stays."""
    for j in range(2, len(w)):
        tail = next((t for t in _NOT_MOVED if tuple(w[j:j + len(t)]) == t), None)
        if tail is None or w[j - 1] not in ("must", "should", "can", "may", "shall") or not (
                j + len(tail) == len(w) or w[j + len(tail)] in PUNCT):
            continue
        s0 = j - 1
        while s0 > 0 and w[s0 - 1] not in PUNCT and w[s0 - 1] not in ("but", "and"):
            s0 -= 1
        if w[s0] in DETERMINERS:
            notes.append(f"'{' '.join(w[s0:j + len(tail)])}' read as 'leave {' '.join(w[s0:j - 1])}'")
            return w[:s0] + ["leave"] + w[s0:j - 1] + w[j + len(tail):]
    return w


def _not_before(w: list[str], notes: list[str]) -> list[str]:
    """'X must not go in before Y is in' → 'X must go in after Y is in' (the order, not a negation)."""
    for i, x in enumerate(w):
        if x == "not" and i and w[i - 1] in ("must", "should", "can", "may", "do", "does", "shall", "will", "cannot"):
            j = next((j for j in range(i + 1, len(w)) if w[j] in PUNCT or w[j] in ("before", "until", "till")), None)
            if j is not None and w[j] not in PUNCT:
                notes.append(f"'not … {w[j]}' read as 'after'")
                return w[:i] + w[i + 1:j] + ["after"] + w[j + 1:]
    return w


def _final_then(w: list[str], notes: list[str]) -> list[str]:
    """'…, and the blue block on the blue tray after that.' → '…, and then the blue block …':
    "after that" ending a clause orders that clause after the one before."""
    for i in range(1, len(w) - 1):
        if w[i:i + 2] in (["after", "that"], ["after", "this"]) and (i + 2 == len(w) or w[i + 2] in PUNCT) \
                and w[i - 1] not in PUNCT:
            s0 = i
            while s0 > 0 and w[s0 - 1] not in PUNCT:
                s0 -= 1
            s0 += 1 if w[s0] == "and" else 0
            if s0 > 0:
                notes.append(f"'{' '.join(w[s0:i + 2])}' read as 'then {' '.join(w[s0:i])}'")
                return w[:s0] + ["then"] + w[s0:i] + w[i + 2:]
    return w


def _order_list(w: list[str], notes: list[str]) -> list[str]:
    """'Put each block on … in this order: green, yellow, blue, red' → 'Put the green block,
    the yellow block, the blue block and the red block on … in that order'."""
    for j in range(len(w) - 4):
        if w[j:j + 4] not in (["in", "that", "order", ":"], ["in", "this", "order", ":"], ["in", "the", "order", ":"]):
            continue
        e = j + 4
        while e < len(w) and (w[e] in COLOURS or w[e] in (",", "and", "then")):
            e += 1
        cols = [x for x in w[j + 4:e] if x in COLOURS]
        q = next((q for q in range(j) if w[q] in ("each", "every", "all") and w[q + 1].isalpha()), None)
        if len(cols) < 2 or q is None:
            continue
        h = q + 1 + (w[q + 1] == "the")
        noun = w[h][:-1] if w[h].endswith("s") and w[q] == "all" else w[h]
        listed = [x for c in cols for x in (",", "the", c, noun)][1:]
        listed[-4] = "and"  # two colours or more (fewer were skipped above)
        notes.append(f"'{' '.join(w[q:h + 1])} … {' '.join(w[j:e])}' read as '{' '.join(listed)} … in that order'")
        return w[:q] + listed + w[h + 1:j] + ["in", "that", "order"] + w[e:]
    return w


#: "leave / save / keep X for last", "… till the end": X is done last
_FOR_LAST = (("for", "last"), ("till", "last"), ("until", "last"), ("for", "the", "end"), ("till", "the", "end"),
             ("until", "the", "end"), ("to", "the", "end"), ("for", "the", "very", "end"), ("to", "last"))


def _for_last(w: list[str], notes: list[str]) -> list[str]:
    """'Leave the cup for last; put …' → 'the cup last; put …': an order, not an exception."""
    for i, x in enumerate(w):
        if x not in ("leave", "save", "keep") or (i and w[i - 1] not in PUNCT | {"and", "but", "please", "just"}):
            continue
        for j in range(i + 2, min(i + 7, len(w))):
            if w[j] in PUNCT:
                break
            tail = next((t for t in _FOR_LAST if tuple(w[j:j + len(t)]) == t), None)
            if tail and w[i + 1] in DETERMINERS | {"it", "them"}:
                notes.append(f"'{' '.join(w[i:j + len(tail)])}' read as '{' '.join(w[i + 1:j])} last'")
                return w[:i] + w[i + 1:j] + ["last"] + w[j + len(tail):]
    return w


#: words that repeat the last command for other things: "do the same with the banana"
SAME_AS_BEFORE = (("do", "the", "same", "with"), ("do", "the", "same", "for"), ("do", "the", "same", "to"),
                  ("the", "same", "goes", "for"), ("same", "goes", "for"), ("same", "for"), ("the", "same", "for"),
                  ("same", "with"), ("likewise", "with"), ("likewise", "for"), ("repeat", "that", "with"),
                  ("repeat", "that", "for"), ("repeat", "with"), ("repeat", "for"))


def _same_as_before(w: list[str], i: int) -> int:
    if i and w[i - 1] not in PUNCT | {"and", "then", "now", "please", "also"}:
        return 0
    return next((len(m) for m in SAME_AS_BEFORE if tuple(w[i:i + len(m)]) == m), 0)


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
        if out[k] in ORDINALS and k > 0 and out[k - 1] in PUNCT and k + 1 < len(out):
            notes.append(f"'{out[k]}' read as 'then'")  # "First X, second Y, third Z"
            out[k] = "then"
        k += 1
    return out
