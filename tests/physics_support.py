"""Helpers for the physics tests: drive one skill handler in a world to its end."""

from __future__ import annotations


def run(world, gen):
    """Step `world` under the skill generator `gen` until it returns; its Outcome."""
    try:
        while True:
            next(gen)
            world.step()
    except StopIteration as e:
        return e.value
