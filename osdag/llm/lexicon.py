"""The words of a scene: what each word of an instruction can mean there, and near misses.

The reader (`osdag.llm.instruction`) reads words against this lexicon: the scene's ids,
kinds and colours, the synonyms of its kinds, its robots, and the closed classes of
words the grammar uses (determiners, quantifiers, prepositions, verbs of moving,
negators, order words, numbers). A word in none of them that is one edit (two, for
long words) from exactly one word of the lexicon — a typo, "teh", "yelow", "blcok" —
is read as that word (`Lexicon.correct`, RapidFuzz's optimal-string-alignment
distance), and the reading lists each such match (`Reading.matched`, in provenance).

>>> from osdag.model import Scene, SceneObject
>>> s = Scene("s", (), (SceneObject("yellow_cube", "cube", (0.0, 0.0, 0.0), "yellow"),), {})
>>> Lexicon(s).correct("yelow"), Lexicon(s).correct("teh"), Lexicon(s).correct("fruit")
('yellow', 'the', None)
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from osdag.model import Scene
from osdag.llm.ground import Grounding

COLOURS = frozenset(
    "red blue green yellow purple orange white black brown pink grey gray violet cyan "
    "magenta gold silver beige".split())

#: words for the same kind of thing; used only when the scene has no object of the
#: word's own kind ("block" names the cubes of a scene without blocks)
SYNONYMS: tuple[frozenset[str], ...] = tuple(frozenset(g.split("|")) for g in (
    "cube|block|brick", "bowl|tray|dish|basin", "plate|dish|tray|saucer|platter", "box|crate|case|carton",
    "basket|bin|hamper", "cup|mug|glass", "teddy bear|teddy|bear|stuffed animal|stuffed bear|stuffed toy|plushie|soft toy",
    "toy car|car", "drawer", "ball|sphere",
))
#: words for a category of kinds ("the fruit", "the toys"): every object of one of its
#: kinds; plain word knowledge, the same in every scene (kinds starting "toy " are toys)
CATEGORIES: dict[str, frozenset[str]] = {w: frozenset(ks.split("|")) for w, ks in (
    ("fruit", "apple|banana|pear|orange|lemon|lime|peach|plum|mango|kiwi|grape|grapes|cherry|strawberry"),
    ("toy", "teddy bear|teddy|toy car|ball|doll|toy"),
    ("cutlery", "spoon|fork|knife"), ("utensil", "spoon|fork|knife"), ("silverware", "spoon|fork|knife"),
)}
#: category words that are mass nouns: "the fruit" is all of it, never "which fruit?"
MASS = frozenset("fruit cutlery silverware".split())
#: colours people group ("the warm-coloured cubes"): the colour wheel's two halves
COLOUR_GROUPS = {"warm": ("red", "orange", "yellow"), "cool": ("blue", "green", "purple")}
#: words for "anything that holds things"
HOLDER_WORDS = frozenset("container receptacle holder".split())
#: words for "any of the things" (with all / every / the ... s)
THING_WORDS = frozenset("thing item object stuff".split())
#: words that follow a determiner but name no object
NOT_HEADS = frozenset(
    "same other others rest colour color colours colors table order way end left right "
    "side half middle time one ones first last next whole robot robots arm arms bowl's "
    "work job task tasks place places spot shape size number person human worker operator someone "
    "somebody colleague machine care lot bunch favour favor moment minute bit wrong".split())
#: words that can stand between a determiner and a head noun
ADJECTIVES = frozenset("small big large little empty full matching own other same remaining coloured "
                       "respective".split())
DETERMINERS = frozenset("the a an all each every any some both your its their this that these those".split())
QUANTIFIERS = frozenset("all each every both".split())
SPATIAL = frozenset("in into on onto inside to".split())
VERBS_MOVE = frozenset("put place move drop sort pack bring carry take set go goes belong belongs "
                       "clear tidy stack load match pair".split())
NEGATORS = ("except for", "except", "apart from", "other than", "but not", "excluding",
            "without", "do not touch", "do not move", "do not put", "never move", "never touch", "never the",
            "not the", "not", "nothing else")


#: words of order and structure the reader knows (read, never corrected into others)
ORDER_WORDS = frozenset("then after before first last next finally afterwards once done finished "
                        "order sequence starting finishing ending end start begin with".split())
#: everyday words that are none of the above but must never be "corrected"
COMMON = frozenset("""
    a about above actually again also am an and anything are as at away back be been being below
    beside besides between but by can could cool colour coloured colours do does done down each else
    everything except few for from get give go goes going gone got had has have he her here him his
    how i if i'm in instead is it its just keep kind leave let like lying make me mean mine more most
    much my near nearest need never no none nope not nothing now of off ok okay on one only onto or
    other others our out over own please pick rather really rest right same scratch see she should
    side sit sitting so some sorry standing stays still such take than thank thanks that the their
    them then there these they thing things this those through to too top under up us use very wait
    want warm was we well were what when where which while who why will with would yes you your
    bottom left middle front behind closest furthest farthest remaining whatever goal table
    one two three four five six seven eight nine ten couple pair both either neither
    fill stash stow grab hand give bring lift hold clean empty swap trade switch arrange organise
    organize collect gather return remove tidy toss throw lay shift carry pass deliver store hide
    pile fetch insert unload unpack person human robot worker operator care goes belongs stays
    whose whom itself themselves each every vice versa respectively otherwise sure ends end up want
    should must shall may might lie lies sits stands contents inside outside top bottom
    barring excepting leaving omitting exclusive including initially begin later neither nor instead
    group classify categorise categorize separate distribute divide split former latter pull push slide swing
    far fast edge corner lid close part bit thought thoughts instruction said told save till until bar minus counting aside
    share shares shared sharing finish wrong sorting sorted opposite reverse home whoops pardon apologies
    """.split())


#: everyday words long and rare enough to be corrected to when misspelt ("leavng out",
#: "evreything"); the rest of COMMON is only known, never a target (a tie or a misreading
#: costs more than the typo: "hmm" is no "him")
TYPO_TARGETS = frozenset("leaving excluding excepting barring omitting initially afterwards subsequently "
                         "finally lastly instead rather besides without everything anything remaining "
                         "matching colour".split())
#: sounds that are no words to correct
COMMON |= frozenset("hmm hm um umm uh er erm ah oh oops".split())


@dataclass
class Tok:
    text: str
    start: int
    end: int


# -- tokens ---------------------------------------------------------------------------

_REWRITES = [
    (r"\s+-+\s+|\s*[\u2013\u2014]\s*", " , "),  # a dash between words is a clause break: "the red cube - wait, …"
    (r"\u2019", "'"), (r"\s*[()\[\]]\s*", " , "),  # a bracket is a clause break: "the red cube (sorry, the blue one)"
    (r"(?i)\bthe other(?: one)?'s\b", "each other's"),  # "into the other's bowl": a swap
    (r"\bi'm\b", "i am"), (r"\b(\w+)'re\b", r"\1 are"), (r"\b(\w+)'ve\b", r"\1 have"),
    (r"\b(\w+)'ll\b", r"\1 will"), (r"\b(i|you|we|they|he|she|it)'d\b", r"\1 would"),
    (r"\bwarm[- ]?(?:colou?red|toned)\b", "red orange yellow"),
    (r"\bcool[- ]?(?:colou?red|toned)\b", "blue green purple"),
    (r"\bdon'?t\b", "do not"), (r"\bdoesn'?t\b", "does not"), (r"\bshouldn'?t\b", "should not"),
    (r"\bmustn'?t\b", "must not"), (r"\bnever\b", "never"), (r"\bsame[- ]colou?red\b", "same colour"),
    (r"\bcolor\b", "colour"), (r"\bcolors\b", "colours"), (r"\bcolored\b", "coloured"), (r"\bhand[- ]over\b", "handover"),
    (r"\bin to\b", "into"), (r"\bon to\b", "onto"), (r"\s*(?:->|=>|\u2192)\s*", " into "),
]


def _tokens(text: str) -> list[Tok]:
    low = text.lower()
    # rewrite with the same length where possible is not needed: spans are informative only
    for pat, rep in _REWRITES:
        low = re.sub(pat, rep, low)
    out = []
    for m in re.finditer(r"\w+(?:'s)?|[,;:.!?]", low):  # \w: any letter (würfel, théière)
        t = m.group(0)
        if t.endswith("'s"):
            t = t[:-2]
        out.append(Tok(t, m.start(), m.end()))
    return out


def _sing(w: str) -> str:
    if len(w) > 3 and w.endswith("ies"):
        return w[:-3] + "y"
    if len(w) > 3 and w.endswith(("ches", "shes", "xes", "sses")):
        return w[:-2]
    if len(w) > 2 and w.endswith("s") and not w.endswith("ss"):
        return w[:-1]
    return w


def _is_plural(w: str) -> bool:
    return _sing(w) != w


def _words(oid: str) -> tuple[str, ...]:
    return tuple(w for w in re.split(r"[_\-\s]+", oid.lower()) if w)


class Lexicon:
    def __init__(self, scene: Scene):
        self.scene = scene
        g = Grounding(scene)
        self.g = g
        self.movables = set(g.movables)
        self.holders = set(g.holders)
        self.openable = set(g.openable)
        from osdag.shapes import CONTAINERS

        #: holders that are containers (bowls, boxes, trays), not things ("everything" leaves them)
        self.containers = {o.id for o in scene.objects if o.id in self.holders and o.kind.lower() in CONTAINERS}
        self.kind = {o.id: o.kind.lower() for o in scene.objects}
        self.colour = {o.id: (o.color or "").lower() for o in scene.objects}
        self.ids = {o.id.lower(): o.id for o in scene.objects}
        self.id_words = {o.id: _words(o.id) for o in scene.objects}
        self.kinds = {}
        for o in scene.objects:
            self.kinds.setdefault(tuple(self.kind[o.id].split()), []).append(o.id)
        self.robots = {r.lower(): r for r in scene.robot_ids}
        id_vocab = {w for ws in self.id_words.values() for w in ws}
        #: words for the words of ids ("the upper drawer" is top_drawer)
        self.aliases = {a: b for a, b in (("upper", "top"), ("lower", "bottom"), ("uppermost", "top"),
                                          ("lowest", "bottom"), ("topmost", "top")) if b in id_vocab}
        scene_words = {w for ws in self.id_words.values() for w in ws} | {
            w for k in self.kinds for w in k} | {c for c in self.colour.values() if c}
        syn = {w for g in SYNONYMS for x in g for w in x.split()} | set(HOLDER_WORDS) | set(THING_WORDS) | set(CATEGORIES)
        closed = (set(DETERMINERS) | set(QUANTIFIERS) | set(SPATIAL) | set(VERBS_MOVE) | set(ADJECTIVES)
                  | {w for n in NEGATORS for w in n.split()} | set(ORDER_WORDS) | set(NOT_HEADS)
                  | set(COLOURS) | {"close", "shut", "open", "opened", "closed", "leave", "keep", "touch"})
        #: every word the lexicon knows; a word outside it may be a typo of one inside
        self.known = scene_words | syn | closed | set(COMMON) | set(self.robots)
        # candidates for a typo: the scene's own words first (a tie with one of them is
        # no tie: "yelow" is yellow in a scene with yellow things, whatever else is near)
        self._scene_vocab = tuple(sorted(scene_words | set(self.robots)))
        self._other_vocab = tuple(sorted((syn | closed | TYPO_TARGETS) - scene_words))

    def knows(self, word: str) -> bool:
        if word in self.known or _sing(word) in self.known or not word.isalpha():
            return True
        for end in ("ed", "d", "ing"):  # "moved", "placing": a word it knows, inflected (no typo)
            stem = word[:-len(end)] if word.endswith(end) and len(word) > len(end) + 2 else ""
            if stem and (stem in self.known or stem + "e" in self.known
                         or (len(stem) > 2 and stem[-1] == stem[-2] and stem[:-1] in self.known)):
                return True
        return False

    def correct(self, word: str) -> str | None:
        """The lexicon's word that `word` is a typo of, or None (known, or no clear match)."""
        if len(word) < 2 or self.knows(word):
            return None
        if len(word) == 2:  # "bx": only a scene word, one edit away
            return _near(word, self._scene_vocab)
        for vocab in (self._scene_vocab, self._other_vocab):
            hit = _near(word, vocab)
            if hit is None and _sing(word) != word:
                hit = _near(_sing(word), vocab)
                if hit is not None:
                    hit = hit + "s"
            if hit is not None:
                return hit
        return None

    def by_kind(self, head: tuple[str, ...]) -> tuple[list[str], str] | None:
        """Objects of a kind named by `head` (singular words): the scene's own kind,
        else a synonym's; None when the word names no kind here."""
        if head in self.kinds:
            return list(self.kinds[head]), "kind"
        word = " ".join(head)
        if word in HOLDER_WORDS:
            return [o.id for o in self.scene.objects if o.id in self.holders], "synonym"
        if word in CATEGORIES:
            found = [o.id for o in self.scene.objects if o.id in self.movables and (
                self.kind[o.id] in CATEGORIES[word] or (word == "toy" and self.kind[o.id].startswith("toy ")))]
            return (found, "category") if found else None
        # a word in two groups ("tray": a bowl or a plate) names what both find: a singular
        # phrase among them is asked, never the first group's
        found = [o.id for o in self.scene.objects if any(word in g and self.kind[o.id] in g for g in SYNONYMS)]
        return (found, "synonym") if found else None



