"""The instruction benchmark with the embedded model: planners, ablations, controls, checks.

    python benchmarks/llm_eval.py                          # test and reworded splits, every arm
    python benchmarks/llm_eval.py --split dev --arms model,reader,overlap
    python benchmarks/llm_eval.py --arms reader,random,first,overlap --category question
    python benchmarks/llm_eval.py --json results.json
    python benchmarks/llm_eval.py --split dev,test,reworded,fresh --arms model,reader,random,first,overlap
                                                           # issue 23's "done when" table, with and without the model

For each arm (see `osdag.llm.evaluate.ARMS`) and category: strict SR (goal met in the
rolled-forward end state, nothing else moved, order kept, each `by` object placed by its
agent; for a question case: a question about its phrase and no plan), SSE (the paper's
success-weighted step efficiency), RT (seconds asking the model: mean, median, max) and
attempts; each split beside the other (the held-out test split and its reworded copy,
`python benchmarks/reword.py --seed 0`) with the wrong plans written (exit 0 with a
plan that misses the instruction, empty plans included; any plan for a question case)
and the questions asked correctly; the issue's "done when" table (strict SR per split
and category in %, the categories under 80 % marked, wrong plans as a count and a share
of the cases, empty plans, question cases asked about their phrase, each split against
its target); then the instruction checks' own precision and
recall, and the paper's Table 1 and Table 2 beside ours. The model is Gemma 3 270M Q4_K_M through
llama-cpp-python on the CPU (`--threads`, default 2), greedy. The machine's load is
printed before and after: timings on a shared machine are only as good as that.

Needs the `llm` extra. Not a test: it prints numbers.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from osdag.llm.backends import LlamaCppBackend  # noqa: E402
from osdag.llm.bench import default_folder, load_splits, parse_splits  # noqa: E402
from osdag.llm.evaluate import (ARMS, check_quality, check_quality_table, evaluate,  # noqa: E402
                                paper_tables, rows, side_by_side, split_rows, table)
from osdag.llm.targets import done_rows, done_when  # noqa: E402

ALL = ("model", "reader", "ask", "ask-0shot", "json", "tasks", "tasks-plain", "random", "first", "overlap")


def load() -> str:
    try:
        a, b, c = os.getloadavg()
        return f"load average {a:.1f} / {b:.1f} / {c:.1f} on {os.cpu_count()} CPUs"
    except OSError:
        return "load unknown"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--split", default="test,reworded",
                    help="dev, test, reworded, fresh, outside, all (dev and test), or several joined by commas "
                         "[default: test,reworded, side by side]")
    ap.add_argument("--arms", default=",".join(ALL))
    ap.add_argument("--category", default=None, help="comma-separated categories")
    ap.add_argument("--trials", type=int, default=5, help="seeds for the random control")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--gguf", default=None, help="another GGUF model (default: the packaged Gemma 3 270M)")
    ap.add_argument("--json", type=Path, default=None, help="also write every trial here")
    a = ap.parse_args()
    arms = [x for x in a.arms.split(",") if x]
    bad = [x for x in arms if x not in ARMS]
    if bad:
        ap.error(f"unknown arm(s) {bad}")
    try:
        splits = parse_splits(a.split)
    except ValueError as e:
        ap.error(str(e))
    cases = load_splits(default_folder(), splits, categories=a.category.split(",") if a.category else None)
    be = {}

    def backend(trial: int):
        if "b" not in be:
            be["b"] = LlamaCppBackend("gemma-3-270m-q4_k_m", gguf=a.gguf, threads=a.threads,
                                      temperature=0.0, seed=0)
        return be["b"]

    print(f"{len(cases)} cases ({a.split}); before: {load()}", flush=True)
    t0 = time.perf_counter()
    trials = evaluate(cases, arms, backend, trials=a.trials,
                      progress=lambda s: print("  " + s, file=sys.stderr, flush=True))
    wall = time.perf_counter() - t0
    model = be["b"].model if be else "(no model used)"
    print(f"model {model}, {a.threads} threads, greedy; {wall:.0f} s in all; after: {load()}")
    print()
    print(table(rows(trials), per_category=len(splits) == 1))
    print()
    print(side_by_side(trials))
    print()
    print(done_when(trials))
    print()
    print("instruction checks (the reader alone) against the judges (cases that want a plan):")
    print(check_quality_table(check_quality([c for c in cases if c.expect == "plan"])))
    print()
    print(paper_tables(trials, arm="model" if "model" in arms else arms[0]))
    if a.json:
        import dataclasses

        a.json.write_text(json.dumps({"split": a.split, "model": model, "threads": a.threads,
                                      "rows": [r.as_dict() for r in rows(trials)],
                                      "split_rows": [r.as_dict() for r in split_rows(trials)],
                                      "done_when": done_rows(trials),
                                      "trials": [dataclasses.asdict(t) for t in trials]}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
