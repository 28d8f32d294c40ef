"""The physics executor: the dispatcher core driven by a SAPIEN clock.

One physics world holds every robot. Time advances in control ticks (a few physics
steps each); on every tick each running skill handler (`osdag.physics.skills`) is
advanced once, in task-id order — all robots move at once, and there is no thread per
robot, so a run is the same every time for the same plan and seed. A handler that ends
reports its outcome at the tick it ended on: a success becomes `complete(t)`, a failure
`fail(t, retry=True)` while retries are left, then `fail(t)` for good — which cancels
what depends on it while everything else goes on. Only after every outcome of an instant
has been reported is the dispatcher asked what starts then (FORMATS.md).

`execute` returns a `Schedule` whose times are simulated seconds; its `extra` carries
`success` (every task done and the scene's goal holding in the final object poses, not in
the symbolic world) and `outcomes`, per task: status, attempts and the reason of each
failed attempt.

Fault injection: with `faults=P`, each pick attempt fails with probability P (the
gripper opens mid-lift); with `drops=Q`, each place/handoff attempt fails with
probability Q (the object slips out of the hand as the carry begins). Both are drawn
from `random.Random(seed)` in the order attempts begin, so a seed gives the same faults
every run.

Recovery after a grasp: whenever a task fails, the executor reconciles the dispatcher's
symbolic world with physics — an object no arm holds any more is "at" the pose physics
gives, not "held" (`World.dropped`). A failed place/handoff whose object fell out of the
hand would then never pass its `holding_object` precondition again, so the executor
retries it itself, inside the same task and its retry budget: a *recovery pick* of the
object where it lies, then the place/handoff again (one attempt = both). Each recovery is
listed in the task's outcome (`recoveries`). If the object fell out of the robot's reach,
or the budget is spent, the task fails for good with the reason, and what depends on it
is cancelled. If physics shows the object already resting in its destination after a
failed attempt (e.g. it was let go a little early), the task is done: physics confirms it.

People (`kind: human` robots) need `humans` (e.g. `osdag.human.TerminalHumans`): their
tasks are shown when dispatched and asked done/failed when due at simulated time, while
the arms go on (`osdag.physics.human`); a "done" moves the object in physics as the
person says, and the outcome carries `reported_by` (the person's word, not a physics
confirmation). Without `humans`, a plan with a person is refused (`OsdagError`).
"""

from __future__ import annotations

import random
import time
from typing import Any, Callable

from osdag.core.dispatch import Dispatcher, Policy
from osdag.policies.registry import make_policy
from osdag.model import Plan
from osdag.core.schedule import Schedule, ScheduledTask
from osdag.core.world import too_far

#: a task whose handler runs longer than this (simulated seconds) fails as timed out
TASK_TIMEOUT = 60.0
#: retries of a failed task (attempts = 1 + retries); 3 keeps a run at P = 0.2 finishing
MAX_RETRIES = 3
#: skills that carry a held object (a failure after the grasp may drop it)
CARRIES = ("place", "handoff")


