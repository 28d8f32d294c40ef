"""What a noun phrase refers to, beyond its own words: the rest, a landmark, a summary, "it".

Passes over the reader's references (`osdag.llm.instruction.Ref`), each from the
instruction's words and the scene's objects (positions included), never its goal:

* **the rest** — "everything else", "the rest", "the others", "the other cubes", "the
  remaining cubes": what the phrase would name, less what the instruction names elsewhere
  (`others`, settled in `subtract_named`);
* **landmarks** — "the cube next to / near / beside / closest to the blue bowl": the
  candidate nearest the landmark, when it is clearly nearest (under `CLEAR` × the next
  one's distance); the landmark itself is neither moved nor a place (role `landmark`);
  "the bowl closest to it": "it" is the one thing named last;
* **a robot's things** — "arm_b's cubes", "the cubes on arm_b's side", "the cubes that
  arm_b can reach": what that robot reaches (`robots_reach`);
* **one or the other** — "the red cube or the green cube": one phrase with both as
  candidates, asked (`choices`), never both moved;
* **summaries** — "two things: the spoon and the cup": the phrase before the colon is
  what the list after it says (dropped);
* **reciprocals** — "the blue and yellow cubes go in each other's bowls": a place of
  relation `swap` (each theme into the holder of the other's colour);
* **"the red one"** — the kind of the last thing (or, for a place, the last place) named
  (`resolve_context`).
"""

from __future__ import annotations

from osdag.model import distance

__all__ = ["mark_others", "landmarks", "choices", "robots_reach", "drop_summaries", "subtract_named", "resolve_context", "agents", "CLEAR"]

#: how much nearer the nearest candidate must be than the next to be "the one next to" it
CLEAR = 0.75
#: words that start a restriction after "the one(s)" ("the ones that …", "the one on …")
RESTRICTS = frozenset("that which who on in near closest nearest next beside by lying sitting".split())
NEAR = (("next", "to"), ("close", "to"), ("closest", "to"), ("nearest", "to"), ("near", "to"), ("near",),
        ("beside",), ("by",), ("nearest",), ("closest",), ("against",))
FILL = frozenset("lying sitting standing placed located resting sits lies stands rests that which is are the one "
                 "right just directly".split())


def mark_others(words, refs) -> None:
    """Flag 'everything else', 'the rest', 'the others', 'the other cubes' (`others`)."""
    n = len(words)
    for r in refs:
        after = words[r.last + 1] if r.last + 1 < n else ""
        mods = words[r.first:r.last]
        pre = words[max(0, r.first - 3):r.first]
        if r.how == "everything" and after == "else":
            r.others = True
        elif any(m in ("other", "remaining") for m in mods) and "each" not in mods:
            r.others = True
        elif pre[-2:] == ["rest", "of"] or pre[-3:-1] == ["rest", "of"]:
            r.others = True


def subtract_named(refs, movables, places_named, containers=(), colour_of=None) -> None:
    """The objects of each `others` phrase, less those named by the instruction's other phrases."""
    named = {o for r in refs if not r.others and r.how != "everything" for o in r.objects}
    for r in refs:
        if not r.others:
            continue
        if r.how in ("everything", "rest"):  # the small things, as "everything" (not the containers)
            base = [o for o in movables if o not in places_named and o not in containers] or \
                [o for o in movables if o not in places_named]
            if r._colours and colour_of is not None:  # "the other red things"
                base = [o for o in base if colour_of[o] in r._colours]
        else:
            base = list(r.objects or r.candidates)
        r.objects = tuple(o for o in base if o not in named)
        r.candidates = ()
        if r.how == "everything":
            r.how = "rest"


