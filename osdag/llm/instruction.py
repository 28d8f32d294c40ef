"""Reading the instruction: what it names, what it excepts, in which order, and how it leaves things.

Everything here comes from the instruction's words and the scene's objects (ids,
kinds, colours), never from the scene's goal. `read(instruction, scene)` returns a
`Reading`:

* **references** — the noun phrases that name scene objects: by id ("the toy car",
  "the top drawer"), by colour and kind ("the red cube", "the red and the blue
  cubes", "the red one"), by kind with a quantifier ("each cube", "all the cubes"),
  by a synonym of a kind when the scene has no object of the word's own kind (block
  and brick for cube, tray and dish for bowl, container for anything that holds
  things), or by "everything" / "clear the table". Each has a role: a *theme* (it
  moves), a *place* (it follows in, into, on, onto, to: something goes into it), a
  *negated* object (it must stay: "except", "but not", "apart from", "do not touch",
  "leave ... where it is"), or a *state* target ("close it", "leave the drawer open").
  A phrase whose head word is no kind of the scene ("the fruit", "the toys") is kept
  as an open question (`Question`): which objects it means is for a model to say.
* **places** — each theme goes to the place named after it (the next place in the
  sentence; the last one when none follows: "put the cup into the drawer before the
  apple"), or, for "the bowl of the same colour", "its bowl", "their trays",
  "matching", "sort ... by colour", to the holder of that kind with the theme's colour.
* **order** — "then", "after that", "finally", "next" cut the instruction into steps:
  the themes of one step come before those of the next. "X before Y", "before X, Y",
  "X after Y", "after X, Y"; "first" and "last" next to a theme; "in that order" and
  "one after the other" order the themes as named.
* **states** — close / shut / open X, leave / keep X open or closed, do not close X
  (then it stays open); "it" is the last thing with an open/closed state named.

`Reading.meaning(answers)` turns the reading (and a model's answers to its questions)
into an MR (`osdag.llm.meaning.Meaning`); `Reading.check(meaning)` names every way an
MR disagrees with the instruction, each finding tagged with the check that made it
(`named`, `negated`, `place`, `order`, `state`, `extra`). The regeneration loop sends
these back, and refuses a plan that still fails them after its last attempt.

>>> from osdag.model import Scene, SceneObject
>>> objs = [("apple", "apple", None), ("banana", "banana", None), ("cup", "cup", None),
...         ("box", "box", None)]
>>> s = Scene("s", (), tuple(SceneObject(i, k, (0.0, 0.0, 0.0), c) for i, k, c in objs), {})
>>> r = read("Put everything except the banana into the box, the cup first.", s)
>>> sorted(r.moved), r.untouched, r.places, r.order
(['apple', 'cup'], ('banana',), {'apple': 'box', 'cup': 'box'}, [('cup', 'apple')])
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Iterable

from osdag.model import Scene
from osdag.llm.lexicon import (  # noqa: F401  (the word classes, re-exported)
    ADJECTIVES, COLOURS, DETERMINERS, HOLDER_WORDS, NEGATORS, NOT_HEADS, QUANTIFIERS, SPATIAL,
    SYNONYMS, THING_WORDS, VERBS_MOVE, Lexicon as _Lexicon, Tok, _is_plural, _sing, _tokens, _words,
)
from osdag.llm.meaning import Meaning, Move

@dataclass
class Ref:
    """A noun phrase that names scene objects (or might: an open question)."""

    first: int  # token span [first, last]
    last: int
    text: str
    objects: tuple[str, ...] = ()  # what it names (empty: an open question)
    candidates: tuple[str, ...] = ()  # for an open question: what it may name
    head: str = ""
    plural: bool = False
    how: str = ""  # id, kind, synonym, generic, everything, context, pronoun, open
    role: str = "theme"  # theme, place, negated, state
    relation: str | None = None  # "colour": the holder of the theme's colour
    state: bool | None = None  # for role state: open at the end?
    step: int = 0
    sentence: int = 0
    first_mark: bool = False
    last_mark: bool = False
    others: bool = False  # "everything else", "the other cubes": less what is named elsewhere
    by: tuple[str, ...] = ()  # the robots the clause's subject can mean ("the person should put …")
    by_words: str = ""
    vague: tuple[str, ...] = ()  # sizes or sides the scene does not record ("the big cube")
    also_place: int | None = None  # a place coordinated with another ("in the red bowl or the blue bowl")

    @property
    def is_open_question(self) -> bool:
        return not self.objects and bool(self.candidates)


@dataclass
class Question:
    """Something the words alone do not settle, for a model to answer.

    `kind` "members": which of `options` the phrase `phrase` names (`many`: any number
    of them, else exactly one); "place": where `theme` goes, one of `options`."""

    key: str
    kind: str
    phrase: str
    options: tuple[str, ...]
    many: bool = True
    theme: str | None = None
    #: for the user, not the model: why the words cannot be settled (`ambiguous`,
    #: `missing`, `count`, `unknown`, as `osdag.llm.questions.Question.kind`); None: a
    #: model may answer it (word knowledge: is an apple a fruit?)
    user: str | None = None
    text: str = ""

    def for_user(self, why: str | None = None):
        """This question as the planner asks it of a person (`osdag.llm.questions.Question`)."""
        from osdag.llm.questions import Question as UserQuestion, either

        kind = self.user or why or ("ambiguous" if self.kind == "place" else "unknown")
        text = self.text
        if not text:
            text = (f"where should {self.theme} go: {either(list(self.options))}?" if self.kind == "place"
                    else f"which objects are '{self.phrase}': {either(list(self.options))}, or none of these?")
        return UserQuestion(self.phrase, kind, list(self.options), text)


@dataclass
class Reading:
    instruction: str
    scene: Scene
    refs: list[Ref] = field(default_factory=list)
    questions: list[Question] = field(default_factory=list)
    # what the words settle (objects): filled by _settle()
    moved: tuple[str, ...] = ()
    untouched: tuple[str, ...] = ()
    places: dict[str, str] = field(default_factory=dict)
    order: list[tuple[str, str]] = field(default_factory=list)
    states: dict[str, bool] = field(default_factory=dict)
    #: who carries what, when the instruction says ("the person should put …"): object → robot
    agents: dict[str, str] = field(default_factory=dict)
    names_everything: bool = False
    #: words read as a near word of the lexicon (a typo): (as written, as read)
    matched: list[tuple[str, str]] = field(default_factory=list)
    #: how the clause structure was put in plain order (`osdag.llm.parse`)
    rewrites: list[str] = field(default_factory=list)
    _ref_pairs: list[tuple[int, int]] = field(default_factory=list)
    _place_of: dict[int, int] = field(default_factory=dict)  # theme ref → place ref
    _implicit_place: str | None = None  # "colour" when "sort" names no place

    @property
    def settled(self) -> bool:
        """Whether the words alone say everything (no open question)."""
        return not self.questions

    # -- from the reading to an MR ------------------------------------------------------

    def resolve(self, answers: dict[str, tuple[str, ...]] | None = None) -> "Reading":
        """The reading with the model's `answers` (question key → objects) filled in."""
        answers = answers or {}
        out = Reading(self.instruction, self.scene,
                      [Ref(**{k: getattr(r, k) for k in r.__dataclass_fields__}) for r in self.refs],
                      [], _ref_pairs=list(self._ref_pairs), _place_of=dict(self._place_of),
                      _implicit_place=self._implicit_place, names_everything=self.names_everything,
                      matched=list(self.matched), rewrites=list(self.rewrites))
        extra_places: dict[str, str] = {}
        for q in self.questions:
            got = tuple(answers.get(q.key, ()))
            if q.key.startswith("twoplaces:"):  # the one place the user chose
                p = int(q.key.split(":")[1])
                for t in [t for t, x in out._place_of.items() if x == p]:
                    for o in (out.refs[t].objects or ()):
                        if got:
                            extra_places[o] = got[0]
                    del out._place_of[t]
                continue
            if q.kind == "members" and q.key.startswith("contra:"):  # the answer: what moves after all
                i = int(q.key.split(":")[1])
                for r in out.refs:
                    if r.role == "negated":
                        r.objects = tuple(o for o in r.objects if o not in got)
                out.refs[i].objects = got
            elif q.kind == "members" and q.key.startswith("by:"):
                out.refs[int(q.key.split(":")[1])].by = got[:1]
            elif q.kind == "members":
                i = int(q.key.split(":")[1])
                out.refs[i].objects = got
            elif q.kind == "place" and got:
                extra_places[q.theme] = got[0]
        _settle(out, extra_places)
        return out

    def meaning(self, answers: dict[str, tuple[str, ...]] | None = None) -> Meaning:
        """The MR the reading (with `answers`) says: each moved object into its place,
        after the objects ordered before it; the negated objects untouched; the states."""
        r = self.resolve(answers) if (answers or self.questions) else self
        before: dict[str, list[str]] = {}
        for a, b in r.order:
            before.setdefault(b, []).append(a)
        moves = tuple(Move(o, r.places[o], tuple(dict.fromkeys(before.get(o, ()))),
                           via=(r.agents[o],) if o in r.agents else None)
                      for o in r.moved if o in r.places)
        return Meaning(moves, r.untouched, dict(r.states))

    # -- checks -----------------------------------------------------------------------

    def check(self, m: Meaning, *, checks: Iterable[str] = ("named", "negated", "place", "order",
                                                              "state", "extra")) -> list[tuple[str, str]]:
        """(check, sentence) for each way the MR `m` disagrees with what the words say.
        Only what the words settle is checked (an open question is not)."""
        checks = set(checks)
        dest = {}
        for mv in m.moves:
            dest[mv.object] = mv.destination
        out: list[tuple[str, str]] = []
        if "named" in checks:
            for o in self.moved:
                if o not in dest:
                    out.append(("named", f"the instruction asks to move {o}, and the answer leaves it where it is"))
        if "negated" in checks:
            for o in self.untouched:
                if o in dest:
                    out.append(("negated", f"the instruction says to leave {o} alone, and the answer moves it into {dest[o]}"))
        if "place" in checks:
            for o, p in self.places.items():
                if o in dest and dest[o] != p:
                    out.append(("place", f"the instruction puts {o} into {p}, not into {dest[o]}"))
        if "order" in checks:
            closure = _closure([(mv.object, a) for mv in m.moves for a in mv.after])
            for a, b in self.order:
                if a in dest and b in dest and (b, a) not in closure:
                    out.append(("order", f'the instruction puts {a} before {b}: the move of {b} needs "after": ["{a}"]'))
        if "state" in checks:
            for o, v in self.states.items():
                if m.states.get(o, None) is not None and m.states[o] != v:
                    out.append(("state", f"the instruction leaves {o} {'open' if v else 'closed'}, "
                                         f"and the answer leaves it {'open' if m.states[o] else 'closed'}"))
                elif o not in m.states and v:  # the compiler would close what it opens
                    out.append(("state", f"the instruction leaves {o} open: say so in \"states\""))
        if "extra" in checks and self.settled:
            for o in dest:
                if o not in self.moved and o not in self.untouched:
                    out.append(("extra", f"the instruction does not ask to move {o}"))
        return out


