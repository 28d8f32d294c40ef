"""Small questions for a model, and the choosers that answer them.

The instruction reader (`osdag.llm.instruction`) settles what the words say; what they
leave open is asked here, one small question at a time, each answered by choosing
among options the scene allows (never free text):

* **members** — which objects does a phrase with no kind of the scene mean ("the
  fruit", "the toys")? The model scores "An apple is a kind of fruit." for each
  candidate (the log-likelihood of the phrase's head word after the object's name);
  the candidates above the widest gap in those scores are the members (one, the best,
  for a singular phrase) — "none of these" when no candidate scores above `NONE_BELOW`,
  and unsure (the user is asked) when that gap is under `MARGIN`. Where a thing goes
  when no place is named is not the model's to say: the user is asked.
* **where** — the per-object question of the `ask` method (no reader: the model alone,
  or a control): for each object in turn, where it goes, "stays" included, after a few
  worked examples from the dev pool chosen by similarity to the instruction.

A chooser answers `where` questions: `ModelChooser` (a backend's `score`, i.e.
log-likelihoods), and three controls run the same way — `RandomChooser` (uniform,
seeded), `FirstChooser` (always the first option) and `OverlapChooser` (no model: the
option sharing the most words with the object's name, "stays" when the instruction does
not name the object). Every question and answer is logged (`Chooser.log`) for the
plan's provenance.
"""

from __future__ import annotations

import json
import random
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from osdag.model import Scene
from osdag.llm.ground import Grounding

STAY = "stays"
DATA = Path(__file__).parent / "data"


def words_of(scene: Scene, oid: str) -> str:
    """An object as words: its id's words, with the kind when the id leaves it out
    ("teddy" → "teddy bear", "red_cube" → "red cube")."""
    o = scene.object(oid)
    w = " ".join(x for x in re.split(r"[_\-\s]+", oid) if x)
    if o.kind.lower() not in w:
        w = f"{w} {o.kind}" if w not in o.kind else o.kind
    return w


def _article(w: str) -> str:
    return "An" if w[:1].lower() in "aeiou" else "A"


@dataclass
class Asked:
    kind: str
    question: str
    options: list[str]
    answer: Any
    scores: list[float] | None = None


@dataclass
class Chooser:
    """The one chooser protocol (`osdag.llm.answerer.Answerer.chooser`): the model's
    (`ModelChooser`) and the controls answer through it. `where(item)`: where an object
    goes, or `STAY`; `members(scene, phrase, options, many)`: which options a phrase
    means — () for none of them, None when unsure (then the user is asked: the default
    for a chooser without word knowledge). `log` keeps every answer, `seconds` the time
    spent answering."""

    name: str = "?"
    log: list[Asked] = field(default_factory=list)
    seconds: float = 0.0

    def where(self, item: "WhereItem") -> str:  # pragma: no cover - interface
        raise NotImplementedError

    def members(self, scene: Scene, phrase: str, options: list[str], many: bool) -> tuple[str, ...] | None:
        return None


@dataclass
class WhereItem:
    instruction: str
    scene: Scene
    obj: str
    options: list[str]  # STAY first, then holder ids
    done: list[tuple[str, str]]  # earlier answers (object, option)


# -- the model ------------------------------------------------------------------------


#: the widest gap in log-likelihood (nats) between what a phrase names and the rest,
#: below which the model is unsure and the user is asked. Gemma 3 270M on the dev split's open phrases: "fruit" 4.0 (banana -0.8 vs
#: red bowl -4.8), "toy" 3.1; near ties of a wrong answer are under 1.
MARGIN = 1.0
#: the best option's log-likelihood below which none of the options fits ("none of these")
NONE_BELOW = -5.0


def _gap_split(scores: list[float]) -> int:
    """How many of the (descending) scores lie above the widest gap between neighbours."""
    if len(scores) < 2:
        return len(scores)
    gaps = [scores[i] - scores[i + 1] for i in range(len(scores) - 1)]
    return max(range(len(gaps)), key=lambda i: gaps[i]) + 1