def execute(
    plan: Plan,
    policy: str | Policy = "online",
    *,
    seed: int = 0,
    faults: float = 0.0,
    drops: float = 0.0,
    max_retries: int = MAX_RETRIES,
    task_timeout: float = TASK_TIMEOUT,
    on_event: Callable[[str, float, int, str], None] | None = None,
    world: Any = None,
    record: Any = None,
    fps: float = 10.0,
    humans: Any = None,
) -> Schedule:
    """Run `plan` in physics under `policy`; return the schedule physics gave.

    `on_event(kind, t, task_id, text)` is told of every start ("start"), success
    ("done"), failed attempt ("retry") and final failure ("failed"). `world` may be a
    prebuilt `PhysicsWorld` of the plan's scene (e.g. to inspect it afterwards).
    `record` (a folder) saves camera frames every `1 / fps` simulated seconds and a GIF
    there (`osdag.physics.record`); it needs a render device (`scene.render_available()`)
    and changes nothing in the run.
    `humans` (an object with `on_start(start)` and `outcome(start, now)`, as
    `osdag.human.TerminalHumans`) answers for the tasks of `kind: human` robots.
    """
    from . import skills
    from osdag.physics.human import SETTLE, human_task
    from osdag.physics.scene import build

    people = {r.id for r in plan.scene.robots if r.kind == "human"}
    if people and humans is None:
        from osdag.errors import OsdagError

        who = sorted(people)[0]
        raise OsdagError(f"robot {who} is a person (kind: human): run with --ask-humans "
                         "(execute(..., humans=TerminalHumans(...)))", file=plan.source or plan.name)

    wall0 = time.perf_counter()
    recorder = None
    if world is None:
        if record is not None:
            from osdag.physics.scene import render_available

            if not render_available():
                raise RuntimeError("--record needs a render device (a GPU, or Mesa lavapipe: "
                                   "scripts/install-lavapipe.sh); none was found")
        world = build(plan.scene, render=record is not None)
    if record is not None:
        from osdag.physics.record import Recorder

        recorder = Recorder(world, record, fps)
    d = Dispatcher(plan, make_policy(policy))
    rng = random.Random(seed)
    running: dict[int, tuple[Any, Any, bool]] = {}  # id → (Start, handler, fault)
    began: dict[int, float] = {}  # id → when its current attempt began
    extra: dict[int, int] = {}  # id → attempts the executor ran itself (recoveries)
    rows: dict[int, ScheduledTask] = {}
    outcomes: dict[int, dict[str, Any]] = {}

    def tell(kind: str, t: float, tid: int, text: str) -> None:
        if on_event is not None:
            on_event(kind, t, tid, text)

    def start(now: float) -> list[int]:
        new = []
        for s in d.dispatch(now):
            t = s.task
            human = s.robot in people
            fault = False if human else draw(t.action)
            arm = world.arms.get(s.robot)
            if human:
                humans.on_start(s)
                gen = human_task(world, s, humans)
            elif arm is None:
                gen = skills._now(skills.Outcome(False, f"robot {s.robot} has no arm in the physics world"))
            else:
                gen = skills.handler(world, arm, t.action, t.object, t.destination, fault=fault)
            running[t.id] = (s, gen, fault)
            began[t.id] = now
            o = outcomes.setdefault(
                t.id, {"id": t.id, "robot": s.robot, "status": "running", "attempts": 0,
                       "expected": round(s.duration, 6), "failures": []}
            )
            o["attempts"] = d.attempts[t.id] + extra.get(t.id, 0)
            sk = plan.scene.skills.get(t.action)
            if sk is not None:
                from osdag.model import distance

                pt = d.world.target_point(s.robot, t, sk.needs_destination)
                o["metres"] = round(distance(d.robots[s.robot].base, pt), 6)
            o["robot"] = s.robot
            if t.id not in rows:
                rows[t.id] = ScheduledTask(t.id, s.robot, now, now, status="running")
            rows[t.id].robot = s.robot
            tell("start", now, t.id, f"{s.robot}: {t.label()}" + (" [fault injected]" if fault else ""))
            new.append(t.id)
        return new

    def draw(action: str) -> bool:
        if action == "pick":
            return faults > 0 and rng.random() < faults
        if action in CARRIES:
            return drops > 0 and rng.random() < drops
        return False

    def recover(s, arm, pick_fault: bool, drop: bool, rec: dict):
        """One executor-run attempt of a carry: pick the object where it lies, carry again."""
        t = s.task
        out = yield from skills.pick(world, arm, t.object, fault=pick_fault)
        rec["pick"] = "done" if out.ok else out.reason
        if not out.ok:
            return skills.Outcome(False, f"recovery pick of {t.object} failed: {out.reason}")
        d.world.apply(("grasp",), s.robot, t)  # physics confirmed the grasp
        return (yield from skills.handler(world, arm, t.action, t.object, t.destination, fault=drop))

    def reconcile(s) -> tuple[bool, Any]:
        """After a failure: (whether the robot still holds the object, where it lies)."""
        t = s.task
        body = world.bodies.get(t.object)
        arm = world.arms.get(s.robot)
        if body is None or not body.dynamic or arm is None:
            return False, None
        if skills.holding(world, arm, t.object):
            return True, None
        pos = tuple(round(float(v), 4) for v in world.position(t.object))
        how, who = d.world.where.get(t.object, (None, None))
        if how == "held" or how == "at":  # the symbolic world learns where physics left it
            d.world.dropped(t.object, pos)
        return False, pos

    def give_up(tid: int, s, row, o, reason: str, now: float) -> None:
        d.fail(tid, now, reason)
        row.status = o["status"] = "failed"
        row.note = reason
        tell("failed", now, tid, reason)

    def finish(tid: int, out, now: float) -> None:
        s, _gen, fault = running.pop(tid)
        row, o = rows[tid], outcomes[tid]
        row.end = now
        tries = d.attempts[tid] + extra.get(tid, 0)
        row.attempts = o["attempts"] = tries
        human = s.robot in people
        if out.ok:
            d.complete(tid, now)
            row.status = o["status"] = "done"
            o["seconds"] = round(now - s.time, 6)
            if human:  # the person's word: physics was made to agree, it did not confirm
                o["reported_by"] = s.robot
            tell("done", now, tid, f"{s.robot}: {s.task.label()}" + (" (reported by the person)"
                                                                     if human else ""))
            return
        o["failures"].append({"at": now, "reason": out.reason, "fault": fault})
        if human:
            o["failures"][-1]["reported_by"] = s.robot
        t = s.task
        held, pos = reconcile(s)
        arm = world.arms.get(s.robot)
        if t.action in CARRIES and arm is not None and not held and pos is not None:
            if skills.verify(world, arm, t.action, t.object, t.destination).ok:
                # the object rests where the task puts it after all: physics confirms it
                o["confirmed_after_failure"] = True
                d.complete(tid, now)
                row.status = o["status"] = "done"
                o["seconds"] = round(now - s.time, 6)
                tell("done", now, tid, f"{s.robot}: {t.label()} (confirmed by physics after: {out.reason})")
                return
            if tries > max_retries:
                return give_up(tid, s, row, o, f"{out.reason}; {t.object} dropped at "
                               f"[{pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f}] and no retries left", now)
            far = too_far(d.robots[s.robot], f"{t.object} where it fell", pos)
            if far:
                return give_up(tid, s, row, o, f"{out.reason}; {far}", now)
            # the executor retries the carry itself: a recovery pick, then the carry again
            extra[tid] = extra.get(tid, 0) + 1
            rec = {"at": now, "object_at": list(pos), "pick": "running"}
            o.setdefault("recoveries", []).append(rec)
            pf, dr = draw("pick"), draw(t.action)
            running[tid] = (s, recover(s, arm, pf, dr, rec), pf or dr)
            began[tid] = now
            o["attempts"] = row.attempts = tries + 1
            tell("retry", now, tid, f"{out.reason}; recovery pick of {t.object} at "
                 f"[{pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f}]" + (" [fault injected]" if pf or dr else ""))
            return
        if tries <= max_retries:
            d.fail(tid, now, out.reason, retry=True)
            tell("retry", now, tid, out.reason)
        else:
            give_up(tid, s, row, o, out.reason, now)

    start(world.now)
    while True:
        now = world.now
        advanced: set[int] = set()
        while True:  # at this instant: advance, report, dispatch, until nothing changes
            ended = []
            for tid in sorted(running):
                if tid in advanced:
                    continue
                advanced.add(tid)
                s, gen, _f = running[tid]
                try:
                    next(gen)
                except StopIteration as e:
                    ended.append((tid, e.value))
                    continue
                if now - began[tid] > task_timeout and s.robot not in people:  # a person's
                    # task ends when due (its expected duration), whatever that is
                    gen.close()
                    ended.append((tid, skills.Outcome(False, f"timed out after {task_timeout:g} s")))
            for tid, out in ended:
                finish(tid, out, now)
            if not ended:
                break
            start(now)
        if not running:
            break
        world.step()
        if recorder is not None:
            recorder.tick()

    if world.settle_after:  # what a person reported moved: let it settle before judging
        for _ in range(max(1, round(SETTLE / world.tick))):
            world.step()
            if recorder is not None:
                recorder.tick()

    # cancelled tasks: their ids and why
    for tid, cause in d.cancelled.items():
        outcomes[tid] = {"id": tid, "status": "cancelled", "attempts": 0,
                         "reason": f"depends on failed task {cause}", "failures": []}
    for b in d.blocked():
        outcomes.setdefault(b.task.id, {"id": b.task.id, "status": "blocked", "attempts": 0,
                                        "reason": b.reason, "failures": []})
    sched = Schedule(plan.name, d.policy.name, sorted(rows.values(), key=lambda t: t.id))
    if not d.all_done:
        sched.blocked = [{"id": b.task.id, "reason": b.reason} for b in d.blocked()]
    sched.unmet_goals = world.goal_unmet()
    success = d.all_done and not sched.unmet_goals
    sched.extra["success"] = success
    sched.extra["outcomes"] = [outcomes[k] for k in sorted(outcomes)]
    sched.extra["executor"] = "sapien"
    sched.extra["seed"] = seed
    sched.extra["faults"] = faults
    if drops:
        sched.extra["drops"] = drops
    wall = time.perf_counter() - wall0
    # not in extra: wall time differs run to run, the schedule must not
    sched.wall_seconds = wall  # type: ignore[attr-defined]
    sched.world = world  # type: ignore[attr-defined]
    if recorder is not None:  # not in extra either: the schedule is the same without
        gif = recorder.close()
        sched.frames = recorder.frames  # type: ignore[attr-defined]
        sched.gif = gif  # type: ignore[attr-defined]
    return sched


def summary(sched: Schedule) -> str:
    """A few human-readable lines: the outcome of every task and the verdict."""
    lines = []
    for o in sched.extra.get("outcomes", []):
        tail = ""
        if o["status"] in ("cancelled", "blocked"):
            tail = f" — {o['reason']}"
        elif o["failures"]:
            tail = " — " + "; ".join(f["reason"] for f in o["failures"])
        if o.get("reported_by"):
            tail += f" (reported by {o['reported_by']}, not confirmed by physics)"
        lines.append(f"task {o['id']}: {o['status']} after {o['attempts']} attempt(s){tail}")
    for g in sched.unmet_goals:
        lines.append(f"goal not met: {g}")
    verdict = "SUCCESS" if sched.extra.get("success") else "FAILURE"
    lines.append(f"{verdict}: makespan {sched.makespan:.2f} s simulated")
    return "\n".join(lines)
