"""Which place each thing goes to: each theme to the place named after it.

`_pair_places`: each theme goes to the next place named after it (the last one when none
follows); a thing said with no place and no verb before a new command ("Put the apple in
the cup, then the banana, then put the cup in the box") goes where the command before it
put things (gapping), not to the next command's place; "in the red bowl and the blue
bowl" is two places for one thing (asked).
"""

from __future__ import annotations

from osdag.llm.lexicon import SPATIAL, VERBS_MOVE, Lexicon as _Lexicon
from osdag.llm.reading import Reading


def _sorts(words) -> bool:
    return any(w in ("sort", "sorting", "sorted", "match") for w in words) or "by colour" in " ".join(words)


_STOPS = frozenset(",;.!?:")


def _new_command(words, r, before) -> bool:
    """Whether the theme `r` starts a command of its own after the theme `before`: a verb
    in its clause before it, or a new sentence with a place of its own after it."""
    from osdag.llm.revise import VERBS

    a = r.first
    while a > 0 and words[a - 1] not in _STOPS:
        a -= 1
    if a <= before.last:
        return False  # the same clause: "the apple and the banana in the box"
    if any(w in VERBS or w in ("carry", "slide", "bring", "set") for w in words[a:r.first]):
        return True
    e = r.last + 1
    while e < len(words) and words[e] not in _STOPS:
        e += 1
    return r.sentence > before.sentence and any(w in SPATIAL for w in words[r.last + 1:e])


def _pair_places(rd: Reading, words, lex: _Lexicon, marks) -> None:
    """Each theme to the next place named after it (the last one when none follows)."""
    pending: list[int] = []
    last_place = None
    for i, r in enumerate(rd.refs):
        prev = rd.refs[i - 1] if i else None
        after = words[r.last + 1] if r.last + 1 < len(words) else ""
        if r.role == "theme" and prev is not None and prev.role == "place" and not pending \
                and after not in SPATIAL | {"goes", "go", "gets", "is", "should", "must"} and r.objects and all(o in lex.holders for o in r.objects) \
                and all(w in ("and", "or", ",", "the", "a", "an") for w in words[prev.last + 1:r.first]) \
                and any(w in ("and", "or") for w in words[prev.last + 1:r.first]):
            r.role, r.also_place = "place", prev.also_place if prev.also_place is not None else i - 1
            continue  # "in the red bowl and the blue bowl": two places for one thing, asked
        if r.role == "place" and not pending and prev is not None and prev.role == "place" \
                and all(w in ("and", "or", ",", "the", "a", "an") or w in SPATIAL for w in words[prev.last + 1:r.first]) \
                and any(w in ("and", "or") for w in words[prev.last + 1:r.first]):
            r.also_place = prev.also_place if prev.also_place is not None else i - 1
            continue  # "in the blue bowl and in the green bowl": two places, asked
        if r.role == "theme" and pending and last_place is not None and _new_command(words, r, rd.refs[pending[-1]]):
            # "…in the cup, then the banana, then put the cup in the box": the banana into the cup
            gapped = [t for t in pending if rd.refs[t].first > rd.refs[last_place].last]
            for t in gapped:
                rd._place_of[t] = last_place
            pending = [t for t in pending if t not in gapped]
        if r.role == "theme" and last_place is not None and r.first > rd.refs[last_place].last and not pending \
                and (words[r.last + 1:r.last + 2] in (["too"], ["also"]) or words[r.last + 1:r.last + 3] == ["as", "well"]) \
                and (r.last + 2 >= len(words) or words[r.last + 2] in _STOPS or words[r.last + 1] == "as"):
            rd._place_of[i] = last_place  # "The banana goes on the plate, the red cube too, …"
            continue
        if r.role == "theme":
            pending.append(i)
        elif r.role == "place":
            for t in pending:
                if rd.refs[t].objects and any(x in ".;!?" for x in words[rd.refs[t].last + 1:r.first]) \
                        and any(x.role == "theme" and x.objects == rd.refs[t].objects for x in rd.refs[t + 1:]):
                    continue  # "Take the pear …; put the former in the bowl": said again, with its place
                rd._place_of[t] = i
            pending = []
            last_place = i
    for t in pending:
        # "…, then sort the others by colour": a theme after the last place, in words that
        # sort, goes by colour, not to that place
        after = rd.refs[last_place].last if last_place is not None else 0
        verb = next((words[k] for k in range(rd.refs[t].first - 1, -1, -1)
                     if words[k] in VERBS_MOVE or words[k] in ("grab", "pick", "lift", "hold")), "")
        if last_place is not None and not (rd.refs[t].first > after and _sorts(words[after + 1:])) \
                and not (rd.refs[t].first > after and verb in ("take", "grab", "pick", "lift", "hold")):
            # ("…, then take the banana": taken where? asked, not carried to the last place)
            rd._place_of[t] = last_place
    if _sorts(words):
        rd._implicit_place = "colour"