def read(instruction: str, scene: Scene) -> Reading:
    """What the instruction says about the scene's objects (see the module's docstring)."""
    lex = _Lexicon(scene)
    toks = _tokens(instruction)
    words = [t.text for t in toks]
    rd = Reading(instruction, scene)
    for k, w in enumerate(words):  # typos: the near word of the lexicon, named in provenance
        hit = lex.correct(w)
        if hit is not None:
            rd.matched.append((w, hit))
            words[k] = hit
    from osdag.llm.parse import restructure

    words, rd.rewrites = restructure(words, lex)
    n = len(words)

    # sentence and step numbers, markers
    sentence = [0] * n
    step = [0] * n
    s = st = 0
    marks: dict[int, str] = {}
    skip: set[int] = set()
    i = 0
    while i < n:
        w = words[i]
        nxt = words[i + 1] if i + 1 < n else ""
        if w in (".", "!", "?", ";"):
            s += 1
        if w == "then" or (w == "after" and nxt == "that") or w in ("finally", "next", "afterwards"):
            if w != "afterwards":
                st += 1
            marks[i] = "then"
            if w == "after":
                marks[i + 1] = "then"
                skip.add(i + 1)
        elif w == "one" and words[i + 1:i + 4] == ["after", "the", "other"]:
            for k in range(i, i + 4):
                marks[k] = "inorder"
        elif w == "in" and words[i + 1:i + 3] in (["that", "order"], ["this", "order"], ["the", "order"]):
            for k in range(i, i + 3):
                marks[k] = "inorder"
        elif w == "in" and nxt == "order" and words[i + 2:i + 3] != ["to"]:
            marks[i] = marks[i + 1] = "inorder"
        elif w in ("first", "last", "before", "after") and i not in marks:
            marks[i] = w
        sentence[i], step[i] = s, st
        i += 1

    # clauses that only say how to hand things over ("hand a cube over when ...")
    clause_of = [0] * n
    c = 0
    for i, w in enumerate(words):
        if w in (",", ";", ":", ".", "!", "?"):
            c += 1
        clause_of[i] = c
    policy_clauses = set()
    for i, w in enumerate(words):
        if w in ("hand", "handover", "handoff", "handoffs", "pass") and (
                w != "hand" or "over" in words[i:i + 5] or "off" in words[i:i + 5]):
            cl = [k for k in range(n) if clause_of[k] == clause_of[i]]
            if any(words[k] in ("when", "if", "where", "whenever") for k in cl):
                policy_clauses.add(clause_of[i])

    from osdag.llm.refer import drop_summaries, landmarks, mark_others

    refs = drop_summaries(words, _find_refs(words, lex, policy_clauses, clause_of, marks))
    mark_others(words, refs)
    for r in refs:
        r.sentence, r.step = sentence[r.first], step[r.first]
    landmarks(words, refs, scene, [])
    _roles(words, refs, lex, marks, clause_of)
    _resolve_context(refs, words, lex)
    from osdag.llm.refer import agents

    for k, who, said in agents(words, refs, scene):
        refs[k].by, refs[k].by_words = who, said
    rd.refs = refs
    _pair_places(rd, words, lex, marks)
    _order(rd, words, marks, sentence, step, clause_of)
    _questions(rd, lex, words)
    _settle(rd, {})
    return rd