class ModelChooser(Chooser):
    """Questions answered by a backend with `score(messages, prefix, options)` (the
    embedded llama.cpp model); `shots` examples for `where` questions."""

    def __init__(self, backend, *, shots: int = 3, pool: list[dict] | None = None):
        super().__init__(name="model")
        self.backend = backend
        self.shots = shots
        self.pool = load_pool() if pool is None else pool

    def _score(self, messages, prefix, options) -> list[float]:
        import time

        t0 = time.perf_counter()
        out = self.backend.score(messages, prefix, options)
        self.seconds += time.perf_counter() - t0
        return out

    def members(self, scene: Scene, phrase: str, options: list[str], many: bool) -> tuple[str, ...] | None:
        """The options the phrase names; () for "none of these" (no option scores above
        `NONE_BELOW`); None when unsure (the gap between members and the rest is under
        `MARGIN`): then the user is asked."""
        head = phrase.split()[-1]
        scored = []
        for o in options:
            w = words_of(scene, o)
            scored.append((self._score(None, f"{_article(w)} {w} is a kind of", [f" {head}"])[0], o))
        scored.sort(key=lambda x: -x[0])
        vals = [s for s, _ in scored]
        k = _gap_split(vals) if many else 1
        got: tuple[str, ...] | None = tuple(o for _, o in scored[:k])
        if not vals or vals[0] < NONE_BELOW:
            got = ()  # none of these
        elif k < len(vals) and vals[k - 1] - vals[k] < MARGIN:
            got = None  # unsure
        self.log.append(Asked("members", f"which objects are '{phrase}' (or none of these)?", list(options),
                              list(got) if got is not None else "unsure", vals))
        return got if got is None else tuple(o for o in options if o in got)

    def where(self, item: WhereItem) -> str:
        msgs = [{"role": "user", "content": where_prompt(item, self.examples(item))}]
        prefix = "".join(f"{o} -> {d}\n" for o, d in item.done) + f"{item.obj} ->"
        s = self._score(msgs, prefix, [f" {o}\n" for o in item.options])
        best = item.options[max(range(len(item.options)), key=lambda i: s[i])]
        self.log.append(Asked("where", f"where does {item.obj} go?", list(item.options), best, s))
        return best

    def examples(self, item: WhereItem) -> list[dict]:
        return similar(self.pool, item.instruction, self.shots)


def where_prompt(item: WhereItem, examples: list[dict]) -> str:
    """The `where` question: worked examples, then this scene and instruction; the
    answer lists `object -> place` (or `stays`) for each object in turn."""
    parts = ["For each object, say where the instruction puts it, or 'stays' when the "
             "instruction does not move it.\n"]
    for ex in examples:
        parts.append(f"Objects: {', '.join(ex['objects'])}\nPlaces: {', '.join(ex['places'])}\n"
                     f"Instruction: {ex['instruction']}\n"
                     + "".join(f"{o} -> {d}\n" for o, d in ex["answer"]))
    g = Grounding(item.scene)
    movables = [o for o in item.scene.object_ids if o in g.movables]
    parts.append(f"Objects: {', '.join(movables)}\nPlaces: {', '.join(g.holders)}\n"
                 f"Instruction: {item.instruction}")
    return "\n".join(parts)


# -- the dev pool of worked examples -----------------------------------------------------


def load_pool(path: Path | None = None) -> list[dict]:
    """The worked examples (from the benchmark's dev split only; see
    benchmarks/make_fewshot.py): instruction, objects, places, answer."""
    p = path or DATA / "fewshot.json"
    if not p.is_file():
        return []
    return json.loads(p.read_text(encoding="utf-8"))


def _bag(text: str) -> set[str]:
    return {w for w in re.findall(r"[a-z]+", text.lower()) if len(w) > 2}


def similar(pool: list[dict], instruction: str, k: int) -> list[dict]:
    """The k examples whose instruction shares the most words with this one (never
    the same instruction), most similar last (nearest the question)."""
    me = _bag(instruction)
    cands = [e for e in pool if e["instruction"].strip().lower() != instruction.strip().lower()]
    cands.sort(key=lambda e: (-len(me & _bag(e["instruction"])) / (1 + len(_bag(e["instruction"]))) ** 0.5,
                              e["instruction"]))
    return list(reversed(cands[:k]))


# -- the controls -------------------------------------------------------------------------


class RandomChooser(Chooser):
    """A uniformly random option (seeded)."""

    def __init__(self, seed: int = 0):
        super().__init__(name="random")
        self.rng = random.Random(seed)

    def where(self, item: WhereItem) -> str:
        pick = self.rng.choice(item.options)
        self.log.append(Asked("where", f"where does {item.obj} go?", list(item.options), pick))
        return pick


class FirstChooser(Chooser):
    """Always the first option the question lists."""

    def __init__(self):
        super().__init__(name="first")

    def where(self, item: WhereItem) -> str:
        self.log.append(Asked("where", f"where does {item.obj} go?", list(item.options), item.options[0]))
        return item.options[0]


class OverlapChooser(Chooser):
    """No model: an object the instruction does not name (by a word of its id or its
    kind) stays; a named one goes to the option sharing the most words with the
    object's name and the instruction (ties: the first)."""

    def __init__(self):
        super().__init__(name="overlap")

    def where(self, item: WhereItem) -> str:
        ins = set(re.findall(r"[a-z]+", item.instruction.lower()))
        ins |= {w[:-1] for w in ins if w.endswith("s")}
        mine = set(words_of(item.scene, item.obj).lower().split())
        kind = item.scene.object(item.obj).kind
        pick = STAY
        if mine & ins:
            best = 0
            for o in item.options:
                if o == STAY or item.scene.object(o).kind == kind:
                    continue
                ow = set(words_of(item.scene, o).lower().split())
                sc = 2 * len(ow & mine) + len(ow & ins)
                if sc > best:
                    best, pick = sc, o
        self.log.append(Asked("where", f"where does {item.obj} go?", list(item.options), pick))
        return pick


CONTROLS = {"random": RandomChooser, "first": FirstChooser, "overlap": OverlapChooser}
