"""The physics executor: the dispatcher core driven by a SAPIEN clock.

One physics world holds every robot. Time advances in control ticks (a few physics
steps each); on every tick each running skill handler (`osdag.physics.skills`) is
advanced once, in task-id order — all robots move at once, and there is no thread per
robot, so a run is the same every time for the same plan and seed. A handler that ends
reports its outcome at the tick it ended on: a success becomes `complete(t)`, a failure
`fail(t, retry=True)` while retries are left, then `fail(t)` for good — which cancels
what depends on it while everything else goes on. Only after every outcome of an instant
has been reported is the dispatcher asked what starts then (FORMATS.md).

`execute` runs one `PhysicsRun` (its steps: build the world, start what the dispatcher
starts, advance the handlers one tick, finish each ended task — done, confirmed after a
failure, recovered, retried or failed for good —, settle, collect) and returns a
`PhysicsResult`: the `Schedule` (times in simulated seconds; its `extra` carries `success`
— every task done and the scene's goal holding in the final object poses, not in the
symbolic world — and `outcomes`, per task: status, attempts and the reason of each failed
attempt) plus the physics facts that are not part of the schedule: the world, the wall
time, the recorded frames and GIF.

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
is cancelled. If physics shows the object resting in its destination after a failed
attempt, however it got there (let go a little early, or fallen a few cm into it), the
task is done: physics confirms it.

People (`kind: human` robots) need `humans` (e.g. `osdag.human.TerminalHumans`): their
tasks are shown when dispatched and asked done/failed when due at simulated time, while
the arms go on (`osdag.physics.human`); a "done" moves the object in physics as the
person says, and the outcome carries `reported_by` (the person's word, not a physics
confirmation). Without `humans`, a plan with a person is refused (`OsdagError`).
"""

from __future__ import annotations

import random
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Generator

from osdag.core.dispatch import Dispatcher, Policy
from osdag.policies.registry import make_policy
from osdag.model import Plan
from osdag.core.schedule import Schedule, ScheduledTask
from osdag.core.world import motion_of, too_far
from osdag.physics.world import RESTING_SPEED

#: a task whose handler runs longer than this (simulated seconds) fails as timed out
TASK_TIMEOUT = 60.0
#: retries of a failed task (attempts = 1 + retries); 3 keeps a run at P = 0.2 finishing
MAX_RETRIES = 3
#: at most this long (simulated s) the world settles after the last task, before the
#: goal is judged
FINAL_SETTLE = 2.0
#: skills that carry a held object (a failure after the grasp may drop it)
CARRIES = ("place", "handoff")
#: with a live view and a renderer: a frame for the page every this many simulated s, at
#: most this many per wall second, and rendering at most this share of the wall time
#: (on a CPU renderer one frame takes ~0.4 s)
LIVE_FRAME_EVERY, LIVE_FRAMES_PER_S, LIVE_RENDER_SHARE = 0.25, 4.0, 0.2


@dataclass
class PhysicsResult:
    """What a physics run gives: the schedule, and the physics facts beside it.

    `schedule` is the FORMATS.md schedule (the same for the same plan and seed);
    `world` the `PhysicsWorld` as the run left it (to inspect the final poses);
    `wall_seconds` the wall time of the run (differs run to run, so not in the
    schedule); `frames` and `gif` what `record` saved (empty / None without)."""

    schedule: Schedule
    world: Any
    wall_seconds: float
    frames: list[Path] = field(default_factory=list)
    gif: Path | None = None

    @property
    def success(self) -> bool:
        """Every task done and the scene's goal holding in the final poses."""
        return bool(self.schedule.extra.get("success"))

    @property
    def outcomes(self) -> list[dict[str, Any]]:
        return self.schedule.extra.get("outcomes", [])

    @property
    def makespan(self) -> float:
        return self.schedule.makespan

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall second."""
        return self.makespan / max(self.wall_seconds, 1e-9)

    def to_json(self) -> dict[str, Any]:
        """The schedule's FORMATS.md JSON object."""
        return self.schedule.to_json()


