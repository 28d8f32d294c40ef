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
        elif after[:1] and after[0] in ("is", "are", "has", "was", "must", "should", "can", "cannot", "needs", "isn"):
            rest = after[1:]
            neg = after[0] == "cannot" or rest[:1] in (["not"], ["t"])
            nxt = next((x for x in rest if x not in ("not", "t", "right", "now")), "")
            if any(x in UNAVAILABLE for x in rest) or rest[:2] == ["being", "serviced"] or (neg and nxt in _DOING):
                said = who  # "arm_b is broken", "arm_a must not move", "arm_a can't be used"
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
