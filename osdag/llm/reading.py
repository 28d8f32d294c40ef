"""The reading of an instruction as data: its references, its open questions, what it settles.

`osdag.llm.instruction.read` makes a `Reading`; `Reading.resolve(answers)` fills in the
answers to its questions (a model's or the user's), `Reading.meaning()` is the MR it says
and `Reading.check(mr)` names every way an MR disagrees with it (`named`, `negated`,
`place`, `order`, `state`, `extra`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable

from osdag.model import Scene
from osdag.llm.lexicon import Lexicon as _Lexicon
from osdag.llm.meaning import Meaning, Move


class Finding(tuple):
    """One way an answer disagrees with the words: a (check, sentence) pair — it compares
    and unpacks as one — carrying the typed parts: `object`, `expected`, `got`.

    >>> f = Finding("place", "the instruction puts apple into box, not into cup", "apple", "box", "cup")
    >>> f == ("place", "the instruction puts apple into box, not into cup"), f.object, f.got
    (True, 'apple', 'cup')
    """

    def __new__(cls, check: str, text: str, object: str, expected=None, got=None):
        self = super().__new__(cls, (check, text))
        self.object, self.expected, self.got = object, expected, got
        return self

    @property
    def check(self) -> str:
        return self[0]

    @property
    def text(self) -> str:
        return self[1]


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
    #: a handoff asked for ("give it to arm_b", `osdag.llm.handover`): the receiver (a robot
    #: id, "other" for "the other arm", "" for an id of no robot here), the giver, the words
    hand_to: str | None = None
    hand_from: str | None = None
    hand_words: str = ""
    hand_then: str | None = None  # who puts it away, said after ("…, and arm_b puts it in the box")
    vague: tuple[str, ...] = ()  # sizes or sides the scene does not record ("the big cube")
    also_place: int | None = None  # a place coordinated with another ("in the red bowl or the blue bowl")
    used: tuple[int, ...] = ()  # words a pass took for this phrase (`osdag.llm.residue`): a robot's reach, a relation
    _colours: list = field(default_factory=list)  # the colour words said before the head ("the red things")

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
    #: the handoffs the instruction asks for: object → (giver, receiver) (`osdag.llm.handover`)
    chains: dict[str, tuple[str, ...]] = field(default_factory=dict)
    #: the robots (and people) the instruction leaves out: no task goes to them (`osdag.llm.crew`)
    excluded: tuple[str, ...] = ()
    excluded_words: str = ""  # the words that say so ("using arm_b only")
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
                      matched=list(self.matched), rewrites=list(self.rewrites), excluded=self.excluded,
                      excluded_words=self.excluded_words)
        extra_places: dict[str, str] = {}
        for q in self.questions:
            got = tuple(answers.get(q.key, ()))
            if q.key.startswith("conflict:"):  # the one place the user chose for it
                o = q.key.split(":", 1)[1]
                for t in [t for t in list(out._place_of) if o in out.refs[t].objects]:
                    del out._place_of[t]
                if got:
                    extra_places[o] = got[0]
                continue
            if q.key.startswith("where:"):  # "… where the red cube was": the place the user named
                _, k, end = q.key.split(":")
                inside = [r for r in out.refs if int(k) < r.first < int(end)]
                for r in inside:  # the words of the where-clause name no thing to move
                    r.objects, r.role = (), "landmark"
                before = [t for t, r in enumerate(out.refs) if r.role == "theme" and r.last < int(k)]
                if got and before:
                    for o in out.refs[before[-1]].objects:
                        extra_places[o] = got[0]
                    out._place_of.pop(before[-1], None)
                continue
            if q.key.startswith(("if:", "sortby:")):  # the user said: plan without it
                continue
            if q.key.startswith("either:"):  # one or the other: only what the user chose moves
                for r in out.refs:
                    if r.role == "theme":
                        r.objects = tuple(o for o in r.objects if o in got)
                continue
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
            elif q.key.startswith(("hand:", "from:")):  # who takes it, who hands it over
                r = out.refs[int(q.key.split(":")[1])]
                if got and q.key.startswith("hand:"):
                    r.hand_to = got[0]
                elif got:
                    r.hand_from = got[0]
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
                           via=r.chains.get(o) or ((r.agents[o],) if o in r.agents else None))
                      for o in r.moved if o in r.places)
        return Meaning(moves, r.untouched, dict(r.states))

    # -- checks -----------------------------------------------------------------------

    def check(self, m: Meaning, *, checks: Iterable[str] = ("named", "negated", "place", "order",
                                                              "state", "extra")) -> list[Finding]:
        """A `Finding` (check, sentence; object, expected, got) for each way the MR `m`
        disagrees with what the words say. Only what the words settle is checked (an open
        question is not)."""
        checks = set(checks)
        dest = {}
        for mv in m.moves:
            dest[mv.object] = mv.destination
        out: list[Finding] = []
        if "named" in checks:
            for o in self.moved:
                if o not in dest:
                    out.append(Finding("named", f"the instruction asks to move {o}, and the answer leaves it where "
                                                f"it is", o, self.places.get(o), None))
        if "negated" in checks:
            for o in self.untouched:
                if o in dest:
                    out.append(Finding("negated", f"the instruction says to leave {o} alone, and the answer moves it "
                                                  f"into {dest[o]}", o, None, dest[o]))
        if "place" in checks:
            for o, p in self.places.items():
                if o in dest and dest[o] != p:
                    out.append(Finding("place", f"the instruction puts {o} into {p}, not into {dest[o]}", o, p, dest[o]))
        if "order" in checks:
            closure = _closure([(mv.object, a) for mv in m.moves for a in mv.after])
            for a, b in self.order:
                if a in dest and b in dest and (b, a) not in closure:
                    out.append(Finding("order", f'the instruction puts {a} before {b}: the move of {b} needs '
                                                f'"after": ["{a}"]', b, a, None))
        if "state" in checks:
            for o, v in self.states.items():
                if m.states.get(o, None) is not None and m.states[o] != v:
                    out.append(Finding("state", f"the instruction leaves {o} {'open' if v else 'closed'}, "
                                                f"and the answer leaves it {'open' if m.states[o] else 'closed'}",
                                       o, v, m.states[o]))
                elif o not in m.states and v:  # the compiler would close what it opens
                    out.append(Finding("state", f"the instruction leaves {o} open: say so in \"states\"", o, v, None))
        if "extra" in checks and self.settled:
            for o in dest:
                if o not in self.moved and o not in self.untouched:
                    out.append(Finding("extra", f"the instruction does not ask to move {o}", o, None, dest[o]))
        return out


def _settle(rd: Reading, extra_places: dict[str, str]) -> None:
    """Objects from references: moved, untouched, places, order, states."""
    from osdag.llm.skipped import _verbatim
    from osdag.llm.refer import subtract_named

    lex = _Lexicon(rd.scene)
    refs = rd.refs
    places_named = {o for r in refs if r.role == "place" for o in r.objects}
    subtract_named(refs, [o for o in rd.scene.object_ids if o in lex.movables], places_named, lex.containers, lex.colour)
    negated = [o for r in refs if r.role == "negated" for o in r.objects]
    theme_objs: dict[int, list[str]] = {}
    for i, r in enumerate(refs):
        if r.role != "theme":
            continue
        if r.how == "everything":
            objs = _everything(rd.scene, lex, places_named)
            cols = r._colours
            if cols:  # "the red things": only those of the colours said
                objs = [o for o in objs if lex.colour[o] in cols]
            rd.names_everything = not cols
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
            elif pref is not None and pref.relation == "near":  # the holder of that kind nearest to it
                from osdag.model import distance
                from osdag.llm.refer import CLEAR

                at = rd.scene.object(o).position
                ranked = sorted((h for h in (pref.objects or pref.candidates) if h != o),
                                key=lambda h: distance(rd.scene.object(h).position, at))
                d = [distance(rd.scene.object(h).position, at) for h in ranked[:2]]
                if ranked and (len(d) < 2 or d[0] < CLEAR * d[1]):
                    places.setdefault(o, ranked[0])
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
    rd.agents = {o: r.by[0] for i, r in enumerate(refs) if len(r.by) == 1 and r.hand_to is None
                 for o in theme_objs.get(i, [])}  # the subject of "arm_a hands X to …" gives it
    from osdag.llm.handover import settle

    settle(rd, lex)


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
