"""What the words leave open: the questions of a reading, for the model or for the user.

A phrase with a head no kind of the scene has and no concrete kind either ("the fruit")
is for a model (word knowledge: is an apple a fruit?); a singular phrase several objects
fit ("the cube" among four), one that fits nothing here ("the purple cube", "the shelf"),
a count that does not say which ("two of the cubes"), sizes or sides the scene does not
record, a thing that cannot move, a thing both to move and to leave, two places for one
thing, or a person the scene lacks is for the user.
"""

from __future__ import annotations

from osdag.llm.lexicon import _CONCRETE, DETERMINERS, QUANTIFIERS, Lexicon as _Lexicon
from osdag.llm.reading import Question, Reading, Ref
from osdag.llm.skipped import (
    _order_unread, _placeless, _relation_place, _restriction_unread, _unplannable, _verbatim, _verbless,
)


NUMBERS = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
           "nine": 9, "ten": 10, "a couple": 2, "a pair": 2}


def _plural_of(kind: str) -> str:
    return kind + ("es" if kind.endswith(("s", "x", "ch", "sh")) else "s")


def _count_before(words, r: Ref) -> int | None:
    """N in "two of the cubes", "two cubes", "3 cubes"."""
    if words[r.first] == "both" and r.first < r.last:
        return 2  # "both cubes": two of them
    k = r.first - 1
    if k >= 1 and words[k] == "of":
        k -= 1
    if k < 0:
        return None
    w = words[k]
    if w.isdigit():
        return int(w)
    if w in NUMBERS and (w != "one" or words[k + 1:k + 2] == ["of"]):
        return NUMBERS[w]
    if k >= 1 and f"{words[k - 1]} {w}" in NUMBERS and words[k + 1:k + 2] == ["of"]:
        return NUMBERS[f"{words[k - 1]} {w}"]
    return None


#: amounts that say neither how many nor which ("some of the cubes")
VAGUE_AMOUNTS = frozenset("some most several few many couple half".split())
#: what a scene records to sort by: colours (kinds are the objects' own, not an order)
SORT_BY = ("colour", "color", "colours", "their", "its", "matching")
#: verbs of a request said as "if you could …" (no condition: the request itself)
_ASKED_TO = frozenset("put place move drop grab pick take bring carry stick pop set get".split())
#: conditions the planner cannot check ("unless it is full")
CONDITIONS = (("unless",), ("if",), ("provided",), ("in", "case"), ("as", "long", "as"), ("only", "if"))


def _vague_amount(words, r: Ref) -> str | None:
    """'some' in "some cubes", "some of the cubes", "a few of the cubes"."""
    if words[r.first] in VAGUE_AMOUNTS:  # "some cubes": the determiner is in the phrase
        return words[r.first]
    k = r.first - 1
    if k >= 1 and words[k] == "of":
        k -= 1
    if k >= 0 and words[k] in VAGUE_AMOUNTS:
        return " ".join(words[k - 1:k + 1]) if k >= 1 and words[k - 1] in ("a", "the") else words[k]
    return None


def _conditions(rd: Reading, words, policy_clauses=()) -> None:
    """'…, unless it is full': a condition nothing here can check; the user says."""
    for k in range(len(words)):
        for c in CONDITIONS:
            if tuple(words[k:k + len(c)]) == c and (k == 0 or words[k - 1] in (",", ";", ".") or words[k - 1].isalpha()):
                end = k
                while end < len(words) and words[end] not in (",", ".", ";", "!", "?"):
                    end += 1
                if any(w in ("hand", "handover", "handoff", "pass") for w in words[k:end]):
                    continue  # how to hand over: the compiler's business
                if c == ("if",) and words[k + 1:k + 2] == ["you"] and words[k + 2:k + 3] and words[k + 2] in (
                        "could", "would", "can", "will") and words[k + 3:k + 4] and words[k + 3] in _ASKED_TO:
                    continue  # "… if you could grab the apple and drop it in the box": the request itself
                if c == ("if",) and words[k + 1:k + 2] == ["you"] and (
                        words[max(0, k - 2):k] in (["appreciate", "it"], ["love", "it"], ["like", "it"])
                        or k and words[k - 1] in ("great", "good", "nice", "helpful")):
                    continue  # "I would appreciate it if you put …": the request itself, no condition
                clause = _verbatim(rd.instruction, " ".join(words[k:end]))
                key = f"if:{k}"
                if not any(q.key == key for q in rd.questions):
                    rd.questions.append(Question(key, "members", clause, (), many=True, user="unknown",
                                                 text=f"I cannot check '{clause}' here: answer 'none' to plan "
                                                      f"without it, or say it another way"))
                break


