"""Grid expansion: a sweep → its rows, one per run, in a fixed order.

A row is plain data — the kind of run, the plan (or benchmark case) and one value of
every axis its kind reads — and its `key`, a hash of exactly that data. A run is a
pure function of its row (every random draw is seeded from the row's `seed`), so the
same row gives the same result on any worker, in any order; `--resume` matches rows
by key, so adding a value to an axis keeps every run already done.

A row's key also covers the files it reads (`inputs`, given by the caller: a digest
of the plan, its scene, robot and skill manifests and models, the skills folder):
after an edit to any of them, `--resume` runs the rows that read it again.

The order is plans (or cases) outermost, then the axes in `spec.AXES` order, seed
innermost: rows of one plan are neighbours (the engine may send them out in another
order, longest first, and writes the table in this one).

>>> from pathlib import Path
>>> from osdag.sweep.spec import Sweep
>>> sw = Sweep("demo", "simulate", Path("s.yaml"), Path("."), plans=("plans/task1.yaml",),
...            axes={"policy": ("online", "fixed"), "seed": (0, 1)}, given=("policy", "seed"))
>>> [(r["policy"], r["seed"]) for r in rows(sw)]
[('online', 0), ('online', 1), ('fixed', 0), ('fixed', 1)]
>>> rows(sw)[0]["key"] == rows(sw)[0]["key"] != rows(sw)[1]["key"]
True
"""

from __future__ import annotations

import hashlib
import itertools
import json
from typing import Any, Callable

from osdag.sweep.spec import AXES, DEFAULTS, Sweep


def row_key(params: dict[str, Any]) -> str:
    """12 hex digits of the SHA-256 of the row's parameters (canonical JSON)."""
    text = json.dumps(params, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def rows(sweep: Sweep, cases: list[str] | None = None,
         inputs: Callable[[dict[str, Any]], str | None] | None = None) -> list[dict[str, Any]]:
    """Every run of `sweep` as a row: `row` (its number), `key`, `run`, `plan` or
    `case`, and one value per axis of its kind. `cases`: the eval cases' ids (the
    caller reads the benchmark). `inputs(params)`: a digest of the files the row's run
    reads, hashed into its key (not a column: the table stays the same wherever it runs)."""
    names = AXES[sweep.run]
    where = ("case", list(cases or [])) if sweep.run == "eval" else ("plan", list(sweep.plans))
    out = []
    for target in where[1]:
        for values in itertools.product(*(sweep.axes.get(a, (DEFAULTS[a],)) for a in names)):
            params = {"run": sweep.run, where[0]: target, **dict(zip(names, values)),
                      **({"settings": sweep.settings} if sweep.settings else {})}
            digest = inputs(params) if inputs is not None else None
            key = row_key(params if digest is None else {**params, "inputs": digest})
            out.append({"row": len(out), "key": key, **params})
    return out
