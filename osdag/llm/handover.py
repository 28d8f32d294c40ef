"""Handoffs the instruction asks for: "give the apple to the other arm", "hand the cup
(over) to arm_b", "arm_a passes the apple to arm_b, and arm_b puts it in the box".

`mark` finds such a phrase before the roles are read (so "to arm_b" is not read as "the
apple closest to arm_b") and notes on the theme's `Ref` who gives (`hand_from`, None: not
said) and who receives (`hand_to`: a robot id, "other" for "the other arm", "" for an id
of no robot here). `settle` resolves them against the scene once the reading is done: the
giver not said is the one robot that reaches the object and can hand it to the receiver;
"the other arm" is the one robot that is not the giver. Anything else is a question naming
the phrase: a handoff asked for is never dropped. A robot named to place what it cannot
reach ("have arm_b put the apple in the box") gets the object handed over by the one
robot that reaches it and can hand it to it (where the scene has a handoff point for the
two); otherwise the compiler says who reaches it.
"""

from __future__ import annotations

GIVE = frozenset("give gives giving hand hands handing pass passes passing".split())
_OTHER_HEADS = frozenset("arm arms robot robots".split())
_PUT = frozenset("put puts places place drops drop sets set moves move stores store".split())


def mark(words, refs, lex) -> None:
    """Note the handoffs the words ask for on their theme refs (see the module)."""
    from osdag.llm.refer import _looks_like_an_id

    n = len(words)
    objects = {o.lower() for o in lex.scene.object_ids}
    for i, w in enumerate(words):
        if w not in GIVE:
            continue
        theme = next((r for r in refs if r.first in (i + 1, i + 2) and r.role == "theme"), None)
        if theme is None or (theme.first == i + 2 and words[i + 1] not in ("over", "off")):
            continue
        k = theme.last + 1
        if k < n and words[k] in ("over", "off"):
            k += 1
        if k + 1 >= n or words[k] != "to":
            continue
        t = words[k + 1]
        if t in lex.robots:
            to, end = lex.robots[t], k + 1
        elif t == "the" and words[k + 2:k + 3] == ["other"] and words[k + 3:k + 4] and words[k + 3] in _OTHER_HEADS:
            to, end = "other", k + 3
        elif _looks_like_an_id(t) and t not in objects:
            to, end = "", k + 1
        else:
            continue
        theme.hand_to, theme.hand_words = to, " ".join(words[k + 1:end + 1])
        theme.hand_from = lex.robots[words[i - 1]] if i and words[i - 1] in lex.robots else None
        theme.used = theme.used + tuple(range(i - (theme.hand_from is not None), i)) + tuple(range(theme.last + 1, end + 1))
        j = end + 1  # "…, and arm_b puts it in the box": who puts it away, said after
        while j + 1 < n and words[j] not in ".;!?":
            if words[j] in lex.robots and words[j + 1] in _PUT:
                theme.hand_then = lex.robots[words[j]]
                theme.used = theme.used + (j,)
                break
            j += 1


def _reachers(lex, obj: str) -> list[str]:
    return [r.id for r in lex.scene.robots if lex.g.pick_skill(r.id) and obj in lex.g.reach.get(r.id, ())]


def _giver(lex, obj: str, to: str) -> list[str]:
    """The robots that reach `obj` and can hand it to `to`."""
    return [g for g in _reachers(lex, obj) if g != to and to in lex.g.handoff_edges.get(g, ())]


def settle(rd, lex) -> None:
    """Resolve the marked handoffs into `rd.chains` (object → giver, receiver), asking where
    the scene does not settle them; and hand over to a named robot that cannot reach."""
    from osdag.llm.questions import either
    from osdag.llm.reading import Question
    from osdag.llm.skipped import _verbatim

    rd.chains = {}
    machines = [r.id for r in lex.scene.robots if r.kind.lower() != "human"]
    asked = {q.key for q in rd.questions}

    def ask(key, phrase, options, text):
        if key not in asked:
            asked.add(key)
            rd.questions.append(Question(key, "members", _verbatim(rd.instruction, phrase), tuple(options),
                                         many=False, user="missing", text=text))

    for i, r in enumerate(rd.refs):
        if r.hand_to is None or not r.objects:
            continue
        phrase = _verbatim(rd.instruction, r.hand_words)
        if r.hand_to == "":
            ask(f"hand:{i}", r.hand_words, machines,
                f"'{phrase}' is no robot here; the robots are {either(machines, 'and')}: which should take "
                f"{either(list(r.objects), 'and')}?")
            continue
        if r.hand_to == "other":
            givers = {r.hand_from} if r.hand_from else {g for o in r.objects for g in _reachers(lex, o)}
            others = [m for m in machines if m not in givers]
            if len(givers) != 1 or len(others) != 1:
                ask(f"hand:{i}", r.hand_words, others or machines,
                    f"'{phrase}' could be {either(others or machines)}: which should take "
                    f"{either(list(r.objects), 'and')}?")
                continue
            r.hand_to = others[0]
        for o in r.objects:
            if r.hand_from is None:
                cands = _giver(lex, o, r.hand_to)
                if len(cands) != 1:
                    who = either(_reachers(lex, o), 'and') or "no robot"
                    ask(f"from:{i}", r.hand_words, cands or machines,
                        f"who should hand {o} to {r.hand_to}? {o} is reached by {who}"
                        + ("" if cands else f"; none of them can hand it to {r.hand_to} here (no handoff point for them)"))
                    continue
            chain = (r.hand_from or _giver(lex, o, r.hand_to)[0], r.hand_to)
            doer = rd.agents.get(o) or r.hand_then
            if doer is not None and doer != chain[-1]:
                ask(f"from:{i}", r.hand_words, machines,
                    f"{o} is handed to {chain[-1]}, but the instruction has {doer} put it away: which "
                    f"robot should put it away?")
                continue
            rd.chains[o] = chain
    for o, doer in rd.agents.items():
        if o in rd.chains or o not in rd.moved or o in lex.g.reach.get(doer, ()):
            continue
        cands = _giver(lex, o, doer)
        if len(cands) == 1:  # "have arm_b put the apple …": arm_a reaches it and hands it over
            rd.chains[o] = (cands[0], doer)