def landmarks(words, refs, scene, questions_out: list, only=None) -> None:
    """'the cube next to the blue bowl': the candidate nearest the landmark (`only`: for
    these refs alone)."""
    from osdag.llm.questions import either

    n = len(words)
    for i, r in enumerate(refs[:-1]):
        if only is not None and all(r is not x for x in only):
            continue
        k = r.last + 1
        while k < n and words[k] in FILL:
            k += 1
        rel = next((m for m in NEAR if tuple(words[k:k + len(m)]) == m), None)
        if rel is None:
            continue
        k += len(rel)
        while k < n and words[k] in ("the", "a", "an"):
            k += 1
        land = next((x for x in refs[i + 1:] if x.first <= k <= x.last), None)
        if land is not None and land.how == "pronoun" and not land.objects:
            # "the bowl closest to it": the one thing named last before the phrase; two named
            # before it in its sentence ("the red cube in the blue bowl, and the cube next to it"): asked
            said = {x.objects for x in refs[:i] if len(x.objects) == 1 and x.sentence == r.sentence
                    and x.role in ("theme", "place")}
            before = next((x for x in reversed(refs[:i]) if len(x.objects) == 1), None)
            if len(said) > 1:
                r.objects, r.candidates = (), tuple(r.objects or r.candidates)
                r.text = " ".join(words[r.first:land.last + 1])
                continue
            if before is not None:
                land.objects = before.objects
        if land is None or len(land.objects) != 1:
            continue
        pool = [o for o in (r.objects or r.candidates) if o != land.objects[0]]
        if not pool:
            continue
        at = scene.object(land.objects[0]).position
        ranked = sorted(pool, key=lambda o: distance(scene.object(o).position, at))
        land.role = "landmark"
        r.used = r.used + tuple(range(r.last + 1, land.first))  # "lying next to the": the relation read
        d0 = distance(scene.object(ranked[0]).position, at)
        d1 = distance(scene.object(ranked[1]).position, at) if len(ranked) > 1 else float("inf")
        if d0 < CLEAR * d1:
            r.objects, r.candidates = (ranked[0],), ()
        else:
            r.objects, r.candidates = (), tuple(ranked[:2])
            questions_out.append((i, f"'{r.text} {' '.join(rel)} {land.text}': {ranked[0]} and {ranked[1]} "
                                     f"are about as near: {either(ranked[:2])}?"))


def _near_each(words, refs) -> None:
    """'each block onto the tray nearest to it', 'into the bowl right next to it': a place
    of relation `near` — each thing into the holder of that kind nearest to it."""
    for r in refs:
        if r.role != "place":
            continue
        k = r.last + 1
        while k < len(words) and words[k] in ("right", "just", "directly", "that", "is"):
            k += 1
        rel = next((m for m in NEAR if tuple(words[k:k + len(m)]) == m), None)
        if rel is None:
            continue
        e = k + len(rel)
        if words[e:e + 1] and words[e] in ("it", "them", "each"):
            r.relation, r.used = "near", r.used + tuple(range(r.last + 1, e + 1))
            for x in refs:
                if x.first == e:
                    x.role, x.objects = "landmark", ()


def choices(words, refs) -> None:
    """'the red cube or the green cube': one of them, which? — one phrase with both as
    candidates (asked), never both moved."""
    for a, b in zip(refs, refs[1:]):
        between = words[a.last + 1:b.first]
        if a.role == b.role == "theme" and "or" in between and all(x in ("or", ",", "the", "a", "an") for x in between) \
                and a.objects and b.objects and not a.plural and not b.plural:
            a.candidates, a.objects = tuple(dict.fromkeys(a.objects + b.objects)), ()
            a.text, a.last, a.how = " ".join(words[a.first:b.last + 1]), b.last, "kind"
            b.role, b.objects = "landmark", ()


def robots_reach(words, refs, lex) -> None:
    """'the cubes on arm_b's side', 'arm_b's cubes', 'the cubes that arm_b can reach',
    'the cubes closest to arm_a': what that robot reaches."""
    for r in refs:
        got = _robot_of(words, r, lex) if r.hand_to is None else None  # "give X to arm_b": no restriction
        rid, span = got if got is not None else (None, ())
        if rid is not None and (r.objects or r.candidates) and _by_distance(words, r, lex, rid, span):
            continue  # "the cube closest to arm_b", "the two cubes furthest from arm_a": by the robot's base
        if rid is not None and (r.objects or r.candidates):
            r.used = r.used + span  # "on arm_b's side", "that arm_b can reach": read
            r.objects = tuple(o for o in r.objects if o in lex.g.reach[rid])
            r.candidates = tuple(o for o in r.candidates if o in lex.g.reach[rid])
            if not r.plural and not r.objects and len(r.candidates) == 1:
                r.objects, r.candidates = r.candidates, ()