def _conflicting_places(rd: Reading) -> None:
    """'the red cube in the blue bowl and the red cube in the green bowl': which one?"""
    seen: dict[str, str] = {}
    for t, p in rd._place_of.items():
        place = rd.refs[p]
        if rd.refs[t].role != "theme" or len(place.objects) != 1 or place.relation:
            continue
        for o in rd.refs[t].objects:
            if o in seen and seen[o] != place.objects[0]:
                opts = (seen[o], place.objects[0])
                said = rd.refs[t].text if rd.refs[t].objects == (o,) else o  # the words, where they name it alone
                rd.questions.append(Question(f"conflict:{o}", "members", said, opts, many=False, user="ambiguous",
                                             text=f"{o} is to go into {opts[0]} and into {opts[1]}: which one?"))
                return
            seen.setdefault(o, place.objects[0])


def _questions(rd: Reading, lex: _Lexicon, words=()) -> None:
    """What the words leave open. A phrase with a head no kind of the scene has ("the
    fruit") is for a model (word knowledge); a singular phrase several objects fit ("the
    cube" among four), one that fits nothing here ("the purple cube", "the shelf"), or a
    count that does not say which ("two of the cubes") is for the user."""
    from osdag.llm.questions import either

    places_named = {o for r in rd.refs if r.role == "place" for o in r.objects}
    holders = tuple(o for o in lex.scene.object_ids if o in lex.holders)
    kept = {o for r in rd.refs if r.role == "negated" and r.how in ("id", "kind", "synonym", "context")
            for o in r.objects}
    _conditions(rd, words)
    _unplannable(rd, words, lex)
    _verbless(rd, words)
    _placeless(rd)
    _order_unread(rd, words)
    _restriction_unread(rd, words)
    _relation_place(rd, words, holders)
    _conflicting_places(rd)
    seen_state: dict[str, tuple[bool, str]] = {}
    for r in rd.refs:  # "Close the drawer and leave it open": which?
        for o in (r.objects if r.role == "state" else ()):
            left_so = any(x in ("leave", "keep", "stay", "stays", "remain") for x in words[max(0, r.first - 3):r.first + 4])
            if o in seen_state and seen_state[o][0] != r.state and left_so and not seen_state[o][0]:
                rd.questions.append(Question(f"if:state:{o}", "members", _verbatim(rd.instruction, seen_state[o][1]), (),
                                             many=True, user="ambiguous", text=f"{o} is to be left both open and closed: "
                                             f"which? (say it again with one)"))
            seen_state.setdefault(o, (bool(r.state), r.text))
    for k in range(len(words) - 1):  # "where the red cube was": a place the scene does not name
        if words[k] == "where" and words[k + 1] in ("the", "a", "an") and k and words[k - 1] not in ("leave", "keep"):
            end = k
            while end < len(words) and words[end] not in (",", ".", ";", "!", "?"):
                end += 1
            phrase = _verbatim(rd.instruction, " ".join(words[k:end]))
            rd.questions.append(Question(f"where:{k}:{end}", "members", phrase,
                                         tuple(o for o in lex.scene.object_ids if o in lex.holders), many=False,
                                         user="unknown", text=f"'{phrase}' is no place I can find: which of "
                                         f"{either([o for o in lex.scene.object_ids if o in lex.holders])}?"))
    for k in range(len(words) - 1):  # "sort the cubes by size": the scene records no sizes
        if words[k] == "by" and words[k + 1].isalpha() and words[k + 1] not in SORT_BY \
                and any(w in ("sort", "sorted", "sorting", "order", "arrange", "group") for w in words[:k]):
            phrase = _verbatim(rd.instruction, " ".join(words[k:k + 2]))
            rd.questions.append(Question(f"sortby:{words[k + 1]}", "members", phrase, (), many=True, user="unknown",
                                         text=f"the scene does not say the things' {words[k + 1]}: sort "
                                              f"'{phrase}' how? (the scene has colours)"))
    for i, r in enumerate(rd.refs):
        prev = rd.refs[i - 1] if i else None
        if prev is not None and prev.role == "place" and r.role == "theme" and words \
                and "or" in words[prev.last + 1:r.first] and "rather" not in words[prev.last + 1:r.first + 1]:
            # "… in the blue bowl or the green cube in …": one or the other, the user says which
            first = [t for t in range(i) if rd.refs[t].role == "theme" and rd._place_of.get(t) == i - 1]
            opts = tuple(dict.fromkeys([o for t in first for o in rd.refs[t].objects] + list(r.objects)))
            phrase = _verbatim(rd.instruction, " ".join(words[rd.refs[first[0]].first if first else prev.first:r.last + 1]))
            rd.questions.append(Question(f"either:{i}", "members", phrase, opts, many=True, user="ambiguous",
                                         text=f"'{phrase}': one or the other — which of {either(list(opts))} "
                                              f"should move?"))
        if r.role == "place" and r.how in ("id", "kind", "synonym") and r.objects \
                and not any(o in lex.holders for o in r.objects):  # "put the cup into the apple"
            phrase = _verbatim(rd.instruction, r.text)
            rd.questions.append(Question(f"ref:{i}", "members", phrase, holders, many=False, user="missing",
                                         text=f"'{phrase}' cannot hold things; the places are "
                                              f"{either(list(holders), 'and')}: which?"))
            r.objects = ()
            continue
        amount = _vague_amount(words, r) if words and r.role in ("theme", "negated") else None
        if amount and r.how == "everything":
            r.objects = tuple(o for o in lex.scene.object_ids if o in lex.movables and o not in lex.containers
                              and o not in places_named)
            r.how = "kind"
        if amount and (r.objects or r.candidates):
            pool = list(r.objects or r.candidates)
            k = r.first if words[r.first] in VAGUE_AMOUNTS else r.first - (2 if words[r.first - 1:r.first] == ["of"] else 1)
            k -= 1 if amount.startswith(("a ", "the ")) else 0
            phrase = _verbatim(rd.instruction, " ".join(words[k:r.last + 1]))
            rd.questions.append(Question(f"ref:{i}", "members", phrase, tuple(pool), many=True, user="count",
                                         text=f"'{phrase}': which of {either(pool, 'and')}?"))
            r.objects, r.candidates = (), tuple(pool)
            continue
        if r.also_place is not None:
            first = rd.refs[r.also_place]
            themes = [t for t, p in rd._place_of.items() if p == r.also_place]
            opts = tuple(dict.fromkeys(list(first.objects) + list(r.objects)))
            what = " and ".join(_verbatim(rd.instruction, rd.refs[t].text) for t in themes) or "it"
            rd.questions.append(Question(f"twoplaces:{r.also_place}", "members", _verbatim(rd.instruction, r.text),
                                         opts, many=False, user="ambiguous",
                                         text=f"'{what}' is to go into {either(list(opts), 'and')}: which one?"))
            continue
        if r.vague and r.role in ("theme", "negated", "place") and (r.objects or r.candidates) \
                and not (not r.plural and len(r.objects or r.candidates) == 1):  # "the little car": the only car
            pool = list(r.objects or r.candidates)
            phrase = _verbatim(rd.instruction, r.text)
            rd.questions.append(Question(f"ref:{i}", "members", phrase, tuple(pool), many=r.plural, user="unknown",
                                         text=f"the scene does not say which things are {' or '.join(r.vague)}: "
                                              f"'{phrase}' is which of {either(pool)}?"))
            r.objects, r.candidates = (), tuple(pool)
            continue
        if r.role == "theme" and r.how in ("id", "kind", "synonym") and r.objects \
                and not any(o in lex.movables for o in r.objects):
            movable = [o for o in lex.scene.object_ids if o in lex.movables]
            phrase = _verbatim(rd.instruction, r.text)
            rd.questions.append(Question(f"ref:{i}", "members", phrase, tuple(movable), many=r.plural,
                                         user="missing",
                                         text=f"'{phrase}' cannot be moved (it stays where it is); the things that "
                                              f"move are {either(movable, 'and')}: which did you mean?"))
            continue
        if r.role == "theme" and r.how in ("id", "kind", "synonym", "context") and r.objects \
                and set(r.objects) <= kept:  # "put the banana in … and leave the banana where it is"
            phrase = _verbatim(rd.instruction, r.text)
            rd.questions.append(Question(f"contra:{i}", "members", phrase, r.objects, many=True, user="ambiguous",
                                         text=f"'{phrase}' is both to move and to leave where it is: move "
                                              f"{either(list(r.objects), 'and')}, or none of these?"))
        if len(r.by) != 1 and r.by_words:
            phrase = _verbatim(rd.instruction, r.by_words)
            text = (f"'{phrase}' could be {either(list(r.by))}: which?" if r.by else
                    f"there is no one here that '{phrase}' can mean; the robots are "
                    f"{either(list(lex.scene.robot_ids), 'and')}: which?")
            rd.questions.append(Question(f"by:{i}", "members", phrase, tuple(r.by or lex.scene.robot_ids),
                                         many=False, user="ambiguous" if r.by else "missing", text=text))
        if r.role not in ("theme", "negated", "place"):
            continue
        phrase = _verbatim(rd.instruction, r.text)
        n = _count_before(words, r) if words else None
        pool = list(r.objects or r.candidates)
        if n is not None and not pool and r.how in ("rest", "everything") and r.role == "theme":
            named = {o for x in rd.refs if x is not r and x.how != "everything" for o in x.objects}
            pool = [o for o in lex.scene.object_ids if o in lex.movables and o not in lex.containers
                    and o not in places_named and o not in named]  # "two of the others": of which?
            if len(pool) == n:
                pool = []  # all of them: read as said
        if n is not None and r.how in ("kind", "synonym", "context", "rest", "everything", "category") \
                and r.plural and len(pool) != n and (pool or r.how not in ("rest", "everything")):
            k = r.first - (2 if words[r.first - 1:r.first] == ["of"] else 1)
            phrase = _verbatim(rd.instruction, " ".join(words[k:r.last + 1]))
            things = _plural_of(r.head) if r.how in ("kind", "synonym") else "things"
            if r.how in ("rest", "everything"):
                r.how = "kind"  # the answer names them (an "everything" phrase would ignore it)
            if len(pool) > n:
                rd.questions.append(Question(f"ref:{i}", "members", phrase, tuple(pool), many=True, user="count",
                                             text=f"'{phrase}': which {words[k]} of {either(pool, 'and')}?"))
            else:
                rd.questions.append(Question(f"ref:{i}", "members", phrase, tuple(pool), many=True, user="missing",
                                             text=f"there are only {len(pool)} {things} here ({either(pool, 'and')}), "
                                                  f"not {n}: which?"))
            r.objects = ()
            continue
        if r.how == "open-mod":  # known head, unknown words before it: the user says which
            same = (lex.by_kind((r.head,)) or ([], ""))[0]
            rd.questions.append(Question(f"ref:{i}", "members", phrase, tuple(same), many=r.plural, user="unknown",
                                         text=f"'{phrase}': which of {either(same)}?"))
            continue
        if r.how == "open":
            if r.role == "place":
                r.candidates = holders
                rd.questions.append(Question(f"ref:{i}", "members", phrase, holders, many=False, user="missing",
                                             text=f"there is no {r.head} here; the places are {either(list(holders), 'and')}: which?"))
            elif r.head in _CONCRETE:  # a kind of thing, not a category: the scene has none
                cands = tuple(o for o in lex.scene.object_ids if o in lex.movables and o not in places_named)
                rd.questions.append(Question(f"ref:{i}", "members", phrase, cands, many=r.plural, user="missing",
                                             text=f"there is no {r.head} here (the things are "
                                                  f"{either(list(cands), 'and')}): which did you mean?"))
            else:
                cands = tuple(o for o in lex.scene.object_ids if o in lex.movables and o not in places_named)
                r.candidates = cands
                rd.questions.append(Question(f"ref:{i}", "members", r.head, cands, many=True,
                                             text=f"which objects are '{phrase}': {either(list(cands))}, or none of these?"))
        elif not r.objects and len(r.candidates) > 1 and r.relation is None:
            rd.questions.append(Question(f"ref:{i}", "members", phrase, r.candidates, many=False, user="ambiguous",
                                         text=f"'{phrase}' could be {either(list(r.candidates))}: which?"))
        elif not r.objects and not r.candidates and r.relation is None and r.how in ("kind", "synonym", "context"):
            same = (lex.by_kind(tuple(r.head.split())) or ([], ""))[0] if r.head and r.head not in ("one", "ones") else []
            if not same:
                same = list(holders) if r.role == "place" else [o for o in lex.scene.object_ids if o in lex.movables]
            what = " ".join(w for w in r.text.split() if w not in DETERMINERS and w not in QUANTIFIERS)
            kinds = _plural_of(r.head) if r.head and r.head not in ("one", "ones") else "things"
            rd.questions.append(Question(f"ref:{i}", "members", phrase, tuple(same), many=r.plural, user="missing",
                                         text=f"there is no {what} here (the {kinds} are {either(same, 'and')}): which did you mean?"))
