"""Write osdag/llm/data/fewshot.json: worked examples for the model's per-object questions.

    python benchmarks/make_fewshot.py

Made from the instruction benchmark's **dev** split only (the test split is held out:
never tuned on, never shown to a model as an example). Each example: the instruction,
the scene's movable objects and places, and for every movable object where the judge
wants it (or "stays").
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from osdag.llm.ask import STAY  # noqa: E402
from osdag.llm.bench import default_folder, load_cases  # noqa: E402
from osdag.llm.ground import Grounding  # noqa: E402


def main() -> int:
    pool = []
    for c in load_cases(default_folder(), split="dev"):
        g = Grounding(c.scene)
        where = {x.object: x.inside for x in c.goal if x.inside}
        movables = [o for o in c.scene.object_ids if o in g.movables]
        pool.append({"case": c.id, "instruction": c.instruction, "objects": movables,
                     "places": list(g.holders),
                     "answer": [[o, where.get(o, STAY)] for o in movables]})
    out = ROOT / "osdag" / "llm" / "data" / "fewshot.json"
    out.write_text(json.dumps(pool, indent=1) + "\n", encoding="utf-8")
    print(f"{out}: {len(pool)} examples from the dev split")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