def _by_distance(words, r, lex, rid, span) -> bool:
    """'the cube closest to arm_b' (one), 'the two cubes furthest from arm_a' (a count): the
    candidates ranked by distance from the robot's base, the clearly nearest (farthest)
    taken, else the two asked about. False: no superlative, or a plural with no count
    ("the cubes closest to arm_a" are the ones it reaches)."""
    from osdag.llm.gaps import _count_before

    said = {words[k] for k in span}
    far = bool(said & {"furthest", "farthest"})
    if not far and not said & {"closest", "nearest"}:
        return False
    n = _count_before(words, r) if r.plural else 1
    if n is None:
        return False
    base = next(x.base for x in lex.scene.robots if x.id == rid)
    pool = list(r.objects or r.candidates)
    ranked = sorted(pool, key=lambda o: distance(lex.scene.object(o).position, base), reverse=far)
    d = [distance(lex.scene.object(o).position, base) for o in ranked]
    r.used = r.used + span
    if len(ranked) <= n or (d[n - 1] < CLEAR * d[n] if not far else d[n] < CLEAR * d[n - 1]):
        r.objects, r.candidates = tuple(ranked[:n]), ()
    else:
        r.objects, r.candidates = (), tuple(ranked[:n + 1])
    return True


#: words after a robot's id that say what it reaches ("that arm_b can reach", "on arm_b's side")
REACH_AFTER = (("can", "reach"), ("could", "reach"), ("reaches",), ("can", "get", "to"), ("side",), ("s", "side"),
               ("is", "able", "to", "reach"), ("can", "grab"), ("can", "get"))


def _robot_of(words, r, lex) -> tuple[str, tuple[int, ...]] | None:
    """The robot a phrase is restricted to by the words around it, and the positions of
    the words read for it (`Ref.used`), or None. "the cubes that arm_b cannot reach" is
    none: the negation is not read here (the residue check asks)."""
    if r.first and words[r.first - 1] in lex.robots and (r.first < 2 or words[r.first - 2] not in (",",)):
        return lex.robots[words[r.first - 1]], (r.first - 1,)  # "arm_a's cubes"
    k = r.last + 1
    while k < len(words) and k <= r.last + 5 and words[k] in (
            "on", "at", "near", "by", "from", "closest", "nearest", "next", "to", "within", "the", "side", "of",
            "reach", "that", "which", "in", "front", "are", "is", "lie", "lying", "sit", "sitting", "furthest",
            "farthest"):
        k += 1
    if not (k < len(words) and words[k] in lex.robots):
        return None
    end = k + 1
    for tail in REACH_AFTER:
        if tuple(words[end:end + len(tail)]) == tail:
            end += len(tail)
            break
    else:
        if k == r.last + 1 or words[end:end + 1] and words[end] in ("can", "could", "cannot", "t", "not", "doesn",
                                                                   "isn", "won"):
            return None  # "… that arm_b cannot reach", "… can't reach": not the robot's things
    return lex.robots[words[k]], tuple(range(r.last + 1, end))


def drop_summaries(words, refs) -> list:
    """'two things: the spoon and the cup': the phrase before the colon says what follows."""
    out = []
    n = len(words)
    for i, r in enumerate(refs):
        if r.how == "everything":
            k = r.last + 1
            while k < n and words[k] not in (":", ".", ";", "!", "?"):
                k += 1
            if k < n and words[k] == ":" and any(x.first > k for x in refs[i + 1:]):
                continue
            if r.first == r.last and words[r.first] in ("all", "both") and words[r.first - 1] in (",", ":") and out \
                    and not any(x in (".", ";", "!", "?") for x in words[out[-1].last:r.first]):
                continue  # "the banana, then the apple, then the cup, all into the box": the list said
        out.append(r)
    return out


