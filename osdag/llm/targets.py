"""Issue 23's "done when" for the instruction benchmark: its targets, and the table that
holds each arm and split to them.

Per category and split, each arm's strict SR in % (a `*` marks a category under the
80 % floor); per arm and split, the strict SR against the split's target (95 % on the
held-out splits, test, fresh and outside; 85 % on the reworded one; none on dev, the tuning
split), the categories under the floor, the wrong plans written (exit 0 with a plan that
misses the instruction, empty plans included, any plan for a question case) as a count
and as a share of the cases run, the empty plans written, the question cases asked about
their phrase, and whether every target is met. Run with the reader, the reader with the
model and the three controls side by side (`osdag eval -p model,reader,random,first,overlap
--split test,reworded,fresh`, or `python benchmarks/llm_eval.py`).
"""

from __future__ import annotations

from osdag.llm.evaluate import Trial, category_grid, split_rows

#: issue 23's "done when", per split: the strict SR a held-out split must reach (dev is
#: for tuning: no target), every category's floor, the most wrong plans written
TARGETS = {"test": 0.95, "fresh": 0.95, "outside": 0.95, "reworded": 0.85}
CATEGORY_FLOOR = 0.80
WRONG_MAX = 0.01


def done_rows(trials: list[Trial]) -> list[dict]:
    """Per arm and split, the issue's "done when" measures: strict SR and its target,
    the categories under the floor, wrong plans written (count and share of the split's
    cases), empty plans written, question cases asked about their phrase, and whether
    every target holds (None for a split with no target)."""
    rws = split_rows(trials)
    cats = {(r.arm, r.split): [] for r in rws}
    for r in rws:
        if r.category != "all":
            cats[(r.arm, r.split)].append(r)
    out = []
    for r in rws:
        if r.category != "all":
            continue
        d = r.as_dict()
        low = [{"category": c.category, "successes": c.successes, "n": c.n, "SR": round(c.sr, 3)}
               for c in cats[(r.arm, r.split)] if c.sr < CATEGORY_FLOOR]
        target = TARGETS.get(r.split)
        wrong_share = d["wrong_plans"] / d["n"] if d["n"] else 0.0
        met = None if target is None else (
            r.sr >= target and not low and wrong_share <= WRONG_MAX and d["empty_plans"] == 0
            and d["questions_right"] == d["questions_n"])
        out.append({"arm": r.arm, "split": r.split, "n": d["n"], "successes": d["successes"],
                    "SR": d["SR"], "target": target, "categories_n": len(cats[(r.arm, r.split)]),
                    "categories_under": low,
                    "wrong_plans": d["wrong_plans"], "wrong_share": round(wrong_share, 4),
                    "empty_plans": d["empty_plans"], "questions_n": d["questions_n"],
                    "questions_right": d["questions_right"], "met": met})
    return out


def done_when(trials: list[Trial]) -> str:
    """The issue's "done when" table: per category and split each arm's strict SR in %
    (`*`: under the 80 % floor), then per arm and split SR against its target, wrong
    plans written (count, % of the cases run), empty plans, question cases asked about
    their phrase, and whether every target is met."""
    lines = category_grid(split_rows(trials), f"done when (issue 23): strict SR % per category, split "
                          f"beside split (* under {CATEGORY_FLOOR:.0%})",
                          lambda r: f"{r.sr:.0%}" + ("*" if r.sr < CATEGORY_FLOOR else " "), "— ", 9)
    lines.append("")
    h = (f"{'arm':<9} {'split':<9} {'n':>4} {'SR':>6} {'target':>6} {'wrong plans':>13} {'empty':>5} "
         f"{'questions right':>15} {'met':>4}  categories under {CATEGORY_FLOOR:.0%}")
    lines += [f"targets: SR >= {TARGETS['test']:.0%} held out (test, fresh, outside), >= {TARGETS['reworded']:.0%} "
              f"reworded; every category >= {CATEGORY_FLOOR:.0%}; wrong plans <= {WRONG_MAX:.0%} of the "
              f"cases; no empty plan; every question case asked about its phrase", h, "-" * len(h)]
    for d in done_rows(trials):
        qs = f"{d['questions_right']}/{d['questions_n']}" if d["questions_n"] else "—"
        tgt = "—" if d["target"] is None else f"{d['target']:.0%}"
        met = {None: "—", True: "yes", False: "no"}[d["met"]]
        low = d["categories_under"]
        under = (f"{len(low)} of {d['categories_n']} categories" if len(low) > 6 else
                 ", ".join(f"{c['category']} {c['SR']:.0%}" for c in low) or "none")
        lines.append(f"{d['arm']:<9} {d['split']:<9} {d['n']:>4} {d['SR'] * 100:>5.1f}% {tgt:>6} "
                     f"{d['wrong_plans']:>4} ({d['wrong_share']:>5.1%}) {d['empty_plans']:>5} {qs:>15} "
                     f"{met:>4}  {under}")
    return "\n".join(lines)
