"""Helpers for the physics tests: drive one skill handler in a world to its end; a
scene whose box and cup overlap."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(world, gen):
    """Step `world` under the skill generator `gen` until it returns; its Outcome."""
    try:
        while True:
            next(gen)
            world.step()
    except StopIteration as e:
        return e.value


def write_clash(tmp: Path) -> Path:
    """A scene in `tmp` whose box and cup overlap (fine for the dry run, not for physics)
    and a plan that puts the cup in the box; the plan's path."""
    arm = ROOT / "robots" / "arm.yaml"
    (tmp / "scene.yaml").write_text(
        "osdag: 1\nname: clash\nrobots:\n"
        f"  - {{id: arm_a, manifest: {arm}, base: [0.0, -0.5, 0.0]}}\n"
        "objects:\n"
        "  - {id: box, kind: box, position: [0.3, 0.0, 0.05]}\n"
        "  - {id: cup, kind: cup, position: [0.3, -0.15, 0.05]}\n"
        "goal:\n  - {object: cup, in: box}\n")
    (tmp / "plan.yaml").write_text(
        "osdag: 1\nname: clash\nscene: scene.yaml\ntasks:\n"
        "  - {id: 1, robot: arm_a, action: pick, object: cup, dependencies: []}\n"
        "  - {id: 2, robot: arm_a, action: place, object: cup, destination: box, dependencies: [1]}\n")
    return tmp / "plan.yaml"