def _concrete() -> frozenset[str]:
    from osdag.llm.ground import FIXED_KINDS, HOLDER_KINDS

    return frozenset({w for g in SYNONYMS for w in g} | HOLDER_KINDS | FIXED_KINDS
                     | set("cube block ball apple banana pear orange lemon spoon fork knife bottle can "
                           "pen pencil book phone toy".split()))


#: words for one kind of thing (not a category like "fruit"): one the scene lacks is missing
_CONCRETE = _concrete()

#: sizes and sides a scene does not record ("the big cube", "the left bowl"): asked
VAGUE = frozenset("small big large little tiny huge biggest smallest largest left right top bottom "
                  "upper lower front back middle near far nearer farther closer".split())

#: words that end a noun phrase the lexicon does not know
_NOT_IN_NP = DETERMINERS | SPATIAL | VERBS_MOVE | COLOURS | frozenset(
    "and or of with is are be that which to from then first last next before after except but not "
    "it them too also instead please where there here so".split())


def _find_refs(words, lex: _Lexicon, policy_clauses, clause_of, marks) -> list[Ref]:
    n = len(words)
    refs: list[Ref] = []
    used = [False] * n
    # multiword ids and kinds first (longest match), then single words
    id_seqs = sorted(((ws, oid) for oid, ws in lex.id_words.items()), key=lambda x: -len(x[0]))
    kind_seqs = sorted(lex.kinds, key=len, reverse=True)
    syn_words = sorted({w for g in SYNONYMS for w in g} | HOLDER_WORDS, key=lambda w: -len(w.split()))
    i = 0
    while i < n:
        if clause_of[i] in policy_clauses or words[i] in marks and marks[i] == "inorder":
            i += 1
            continue
        w = words[i]
        hit = None
        if w in lex.ids:  # an id written as is: red_cube
            hit = (i, i, (lex.ids[w],), "id", _words(w))
        if hit is None:
            for ws, oid in id_seqs:
                k = len(ws)
                if len(ws) > 1 and tuple(_sing(x) if j == k - 1 else x
                                         for j, x in enumerate(words[i:i + k])) == ws:
                    # "red cube" is colour + kind, handled below; ids like "toy car"
                    # or "top drawer" that are not colour + kind are matched here
                    if not (ws[0] in COLOURS and ws[1:] in lex.kinds):
                        hit = (i, i + k - 1, (oid,), "id", ws)
                        break
        if hit is None:
            for ks in kind_seqs:
                k = len(ks)
                cand = tuple(words[i:i + k])
                if len(cand) == k and cand[:-1] + (_sing(cand[-1]),) == ks:
                    hit = (i, i + k - 1, None, "kind", ks)
                    break
        if hit is None:
            for sw in syn_words:
                ks = tuple(sw.split())
                k = len(ks)
                cand = tuple(words[i:i + k])
                if len(cand) == k and cand[:-1] + (_sing(cand[-1]),) == ks and lex.by_kind(ks):
                    hit = (i, i + k - 1, None, "kind", ks)
                    break
        if hit is None and (w in lex.ids or (len(_words(w)) == 1 and w in {x[0] for x in lex.id_words.values() if len(x) == 1})):
            oid = next(o for o, ws in lex.id_words.items() if ws == (w,))
            hit = (i, i, (oid,), "id", (w,))
        if hit is None and (_sing(w) in THING_WORDS or w in ("everything", "all")):
            if w == "everything" or (w == "all" and (i + 1 >= n or words[i + 1] in (",", ".", "into", "in", "on", "except", "but"))):
                hit = (i, i, None, "everything", (w,))
            elif _sing(w) in THING_WORDS and _is_plural(w) or (i and words[i - 1] in ("every", "each", "all")):
                hit = (i, i, None, "everything", (w,))
        if hit is None and w == "table" and i >= 2 and words[i - 2] in ("clear", "tidy") and words[i - 1] == "the":
            hit = (i, i, None, "everything", (w,))
        if hit is None and w in ("one", "ones") and i and (words[i - 1] in COLOURS or words[i - 1] in ("other",)):
            hit = (i, i, None, "context", (w,))
        if hit is None and w in ("rest", "others", "remainder") and i and words[i - 1] == "the" \
                and words[i + 1:i + 2] != ["of"]:
            hit = (i, i, None, "everything", (w,))
        if hit is None and w in ("it", "them"):
            hit = (i, i, None, "pronoun", (w,))
        relative = i >= 2 and words[i - 1] in ("that", "which") and words[i - 2].isalpha() \
            and words[i - 2] not in DETERMINERS | SPATIAL | VERBS_MOVE  # "the bowl that matches"
        if hit is None and i and not relative and words[i - 1] in DETERMINERS | COLOURS and w.isalpha() \
                and w not in NOT_HEADS and w not in DETERMINERS and w not in COLOURS \
                and w not in SPATIAL and w not in VERBS_MOVE and w not in ADJECTIVES \
                and w not in ("and", "or", "of", "with", "is", "are", "be", "other", "same", "rest"):
            # a head noun the scene has no kind for: "the fruit", "the toys", "the top
            # shelf"; or words it does not know before a kind ("the warm-coloured cubes")
            j, kind_head = i, None
            while j + 1 < n and words[j + 1].isalpha() and words[j + 1] not in _NOT_IN_NP \
                    and words[j + 1] not in NOT_HEADS:
                j += 1
                if lex.by_kind((_sing(words[j]),)):
                    kind_head = _sing(words[j])
                    break
            hit = (i, j, None, "open-mod", (kind_head,)) if kind_head else (i, j, None, "open", (_sing(words[j]),))
        if hit is None or any(used[k] for k in range(hit[0], hit[1] + 1)):
            i += 1
            continue
        a, b, objs, how, head = hit
        # modifiers before the head: colours (a list of them), quantifiers, adjectives
        start = a
        colours: list[str] = []
        quant = False
        vague: list[str] = []
        j = a - 1
        while j >= 0 and not used[j]:
            x = words[j]
            if x in COLOURS:
                colours.append(x)
            elif x in VAGUE and how != "id":  # the scene says no sizes or sides: asked
                vague.append(x)
            elif x in QUANTIFIERS or x in ("only", "just"):
                quant = quant or x in QUANTIFIERS
            elif x in DETERMINERS or x in ADJECTIVES or x in (",", "and", "or"):
                if x in (",", "and", "or") and not (j > 0 and (words[j - 1] in COLOURS or words[j - 1] == "the")):
                    break
            else:
                break
            start = j
            j -= 1
        while start < a and words[start] in (",", "and", "or"):
            start += 1
        plural = _is_plural(words[b]) or quant or words[b] == "ones" or len(colours) > 1
        r = Ref(start, b, " ".join(words[start:b + 1]), head=" ".join(head), plural=plural, how=how)
        r.vague = tuple(reversed(vague))
        if objs is not None:
            r.objects = objs
        elif how == "kind":
            found, r.how = lex.by_kind(head)
            if colours:
                found = [o for o in found if lex.colour[o] in colours]
            r.objects = tuple(found) if (plural or len(found) <= 1) else ()
            if not r.objects:
                r.candidates = tuple(found)
            r.plural = plural
        r._colours = colours  # type: ignore[attr-defined]
        refs.append(r)
        for k in range(start, b + 1):
            used[k] = True
        i = b + 1
    # bare colour lists with no head ("green, orange and yellow into their bowls")
    i = 0
    while i < n:
        if words[i] in COLOURS and not used[i] and clause_of[i] not in policy_clauses:
            j = i
            cols = []
            while j < n and (words[j] in COLOURS or words[j] in (",", "and", "or", "the")) and not used[j]:
                if words[j] in COLOURS:
                    cols.append(words[j])
                j += 1
            last = j - 1
            while words[last] not in COLOURS:
                last -= 1
            r = Ref(i, last, " ".join(words[i:last + 1]), how="context", head="", plural=len(cols) > 1)
            r._colours = cols  # type: ignore[attr-defined]
            refs.append(r)
            for k in range(i, last + 1):
                used[k] = True
            i = last + 1
        else:
            i += 1
    refs.sort(key=lambda r: r.first)
    for r in refs:
        if not hasattr(r, "_colours"):
            r._colours = []  # type: ignore[attr-defined]
    return refs