@dataclass
class _Running:
    """A task's attempt in progress: its dispatch, its handler, whether a fault was drawn."""

    start: Any  # osdag.dispatch.Start
    handler: Generator
    fault: bool
    began: float  # when this attempt began (simulated s)
    waited0: float = 0.0  # the robot's zone waits (s) before it began


class PhysicsRun:
    """One run of a plan in physics: the dispatcher, the world and the handlers.

    `run()` takes the steps in order: `start_ready` (what the dispatcher starts now),
    then per tick `advance` (every running handler one tick, each ended task `finish`ed,
    what that frees started, until nothing changes at this instant) and a world step;
    at the end `settle` and `result`. `finish` decides an ended attempt: `_done`,
    `_confirmed` (physics shows the object in place after a failure), `_recover` (the
    executor picks a dropped object again itself), a retry, or `_give_up`.
    """

    def __init__(self, plan: Plan, policy: str | Policy = "online", *, seed: int = 0,
                 faults: float = 0.0, drops: float = 0.0, max_retries: int = MAX_RETRIES,
                 task_timeout: float = TASK_TIMEOUT,
                 on_event: Callable[[str, float, int, str], None] | None = None,
                 world: Any = None, record: Any = None, fps: float = 10.0, humans: Any = None,
                 feed: Any = None):
        self.plan = plan
        self.feed = feed
        self.seed, self.faults, self.drops = seed, faults, drops
        self.max_retries, self.task_timeout = max_retries, task_timeout
        self.on_event, self.humans = on_event, humans
        self.people = {r.id for r in plan.scene.robots if r.kind == "human"}
        self._refuse_people_without_humans()
        from osdag.physics.handled import refuse_unhandled

        refuse_unhandled(plan)  # before the world is built: one message, not a cancelled run
        self.wall0 = time.perf_counter()
        live = False  # live frames for the page, where a render device exists
        if world is None and feed is not None:
            from osdag.physics.render import render_available

            live = render_available()
        self.world = world if world is not None else self._build(record is not None, live)
        self.recorder = None
        if record is not None:
            from osdag.physics.record import Recorder

            self.recorder = Recorder(self.world, record, fps)
        self.camera = None  # the live view's camera (the recorder's, when recording)
        if feed is not None and getattr(self.world, "render", False):
            from osdag.physics.record import Recorder

            self.camera = self.recorder or Recorder(self.world, None)
        self.ticks = 0
        self._frame_ticks = max(1, round(LIVE_FRAME_EVERY / self.world.tick))
        self._next_frame = 0.0  # wall time (perf_counter) before which no live frame is taken
        self.d = Dispatcher(plan, make_policy(policy))
        self.rng = random.Random(seed)
        self.running: dict[int, _Running] = {}
        self.extra: dict[int, int] = {}  # id → attempts the executor ran itself (recoveries)
        self.rows: dict[int, ScheduledTask] = {}
        self.outcomes: dict[int, dict[str, Any]] = {}

    # -- setting up -------------------------------------------------------------------

    def _refuse_people_without_humans(self) -> None:
        if self.people and self.humans is None:
            from osdag.errors import OsdagError

            who = sorted(self.people)[0]
            raise OsdagError(f"robot {who} is a person (kind: human): run with --ask-humans "
                             "(execute(..., humans=TerminalHumans(...)))",
                             file=self.plan.source or self.plan.name)

    def _build(self, render: bool, live: bool = False):
        from osdag.physics.build import build

        if render:
            from osdag.physics.render import render_available

            if not render_available():
                raise RuntimeError("--record needs a render device (a GPU, or Mesa lavapipe: "
                                   "scripts/install-lavapipe.sh); none was found")
        return build(self.plan.scene, render=render or live)

    # -- the steps ----------------------------------------------------------------------

    def run(self) -> PhysicsResult:
        """Run the plan to its end; the result."""
        self.start_ready(self.world.now)
        if self.feed is not None:
            self.feed.sync(self.d, self.world.now)
        while True:
            now = self.world.now
            changed = self.advance(now)
            if self.feed is not None:
                if changed:
                    self.feed.sync(self.d, now)
                else:
                    self.feed.tick(now)
                self.live_frame()
            if not self.running:
                break
            self.step()
        self.settle()
        if self.camera is not None:  # the final picture
            self.live_frame(final=True)
        return self.result()

    def step(self) -> None:
        """One control tick of the world (and a picture when one is due)."""
        self.world.step()
        self.ticks += 1
        if self.recorder is not None:
            self.recorder.tick()

    def live_frame(self, final: bool = False) -> None:
        """Give the live view the latest camera picture, when one is due: every
        `LIVE_FRAME_EVERY` simulated s, rendering at most `LIVE_RENDER_SHARE` of the wall time."""
        if self.camera is None:
            return
        if not final and (self.ticks % self._frame_ticks or time.perf_counter() < self._next_frame):
            return
        from osdag.physics.record import png_bytes

        t0 = time.perf_counter()
        self.feed.frame(png_bytes(self.camera.picture()))
        took = time.perf_counter() - t0
        self._next_frame = t0 + max(1.0 / LIVE_FRAMES_PER_S, took / LIVE_RENDER_SHARE)

    def start_ready(self, now: float) -> list[int]:
        """Start every task the dispatcher starts at `now`; their ids."""
        from . import skills
        from osdag.physics.human import human_task

        new = []
        for s in self.d.dispatch(now):
            t = s.task
            human = s.robot in self.people
            fault = False if human else self.draw(t.action)
            arm = self.world.arms.get(s.robot)
            if human:
                self.humans.on_start(s)
                gen = human_task(self.world, s, self.humans)
            elif arm is None:
                gen = skills._now(skills.Outcome(False, f"robot {s.robot} has no arm in the physics world"))
            else:
                gen = skills.handler(self.world, arm, t.action, t.object, t.destination, fault=fault)
                if s.robot in self.world.aside:  # another arm moves it out of its way first
                    gen = skills.while_aside(self.world, arm, gen)
            self.running[t.id] = _Running(s, gen, fault, now, self.world.waited.get(s.robot, 0.0))
            self.world.busy.add(s.robot)
            if self.feed is not None:
                self.feed.started(s, self.d.attempts[t.id] + self.extra.get(t.id, 0), now + s.duration)
            self._note_start(s, now)
            self.tell("start", now, t.id, f"{s.robot}: {t.label()}" + (" [fault injected]" if fault else ""))
            new.append(t.id)
        return new

    def advance(self, now: float) -> bool:
        """At instant `now`: advance every running handler once, report what ended,
        start what that frees (and advance those once too), until nothing changes.
        Whether any task ended."""
        from . import skills

        advanced: set[int] = set()
        changed = False
        while True:
            ended = []
            for tid in sorted(self.running):
                if tid in advanced:
                    continue
                advanced.add(tid)
                r = self.running[tid]
                try:
                    next(r.handler)
                except StopIteration as e:
                    ended.append((tid, e.value))
                    continue
                # a person's task ends when due (its expected duration), whatever that is
                if now - r.began > self.task_timeout and r.start.robot not in self.people:
                    r.handler.close()
                    ended.append((tid, skills.Outcome(False, f"timed out after {self.task_timeout:g} s")))
            for tid, out in ended:
                self.finish(tid, out, now)
            if not ended:
                return changed
            changed = True
            self.start_ready(now)

    def finish(self, tid: int, out, now: float) -> None:
        """An attempt of task `tid` ended with `out`: done, confirmed, recovered, retried
        or failed for good."""
        r = self.running.pop(tid)
        s = r.start
        self.world.busy = {x.start.robot for x in self.running.values()}
        row, o = self.rows[tid], self.outcomes[tid]
        row.end = now
        tries = self.d.attempts[tid] + self.extra.get(tid, 0)
        row.attempts = o["attempts"] = tries
        if out.ok:
            # seconds of this attempt spent waiting for a zone another robot held
            o["waited"] = round(self.world.waited.get(s.robot, 0.0) - r.waited0, 6)
            # when, after the attempt began, the arm asked for a zone and let it go
            asked, freed = self.world.zone_times.get(s.robot, (-1.0, -1.0))
            if r.began <= asked <= freed <= now:
                o["zone"] = [round(asked - r.began, 6), round(freed - r.began, 6)]
            return self._done(s, now, human=s.robot in self.people)
        o["failures"].append({"at": now, "reason": out.reason, "fault": r.fault})
        if s.robot in self.people:
            o["failures"][-1]["reported_by"] = s.robot
        t = s.task
        held, pos = self.reconcile(s)
        if t.action in CARRIES and self.world.arms.get(s.robot) is not None and not held and pos is not None:
            return self._after_drop(s, out.reason, pos, tries, now)
        if tries <= self.max_retries:
            self.d.fail(tid, now, out.reason, retry=True)
            self.tell("retry", now, tid, out.reason)
            if self.feed is not None:
                self.feed.ended(tid, now, "retried", out.reason)
        else:
            self._give_up(tid, out.reason, now)

    def settle(self) -> None:
        """Before the goal is judged, everything comes to rest (an apple rolling in a
        drawer just shut is not yet "in" it): up to `FINAL_SETTLE` simulated seconds
        until no object moves; what a person reported moved settles `SETTLE` first.
        The schedule's times do not change (nothing runs)."""
        from osdag.physics.human import SETTLE

        w = self.world
        if w.settle_after:
            for _ in range(max(1, round(SETTLE / w.tick))):
                self.step()
        moving = [k for k, b in w.bodies.items() if b.dynamic]
        for _ in range(max(1, round(FINAL_SETTLE / w.tick))):
            if all(w.speed(k) <= RESTING_SPEED / 5 for k in moving):
                break
            self.step()

    def result(self) -> PhysicsResult:
        """The schedule and outcomes of the run as it stands."""
        d, outcomes = self.d, self.outcomes
        for tid, cause in d.cancelled.items():  # cancelled tasks: their ids and why
            outcomes[tid] = {"id": tid, "status": "cancelled", "attempts": 0,
                             "reason": f"depends on failed task {cause}", "failures": []}
        self._close_unfinished(d.blocked())
        sched = Schedule(self.plan.name, d.policy.name, sorted(self.rows.values(), key=lambda t: t.id))
        if not d.all_done:
            sched.blocked = [{"id": b.task.id, "reason": b.reason} for b in d.blocked()]
        sched.unmet_goals = self.world.goal_unmet()
        sched.extra["success"] = d.all_done and not sched.unmet_goals
        sched.extra["outcomes"] = [outcomes[k] for k in sorted(outcomes)]
        sched.extra["executor"] = "sapien"
        sched.extra["seed"] = self.seed
        sched.extra["faults"] = self.faults
        sched.extra["drops"] = self.drops
        wall = time.perf_counter() - self.wall0
        res = PhysicsResult(sched, self.world, wall)
        if self.recorder is not None:
            res.gif = self.recorder.close()
            res.frames = list(self.recorder.frames)
        return res

    def _close_unfinished(self, blocked) -> None:
        """Every task ends done, failed or cancelled, with its reason: a task whose failed
        attempt was never tried again fails (its last failure, and why no retry began);
        one that never started is cancelled (why it could not)."""
        for b in blocked:
            tid = b.task.id
            if tid in self.d.cancelled:
                continue
            o = self.outcomes.get(tid)
            if o is not None and o["status"] == "running":
                last = o["failures"][-1]["reason"] if o["failures"] else "no outcome"
                reason = f"{last}; not tried again: {b.reason}"
                o["status"], o["reason"] = "failed", reason
                row = self.rows[tid]
                row.status, row.note = "failed", reason
            elif o is None:
                self.outcomes[tid] = {"id": tid, "status": "cancelled", "attempts": 0,
                                      "reason": f"never started: {b.reason}", "failures": []}

    # -- the parts ------------------------------------------------------------------------

    def tell(self, kind: str, t: float, tid: int, text: str) -> None:
        if self.on_event is not None:
            self.on_event(kind, t, tid, text)

    def draw(self, action: str) -> bool:
        """Whether this attempt of `action` gets an injected fault (one draw per attempt)."""
        if action == "pick":
            return self.faults > 0 and self.rng.random() < self.faults
        if action in CARRIES:
            return self.drops > 0 and self.rng.random() < self.drops
        return False

    def _note_start(self, s, now: float) -> None:
        """The outcome and schedule rows of a task whose attempt starts now."""
        t = s.task
        o = self.outcomes.setdefault(
            t.id, {"id": t.id, "robot": s.robot, "status": "running", "attempts": 0,
                   "expected": round(s.duration, 6), "failures": []}
        )
        o["attempts"] = self.d.attempts[t.id] + self.extra.get(t.id, 0)
        sk = self.plan.scene.skills.get(t.action)
        if sk is not None:  # what the skill's duration model measures (calibrate fits to it)
            m = motion_of(t, self.d.robots[s.robot], self.d.world, sk.needs_destination)
            o.update((k, round(v, 6)) for k, v in m._asdict().items())
        o["robot"] = s.robot
        if t.id not in self.rows:
            self.rows[t.id] = ScheduledTask(t.id, s.robot, now, now, status="running")
        self.rows[t.id].robot = s.robot

    def _done(self, s, now: float, *, human: bool = False, confirmed_after: str | None = None) -> None:
        tid = s.task.id
        row, o = self.rows[tid], self.outcomes[tid]
        if confirmed_after is not None:
            o["confirmed_after_failure"] = True
        self.d.complete(tid, now)
        row.status = o["status"] = "done"
        o["seconds"] = round(now - s.time, 6)
        if human:  # the person's word: physics was made to agree, it did not confirm
            o["reported_by"] = s.robot
        if self.feed is not None:
            self.feed.ended(tid, now, "done", None if confirmed_after is None
                            else f"confirmed by physics after: {confirmed_after}")
        label = f"{s.robot}: {s.task.label()}"
        if confirmed_after is not None:
            label += f" (confirmed by physics after: {confirmed_after})"
        elif human:
            label += " (reported by the person)"
        self.tell("done", now, tid, label)

    def _after_drop(self, s, reason: str, pos, tries: int, now: float) -> None:
        """A carry failed and its object lies at `pos`, out of the hand: confirmed if it
        rests where the task puts it, else a recovery pick (or failed for good)."""
        from . import skills

        t = s.task
        tid = t.id
        arm = self.world.arms[s.robot]
        if skills.verify(self.world, arm, t.action, t.object, t.destination).ok:
            # resting where the task puts it, however it got there (set down and only the
            # retreat failed, or it slipped from the hand a few cm above the floor and
            # lay still there): physics confirms it; a recovery would pick it out again
            return self._done(s, now, confirmed_after=reason)
        if tries > self.max_retries:
            return self._give_up(tid, f"{reason}; {t.object} dropped at "
                                 f"[{pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f}] and no retries left", now)
        far = too_far(self.d.robots[s.robot], f"{t.object} where it fell", pos)
        if far:
            return self._give_up(tid, f"{reason}; {far}", now)
        # the executor retries the carry itself: a recovery pick, then the carry again
        self.extra[tid] = self.extra.get(tid, 0) + 1
        rec = {"at": now, "object_at": list(pos), "pick": "running"}
        o = self.outcomes[tid]
        o.setdefault("recoveries", []).append(rec)
        pf, dr = self.draw("pick"), self.draw(t.action)
        self.running[tid] = _Running(s, self._recover(s, arm, pf, dr, rec), pf or dr, now,
                                     self.world.waited.get(s.robot, 0.0))
        self.world.busy.add(s.robot)
        o["attempts"] = self.rows[tid].attempts = tries + 1
        if self.feed is not None:  # the recovery is a new attempt: a new bar from now
            self.feed.ended(tid, now, "retried", reason)
            self.feed.started(s._replace(time=now), tries + 1, now + s.duration)
        self.tell("retry", now, tid, f"{reason}; recovery pick of {t.object} at "
                  f"[{pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f}]" + (" [fault injected]" if pf or dr else ""))

    def _recover(self, s, arm, pick_fault: bool, drop: bool, rec: dict):
        """One executor-run attempt of a carry: pick the object where it lies, carry again."""
        from . import skills

        t = s.task
        out = yield from skills.pick(self.world, arm, t.object, fault=pick_fault)
        rec["pick"] = "done" if out.ok else out.reason
        if not out.ok:
            return skills.Outcome(False, f"recovery pick of {t.object} failed: {out.reason}")
        self.d.world.apply(("grasp",), s.robot, t)  # physics confirmed the grasp
        return (yield from skills.handler(self.world, arm, t.action, t.object, t.destination, fault=drop))

    def reconcile(self, s) -> tuple[bool, Any]:
        """After a failure: (whether the robot still holds the object, where it lies);
        the symbolic world learns where physics left an object no one holds."""
        from . import skills

        t = s.task
        w = self.world
        body = w.bodies.get(t.object)
        arm = w.arms.get(s.robot)
        if body is None or not body.dynamic or arm is None:
            return False, None
        if skills.holding(w, arm, t.object):
            return True, None
        pos = tuple(round(float(v), 4) for v in w.position(t.object))
        how, _who = self.d.world.where.get(t.object, (None, None))
        if how == "held" or how == "at":
            self.d.world.dropped(t.object, pos)
        return False, pos

    def _give_up(self, tid: int, reason: str, now: float) -> None:
        """Task `tid` fails for good (what depends on it is cancelled)."""
        self.d.fail(tid, now, reason)
        row, o = self.rows[tid], self.outcomes[tid]
        row.status = o["status"] = "failed"
        row.note = o["reason"] = reason
        self.tell("failed", now, tid, reason)
        if self.feed is not None:
            self.feed.ended(tid, now, "failed", reason)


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
    feed: Any = None,
) -> PhysicsResult:
    """Run `plan` in physics under `policy`; the schedule physics gave, and the world.

    `on_event(kind, t, task_id, text)` is told of every start ("start"), success
    ("done"), failed attempt ("retry") and final failure ("failed"). `world` may be a
    prebuilt `PhysicsWorld` of the plan's scene (e.g. to inspect it afterwards).
    `record` (a folder) saves camera frames every `1 / fps` simulated seconds and a GIF
    there (`osdag.physics.record`); it needs a render device (`render_available()`)
    and changes nothing in the run.
    `humans` (an object with `on_start(start)` and `outcome(start, now)`, as
    `osdag.human.TerminalHumans`) answers for the tasks of `kind: human` robots.
    `feed` (an `osdag.run.events.Feed`) is told every start, end and instant for the
    live view, and — where a render device exists — gets the latest camera frame
    every `LIVE_FRAME_EVERY` simulated seconds.
    """
    return PhysicsRun(plan, policy, seed=seed, faults=faults, drops=drops, max_retries=max_retries,
                      task_timeout=task_timeout, on_event=on_event, world=world, record=record,
                      fps=fps, humans=humans, feed=feed).run()


def summary(sched: Schedule) -> str:
    """A few human-readable lines: the outcome of every task and the verdict."""
    lines = []
    for o in sched.extra.get("outcomes", []):
        tail = ""
        if o["status"] == "cancelled" or "reason" in o:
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
