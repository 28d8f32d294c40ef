"""Words about how things are left or found: open, closed, shut.

`_states`: "pull the drawer open" / "push it closed" are "open the drawer" / "close it";
"make sure the drawer is (ends up, gets) closed" is a final state ("stays closed").
`_by_state`: "the closed drawer", "the drawer that's open", "whichever drawer is open" —
the one thing of that kind in that state in the scene, by its id's words.
"""

from __future__ import annotations

from osdag.llm.lexicon import DETERMINERS, Lexicon, _sing
from osdag.llm.revise import PUNCT


_PUSHED = {"open": "open", "closed": "close", "shut": "close"}


def _states(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'pull the drawer open' / 'push it closed' → 'open the drawer' / 'close it'; 'make
    sure the drawer is (ends up) closed' → 'the drawer stays closed' (a final state)."""
    out = list(w)
    i = 0
    while i < len(out) - 2:
        if out[i] in ("pull", "push", "slide", "swing", "pop"):
            j = next((j for j in range(i + 2, min(i + 5, len(out))) if out[j] in _PUSHED and out[j - 1] not in DETERMINERS
                      and not any(x in PUNCT for x in out[i + 1:j])), None)
            if j is not None:
                notes.append(f"'{' '.join(out[i:j + 1])}' read as '{_PUSHED[out[j]]} {' '.join(out[i + 1:j])}'")
                out[i:j + 1] = [_PUSHED[out[j]]] + out[i + 1:j]
        i += 1
    opening = {w for o in lex.openable for w in lex.id_words[o]} | {lex.kind[o] for o in lex.openable}
    for i in range(1, len(out) - 1):
        k = i + (2 if out[i:i + 2] in (["ends", "up"], ["end", "up"]) else 1)
        if out[i] in ("is", "are", "ends", "end", "gets", "get") and k < len(out) and out[k] in ("closed", "open", "shut") \
                and out[i - 1] in opening | {"it"} and not any(
                    c in ("once", "when", "after", "if", "unless", "until", "while") for c in out[max(0, i - 6):i]):
            notes.append(f"'{' '.join(out[i:k + 1])}' read as 'stays {out[k]}'")
            return out[:i] + ["stays", out[k]] + out[k + 1:]
    return out


_STATE_WORDS = {"open": True, "opened": True, "closed": False, "shut": False}


def _by_state(w: list[str], lex: Lexicon, notes: list[str]) -> list[str]:
    """'the closed drawer', 'the drawer that's open', 'whichever drawer is open' → the one
    thing of that kind in that state, by its id's words (several or none: left as said)."""
    for i in range(len(w) - 2):
        if w[i] in ("the", "whichever") and w[i + 1] in _STATE_WORDS and lex.by_kind((_sing(w[i + 2]),)):
            a, b, kind, st = i, i + 3, w[i + 2], _STATE_WORDS[w[i + 1]]
        elif w[i] in ("the", "whichever") and lex.by_kind((_sing(w[i + 1]),)) and w[i + 2:i + 3] and (
                w[i + 2:i + 5] in (["that", "is", s] for s in _STATE_WORDS) or w[i + 2:i + 4] in (
                ["is", s] for s in _STATE_WORDS) or w[i + 2:i + 4] in (["that", s] for s in _STATE_WORDS)):
            b = i + 2 + next(n for n in (2, 3) if w[i + 2 + n - 1] in _STATE_WORDS)  # "that's open": "that open"
            a, kind, st = i, w[i + 1], _STATE_WORDS[w[b - 1]]
        else:
            continue
        found = [o for o in lex.by_kind((_sing(kind),))[0] if o in lex.openable
                 and bool((lex.scene.object(o).state or {}).get("open", False)) == st]
        if len(found) == 1:
            notes.append(f"'{' '.join(w[a:b])}' read as '{found[0]}' (its state in the scene)")
            return _by_state(w[:a] + ["the"] + list(lex.id_words[found[0]]) + w[b:], lex, notes)
    return w