def _roles(words, refs: list[Ref], lex: _Lexicon, marks, clause_of) -> None:
    n = len(words)
    text = " ".join(words)
    # negation scopes: from a negator to the end of its clause
    negated_at = [False] * n
    i = 0
    while i < n:
        for neg in NEGATORS:
            ws = neg.split()
            if words[i:i + len(ws)] == ws:
                if neg in ("not",) and words[i + 1:i + 2] and words[i + 1] in ("close", "shut", "open"):
                    break  # "do not close it": a state, below
                j = i + len(ws)
                while j < n and words[j] not in (",", ";", ".", ":", "!", "?") and marks.get(j) != "then" \
                        and not _next_command(words, j):
                    negated_at[j] = True
                    j += 1
                break
        if words[i] == "leave" or words[i] == "keep":
            # leave X (where it is / alone): negated, up to the next command ("leave the
            # cup and put the apple into the box"); leave X open/closed: a state
            j = i + 1
            while j < n and words[j] not in (",", ";", ".", "!", "?", "open", "closed", "shut", "opened") \
                    and marks.get(j) != "then" and not _next_command(words, j):
                j += 1
            if not (j < n and words[j] in ("open", "closed", "shut", "opened")):
                for k in range(i + 1, j):
                    negated_at[k] = True
        i += 1
    # "the cubes on arm_b's side": what that robot reaches
    for r in refs:
        k = r.last + 1
        if k + 1 < n and words[k] in ("on", "at", "near", "by", "from") and words[k + 1] in lex.robots:
            rid = lex.robots[words[k + 1]]
            if r.objects:
                r.objects = tuple(o for o in r.objects if o in lex.g.reach[rid])
    last_openable: str | None = None
    last_theme: tuple[str, ...] = ()
    for idx, r in enumerate(refs):
        if r.role == "landmark":  # "next to the blue bowl": neither moved nor a place
            continue
        before = words[r.first - 1] if r.first else ""
        before2 = words[r.first - 2] if r.first >= 2 else ""
        after = words[r.last + 1] if r.last + 1 < n else ""
        verb_before = before if before not in DETERMINERS else before2
        if r.how == "pronoun":
            r.objects = (last_openable,) if last_openable else ()
        # state: close/shut/open X, leave/keep X open/closed, do not close X
        st = None
        vb = before if before in ("close", "shut", "open") else (before2 if before2 in ("close", "shut", "open") and before in DETERMINERS else None)
        if vb:
            st = vb == "open"
            k = r.first - (1 if before == vb else 2)
            if k >= 2 and words[k - 2:k] == ["do", "not"] or k >= 1 and words[k - 1] in ("not", "never"):
                st = not st
        elif after in ("open", "opened", "closed", "shut") and any(
                w in ("leave", "keep", "left", "stay", "stays", "remain") for w in words[max(0, r.first - 4):r.first] + [words[r.last + 2] if r.last + 2 < n else ""]):
            st = after in ("open", "opened")
        if st is not None and (r.objects or r.candidates) and all(o in lex.openable for o in (r.objects or r.candidates)):
            r.role, r.state = "state", st
        elif r.how == "pronoun" and before in VERBS_MOVE and last_theme:
            r.role, r.objects = "theme", last_theme  # "take the cup and put it in the box"
        elif r.how == "pronoun":
            r.role = "pronoun"
        elif negated_at[r.first] and before not in SPATIAL:
            r.role = "negated"
        elif before in SPATIAL or (before == "with" and any(w in ("match", "pair") for w in words[:r.first])) \
                or ((verb_before in ("pack", "fill", "load") or before in ("pack", "fill", "load"))
                    and after not in SPATIAL):
            r.role = "place"
        else:
            r.role = "theme"
        if r.role == "theme" and r.objects and r.how != "pronoun":
            last_theme = r.objects
        objs = r.objects or r.candidates
        if objs and all(o in lex.openable for o in objs):
            last_openable = objs[-1]
        if r.role == "place":
            tail = " ".join(words[r.last + 1:r.last + 7])
            mods = " ".join(words[r.first:r.last + 1])
            if (any(x in mods.split() for x in ("its", "their", "matching", "own")) and not r._colours) \
                    or re.match(r"(of|with|in|that has) (the )?(same|its|their|matching|own)\b", tail) \
                    or tail.startswith("whose colour") or tail.startswith(("that match", "which match")) \
                    or re.match(r"(that|which) (is|are) the same colour", tail) \
                    or words[max(0, r.first - 2):r.first] == ["same", "colour"] \
                    or words[r.first:r.first + 3] in (["the", "same", "colour"], ["same", "colour"]):
                r.relation = "colour"
            if "each other" in mods or words[max(0, r.first - 2):r.first] == ["each", "other"]:
                r.relation = "swap"  # "each other's bowls": the holder of the other's colour
    # "by colour" anywhere in a sentence: its places are colour relations
    if "by colour" in text or "by their colour" in text or "by its colour" in text:
        for r in refs:
            if r.role == "place" and not r._colours:
                r.relation = "colour"


