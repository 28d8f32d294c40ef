"""Who may do the work: robots and people the instruction leaves out, or the only ones it allows.

Read from the words and the scene's robots (their ids, which are human), never its goal:

* **left out** — a robot or person said to be unavailable ("arm_b is broken", "arm_c is
  offline", "the worker is on a break", "the person has gone home", "arm_a can't be
  used"), or kept out ("without arm_c", "without using arm_b", "keep arm_b out of the
  way", "don't let arm_b touch anything", "arm_a must not move", "no humans", "any arm
  except arm_a");
* **the only ones** — "only arm_b should work", "use only arm_a", "using arm_b only",
  "robots only", "nobody but arm_b", "no robot but arm_a and arm_b".

`left_out(words, lex)` gives the robot ids left out and the token positions read for it
(the residue check counts them as read). The read method plans on the scene without them
(`without`), so no task and no hand-over goes to them; a plan the others cannot make is
refused with the reason, never written.
"""

from __future__ import annotations

from dataclasses import replace

from osdag.model import Scene

#: predicates that say a robot or person cannot work now
UNAVAILABLE = frozenset("broken offline busy away unavailable serviced servicing maintenance break gone home rest "
                        "charging elsewhere down off out sick absent resting".split())
PEOPLE = frozenset("person people human humans worker workers operator".split())
MACHINES = frozenset("robot robots arm arms machine machines".split())
_STOP = frozenset(".;!?:,")
#: what a robot kept out would do ("don't let arm_b touch …", "arm_a must not move")
_DOING = frozenset("be move work help do touch handle take participate used".split())


def _clause(words, k: int) -> tuple[int, int]:
    a = b = k
    while a > 0 and words[a - 1] not in _STOP:
        a -= 1
    while b + 1 < len(words) and words[b + 1] not in _STOP:
        b += 1
    return a, b


def _who(words, k: int, lex) -> tuple[set[str], int] | None:
    """The robots the word at `k` names and where the naming ends: an id, "the person",
    "the worker", "humans", "robots" — or None."""
    humans = {r.id for r in lex.scene.robots if r.kind.lower() == "human"}
    machines = {r.id for r in lex.scene.robots if r.kind.lower() != "human"}
    w = words[k]
    if w in lex.robots:
        got, end = {lex.robots[w]}, k
        while end + 2 < len(words) and words[end + 1] in ("and", "or", ",") and words[end + 2] in lex.robots:
            got.add(lex.robots[words[end + 2]])  # "arm_a and arm_b"
            end += 2
        return got, end
    if w in PEOPLE:
        return set(humans), k
    if w in MACHINES:
        return set(machines), k
    return None


_COPULAS = frozenset("is are has was must should can cannot needs isn".split())
#: words between the copula and the predicate that change nothing ("is currently broken")
_ADVERBS = frozenset("right now currently still again today presently".split())


def _unavailable(after) -> bool | None:
    """Whether the words after a robot ("is broken", "is not busy", "should put …") say it
    cannot work: the predicate next to the copula or modal, turned round by a negation
    ("not", "isn't", "no longer"); a word of the rest of the clause ("put it down") says nothing.
    True: left out; False: said to be able to work ("is not broken"); None: neither."""
    rest = list(after[1:])
    neg = after[0] in ("cannot", "isn") or rest[:1] in (["not"], ["t"], ["never"])
    while rest and rest[0] in ("not", "t", "never"):
        rest = rest[1:]
    if rest[:2] == ["no", "longer"]:
        neg, rest = True, rest[2:]
    while rest and rest[0] in _ADVERBS:
        rest = rest[1:]
    if not rest:
        return None
    if after[0] in ("must", "should", "can", "cannot") and neg:
        return True if rest[0] in _DOING else None  # "arm_a can't be used", "arm_a must not move"
    if after[0] in ("must", "should", "can", "cannot", "needs") and rest[0] == "be":
        rest = rest[1:]  # "arm_b needs to be serviced", "arm_b must be charging"
    if after[0] == "needs" and rest[:1] == ["to"]:
        rest = rest[1:]
    if rest[:1] == ["being"]:
        rest = rest[1:]
    if after[0] in ("needs", "has", "is") and rest[:1] in (["a"], ["an"], ["some"]) and len(rest) > 1:
        rest = rest[1:]  # "arm_b needs a rest", "arm_b is on a break" (below)
    if rest[:1] in (["switched"], ["turned"], ["powered"], ["shut"], ["broken"]) and rest[1:2] in (
            ["off"], ["down"], ["out"]):
        rest = rest[1:]  # "arm_b is switched off", "arm_b is powered down"
    if after[0] == "needs" and rest[:1] in (["repair"], ["repairs"], ["charge"], ["recharging"], ["fixing"]):
        rest = ["broken"]
    if rest[:1] in (["off"], ["back"]) and "break" in rest[1:4] or rest[:1] == ["back"] and len(rest) < 3:
        return None if neg else False  # "arm_c is off its break", "arm_c is back": at work again
    if after[0] == "has" and rest[:1] == ["gone"]:
        said = True  # "the person has gone home"
    elif rest[0] in ("on", "at") and any(x in ("break", "lunch", "leave", "holiday", "vacation") for x in rest[1:4]):
        said = True  # "arm_b is on a break"
    elif rest[:3] == ["out", "of", "order"] or rest[:3] == ["out", "of", "service"]:
        said = True
    else:
        said = rest[0] in UNAVAILABLE and not (rest[0] in ("out", "off", "down") and len(rest) > 1
                                              and rest[1] not in ("now", "today", "for"))
    if not said:
        return None
    return not neg


