"""The order an instruction states, as pairs of its references (first, then).

"then", "after that", "finally", "next" cut the instruction into steps: the themes of one
step come before those of the next. "X before Y", "before X, Y", "X after Y", "after X,
Y"; "first" and "last" next to a theme; "in that order" and "one after the other" order
the themes as named.
"""

from __future__ import annotations

from osdag.llm.reading import Reading

#: words with which a clause of order points back at the command before it
ANAPHORS = frozenset("that this it so those them".split())


def _order(rd: Reading, words, marks, sentence, step, clause_of) -> None:
    refs = rd.refs
    themes = [i for i, r in enumerate(refs) if r.role == "theme"]
    pairs: list[tuple[int, int]] = []

    def add(a, b):
        if a != b and (a, b) not in pairs:
            pairs.append((a, b))

    # steps: "then", "after that", "finally", "next"
    by_step: dict[int, list[int]] = {}
    for t in themes:
        by_step.setdefault(refs[t].step, []).append(t)
    steps = [by_step[k] for k in sorted(by_step)]
    for a_grp, b_grp in zip(steps, steps[1:]):
        for b in b_grp:
            for a in a_grp:
                add(a, b)
    # before / after inside a sentence
    for i, m in marks.items():
        if m not in ("before", "after"):
            continue
        sent = sentence[i]
        at_start = i == 0 or words[i - 1] in (".", ";", ":", "!", "?")
        in_sent = [t for t in themes if refs[t].sentence == sent]
        if at_start:  # "Before X, Y": Y first; "After X, Y": X first
            comma = next((k for k in range(i, len(words)) if words[k] == "," and sentence[k] == sent), None)
            if comma is None:
                continue
            x = [t for t in in_sent if refs[t].first < comma and refs[t].first > i]
            y = [t for t in in_sent if refs[t].first > comma]
            first, second = (y, x) if m == "before" else (x, y)
        else:  # "X before Y": X first; "X after Y": Y first
            st = step[i]
            x = [t for t in in_sent if refs[t].first < i and refs[t].step == st]
            y = [t for t in in_sent if refs[t].first > i and refs[t].step == st]
            first, second = (x, y) if m == "before" else (y, x)
            k = i + 1 + (2 if words[i + 1:i + 3] and words[i + 1] in ("either", "both", "all", "each", "any")
                         and words[i + 2] == "of" else 0)
            if words[k:k + 1] and words[k] in ANAPHORS and (k + 1 >= len(words) or words[k + 1] in ".;!?,"):
                # "…, and the apple and the cup before that", "… before either of them": before (after)
                # the clauses said before this one
                before_i = [t for t in themes if refs[t].first < i and refs[t].sentence >= sent - 1]
                earlier = [t for t in before_i if clause_of[refs[t].first] < clause_of[i]]
                this = [t for t in before_i if clause_of[refs[t].first] == clause_of[i]]
                if earlier and this:
                    first, second = (this, earlier) if m == "before" else (earlier, this)
            comma = next((k for k in range(i, len(words)) if words[k] in (",", ";", ":") or sentence[k] != sent), None)
            if comma is not None and words[comma] == "," and not any(i < refs[t].first < comma for t in themes) \
                    and any(w in ANAPHORS for w in words[i + 1:comma]):
                # "X, but before you do that, Y": the clause with "before" points back at X,
                # and Y is the main clause after it: Y first ("after doing so, Y": X first)
                y = [t for t in in_sent if refs[t].first > comma]
                first, second = (y, x) if m == "before" else (x, y)
        for a in first:
            for b in second:
                if (b, a) in pairs:
                    pairs.remove((b, a))  # said outright: it overrides the steps ("…, then B, but C before them")
                add(a, b)
    # first / last next to a theme
    for i, m in marks.items():
        if m not in ("first", "last"):
            continue
        cl = clause_of[i]
        near = [t for t in themes if refs[t].last < i and clause_of[refs[t].last] == cl]
        if not near and words[max(0, i - 2):i] in (["do", "that"], ["do", "this"], ["do", "it"]):
            near = [t for t in themes if refs[t].last < i]  # "Put the apple in. Do that first, …": what was said
        if near:
            t = near[-1]
        else:
            after = [t for t in themes if refs[t].first > i and refs[t].sentence == sentence[i]]
            if not after:
                continue
            t = after[0]
        if m == "first":
            refs[t].first_mark = True
        else:
            refs[t].last_mark = True
    if any(words[k:k + 3] == ["in", "reverse", "order"] for k in range(len(words))):
        for a, b in zip(themes, themes[1:]):  # "…, but in the opposite order": last named first
            add(b, a)
    # in that order / one after the other: as named
    if any(m == "inorder" for m in marks.values()):
        for a, b in zip(themes, themes[1:]):
            add(a, b)
    rd._ref_pairs = pairs
