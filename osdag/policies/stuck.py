"""Which shipped policies cannot finish a plan, and why — for `osdag validate`'s warnings.

A valid plan finishes under `online` (validation rolls it forward so). `fixed` and
`sequential` keep to one order (the plan's Kahn order) and wait for the next task of it,
so a runtime precondition can stop them for good where online goes round it: an arm
whose next pick in that order comes while its hand still holds the cube of an earlier
pick waits forever. `stuck_policies(plan)` rolls the plan forward under each of them and
returns one warning per policy that gets stuck (the task, the reason, and a dependency
that fixes it where one does), grouped when several policies stop at the same task for
the same reason.

>>> from osdag.model import DurationModel, Plan, Robot, Scene, SceneObject, Skill, Task
>>> pick = Skill("pick", False, DurationModel(1.0), ("hand_empty",), ("grasp",))
>>> place = Skill("place", True, DurationModel(1.0), ("holding_object",), ("release",))
>>> s = Scene("s", (Robot("a", "manipulator", (0.0, 0.0, 0.0), 1.0, ("pick", "place")),),
...           tuple(SceneObject(o, "cube", (0.5, 0.0, 0.0)) for o in ("x", "y", "bin")),
...           {"pick": pick, "place": place})
>>> p = Plan("p", s, (Task(1, "a", "pick", "x"), Task(2, "a", "pick", "y"),
...                   Task(3, "a", "place", "y", "bin", (2,)), Task(4, "a", "place", "x", "bin", (1,))))
>>> [(w.policies, w.task, w.reason, w.fix) for w in stuck_policies(p)]
[(('fixed', 'sequential'), 2, 'robot a still holds x', 4)]
"""

from __future__ import annotations

from dataclasses import dataclass

from osdag.model import Plan

__all__ = ["Stuck", "stuck_policies", "CHECKED"]

#: the policies checked: the ones that keep to one order (online is validation's own)
CHECKED = ("fixed", "sequential")


@dataclass(frozen=True)
class Stuck:
    """`policies` cannot finish the plan: `task` waits forever because of `reason`;
    `fix`: a task that, made a dependency of `task`, lets them finish it (or None)."""

    policies: tuple[str, ...]
    task: int
    reason: str
    fix: int | None = None

    def message(self) -> str:
        who = " and ".join(self.policies)
        return (f"under --policy {who} the plan cannot finish: this task waits forever ({self.reason}); "
                "online finishes it")

    def hint(self) -> str | None:
        return None if self.fix is None else f"give task {self.task} dependency {self.fix} to run it under {' and '.join(self.policies)}"


def stuck_policies(plan: Plan, policies=CHECKED) -> list[Stuck]:
    """One `Stuck` per (task, reason) where some of `policies` get stuck, in task order.
    None where nothing in the world can stop a task (validate's quick-path condition:
    no skill with a precondition or an effect, nothing pooled): no roll-forward made."""
    from osdag.core.rollforward import roll_forward
    from osdag.core.validate import _nothing_to_roll

    if _nothing_to_roll(plan, frozenset()):
        return []
    from osdag.policies.registry import make_policy

    found: dict[tuple[int, str], list[str]] = {}
    fixes: dict[int, int | None] = {}
    for name in policies:
        rf = roll_forward(plan, make_policy(name))
        if rf.finished or not rf.stuck:
            continue
        tid = min(rf.stuck)
        why = rf.stuck[tid]
        found.setdefault((tid, why), []).append(name)
        if tid not in fixes:
            fixes[tid] = _fix(plan, tid, rf)
    out = []
    for (tid, why), ps in sorted(found.items()):
        fix = fixes[tid]
        if fix is not None and not _fixed_by(plan, tid, fix, ps):
            fix = None  # (a hint is given only when it is seen to work)
        out.append(Stuck(tuple(ps), tid, why, fix))
    return out


def _fixed_by(plan: Plan, tid: int, dep: int, policies) -> bool:
    """Whether the plan with `dep` added to task `tid`'s dependencies gets past `tid`
    under every one of `policies`."""
    import dataclasses

    from osdag.core.rollforward import roll_forward
    from osdag.policies.registry import make_policy

    tasks = tuple(dataclasses.replace(t, dependencies=t.dependencies + (dep,)) if t.id == tid else t
                  for t in plan.tasks)
    changed = dataclasses.replace(plan, tasks=tasks)
    return all(tid not in roll_forward(changed, make_policy(n)).stuck for n in policies)


def _fix(plan: Plan, tid: int, rf) -> int | None:
    """The one unfinished task that puts down what the stuck task's robot still holds,
    when making it a dependency of the stuck task makes no cycle; else None."""
    world = rf.world
    task = plan.by_id[tid]
    if world is None or not isinstance(task.robot, str):
        return None
    held = world.holding.get(task.robot)
    if held is None:
        return None
    from osdag.core.validate import _behind
    from osdag.core.world import has_effect

    done = {s.task.id for s, _ in rf.starts}
    puts = [t.id for t in plan.tasks if t.object == held and t.id not in done
            and has_effect(plan.scene, t, "release")]
    if len(puts) != 1:
        return None
    if puts[0] == tid or puts[0] in _behind(plan, {tid}):  # it comes after the stuck task already
        return None
    return puts[0]