def left_out(words, lex) -> tuple[set[str], set[int], str]:
    """The robot ids the words leave out, the positions read for it, and the first words
    that say so."""
    everyone = {r.id for r in lex.scene.robots}
    out: set[str] = set()
    used: set[int] = set()
    first = ""
    n = len(words)
    for k in range(n):
        got = _who(words, k, lex)
        if got is None:
            continue
        who, end = got
        a, b = _clause(words, k)
        before, after = words[a:k], words[end + 1:b + 1]
        said = None
        if after[:2] in (["isn", "t"], ["in", "t"], ["aren", "t"]):  # "isn't" (read "in t" by the spelling pass)
            after = ["is", "not"] + after[2:]
        if after[:1] == ["but"]:
            continue  # "no robot but arm_a …": read at arm_a
        if before[-1:] in (["only"], ["just"]) or after[:1] == ["only"] or before[-2:] in (
                ["nobody", "but"], ["none", "but"]) or before[-3:] in (["no", "robot", "but"], ["no", "one", "but"],
                                                                   ["no", "arm", "but"], ["no", "robots", "but"]):
            said = everyone - who  # "only arm_b", "using arm_b only", "nobody but arm_b", "no robot but arm_a"
        elif before[-1:] and before[-1] in ("without", "no", "except", "not") or before[-2:] == ["without", "using"]:
            said = who  # "without arm_c", "no humans", "any arm except arm_a"
        elif (before[-1:] == ["keep"] or before[-2:] == ["keep", "the"]) and "out" in after \
                or before[-3:] == ["do", "not", "let"] and after[:1] and after[0] in _DOING:
            said = who  # "keep arm_b out of the way", "don't let arm_b touch anything"
        elif after[:1] and after[0] in _COPULAS or words[end + 1:end + 2] == [","] and words[end + 2:end + 3] in (
                ["which"], ["who"]):
            if not after:  # "arm_b, which is broken, …": the relative clause says it
                a, b = _clause(words, end + 3)
                after = words[end + 3:b + 1]
            state = _unavailable(after) if after[:1] and after[0] in _COPULAS else None
            if state is False:  # "arm_b is not broken", "arm_c is off its break now": read, nobody left out
                used.update(range(a, b + 1))
            said = who if state else None
        if said:
            if not out:
                first = " ".join(words[a:b + 1])
            out |= said
            used.update(range(a, b + 1) if not any(x in ("put", "place", "move", "set") for x in words[a:k])
                        else range(max(a, k - 3), end + 1))
    return out, used, (first if out else "")


def without(scene: Scene, robots) -> Scene:
    """The scene without these robots (and the hand-over points that name them)."""
    gone = set(robots)
    if not gone:
        return scene
    return replace(scene, robots=tuple(r for r in scene.robots if r.id not in gone),
                   handoffs=tuple(h for h in scene.handoffs if h.giver not in gone and h.receiver not in gone))


def stuck(scene: Scene, gone, objects, said: str = ""):
    """A question when the robots left in reach none of some of `objects` (to pick), naming
    the ones left out ('arm_a'): which of them may do it after all? None when all is
    reachable."""
    from osdag.llm.ground import Grounding
    from osdag.llm.questions import Question, either

    g = Grounding(scene)
    rest = [r.id for r in scene.robots if r.id not in gone and g.pick_skill(r.id)]
    cannot = [o for o in objects if not any(o in g.reach.get(r, ()) for r in rest)]
    if not cannot:
        return None
    out = sorted(gone)
    return Question(said or " and ".join(out), "missing", out,
                    f"the instruction leaves {either(out, 'and')} out, and no other robot reaches "
                    f"{either(cannot, 'and')}: which of {either(out)} may do it after all (or none)?")