#: words for a person, and for a robot, as the subject of a clause ("the person should put …")
PERSON_WORDS = frozenset("person human worker operator someone somebody colleague".split())
ROBOT_WORDS = frozenset("robot arm machine".split())
_CLAUSE_END = frozenset(".;!?")
#: what a robot named beside a command does to its things ("with arm_c handling …")
_DOING = frozenset("handling handle handles doing taking moving putting carrying".split())


def _looks_like_an_id(word: str) -> bool:
    """A word written as an id (a letter and an underscore or a digit: arm_c, robot3)."""
    return any(c.isalpha() for c in word) and ("_" in word or any(c.isdigit() for c in word))


def agents(words, refs, scene, skip=()) -> list[tuple[int, tuple[str, ...], str]]:
    """Who does what: for each theme in a clause whose subject is a person ("the person
    should put …"), a robot ("the robot takes care of …", when the scene has one) or a
    robot's id, the robots that word can mean: (ref index, robot ids, the words). One id:
    that robot carries it (`via`); several people, or none, or an id of no robot here
    ("have arm_c put …"): a question. "The robot" among
    several arms fixes nothing (reach decides)."""
    humans = tuple(r.id for r in scene.robots if r.kind.lower() == "human")
    machines = tuple(r.id for r in scene.robots if r.kind.lower() != "human")
    ids = {r.id.lower(): r.id for r in scene.robots}
    objects = {o.lower() for o in scene.object_ids}
    n = len(words)
    subjects = []  # (start, position, robots)
    for i, w in enumerate(words):
        if i in skip:
            continue  # "no robot but arm_a and arm_b may work": who may, not who does (`osdag.llm.crew`)
        det = i and words[i - 1] in ("the", "a", "one")
        if w in PERSON_WORDS and (i == 0 or det or words[i - 1] in _CLAUSE_END | {","}):
            who = humans
        elif w in ROBOT_WORDS and (i == 0 or det or words[i - 1] in _CLAUSE_END | {","}):
            if len(machines) != 1:
                continue  # several: reach decides which
            who = machines
        elif w in ids:
            who = (ids[w],)
        elif _looks_like_an_id(w) and w not in objects:
            who = ()  # "Have arm_c put …" with no arm_c here: asked, never dropped
        else:
            continue
        start = i - 1 if det else i
        if who is not None and w not in PERSON_WORDS | ROBOT_WORDS and i and words[i - 1] in ROBOT_WORDS:
            start = i - 2 if i > 1 and words[i - 2] in ("the", "a", "one") else i - 1  # "the robot arm_b"
        if words[i + 1:i + 2] and (words[i + 1] in ("is", "are", "was", "has", "had", "isn") and not (
                words[i + 2:i + 3] and (words[i + 2] in _DOING or words[i + 2] in ("to", "going", "putting")))
                or words[i + 1] in ("cannot", "won") or words[i + 1:i + 3] == ["can", "t"]):
            continue  # "arm_b is broken, so …", "the person has gone home": about the robot, not who does it
        # the subject of its clause: nothing but a determiner (or "have", "let") before it
        if start > 0 and words[start - 1] not in _CLAUSE_END | {",", "and", "then", "while", "have", "let", "so",
                                                                 "get", "ask", "tell"}:
            continue
        subjects.append((start, i, who))
    out = []
    for i, w in enumerate(words):  # "the cup should be put in the bowl by arm_b": the agent of a passive
        vocative = w in ids and i and words[i - 1] == "," and (i + 1 == n or words[i + 1] in _CLAUSE_END)
        if vocative or w in ids and i and words[i - 1] == "by" and i >= 2 and any(
                r.last == i - 2 and r.role == "place" for r in refs):  # "…, arm_a.": who is spoken to
            c0 = i - 1 if vocative else i
            while c0 > 0 and words[c0 - 1] not in _CLAUSE_END | ({","} if not vocative else set()):
                c0 -= 1
            for x, r in enumerate(refs):
                if r.role == "theme" and c0 <= r.first < i:
                    out.append((x, (ids[w],), w if vocative else f"by {w}"))
                    r.used = r.used + (i - 1, i)
    for i, w in enumerate(words):
        if w not in ids or i + 1 >= n:
            continue
        if words[i - 1:i] == ["with"] and words[i + 1] in _DOING:  # "…, with arm_c handling the purple ones"
            j = i + 2
            while j < n and words[j] not in _CLAUSE_END | {","}:
                j += 1
            mine = [x for x, r in enumerate(refs) if r.role == "theme" and i < r.first < j]
        elif words[i + 1] in _DOING | {"do", "does", "take", "takes", "deal"} and any(
                x in ("it", "that", "this", "them", "those") for x in words[i + 2:i + 5]):  # "let arm_c do it"
            s0 = i
            while s0 > 0 and words[s0 - 1] not in ".!?":
                s0 -= 1
            mine = [x for x, r in enumerate(refs) if r.role == "theme" and s0 <= r.first < i]
        else:
            continue
        for x in mine:
            out.append((x, (ids[w],), w))
            refs[x].used = refs[x].used + (i, i + 1)
    for k, (start, i, who) in enumerate(subjects):
        j = i + 1
        stop = subjects[k + 1][0] if k + 1 < len(subjects) else n
        while j < min(n, stop) and words[j] not in _CLAUSE_END:
            j += 1
        for x, r in enumerate(refs):
            if r.role == "theme" and i < r.first < j:
                out.append((x, who, " ".join(words[start:i + 1])))
                r.used = r.used + tuple(range(start, i + 1))  # the subject: read
    return out


