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

from osdag.model import Scene
from osdag.llm.lexicon import (  # noqa: F401  (the word classes, re-exported)
    ADJECTIVES, COLOURS, DETERMINERS, HOLDER_WORDS, NEGATORS, NOT_HEADS, QUANTIFIERS, SPATIAL,
    CATEGORIES, MASS, SYNONYMS, THING_WORDS, VAGUE, VERBS_MOVE, Lexicon as _Lexicon, Tok, _is_plural, _sing, _tokens, _words,
)
from osdag.llm.gaps import _questions
from osdag.llm.handover import mark
from osdag.llm.order import _order
from osdag.llm.pairing import _pair_places, _sorts  # noqa: F401
from osdag.llm.residue import residue
from osdag.llm.refer import (
    RESTRICTS as _RESTRICTS, agents, choices, drop_summaries, landmarks, mark_others, resolve_context, subtract_named,
)
from osdag.llm.reading import Question, Reading, Ref, _closure, _settle  # noqa: F401  (re-exported)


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
    words = [lex.aliases.get(w, w) for w in words]  # "the upper drawer" where an id says top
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
            if w != "afterwards" or i == 0 or words[i - 1] in (".", "!", "?", ";", ",", "and"):
                st += 1  # "afterwards" ending a clause ("close it afterwards") starts nothing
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

    found = _find_refs(words, lex, policy_clauses, clause_of, marks)
    refs = drop_summaries(words, found)
    also_used = {k for r in found if all(r is not x for x in refs) for k in range(r.first - 1, r.last + 1)} \
        | {k for k in range(n) if clause_of[k] in policy_clauses}  # a summary, how to hand over: read
    mark_others(words, refs)
    for r in refs:
        r.sentence, r.step = sentence[r.first], step[r.first]
    landmarks(words, refs, scene, [])
    mark(words, refs, lex)  # "give the apple to arm_b": before "to arm_b" is read as a restriction
    _roles(words, refs, lex, marks, clause_of)
    choices(words, refs)
    resolve_context(refs, words, lex)
    from osdag.llm.crew import left_out

    gone, crew_used, rd.excluded_words = left_out(words, lex)  # "arm_b is broken", "robots only": who may not work
    rd.excluded = tuple(sorted(gone))
    for r in refs:  # "the worker is on a break": the words say who may work, they name no thing
        if r.how in ("open", "open-mod") and set(range(r.first, r.last + 1)) <= crew_used:
            r.role = "landmark"
    for k, who, said in agents(words, refs, scene, skip=crew_used):
        refs[k].by, refs[k].by_words = who, said
    rd.refs = refs
    _pair_places(rd, words, lex, marks)
    _order(rd, words, marks, sentence, step, clause_of)
    subtract_named(refs, [o for o in scene.object_ids if o in lex.movables],
                   {o for r in refs if r.role == "place" for o in r.objects}, lex.containers, lex.colour)
    _questions(rd, lex, words)
    residue(rd, words, lex, marks, also_used | crew_used)  # every content word read by a pass, or asked
    _settle(rd, {})
    return rd


#: words that end a noun phrase the lexicon does not know
_NOT_IN_NP = DETERMINERS | SPATIAL | VERBS_MOVE | COLOURS | frozenset(
    "and or of with is are be that which to from then first last next before after except but not "
    "would could should will can may might must shall was were been am do does did have has had "
    "it them too also instead please where there here so one two three four five six seven eight "
    "nine ten both".split())


