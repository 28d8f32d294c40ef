"""Perturbed layouts: a plan's scene with its objects moved a few centimetres.

`perturbed(plan, seed, shift)` moves every object except drawers by up to `shift`
metres in x and y (uniform, `random.Random(seed)`), keeps the heights, and accepts the
layout only if no two objects' footprints come closer than `CLEARANCE` and the plan
still validates (reach included) and builds true (`footprint.scene_problems`: no
overlap, nothing in a drawer's travel); else it draws again. For judging a model on layouts
nobody tuned (`benchmarks/physics_calibration.py`); the plan is named `NAME~SEED`.
"""

from __future__ import annotations

import dataclasses
import math
import random

from osdag.model import Plan
from osdag.shapes import shape_of

#: the least gap (m) between two objects' footprints in a perturbed layout
CLEARANCE = 0.015
TRIES = 200


def _clear(objects) -> bool:
    for i, a in enumerate(objects):
        for b in objects[i + 1:]:
            if "drawer" in (a.kind, b.kind):
                continue
            ra, rb = max(shape_of(a.kind).half[:2]), max(shape_of(b.kind).half[:2])
            if math.hypot(a.position[0] - b.position[0], a.position[1] - b.position[1]) < ra + rb + CLEARANCE:
                return False
    return True


def perturbed(plan: Plan, seed: int, shift: float = 0.05) -> Plan:
    """`plan` with its scene's objects moved by up to `shift` m (see the module doc);
    ValueError when no valid layout turns up in `TRIES` draws."""
    from osdag.core.validate import validate
    from osdag.physics.footprint import scene_problems

    rng = random.Random(seed)
    for _ in range(TRIES):
        objs = tuple(
            o if o.kind == "drawer" else dataclasses.replace(
                o, position=(o.position[0] + rng.uniform(-shift, shift),
                             o.position[1] + rng.uniform(-shift, shift), o.position[2]))
            for o in plan.scene.objects
        )
        if not _clear(objs):
            continue
        p = dataclasses.replace(plan, scene=dataclasses.replace(plan.scene, objects=objs),
                                name=f"{plan.name}~{seed}")
        if not validate(p) and not scene_problems(p.scene):
            return p
    raise ValueError(f"{plan.name}: no valid layout with objects moved by up to {shift} m in {TRIES} draws")