_VOCAB_CACHE: dict = {}


def _near(word: str, vocab: tuple[str, ...]) -> str | None:
    """The one word of `vocab` within one edit of `word` (two for words of 7 letters or
    more), keeping its first letter (or swapping the first two); None when none or two
    tie."""
    from rapidfuzz.distance import OSA
    from rapidfuzz import process

    limit = 2 if len(word) >= 7 else 1
    best = process.extract(word, vocab, scorer=OSA.distance, score_cutoff=limit, limit=4)
    best = [(w, d) for w, d, _ in best if w[0] == word[0] or w[:2] == word[1::-1]]
    if not best:
        return None
    top = min(d for _, d in best)
    hits = [w for w, d in best if d == top]
    return hits[0] if len(hits) == 1 else None


def _concrete() -> frozenset[str]:
    from osdag.llm.ground import FIXED_KINDS, HOLDER_KINDS

    return frozenset({w for g in SYNONYMS for w in g} | HOLDER_KINDS | FIXED_KINDS
                     | set("cube block ball apple banana pear orange lemon spoon fork knife bottle can "
                           "pen pencil book phone".split()))


#: words for one kind of thing (not a category like "fruit"): one the scene lacks is missing
_CONCRETE = _concrete()


#: sizes and sides a scene does not record ("the big cube", "the left bowl"): asked
VAGUE = frozenset("small big large little tiny huge biggest smallest largest left right top bottom "
                  "upper lower front back middle near far nearer farther closer".split())