def _find_refs(words, lex: _Lexicon, policy_clauses, clause_of, marks) -> list[Ref]:
    n = len(words)
    refs: list[Ref] = []
    used = [False] * n
    # multiword ids and kinds first (longest match), then single words
    id_seqs = sorted(((ws, oid) for oid, ws in lex.id_words.items()), key=lambda x: -len(x[0]))
    kind_seqs = sorted(lex.kinds, key=len, reverse=True)
    syn_words = sorted({w for g in SYNONYMS for w in g} | HOLDER_WORDS | set(CATEGORIES), key=lambda w: -len(w.split()))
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
            elif _sing(w) in THING_WORDS and _is_plural(w) or (i and words[i - 1] in ("every", "each", "all")) \
                    or (i > 1 and words[i - 1] in COLOURS and words[i - 2] in ("every", "each", "all")):  # "every red thing"
                hit = (i, i, None, "everything", (w,))
            elif w in THING_WORDS and w != "stuff" and i and (words[i - 1] in COLOURS or words[i - 1] in ("the", "a", "an")):
                hit = (i, i, None, "thing", (w,))  # "the red thing": one of the things, which?
        if hit is None and w == "table" and i >= 2 and words[i - 2] in ("clear", "tidy") and words[i - 1] == "the":
            hit = (i, i, None, "everything", (w,))
        if hit is None and i + 1 < n and words[i + 1] == "one":  # "the bottom one": bottom_drawer
            named = [o for o, ws in lex.id_words.items() if len(ws) > 1 and w == ws[0]]
            if len(named) == 1:
                hit = (i, i + 1, (named[0],), "id", (w, "one"))
        if hit is None and w in ("one", "ones") and i and (words[i - 1] in COLOURS or words[i - 1] in ("other",) or (
                words[i - 1] == "the" and words[i + 1:i + 2] and (words[i + 1] in _RESTRICTS or words[i + 1] in lex.robots))):
            # "the red one", "the other ones", "the ones arm_a can reach": the kind said last
            hit = (i, i, None, "context", (w,))
        if hit is None and w in ("rest", "others", "remainder") and i and words[i - 1] == "the" \
                and words[i + 1:i + 2] != ["of"]:
            hit = (i, i, None, "everything", (w,))
        if hit is None and (w in ("it", "them") or w == "one" and i and words[i - 1] in ("that", "this")):
            hit = (i - (w == "one"), i, None, "pronoun", (w,))  # "on that one": as "on it"
        relative = i >= 2 and words[i - 1] in ("that", "which") and words[i - 2].isalpha() \
            and words[i - 2] not in DETERMINERS | SPATIAL | VERBS_MOVE  # "the bowl that matches"
        if hit is None and i and not relative and words[i - 1] in DETERMINERS | COLOURS and w.isalpha() \
                and w not in NOT_HEADS and w not in DETERMINERS and w not in COLOURS \
                and w not in SPATIAL and w not in VERBS_MOVE and w not in ADJECTIVES \
                and w not in ("and", "or", "of", "with", "is", "are", "be", "other", "same", "rest") \
                and w not in _NOT_IN_NP and not (i >= 2 and words[i - 2] in ("be", "is", "are", "was", "being")
                                                 and words[i - 1] in ("a", "an")):  # "be a dear": said of no thing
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
        quant = either_or = False
        vague: list[str] = []
        j = a - 1
        while j >= 0 and not used[j]:
            x = words[j]
            if x in COLOURS:
                colours.append(x)
            elif x in VAGUE and how != "id":  # the scene says no sizes or sides: asked
                vague.append(x)
            elif x == "colour" and j > 0 and words[j - 1] in ("own", "its", "their", "same", "matching"):
                pass  # "its own colour's bowl": part of the phrase
            elif x in QUANTIFIERS or x in ("only", "just"):
                quant = quant or x in QUANTIFIERS
            elif x in DETERMINERS or x in ADJECTIVES or x in (",", "and", "or"):
                if x in (",", "and", "or") and not (j > 0 and (words[j - 1] in COLOURS or words[j - 1] == "the")):
                    break
                either_or = either_or or x == "or"
            else:
                break
            start = j
            j -= 1
        while start < a and words[start] in (",", "and", "or"):
            start += 1
        plural = _is_plural(words[b]) or quant or words[b] == "ones" or len(colours) > 1 or words[b] in MASS
        if either_or and len(colours) > 1 and not _is_plural(words[b]):
            plural = False  # "the red or the green cube": one of them, which? (asked)
        r = Ref(start, b, " ".join(words[start:b + 1]), head=" ".join(head), plural=plural, how=how)
        r.vague = tuple(reversed(vague))
        if objs is not None and colours and any(lex.colour[o] and lex.colour[o] not in colours for o in objs):
            # "the green apple" where the apple is red: no such thing here (asked)
            r.how, r.head, r.objects, r.candidates = "kind", lex.kind[objs[0]], (), ()
        elif objs is not None:
            r.objects = objs
        elif how == "thing":  # one thing (of the colours said): the only one, else asked
            found = [o for o in lex.scene.object_ids if o in lex.movables and o not in lex.containers
                     and (not colours or lex.colour[o] in colours)]
            r.how, r.objects, r.candidates = "kind", tuple(found) if len(found) == 1 else (), tuple(found)
        elif how == "kind":
            found, r.how = lex.by_kind(head)
            if colours:
                found = [o for o in found if lex.colour[o] in colours]
            r.objects = tuple(found) if (plural or len(found) <= 1) else ()
            if not r.objects:
                r.candidates = tuple(found)
            r.plural = plural
        r._colours = colours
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
            r._colours = cols
            refs.append(r)
            for k in range(i, last + 1):
                used[k] = True
            i = last + 1
        else:
            i += 1
    refs.sort(key=lambda r: r.first)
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
                j = i + len(ws) - (1 if ws[-1] == "the" else 0)  # "not the cup": the phrase starts at "the"
                while j < n and words[j] not in (",", ";", ".", ":", "!", "?") and marks.get(j) != "then" \
                        and not _next_command(words, j):
                    negated_at[j] = True
                    j += 1
                break
        if words[i] == "leave" or words[i] == "keep":
            # leave X (where it is / alone): negated, up to the next command ("leave the
            # cup and put the apple into the box"); leave X open/closed: a state
            j = i + 1
            while j < n and words[j] not in (",", ";", ":", ".", "!", "?", "open", "closed", "shut", "opened") \
                    and marks.get(j) != "then" and not _next_command(words, j):
                j += 1
            if not (j < n and words[j] in ("open", "closed", "shut", "opened")):
                for k in range(i + 1, j):
                    negated_at[k] = True
        i += 1
    from osdag.llm.refer import robots_reach

    robots_reach(words, refs, lex)  # "the cubes on arm_b's side", "arm_b's cubes"
    last_openable: str | None = None
    last_theme: tuple[str, ...] = ()
    last_holder: tuple[str, ...] = ()
    for idx, r in enumerate(refs):
        if r.objects and r.how != "pronoun" and all(o in lex.holders for o in r.objects):
            last_holder = r.objects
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
        elif st is None:  # "the drawer must stay open", "the drawer should be left closed"
            tail3 = words[r.last + 1:r.last + 5]
            k = next((x for x in range(len(tail3)) if tail3[x] in ("open", "opened", "closed", "shut")), None)
            if k is not None and k > 0 and all(w in ("must", "should", "has", "to", "stay", "stays", "remain",
                                                     "remains", "be", "is", "left", "kept", "can")
                                               for w in tail3[:k]) \
                    and any(w in ("stay", "stays", "remain", "remains", "left", "kept", "be") for w in tail3[:k]):
                st = tail3[k] in ("open", "opened")
        if st is not None and (r.objects or r.candidates) and all(o in lex.openable for o in (r.objects or r.candidates)):
            r.role, r.state = "state", st
        elif r.how == "pronoun" and before in VERBS_MOVE and last_theme:
            r.role, r.objects = "theme", last_theme  # "take the cup and put it in the box"
        elif r.how == "pronoun" and before in SPATIAL and (r.objects or last_holder):
            # "… nearest to the green bowl goes into it", "open the drawer, put the banana in it"
            r.role, r.objects = "place", (r.objects or last_holder)
        elif r.how == "pronoun":
            r.role = "pronoun"
        elif negated_at[r.first] and before not in SPATIAL:
            r.role = "negated"
        elif after in ("stays", "stay", "remains", "remain") and r.last + 2 < n \
                and words[r.last + 2] in ("where", "put", "there", "untouched", "alone", "in"):
            r.role = "negated"  # "make sure the green cube stays where it is"
        elif before in SPATIAL or (before == "with" and any(w in ("match", "pair") for w in words[:r.first])) \
                or ((verb_before in ("pack", "fill", "load") or before in ("pack", "fill", "load"))
                    and not _place_follows(words, r.last + 1)):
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
                    or ("same colour" in mods and not r._colours) \
                    or re.match(r"(of|with|in|that has) (the )?(same|its|their|matching|own)\b", tail) \
                    or tail.startswith("whose colour") or tail.startswith(("that match", "which match")) \
                    or re.match(r"(that|which) (is|are) the same colour", tail) \
                    or words[max(0, r.first - 2):r.first] == ["same", "colour"] \
                    or (words[r.first - 1:r.first] == ["colour"] and words[r.first - 2:r.first - 1]
                        and words[r.first - 2] in ("own", "its", "their", "matching")) \
                    or tail.startswith(("matching", "that match", "which match")) \
                    or words[r.first:r.first + 3] in (["the", "same", "colour"], ["same", "colour"]):
                r.relation = "colour"
            if "each other" in mods or words[max(0, r.first - 2):r.first] == ["each", "other"]:
                r.relation = "swap"  # "each other's bowls": the holder of the other's colour
    # "by colour" anywhere in a sentence: its places are colour relations
    if "by colour" in text or "by their colour" in text or "by its colour" in text:
        for r in refs:
            if r.role == "place" and not r._colours:
                r.relation = "colour"


def _place_follows(words, j: int) -> bool:
    """Whether a place phrase (in / into / on …) follows in the clause from `j`:
    "load the cup and the banana into the box" loads the box, not the cup; a list of things
    joined by ", then the" shares the place said at its end ("pack the apple, then the
    banana, then the cup into the box")."""
    while j < len(words) and (words[j] not in (",", ";", ".", "!", "?") or (
            words[j] == "," and words[j + 1:j + 2] in (["then"], ["and"]) and words[j + 2:j + 3] in (["the"], ["a"], ["an"]))):
        if words[j] in SPATIAL and words[j] != "to":
            return True
        j += 1
    return False


def _next_command(words, j: int) -> bool:
    """Whether a new command starts at `j`: "and put ...", "but move ...", "and then"."""
    return words[j] in ("and", "but", "or") and j + 1 < len(words) and (
        words[j + 1] in VERBS_MOVE or words[j + 1] in ("then", "close", "shut", "open", "leave", "keep"))
