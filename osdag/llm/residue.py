"""What the reading did not use: every content word is read by some pass, or asked.

The passes read the constructions they know and skip the rest. Skipping a word that
says nothing ("carefully", "please", "for me") is right; skipping one that restricts,
relates, counts or conditions ("the cubes *that arm_b cannot reach*", "the cube *on the
left side*", "*only after lunch*") writes a plan the words did not ask for. So after
reading, each word of the (restructured) instruction is accounted for:

* **used** — inside a noun phrase the reader resolved (`Ref.first`…`Ref.last`), or in
  the words a pass took for that phrase (`Ref.used`: a robot's reach, a landmark's
  relation), or an order word the reader marked;
* **grammar** — a closed-class word whose job the passes do wherever it stands
  (determiners, conjunctions, prepositions of place, auxiliaries, pronouns, the verbs of
  moving and of state, negators, order and correction words, politeness), or a manner
  word (an adverb in -ly other than "only"), which changes no plan.

Any other word left over is a *residue*: its run of words (with the grammar words around
it, to the clause's edge) becomes a question naming them ('none' plans without them),
unless a question already names those words. One check over the whole parse, in place
of a net per construction.

>>> from osdag.model import Scene, SceneObject
>>> objs = [("red_cube", "cube", "red"), ("blue_cube", "cube", "blue"), ("red_bowl", "bowl", "red")]
>>> s = Scene("s", (), tuple(SceneObject(i, k, (0.0, 0.0, 0.0), c) for i, k, c in objs), {})
>>> from osdag.llm.instruction import read
>>> [q.phrase for q in read("Put the cubes on the left side in the red bowl.", s).questions]
['on the left side']
>>> read("Carefully put the red cube in the red bowl, thanks.", s).questions
[]
"""

from __future__ import annotations

from osdag.llm.lexicon import DETERMINERS, NEGATORS, ORDER_WORDS, QUANTIFIERS, SPATIAL, VERBS_MOVE
from osdag.llm.reading import Question, Reading

#: words whose job the passes do wherever they stand (or that say nothing to plan)
GRAMMAR = frozenset(
    "and or nor of to is are be been being was were am it them they their its it's you i we me us my our "
    "your he she him her his this that these those there here where what which who whom whose lot bunch much very "
    "please thanks thank cheers kindly ok okay so now just also too as well then yes hey hi hello "
    "can could would will should must shall may might need needs want wants wanted like let lets "
    "have has had having do does did doing done make makes made sure get gets got go goes going gone "
    "end ends up into onto out away back over for with by from at if when once "
    "hmm hm um umm uh er erm ah oh oops alright "
    "no not never nothing else except excepting excluding apart other than but without besides barring "
    "save leaving omitting touch touching alone untouched stays stay stayed remain remains remaining "
    "same colour color colours colors coloured colored matching match matches matched own respective "
    "each every all both either any some none others rest remainder whatever "
    "sorry wait actually mean meant rather instead correction scratch forget mind oh well "
    "first last next finally afterwards after before later earlier order sequence lastly "
    "robot robots arm arms person human worker operator someone somebody "
    "thing things item items object objects stuff everything anything "
    "hand hands pass give handover handoff over "
    "open opened close closed shut leave left keep kept "
    "ajar where it whichever shares share shared lying sitting standing located yourself yourselves though wrong see notice spot only how again round around down ahead along pretty until second third fourth fifth said say told tell plz pls thx "
    "fast quick slow careful gentle soon possible asap".split()) | DETERMINERS | QUANTIFIERS | SPATIAL | VERBS_MOVE | ORDER_WORDS \
    | frozenset(w for n in NEGATORS for w in n.split())
#: verbs of acting on things the passes read (or the nets ask about) wherever they stand
ACTIONS = frozenset("fill stash stow grab bring lift hold clean empty swap trade switch arrange organise organize "
                    "collect gather return remove tidy toss throw lay shift carry deliver store hide pile fetch "
                    "insert unload unpack group classify categorise categorize separate distribute divide split "
                    "pull push slide swing pick set sort place put move drop stick pop chuck transfer relocate "
                    "ensure belong belongs goes sit sits lie lies rest placed put putting moving placing "
                    "taking take takes grab grabbing start starting begin beginning finish finishing ending "
                    "deal handle care love prefer appreciate wish tuck deposit slot shove plonk plop dump".split())
#: where everything is: "everything on the table" restricts nothing
PLACES_AROUND = frozenset("table desk workspace scene surface counter".split()) - {"counter"}
#: grammar words a typo may stand for without changing the plan
_POLITE = ("please", "thanks", "could", "would", "should")
#: the grammar words long enough to be told from a content word by one or two edits
_LONG_GRAMMAR = tuple(sorted(w for w in GRAMMAR | ACTIONS if len(w) >= 5 and w.isalpha()))
#: adverbs in -ly that say how, not which or when
_NOT_MANNER = frozenset("only early respectively".split())