def _next_command(words, j: int) -> bool:
    """Whether a new command starts at `j`: "and put ...", "but move ...", "and then"."""
    return words[j] in ("and", "but", "or") and j + 1 < len(words) and (
        words[j + 1] in VERBS_MOVE or words[j + 1] in ("then", "close", "shut", "open", "leave", "keep"))


def _resolve_context(refs: list[Ref], words, lex: _Lexicon) -> None:
    """'the red one', 'green, orange and yellow': the kind of the last theme named."""
    last_kind: tuple[str, ...] | None = None
    for r in refs:
        if r.how in ("kind", "synonym") and r.role in ("theme", "negated"):
            last_kind = tuple(r.head.split())
        if r.how == "context":
            if last_kind is None:
                # no kind named before: the movable objects of these colours
                found = [o for o in lex.scene.object_ids if o in lex.movables and lex.colour[o] in r._colours]
            else:
                found, _ = lex.by_kind(last_kind) or ([], "")
                found = [o for o in found if lex.colour[o] in r._colours]
            r.objects = tuple(found)


def _pair_places(rd: Reading, words, lex: _Lexicon, marks) -> None:
    """Each theme to the next place named after it (the last one when none follows)."""
    pending: list[int] = []
    last_place = None
    for i, r in enumerate(rd.refs):
        prev = rd.refs[i - 1] if i else None
        if r.role == "theme" and prev is not None and prev.role == "place" and not pending \
                and r.objects and all(o in lex.holders for o in r.objects) \
                and all(w in ("and", "or", ",", "the", "a", "an") for w in words[prev.last + 1:r.first]) \
                and any(w in ("and", "or") for w in words[prev.last + 1:r.first]):
            r.role, r.also_place = "place", prev.also_place if prev.also_place is not None else i - 1
            continue  # "in the red bowl and the blue bowl": two places for one thing, asked
        if r.role == "theme":
            pending.append(i)
        elif r.role == "place":
            for t in pending:
                rd._place_of[t] = i
            pending = []
            last_place = i
    for t in pending:
        if last_place is not None:
            rd._place_of[t] = last_place
    if any(w in ("sort", "sorting", "sorted", "match") for w in words) or "by colour" in " ".join(words):
        rd._implicit_place = "colour"


