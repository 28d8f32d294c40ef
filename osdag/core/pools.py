"""Capability pools: which robots may do a task.

A task names one robot, a list of robots, or `any` (FORMATS.md). The robots that may do
a pooled task are those of its pool, in scene order, that exist, declare the task's
skill, and are not the task's handoff receiver (nobody hands an object to itself).
At dispatch time a pooled task also needs the chosen robot to reach the object, even
when the skill itself names no reach precondition (`preconditions_for`).

One more rule keeps pools from dead-ending: a pooled task that grasps an object which a
dependent task of a fixed robot must then be holding (a pick before that robot's place)
is bound to that robot, since a pick and its place are one robot's work. Without it a
free robot could take the pick and leave the place's robot waiting forever.

The dispatcher, the validator's roll-forward and the bounds all ask this module, so
they agree on who may do what.
"""

from __future__ import annotations

from osdag.core.graph import successors
from osdag.model import ANY, Plan, Scene, Task
from osdag.core.world import World


def listed(task: Task, scene: Scene) -> list[str]:
    """The robot ids the task names (for `any`: every robot of the scene)."""
    if task.robot == ANY:
        return list(scene.robot_ids)
    if isinstance(task.robot, str):
        return [task.robot]
    return list(task.robot)


def capable(task: Task, scene: Scene) -> list[str]:
    """Robots of the task's pool, in scene order, that declare its skill (no self-handoff)."""
    named = set(listed(task, scene))
    return [
        r.id for r in scene.robots
        if r.id in named and task.action in r.skills and r.id != task.destination
    ]


def pools(plan: Plan) -> dict[int, list[str]]:
    """id → the robots that may do it, for every pooled task of the plan.

    A pooled grasp is narrowed to the robots that can go on with what the grasp is
    for: the robot of a fixed task that must then hold the object; for a pooled one,
    the robots that may do it and reach where it goes. A pooled grasp of an object
    that a task hands to robot X is X's (the handoff was made for X).
    """
    scene = plan.scene
    if not any(t.is_pooled for t in plan.tasks):
        return {}
    succ = successors(plan.tasks)
    tasks = plan.by_id
    world = World.initial(scene)
    out: dict[int, list[str]] = {}
    for t in plan.tasks:
        if not t.is_pooled:
            continue
        cands = capable(t, scene)
        skill = scene.skills.get(t.action)
        if skill is not None and "grasp" in skill.effects:
            for s in (tasks[i] for i in succ[t.id]):
                if s.object != t.object or not _needs(scene, s, "holding_object"):
                    continue
                if not s.is_pooled:
                    keep = {s.robot}
                else:
                    keep = {r for r in capable(s, scene) if _reaches_target(world, scene, r, s)}
                cands = [r for r in cands if r in keep]
            for d in t.dependencies:
                p = tasks.get(d)
                if (p is not None and p.object == t.object and p.destination in scene.robot_ids
                        and "release" in getattr(scene.skills.get(p.action), "effects", ())):
                    cands = [r for r in cands if r == p.destination]
        out[t.id] = cands
    return out


def _needs(scene: Scene, task: Task, precondition: str) -> bool:
    return precondition in getattr(scene.skills.get(task.action), "preconditions", ())


def _reaches_target(world: World, scene: Scene, robot: str, task: Task) -> bool:
    """Whether `robot` reaches where `task` goes (its destination, else its object),
    judged where things stand in the scene: a static first cut for allocation."""
    if task.destination:
        point = world.destination_point(robot, task.destination)
    else:
        point = world.position(task.object)
    return scene.robot(robot).reaches(point)


def preconditions_for(task: Task, scene: Scene) -> tuple[str, ...]:
    """The skill's preconditions; for a pooled task, reaching the object is one of them."""
    skill = scene.skills.get(task.action)
    pre = skill.preconditions if skill is not None else ()
    if task.is_pooled and "object_reachable" not in pre:
        pre = tuple(pre) + ("object_reachable",)
    return tuple(pre)