def _grammar(w: str, lex) -> bool:
    from osdag.llm.revise import VERBS

    if not any(c.isalnum() for c in w) or w in GRAMMAR or w in VERBS or w in ACTIONS \
            or (w.endswith("ly") and len(w) > 4 and w not in _NOT_MANNER):
        return True
    for end in ("s", "es", "ing", "ed"):  # "puts", "placing", "moved"
        stem = w[:-len(end)] if w.endswith(end) else ""
        if stem and (stem in VERBS or stem in ACTIONS or stem in GRAMMAR or stem + "e" in VERBS or stem + "e" in ACTIONS
                     or (len(stem) > 2 and stem[-1] == stem[-2] and stem[:-1] in VERBS | ACTIONS)):
            return True
    if not w.isalpha():
        return False  # an id ("arm_a"), a number
    if not lex.knows(w):  # a typo of a grammar word ("plase", "alnoe"): what the grammar words say
        from rapidfuzz.distance import OSA
        from osdag.llm.lexicon import _near

        return any(w[0] == g[0] and OSA.distance(w, g) <= (1 if len(w) < 7 else 2) for g in _POLITE) \
            or (len(w) >= 5 and _slip(w, _near(w, _LONG_GRAMMAR)))
    return False


def _slip(w: str, g: str | None) -> bool:
    """Whether `w` is `g` with a letter doubled, dropped or two swapped — the slips of
    typing; a letter changed makes other words too ("check" is no "chuck")."""
    if g is None:
        return False
    if len(w) == len(g):
        return sorted(w) == sorted(g) and sum(a != b for a, b in zip(w, g)) == 2
    return abs(len(w) - len(g)) == 1


def used_tokens(rd: Reading, words, marks) -> set[int]:
    """The token positions a pass read: phrases, the words taken for them, order marks."""
    from osdag.llm.gaps import NUMBERS

    used = set(marks)
    for r in rd.refs:
        if r.role == "pronoun":
            continue  # "check it is clean": a pronoun no pass tied to anything reads nothing
        used.update(range(r.first, r.last + 1))
        used.update(r.used)
        k = r.first - 1 - (words[r.first - 1:r.first] == ["of"])
        if k >= 0 and (words[k] in NUMBERS or words[k].isdigit()):
            used.update(range(k, r.first))  # "two of the cubes": the count, read (or asked) by gaps
    for k, w in enumerate(words):
        if w in PLACES_AROUND and k >= 2 and words[k - 1] == "the" and words[k - 2] in ("on", "from", "off", "at", "of"):
            used.update((k - 2, k - 1, k))  # "everything on the table", "off the table": where things are, not which
        if w == "right" and words[k - 1:k] != ["the"] and words[k + 1:k + 2] and words[k + 1] in ("next", "beside", "by", "near", "into", "in", "on",
                                                                "onto", "inside", "now", "away", "there", "here"):
            used.add(k)  # "right next to", "right now": no side
        if w.endswith("ing") and k and words[k - 1] == "without":
            used.add(k)  # "without spilling": how, not what
    return used


def residue(rd: Reading, words, lex, marks, also_used=()) -> None:
    """Ask about each run of content words no pass read (see the module's docstring);
    `also_used`: positions read by passes that keep no phrase (a summary, a clause on how
    to hand over)."""
    if not any(r.role in ("theme", "state") for r in rd.refs):
        return  # nothing would be planned: the question of what to do is asked instead
    _placeless(rd, words)
    used = used_tokens(rd, words, marks) | set(also_used)
    n = len(words)
    left = [i for i in range(n) if i not in used and not _grammar(words[i], lex)]
    asked = " ".join(q.phrase.lower() for q in rd.questions)
    from osdag.llm.skipped import _verbatim

    done: set[int] = set()
    for i in left:
        if i in done:
            continue
        a = b = i
        while b + 1 < n and b + 1 not in used and words[b + 1] not in (",", ";", ".", "!", "?", ":") \
                and not (words[b + 1] in ("and", "then") and b + 2 < n and (words[b + 2] in VERBS_MOVE)):
            b += 1  # the run of words no pass read, to the clause's edge
        while a - 1 >= 0 and a - 1 not in used and words[a - 1] not in (",", ";", ".", "!", "?", ":"):
            a -= 1
        while b > i and _grammar(words[b], lex) and words[b] not in ("one", "ones"):
            b -= 1  # "… on the left side and" → "on the left side"
        done.update(range(a, b + 1))
        if _aside(rd, words, a, b, lex):
            continue
        phrase = _verbatim(rd.instruction, " ".join(words[a:b + 1]))
        if any(w in asked for w in words[i:b + 1] if not _grammar(w, lex)):
            continue  # a question already names these words
        rd.questions.append(Question(f"if:res{a}", "members", phrase, (), many=True, user="unknown",
                                     text=f"I could not read '{phrase}' here: answer 'none' to plan "
                                          f"without it, or say it another way"))


