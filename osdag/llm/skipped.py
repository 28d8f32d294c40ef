"""Words the reader's passes skipped, caught before a plan is written.

The passes read what their rules cover and skip the rest; a skipped word that would
change the plan must not be dropped silently. Each net here turns one kind of skip into
a question that names the words said (`Question` with no options: 'none' plans without
that part): actions the plans cannot make (taking out, doing twice, handing to a person,
stacking, the table as a place, "the same" with nothing to copy), a word no lexicon
knows where a command starts ("… and juggle the cup"), a verb with nothing read after it
("swap the other two"), a count left out of an exception ("except one"), where things are
now ("already"), a sentence that only names a thing ("The cup."), a place nothing goes
into, order words with no order read, and places beside in / on ("next to the box").
"""

from __future__ import annotations

import re

from osdag.llm.lexicon import DETERMINERS, SPATIAL
from osdag.llm.reading import Question, Reading
from osdag.llm.refer import NEAR


def _verbatim(instruction: str, text: str) -> str:
    """The words `text` (lowered, tokenised) as the instruction writes them."""
    ws = [w for w in text.split() if w]
    if not ws:
        return text
    pat = r"\W+".join(re.escape(w) + ("(?:'s)?" if w.isalpha() else "") for w in ws)
    m = re.search(r"(?<![a-z0-9_])" + pat + r"(?![a-z0-9_])", instruction, re.I)
    return m.group(0) if m else text


#: verbs that take things out or repeat an action the words do not spell out
OUT_VERBS = frozenset("remove unpack unload empty".split())


def _unknown_verb(words, k: int, lex) -> bool:
    """'… and juggle the cup': a word the lexicon does not know where a command starts,
    before a thing, with no place after it (a verb with a place, "deposit the cube in
    the bowl", reads as a put)."""
    from osdag.llm.revise import VERBS

    w = words[k]
    if not w.isalpha() or lex.knows(w) or w in VERBS or k + 1 >= len(words) or words[k + 1] not in DETERMINERS:
        return False
    if k and words[k - 1] not in (",", ";", ".", "!", "?", "and", "then", "also", "please", "now"):
        return False
    end = k + 1  # to the next command: "the pear and the apple onto the plate" is one
    while end < len(words) and words[end] not in (",", ";", ".", "!", "?", "then") \
            and not (words[end] == "and" and end + 1 < len(words) and words[end + 1] in VERBS):
        end += 1
    return not any(x in SPATIAL or x in ("by", "with", "there", "where", "away") for x in words[k + 1:end])


#: words that make a sentence say something about its things (beside the verbs of moving)
_VERBISH = frozenset(":; stay stays remain remains too also take takes handle handles do does can could should "
                     "will would must get gets deal deals goes go belong belongs want wants need needs have has "
                     "let make is are next then first last finally afterwards after before well".split())


def _verbless(rd: Reading, words) -> None:
    """'Put the apple in the box. The cup.': a sentence after the first that names a thing
    and says nothing about it (no verb, no place, no colon) — also, or instead? asked."""
    from osdag.llm.revise import VERBS

    start = 0
    for end in [k for k, x in enumerate(words) if x in (".", "!", "?", ";")] + [len(words)]:
        part = words[start:end]
        if start and part and not any(x in VERBS or x in SPATIAL or x in _VERBISH for x in part) \
                and any(r.role == "theme" and start <= r.first < end for r in rd.refs):
            phrase = _verbatim(rd.instruction, " ".join(part))
            rd.questions.append(Question(f"if:{start}", "members", phrase, (), many=True, user="unknown",
                                         text=f"'{phrase}' says nothing to do with it: answer 'none' to plan "
                                              f"without it, or say it another way"))
            return
        start = end + 1


#: where things can be put beside in / on, which no plan here makes
RELATIONS = tuple(sorted(set(NEAR) - {("by",), ("nearest",), ("closest",)} | {
    ("under",), ("underneath",), ("below",), ("beneath",), ("behind",), ("in", "front", "of"), ("nearby",),
    ("left", "of"), ("right", "of"), ("to", "the", "left", "of"), ("to", "the", "right", "of"), ("above",),
    ("around",), ("between",), ("alongside",)}, key=lambda m: (-len(m), m)))


