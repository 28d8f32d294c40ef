"""Which tasks physics can run: the executor has a handler (a motion) for the skills in
`kinematic.MOVES` — pick, place, handoff, open, close; a task of any other skill (a
custom manifest's `work` or `weld`) runs in the dry run only. `osdag validate` (its
physics target) says so, and the executor refuses such a plan before it builds a world
(one message, not a failed first task and thousands of cancellations). A person's task
(`kind: human`) is the person's to do, whatever its skill. Imports nothing heavy."""

from __future__ import annotations

from osdag.errors import PhysicsError, Problem
from osdag.model import Plan
from osdag.physics.kinematic import MOVES

__all__ = ["unhandled", "refuse_unhandled"]


def unhandled(plan: Plan) -> list[Problem]:
    """One problem per skill the plan's robot tasks use that physics has no handler for,
    at its first task, with how many tasks use it."""
    people = {r.id for r in plan.scene.robots if r.kind == "human"}
    uses: dict[str, list] = {}
    for t in plan.tasks:
        robots = (t.robot,) if isinstance(t.robot, str) else tuple(t.robot)
        if t.action not in MOVES and not all(r in people for r in robots):
            uses.setdefault(t.action, []).append(t)
    file = str(plan.source) if plan.source is not None else plan.name
    out = []
    for skill, tasks in uses.items():
        more = len(tasks) - 1
        which = f"{len(tasks):,} tasks use it" if more else "the only task that uses it"
        out.append(Problem(file, f"skill {skill} has no physics handler ({which}; the executor moves "
                                 f"{', '.join(MOVES)})", line=tasks[0].line, task=tasks[0].id,
                           hint="osdag simulate runs it; osdag execute cannot", code="physics-skill"))
    return out


def refuse_unhandled(plan: Plan) -> None:
    """`PhysicsError` naming each skill physics cannot run, before any world is built."""
    if problems := unhandled(plan):
        raise PhysicsError(problems)