#: words that place, count or pick out things: never an aside
SIDES = frozenset("left right side sides top bottom front back middle centre center corner edge edges near far "
                  "behind under above below beside between outside opposite upside nearest closest furthest "
                  "farthest".split())
_PUNCT = frozenset(",;.!?:")
#: words for who does the work: a clause about them says who may, never an aside
_AGENTS = frozenset("robot robots arm arms person people human humans worker workers operator someone somebody "
                    "nobody everyone".split())
#: words that make a clause say when or whether (never an aside)
_TIMING = frozenset("after before until till once unless if only since while during except without".split())


def _aside(rd: Reading, words, a: int, b: int, lex) -> bool:
    """Whether the run `a`…`b` is an aside that changes no plan: a clause of its own that
    names no thing ("that would be great", "when you have a moment", "Quick task for
    you:"), or a wrapper before the command ("Do me a favour and put …", "I would
    appreciate it if you put …"). Never one that places, counts or names ("On the left
    side, …", "use arm_a"), nor a word that acts on what follows ("Wash the cube")."""
    from osdag.llm.gaps import NUMBERS
    from osdag.llm.revise import VERBS

    n = len(words)
    content = [w for w in words[a:b + 1] if not _grammar(w, lex)]
    if any(not w.isalpha() or w in SIDES or w in NUMBERS or w in lex.robots or w in lex._scene_vocab or lex.correct(w) is not None
           for w in content):
        return False
    nxt = words[b + 1] if b + 1 < n else ""
    if nxt in DETERMINERS or nxt in ("it", "them", "this", "these", "those") or any(r.first == b + 1 for r in rd.refs):
        return False  # "wash the cube", "check it": it acts on a thing
    c0, c1 = a, b
    while c0 > 0 and words[c0 - 1] not in _PUNCT:
        c0 -= 1
    while c1 + 1 < n and words[c1 + 1] not in _PUNCT:
        c1 += 1
    if any(w in _AGENTS or w in lex.robots for w in words[c0:c1 + 1]):
        return False  # "The person has gone home, so …": about who does the work
    if any(w in _TIMING and words[k + 1:k + 2] not in (["you"], ["we"]) for k, w in enumerate(words[:c1 + 1]) if k >= c0):
        return False  # "but only after lunch", "unless …": when or whether ("when you have a moment": an aside)
    things = [r for r in rd.refs if r.how != "pronoun" and c0 <= r.first <= c1]
    if not things and c0 >= 2 and c1 + 2 < n and words[c0 - 1] == words[c1 + 1] == "," \
            and any(r.last == c0 - 2 for r in rd.refs) and any(r.first in (c1 + 2, c1 + 3) for r in rd.refs):
        return False  # "the red cube, whoops, the blue cube": between two phrases it may take one back
    if not things:
        return True  # a clause about no thing
    if any(r.last < a for r in things):
        return False  # after a thing, in its clause: it may restrict it
    first = min(r.first for r in things)
    return any(w in VERBS or w in ACTIONS for w in words[b + 1:first])  # a wrapper before the command


#: verbs that send a thing somewhere: with no place of their own, after another command, the
#: plan would not do them ("… and then return it", "then bring it back")
_SENDING = frozenset("return bring put move send carry place set".split())


def _placeless(rd: Reading, words) -> None:
    """Ask about a command that moves a thing said before ("it", "them") to no place:
    "Put the red cube in the red bowl and then return it" — the compiled plan has no move
    for it, so it would be dropped."""
    n = len(words)
    for k, w in enumerate(words):
        if w not in _SENDING and not (w == "take" and "back" in words[k + 1:k + 4]):
            continue
        if k == 0 or words[k + 1:k + 2] not in (["it"], ["them"], ["that"], ["this"], ["those"]):
            continue
        if not any(r.role == "place" and r.last < k for r in rd.refs):
            continue  # no command before it with a place: the place is asked for
        e = k + 1
        while e + 1 < n and words[e + 1] not in _PUNCT and not (
                words[e + 1] in ("and", "then") and e + 2 < n and words[e + 2] in VERBS_MOVE | _SENDING):
            e += 1
        if any(r.role == "place" and k <= r.first <= e for r in rd.refs) or any(
                x in ("away", "aside", "down", "there", "here", "too", "also") for x in words[k:e + 1]):
            continue
        from osdag.llm.skipped import _verbatim

        phrase = _verbatim(rd.instruction, " ".join(words[k:e + 1]))
        if phrase.lower() in " ".join(q.phrase.lower() for q in rd.questions):
            continue
        rd.questions.append(Question(f"if:res{k}", "members", phrase, (), many=True, user="unknown",
                                     text=f"I cannot plan '{phrase}': it says no place, and the move before "
                                          f"it already puts the thing somewhere: answer 'none' to plan "
                                          f"without it, or say where"))