def _relation_place(rd: Reading, words, holders) -> None:
    """'Put the apple next to the box': a place no plan here makes (things go in or on a
    holder) — asked with the words said, never read as a move somewhere else."""
    from osdag.llm.questions import either

    for i, r in enumerate(rd.refs):
        if r.role != "theme" or (i in rd._place_of and any(x.role == "landmark" for x in rd.refs[i + 1:i + 2])):
            continue  # "the cube next to the blue bowl into …": a landmark, read
        k = r.last + 1
        while k < len(words) and words[k] in ("right", "just", "carefully", "gently", "directly", "exactly", "somewhere",
                                              "up", "down", "neatly"):
            k += 1  # "right next to", "carefully behind"
        rel = next((m for m in RELATIONS if tuple(words[k:k + len(m)]) == m), None)
        if rel is None or {x.lower() for x in rd.scene.robot_ids} & set(words[k + len(rel):k + len(rel) + 2]):
            continue  # "the cubes near arm_a": a robot's things, read
        end = k + len(rel)
        while end < len(words) and words[end] not in (",", ".", ";", "!", "?", "and", "then"):
            end += 1
        phrase = _verbatim(rd.instruction, " ".join(words[k:end]))
        rd.questions.append(Question(f"if:rel{i}", "members", phrase, (), many=True, user="missing",
                                     text=f"'{phrase}' is no place I can plan: things go into or onto "
                                          f"{either(list(holders))} (answer 'none', then say which when asked, "
                                          f"or say it another way)"))
        return


#: words that say an order; one in an instruction whose reading has none was not read
ORDER_CUES = frozenset("after before first last once until follows follow following followed earlier later "
                       "second third finally next then beforehand precede precedes preceding afterwards "
                       "lastly sequence order".split())


def _order_unread(rd: Reading, words) -> None:
    """'The banana goes in the box; the apple follows it.': order words, two things to
    move, and no order read — asked, never dropped."""
    said = [w for k, w in enumerate(words) if w in ORDER_CUES and not (w == "next" and words[k + 1:k + 2] == ["to"])]
    themes = [r for r in rd.refs if r.role == "theme"]
    if not said or rd._ref_pairs or len(themes) < 2 or any(r.role == "state" for r in rd.refs) \
            or any(q.key.startswith("if:") for q in rd.questions) \
            or any(r.first_mark or r.last_mark for r in rd.refs) or len({r.step for r in themes}) > 1:
        return
    if len({o for r in themes for o in (r.objects or r.candidates)}) < 2 and not any(r.plural for r in themes):
        return
    word = next((n.split("'")[1] for n in rd.rewrites if n.endswith(f"read as '{said[0]}'")), said[0])
    phrase = _verbatim(rd.instruction, word)  # the user's words ("later"), not the reading's ("then")
    rd.questions.append(Question("if:order", "members", phrase, (), many=True, user="unknown",
                                 text=f"I could not read the order '{phrase}' asks for: answer 'none' to plan "
                                      f"in any order, or say it another way"))


def _placeless(rd: Reading) -> None:
    """'… and the rest of them in the green bowl' where 'the rest of them' was not read: a
    place that nothing is put into means words were skipped — asked, never dropped."""
    used = set(rd._place_of.values()) | {r.also_place for r in rd.refs if r.also_place is not None}
    for i, r in enumerate(rd.refs):
        if r.role != "place" or i in used or rd._implicit_place or r.relation or r.also_place is not None:
            continue
        before = [x for x in rd.refs[:i] if x.role in ("theme", "pronoun")]
        if not before and rd._place_of:  # "into the box, put …": a place said first, paired later
            continue
        phrase = _verbatim(rd.instruction, r.text)
        rd.questions.append(Question(f"if:place{i}", "members", phrase, (), many=True, user="unknown",
                                     text=f"I cannot tell what goes into '{phrase}': answer 'none' to plan "
                                          f"without it, or say it another way"))
        return


#: who does the work ("robots only", "no humans", "without the worker")
_AGENT_WORDS = frozenset("robot robots person people human humans worker workers operator".split())
NUMBER_WORDS = frozenset("one two three four five six seven eight nine ten 1 2 3 4 5 6 7 8 9 10".split())
#: verbs that act on things: one with no phrase of the reader after it skipped its words
ACTING = frozenset("put place move drop sort pack swap trade switch exchange stack arrange rearrange "
                   "rotate shuffle".split())


def _to_a_person(words, k: int) -> bool:
    """'Bring me the apple', 'give the worker the cube': a person as the place."""
    return words[k] in ("bring", "give", "hand", "pass", "fetch") and k + 1 < len(words) and (
        words[k + 1] in ("me", "us", "him", "her") or (
            words[k + 1] == "the" and words[k + 2:k + 3] and words[k + 2] in ("person", "worker", "human", "operator")))


def _place_in_clause(words, k: int) -> bool:
    end = k + 1
    while end < len(words) and words[end] not in (",", ";", ".", "!", "?", "then"):
        end += 1
    return any(x in SPATIAL for x in words[k + 1:end])


def _clause(words, k: int) -> list[str]:
    a, b = k, k
    while a > 0 and words[a - 1] not in (",", ";", ".", "!", "?"):
        a -= 1
    while b < len(words) and words[b] not in (",", ";", ".", "!", "?"):
        b += 1
    return words[a:b]