def _order(rd: Reading, words, marks, sentence, step, clause_of) -> None:
    refs = rd.refs
    themes = [i for i, r in enumerate(refs) if r.role == "theme"]
    pairs: list[tuple[int, int]] = []

    def add(a, b):
        if a != b and (a, b) not in pairs:
            pairs.append((a, b))

    # steps: "then", "after that", "finally", "next"
    by_step: dict[int, list[int]] = {}
    for t in themes:
        by_step.setdefault(refs[t].step, []).append(t)
    steps = [by_step[k] for k in sorted(by_step)]
    for a_grp, b_grp in zip(steps, steps[1:]):
        for b in b_grp:
            for a in a_grp:
                add(a, b)
    # before / after inside a sentence
    for i, m in marks.items():
        if m not in ("before", "after"):
            continue
        sent = sentence[i]
        at_start = i == 0 or words[i - 1] in (".", ";", ":", "!", "?")
        in_sent = [t for t in themes if refs[t].sentence == sent]
        if at_start:  # "Before X, Y": Y first; "After X, Y": X first
            comma = next((k for k in range(i, len(words)) if words[k] == "," and sentence[k] == sent), None)
            if comma is None:
                continue
            x = [t for t in in_sent if refs[t].first < comma and refs[t].first > i]
            y = [t for t in in_sent if refs[t].first > comma]
            first, second = (y, x) if m == "before" else (x, y)
        else:  # "X before Y": X first; "X after Y": Y first
            st = step[i]
            x = [t for t in in_sent if refs[t].first < i and refs[t].step == st]
            y = [t for t in in_sent if refs[t].first > i and refs[t].step == st]
            first, second = (x, y) if m == "before" else (y, x)
        for a in first:
            for b in second:
                add(a, b)
    # first / last next to a theme
    for i, m in marks.items():
        if m not in ("first", "last"):
            continue
        cl = clause_of[i]
        near = [t for t in themes if refs[t].last < i and clause_of[refs[t].last] == cl]
        if near:
            t = near[-1]
        else:
            after = [t for t in themes if refs[t].first > i and refs[t].sentence == sentence[i]]
            if not after:
                continue
            t = after[0]
        if m == "first":
            refs[t].first_mark = True
        else:
            refs[t].last_mark = True
    # in that order / one after the other: as named
    if any(m == "inorder" for m in marks.values()):
        for a, b in zip(themes, themes[1:]):
            add(a, b)
    rd._ref_pairs = pairs