def resolve_context(refs, words, lex) -> None:
    """'the red one', 'green, orange and yellow': the kind of the last theme named."""
    last_kind: tuple[str, ...] | None = None
    last_place_kind: tuple[str, ...] | None = None
    for r in refs:
        if r.how in ("kind", "synonym") and r.role in ("theme", "negated"):
            last_kind = tuple(r.head.split())
        if r.how in ("kind", "synonym") and r.role == "place":
            last_place_kind = tuple(r.head.split())
        if r.how == "context" and r.role == "place" and last_place_kind is not None:
            # "… into the red one": the kind of the last place named
            found, _ = lex.by_kind(last_place_kind) or ([], "")
            found = [o for o in found if not r._colours or lex.colour[o] in r._colours]
            r.objects, r.candidates = (tuple(found), ()) if r.plural or len(found) <= 1 else ((), tuple(found))
            continue
        if r.how == "context":
            if last_kind is None:
                # no kind named before: the movable things of these colours (a bowl of
                # that colour only when no smaller thing has it)
                found = [o for o in lex.scene.object_ids if o in lex.movables
                         and (not r._colours or lex.colour[o] in r._colours)]
                things = [o for o in found if o not in lex.containers]
                found = things if r.role == "theme" and things else found
            else:
                found, _ = lex.by_kind(last_kind) or ([], "")
                found = [o for o in found if not r._colours or lex.colour[o] in r._colours]  # "the ones …": all
            if not r.plural and len(found) > 1:  # "the red one" and two red things: asked
                r.objects, r.candidates = (), tuple(found)
            else:
                r.objects = tuple(found)
    _near_each(words, refs)
    for k, r in enumerate(refs):  # "every red thing except the bowl": the one of them of those colours
        if r.role == "negated" and not r.objects and len(r.candidates) > 1:
            cols = next((x._colours for x in reversed(refs[:k]) if x.role == "theme" and x._colours), None)
            fit = [o for o in r.candidates if cols and lex.colour[o] in cols]
            if len(fit) == 1:
                r.objects, r.candidates = tuple(fit), ()
    late = [r for r in refs if r.how == "context" and r.head in ("one", "ones")]
    if late:  # "the ones arm_a can reach", "the one next to the box": their kind is known now
        robots_reach(words, late, lex)
        landmarks(words, refs, lex.scene, [], only=late)