def _nothing_to_act_on(words, k: int, rd: Reading) -> bool:
    """'… and swap the other two': a verb that acts on things, and no phrase the reader
    read after it in its command."""
    if words[k] not in ACTING or (k and words[k - 1] in ("to", "a", "the", "should", "may", "can", "must")):
        return False
    end = k + 1
    while end < len(words) and words[end] not in (",", ";", ".", "!", "?", "then", "and"):
        end += 1
    return end > k + 1 and not any(k < r.first < end or k < r.last < end for r in rd.refs) \
        and any(x.isalpha() for x in words[k + 1:end])


def _unplannable(rd: Reading, words, lex=None) -> None:
    """'take it out again', 'remove the apple', 'do the same for the others': nothing here
    plans taking things out, or repeats an action the words do not spell out."""
    for k, w in enumerate(words):
        what = None
        if w in OUT_VERBS or (w in ("take", "get", "pull", "lift") and "out" in words[k + 1:k + 5]):
            what = "taking things out"
        elif lex is not None and _unknown_verb(words, k, lex):
            what = f"'{w}', a word I do not know as an action,"
        elif _to_a_person(words, k):
            what, k = "handing things to a person", k + 1
        elif w in ("stack", "pile") and not _place_in_clause(words, k):
            what = "stacking things on each other"
        elif w == "away" and k and words[k - 1] in ("throw", "toss", "chuck", "put") and not _place_in_clause(words, k):
            what = "putting things away with no place said"
        elif w in ("table", "floor", "ground") and k > 1 and words[k - 1] == "the" \
                and words[k - 2] in SPATIAL and not (k > 2 and words[k - 3] in ("clear", "tidy")) \
                and sum(x in SPATIAL for x in _clause(words, k)) == 1:  # "everything on the table in …": where they are
            what, k = f"putting things on the {w} (no holder here)", k - 1
        elif (w in _AGENT_WORDS or (lex is not None and w in lex.robots)) and not rd.excluded and (
                words[k + 1:k + 2] == ["only"] or (k and words[k - 1] in ("only", "just", "no", "without", "except", "but"))):
            what, k = "leaving robots or people out (say who may carry what)", k - (k > 0 and words[k - 1].isalpha())
        elif w in ("twice", "thrice") or (w == "times" and k and words[k - 1] in NUMBER_WORDS):
            what = "doing a thing more than once"
        elif w in ("already", "currently") or (w == "still" and words[k + 1:k + 2] and words[k + 1] in ("in", "on", "there")):
            what = "checking where things are now"
        elif w in ("except", "but") and words[k + 1:k + 2] and words[k + 1] in NUMBER_WORDS:
            what = "leaving out a number of things without saying which"
        elif lex is not None and _nothing_to_act_on(words, k, rd):
            what = f"'{w}' with nothing I could read to {w}"
        elif w == "same" and k and words[k - 1] == "the" and words[k + 1:k + 2] and words[k + 1] in ("for", "with", "to", ".", ",") \
                or (w == "same" and words[k - 2:k] == ["do", "the"]):
            what = "repeating what 'the same' means"
        if what is None:
            continue
        end = k
        while end < len(words) and words[end] not in (",", ".", ";", "!", "?"):
            end += 1
        phrase = _verbatim(rd.instruction, " ".join(words[max(0, k - 1) if w == "same" else k:end]))
        rd.questions.append(Question(f"if:{k}", "members", phrase, (), many=True, user="unknown",
                                     text=f"I cannot plan {what} ('{phrase}'): answer 'none' to plan "
                                          f"without it, or say it another way"))
        return


#: words that start a restriction after a noun ("the cubes that …", "the cubes lying …")
RESTRICTS = frozenset("that which who whose closest nearest near lying sitting standing located placed "
                      "furthest farthest".split())


def _restriction_unread(rd: Reading, words) -> None:
    """'the cubes that are already sorted', 'the cubes lying by the window': a plural
    phrase whose restriction was not read — asked, never read as all of them."""
    for i, r in enumerate(rd.refs):
        k = r.last + 1
        if r.role != "theme" or not r.plural or k >= len(words) or words[k] not in RESTRICTS:
            continue
        if any(x.role == "landmark" and x.first > r.last for x in rd.refs[i + 1:i + 2]) \
                or {w.lower() for w in rd.scene.robot_ids} & set(words[k:k + 6]):
            continue  # "the cubes next to the blue bowl", "the cubes that arm_b can reach": read
        end = k
        while end < len(words) and words[end] not in (",", ";", ".", "!", "?") and not (
                words[end] in SPATIAL and end > k + 1 and words[end - 1] not in ("is", "are", "lying", "sitting")):
            end += 1
        phrase = _verbatim(rd.instruction, " ".join(words[r.first:end]))
        rd.questions.append(Question(f"if:restrict{i}", "members", phrase, (), many=True, user="unknown",
                                     text=f"I could not read which things '{phrase}' means: say which, or "
                                          f"answer 'none' to plan without it"))
        return