NUMBERS = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
           "nine": 9, "ten": 10, "a couple": 2, "a pair": 2}


def _verbatim(instruction: str, text: str) -> str:
    """The words `text` (lowered, tokenised) as the instruction writes them."""
    ws = [w for w in text.split() if w]
    if not ws:
        return text
    pat = r"\W+".join(re.escape(w) + ("(?:'s)?" if w.isalpha() else "") for w in ws)
    m = re.search(r"(?<![a-z0-9_])" + pat + r"(?![a-z0-9_])", instruction, re.I)
    return m.group(0) if m else text


def _plural_of(kind: str) -> str:
    return kind + ("es" if kind.endswith(("s", "x", "ch", "sh")) else "s")


def _count_before(words, r: Ref) -> int | None:
    """N in "two of the cubes", "two cubes", "3 cubes"."""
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
    for i, r in enumerate(rd.refs):
        if r.also_place is not None:
            first = rd.refs[r.also_place]
            themes = [t for t, p in rd._place_of.items() if p == r.also_place]
            opts = tuple(dict.fromkeys(list(first.objects) + list(r.objects)))
            what = " and ".join(_verbatim(rd.instruction, rd.refs[t].text) for t in themes) or "it"
            rd.questions.append(Question(f"twoplaces:{r.also_place}", "members", _verbatim(rd.instruction, r.text),
                                         opts, many=False, user="ambiguous",
                                         text=f"'{what}' is to go into {either(list(opts), 'and')}: which one?"))
            continue
        if r.vague and r.role in ("theme", "negated", "place") and (r.objects or r.candidates):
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
        if n is not None and r.how in ("kind", "synonym", "context") and r.plural and len(pool) != n:
            k = r.first - (2 if words[r.first - 1:r.first] == ["of"] else 1)
            phrase = _verbatim(rd.instruction, " ".join(words[k:r.last + 1]))
            if len(pool) > n:
                rd.questions.append(Question(f"ref:{i}", "members", phrase, tuple(pool), many=True, user="count",
                                             text=f"'{phrase}': which {words[k]} of {either(pool, 'and')}?"))
            else:
                rd.questions.append(Question(f"ref:{i}", "members", phrase, tuple(pool), many=True, user="missing",
                                             text=f"there are only {len(pool)} {_plural_of(r.head)} here ({either(pool, 'and')}), "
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


def _settle(rd: Reading, extra_places: dict[str, str]) -> None:
    """Objects from references: moved, untouched, places, order, states."""
    from osdag.llm.refer import subtract_named

    lex = _Lexicon(rd.scene)
    refs = rd.refs
    places_named = {o for r in refs if r.role == "place" for o in r.objects}
    subtract_named(refs, [o for o in rd.scene.object_ids if o in lex.movables], places_named, lex.containers)
    negated = [o for r in refs if r.role == "negated" for o in r.objects]
    theme_objs: dict[int, list[str]] = {}
    for i, r in enumerate(refs):
        if r.role != "theme":
            continue
        if r.how == "everything":
            objs = _everything(rd.scene, lex, places_named)
            rd.names_everything = True
        else:
            objs = [o for o in r.objects if o in lex.movables]
        theme_objs[i] = [o for o in objs if o not in negated]
    moved: list[str] = []
    for i in sorted(theme_objs):
        for o in theme_objs[i]:
            if o not in moved:
                moved.append(o)
    places: dict[str, str] = {}
    swapped: dict[int, list[str]] = {}
    for i, objs in theme_objs.items():
        p = rd._place_of.get(i)
        if p is not None and refs[p].relation == "swap":
            swapped.setdefault(p, []).extend(objs)
    for p, objs in swapped.items():  # two themes, each into the holder of the other's colour
        pool = list(refs[p].objects or refs[p].candidates)
        if len(objs) == 2:
            for o, other in (objs, objs[::-1]):
                match = [h for h in pool if lex.colour[h] and lex.colour[h] == lex.colour[other]]
                if len(match) == 1:
                    places.setdefault(o, match[0])
    for i, objs in theme_objs.items():
        p = rd._place_of.get(i)
        pref = refs[p] if p is not None else None
        if pref is not None and pref.relation == "swap":
            continue
        for o in objs:
            if pref is not None and pref.relation == "colour" or pref is None and rd._implicit_place == "colour":
                pool = list(pref.objects or pref.candidates) if pref is not None and (pref.objects or pref.candidates) \
                    else [h for h in rd.scene.object_ids if h in lex.holders]
                match = [h for h in pool if h != o and lex.colour[h] and lex.colour[h] == lex.colour[o]]
                if len(match) == 1:
                    places.setdefault(o, match[0])
            elif pref is not None and len(pref.objects) == 1 and pref.objects[0] != o:
                places.setdefault(o, pref.objects[0])
    for o, p in extra_places.items():
        places.setdefault(o, p)
    # themes whose place the words do not settle: questions
    if not rd.questions or all(q.kind != "place" for q in rd.questions):
        for o in moved:
            if o not in places and not any(q.theme == o for q in rd.questions) and not any(
                    o in objs and rd._place_of.get(i) is not None and f"ref:{rd._place_of[i]}" in
                    {q.key for q in rd.questions} for i, objs in theme_objs.items()):
                opts = tuple(h for h in rd.scene.object_ids if h in lex.holders and h != o)
                if opts:
                    ref = next((refs[i] for i, objs in theme_objs.items() if o in objs), None)
                    phrase = _verbatim(rd.instruction, ref.text) if ref is not None else o
                    rd.questions.append(Question(f"place:{o}", "place", phrase, opts, many=False, theme=o))
    # order, as objects
    order: list[tuple[str, str]] = []

    def add(a, b):
        if a != b and a in moved and b in moved and (a, b) not in order:
            order.append((a, b))

    for a, b in rd._ref_pairs:
        for x in theme_objs.get(a, []):
            for y in theme_objs.get(b, []):
                add(x, y)
    firsts = [o for i, r in enumerate(refs) if r.first_mark for o in theme_objs.get(i, [])]
    lasts = [o for i, r in enumerate(refs) if r.last_mark for o in theme_objs.get(i, [])]
    for f in firsts:
        for o in moved:
            if o not in firsts:
                add(f, o)
    for l_ in lasts:
        for o in moved:
            if o not in lasts:
                add(o, l_)
    states: dict[str, bool] = {}
    for r in refs:
        if r.role == "state":
            for o in r.objects:
                states[o] = bool(r.state)
    untouched = [o for o in negated if o not in moved]
    # a negated openable stays as it is: no state to set for it
    rd.moved, rd.untouched, rd.places = tuple(moved), tuple(dict.fromkeys(untouched)), places
    rd.order, rd.states = order, states
    rd.agents = {o: r.by[0] for i, r in enumerate(refs) if len(r.by) == 1 for o in theme_objs.get(i, [])}


def _everything(scene: Scene, lex: _Lexicon, places_named) -> list[str]:
    """What "everything" moves: the small things, not the containers (a bowl or a box that
    could be carried; a cup is a thing) unless the scene has nothing else to move."""
    small = [o for o in scene.object_ids if o in lex.movables and o not in places_named
             and o not in lex.containers]
    return small or [o for o in scene.object_ids if o in lex.movables and o not in places_named]


def _closure(pairs: list[tuple[str, str]]) -> set[tuple[str, str]]:
    """(x, y) for every x that (transitively) lists y in its `after`."""
    after: dict[str, set[str]] = {}
    for x, y in pairs:
        after.setdefault(x, set()).add(y)
    out = set()
    for x in list(after):
        stack, seen = list(after[x]), set()
        while stack:
            y = stack.pop()
            if y in seen:
                continue
            seen.add(y)
            out.add((x, y))
            stack.extend(after.get(y, ()))
    return out
