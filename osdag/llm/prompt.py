"""The prompt Φ(I, {S(N_i)}, {A(N_i)}, σ): the instruction, grounded in the scene.

One compact text: the instruction I; each robot with the objects it reaches (from the
reach matrix R) and its skills; each skill with its preconditions and effects; the
objects with their state (a closed drawer); the handoff points; then what to answer
(the output schema by example) and the rules a valid answer keeps. The same builder
makes the prompt for both modes (`tasks`, `goals`); `grounded=False` drops the reach
and skill facts (the `--no-grounding` ablation) and `flat=True` asks for a task list
without dependencies (the paper's "w/o Graph").

`feedback(problems, answer)` is the text of a second request: the rejected answer and
each problem in words.

`token_count` estimates tokens without a tokenizer (word pieces and punctuation, the
way BPE tokenizers split JSON-ish text); it is within about 15 % of real tokenizers on
these prompts and is what provenance records unless a backend reports real counts.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass

from osdag.model import Scene
from osdag.llm.ground import Grounding


def token_count(text: str) -> int:
    """An estimate of the number of tokens in `text`.

    >>> token_count('{"object": "red_cube"}')
    11
    """
    n = 0
    for piece in re.findall(r"[A-Za-z]+|[0-9]|[^\sA-Za-z0-9]", text):
        n += 1 + (len(piece) - 1) // 8 if piece.isalpha() else 1
    return n


@dataclass(frozen=True)
class Prompt:
    system: str
    user: str
    mode: str

    @property
    def text(self) -> str:
        return self.system + "\n\n" + self.user

    @property
    def sha256(self) -> str:
        return hashlib.sha256(self.text.encode("utf-8")).hexdigest()

    @property
    def tokens(self) -> int:
        return token_count(self.text)

    def messages(self, extra: str | None = None) -> list[dict[str, str]]:
        user = self.user if not extra else self.user + "\n\n" + extra
        return [{"role": "system", "content": self.system}, {"role": "user", "content": user}]


SYSTEM = (
    "You plan work for a team of robots. Answer with one JSON object and nothing else."
)


def _fmt_point(p) -> str:
    return "(" + ", ".join(f"{x:.2f}" for x in p) + ")"


def _object_line(o) -> str:
    bits = [o.kind]
    if o.color:
        bits.insert(0, o.color)
    st = dict(o.state or {})
    if "open" in st:
        bits.append("open" if st.pop("open") else "closed")
    bits += [f"{k}={v}" for k, v in st.items()]
    return f"- {o.id}: {' '.join(bits)}"


def scene_facts(scene: Scene, *, grounded: bool = True) -> str:
    """The scene part of Φ: robots, what they reach, skills, objects and their state."""
    g = Grounding(scene)
    out = ["Robots:"]
    for r in scene.robots:
        line = f"- {r.id} ({r.kind}): skills {', '.join(r.skills)}"
        if grounded:
            line += f"; reaches {', '.join(g.reach[r.id]) or 'nothing'}"
        out.append(line)
    if grounded:
        out.append("Skills (needs -> effect):")
        used = dict.fromkeys(s for r in scene.robots for s in r.skills)
        for name in used:
            sk = scene.skills.get(name)
            if sk is None:
                continue
            dest = "(destination)" if sk.needs_destination else ""
            out.append(
                f"- {name}{dest}: {', '.join(sk.preconditions) or 'nothing'} -> "
                f"{', '.join(sk.effects) or 'nothing'}"
            )
    out.append("Objects:")
    out += [_object_line(o) for o in scene.objects]
    if grounded:
        hand = []
        for giver, rcvs in g.handoff_edges.items():
            for rcv in rcvs:
                hand.append(f"- {giver} -> {rcv} at {_fmt_point(scene.handoff_point(giver, rcv))}")
        if hand:
            out.append("Handoff points (both robots reach them):")
            out += hand
    return "\n".join(out)


def goal_facts(scene: Scene, *, grounded: bool = True) -> str:
    """The scene part of Φ for goals mode: the model says only what goes where, so it
    gets the objects and their state; robots are named (OSDAG assigns them by reach,
    and inserts handoffs and openings itself), their reach and skills left out."""
    g = Grounding(scene)
    out = [f"Robots: {', '.join(scene.robot_ids)} (assigned by OSDAG from their reach)."]
    if grounded:
        out.append("Objects that can be moved:")
        out += [_object_line(scene.object(o)) for o in g.movables]
        out.append("Places they can go into:")
        out += [_object_line(scene.object(o)) for o in g.destinations]
    else:
        out.append("Objects:")
        out += [_object_line(o) for o in scene.objects]
    return "\n".join(out)


def _tasks_rules(flat: bool) -> str:
    if flat:
        return (
            'Answer {"tasks": [{"id": 1, "robot": ROBOT, "action": SKILL, "object": OBJECT, '
            '"destination": OBJECT or ROBOT or null}, ...]} in the order to do them.\n'
            "Rules: a robot only uses its own skills on objects it reaches; pick an object "
            "before placing it; place it into its destination; a robot holds one object at a "
            "time; to give an object to a robot that reaches its destination, the holder does "
            "handoff with destination = that robot, then that robot picks it; open a closed "
            "destination first."
        )
    return (
        'Answer {"tasks": [{"id": 1, "robot": ROBOT, "action": SKILL, "object": OBJECT, '
        '"destination": OBJECT or ROBOT or null, "dependencies": [ids]}, ...]}.\n'
        "Rules: ids are 1, 2, 3, ...; dependencies name ids of tasks that must finish first; "
        "a robot only uses its own skills on objects it reaches; each place depends on the "
        "pick of its object; a robot holds one object at a time, so its next pick depends on "
        "its previous place; to give an object to a robot that reaches its destination, the "
        "holder does handoff with destination = that robot, and that robot's pick depends on "
        "the handoff; a place into a closed object depends on the task that opens it."
    )


GOALS_RULES = (
    'Answer {"moves": [{"object": OBJECT, "destination": OBJECT, "after": [OBJECTS]}, ...]}: '
    "one move for every object the instruction wants moved, saying where it must end up. "
    '"after" lists objects whose move must finish first (empty when the order does not '
    "matter). Do not say which robot: that is worked out from the reach.\n"
    'Example (another scene, "put the pen and then the cap in the tray, the mug in the sink"): '
    '{"moves": [{"object": "pen", "destination": "tray", "after": []}, '
    '{"object": "cap", "destination": "tray", "after": ["pen"]}, '
    '{"object": "mug", "destination": "sink", "after": []}]}'
)


def build_prompt(
    instruction: str,
    scene: Scene,
    mode: str = "goals",
    *,
    grounded: bool = True,
    flat: bool = False,
    hint: str | None = None,
) -> Prompt:
    """Φ for `instruction` in `scene`, asking for `mode` (`tasks` or `goals`); `hint`:
    what the instruction reader made of the words, said after the instruction."""
    if mode not in ("tasks", "goals"):
        raise ValueError(f"unknown mode {mode!r} (tasks or goals)")
    if mode == "tasks":
        facts, rules = scene_facts(scene, grounded=grounded), _tasks_rules(flat)
    else:
        facts, rules = goal_facts(scene, grounded=grounded), GOALS_RULES
    said = f"\nWhat it asks for (read from its words): {hint}." if hint else ""
    user = f"Instruction: {instruction.strip()}{said}\n\n{facts}\n\n{rules}"
    return Prompt(SYSTEM, user, mode)


def feedback(problems: list[str], answer: str | None, *, echo: bool = True) -> str:
    """The text added to the next request: what was wrong, in words (with the rejected
    answer when `echo`: task problems name task ids, which need it to make sense)."""
    shown = (answer or "").strip() if echo else ""
    if len(shown) > 1500:
        shown = shown[:1500] + " …"
    lines = ["Your previous answer was rejected."]
    if shown:
        lines.append(f"It was: {shown}")
    lines.append("Problems:")
    lines += [f"- {p}" for p in problems[:12]]
    if len(problems) > 12:
        lines.append(f"- … and {len(problems) - 12} more")
    lines.append("Write the whole corrected answer.")
    return "\n".join(lines)
