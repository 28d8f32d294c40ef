"""The dry run: the dispatcher driven by a discrete-event clock.

Each started task is one timed event of its duration (the task's `duration`, or its
skill's model × the robot's speed, optionally with noise). When the last event of an
instant has been processed — so every task finishing at t has been reported — the
dispatcher is asked what starts at t. No process per robot and no polling: the cost is
one event per task, on SimPy's `Environment` (`osdag.run.clock`). A skill whose model has `zone` works over a zone one robot
at a time (`core.zones`), for the share of its duration the model gives: a task
that comes to its zone while another robot's task holds it waits inside the task, as
the arm does in physics, and ends that much later.

`simulate` returns a `Schedule`; `monte_carlo` repeats it with noisy durations and
returns the makespan distribution: one σ for every task, or each skill's own
(`CALIBRATED`: the `noise_pct` that `osdag calibrate` measured in physics); with
`faults=P`, each pick attempt also fails with probability P and is retried, as
`osdag execute --faults P` injects faults in physics (`with_faults`).

`durations` (a `Timed`) replaces the skill models' durations with another source's
per task — `osdag.physics.kinematic`'s, the motions the executor would run — and its
per-task zone shares; the CLI injects it (this layer imports no physics), and the
schedule's `extra["durations"]` names the model that timed the run.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Callable

from osdag.core.dispatch import Dispatcher, Policy, Start
from osdag.core.schedule import Schedule, ScheduledTask
from osdag.core.zones import ZoneBook
from osdag.files.bulk import gc_paused
from osdag.model import Plan
from osdag.policies.registry import make_policy
from osdag.run.clock import Clock, Paced, default_clock

if TYPE_CHECKING:
    import random

# End times are rounded to this grid so that tasks finishing "at the same time" by
# different sums of floats really do finish at the same instant.
_GRID = 9


#: `monte_carlo(noise_pct=CALIBRATED)`: each skill's own measured spread
CALIBRATED = "calibrated"
#: `monte_carlo(faults=P)`: the skills whose attempts fail with probability P — those
#: `osdag execute --faults P` injects faults into (a pick's hand opens mid-lift)
FAULTY = ("pick",)
#: ... the reason a failed attempt gives, and the retries a task has (as
#: `osdag.physics.execute.MAX_RETRIES`; a test keeps them equal)
INJECTED = "injected fault: the hand opened mid-lift"
FAULT_RETRIES = 3
#: ... and what a failed attempt costs, × its duration: in physics a faulted pick goes
#: on to mid-lift, lets go, rises and goes home. 1.17: the mean over 26 faulted picks
#: (5 plans × seeds 0–4, `benchmarks/physics_calibration.py --first-seed 601`); judged
#: on seeds 5–9 with other layouts' models, the dry run replaying physics' own failures
#: erred −2.1 % (mean |error| 4.1 %) against −4.0 % (5.6 %) charging 1× (docs/physics.md)
FAULT_COST = 1.17


@dataclass(frozen=True)
class Timed:
    """Task durations from a source other than the skill manifests: `model` names it
    ("kinematic"); `seconds` task id → seconds of work (zone waits not included; a
    task not in it keeps its manifest duration); `zones` task id → (from, to), the
    shares of those seconds it works over its work zone (`core.zones`); `noise_pct`
    skill → σ (%) of physics' durations about this source's, which `monte_carlo`
    draws with for `noise_pct=CALIBRATED` (in place of the manifests' `noise_pct`);
    `spread` skill → the quantiles (at 0, 1/(n−1), …, 1) of physics' duration ÷ this
    source's, which `CALIBRATED` draws from instead where a skill has them (a shape,
    not only a width: most tasks match to the tick, a few take much longer)."""

    model: str
    seconds: dict[int, float]
    zones: dict[int, tuple[float, float]] = field(default_factory=dict)
    noise_pct: dict[str, float] = field(default_factory=dict)
    spread: dict[str, tuple[float, ...]] = field(default_factory=dict)

    def start(self, s: Start) -> Start:
        """`s` with this source's duration for its task (× the robot's speed is in it)."""
        d = self.seconds.get(s.task.id)
        return s if d is None or s.task.duration is not None else s._replace(duration=d)


def noisy(pct: float, rng: random.Random) -> Callable[[Start], float]:
    """A started task's duration × (1 + ε), ε ~ Normal(0, pct/100), clipped so a task
    never takes < 10%."""
    sigma = pct / 100.0

    def f(s: Start) -> float:
        return s.duration * max(0.1, 1.0 + rng.gauss(0.0, sigma))

    return f


def skill_noise(plan: Plan) -> dict[str, float]:
    """Each skill's calibrated σ (%), from its manifest's `duration.noise_pct`; an
    `OsdagError` naming the skills the plan's tasks use that have none."""
    from osdag.errors import OsdagError, Problem

    used = {t.action for t in plan.tasks}
    missing = [s for k, s in plan.scene.skills.items() if k in used and s.duration.noise_pct is None]
    if missing:
        raise OsdagError([Problem(str(s.source or plan.source or plan.name),
                                  f"skill {s.name} has no calibrated noise (duration.noise_pct): "
                                  f"measure it with `osdag calibrate` over plans that use {s.name} "
                                  "(a skill with fewer than 3 samples gets no manifest) and pass --skills DIR")
                          for s in missing])
    return {k: float(s.duration.noise_pct) for k, s in plan.scene.skills.items() if k in used}


def noisy_by_skill(sigmas: dict[str, float], rng: random.Random) -> Callable[[Start], float]:
    """As `noisy`, with each task's σ its skill's (`skill_noise`)."""

    def f(s: Start) -> float:
        return s.duration * max(0.1, 1.0 + rng.gauss(0.0, sigmas.get(s.task.action, 0.0) / 100.0))

    return f


def noisy_by_quantiles(spread: dict[str, tuple[float, ...]], sigmas: dict[str, float],
                       rng: random.Random) -> Callable[[Start], float]:
    """A started task's duration × a ratio drawn from its skill's quantiles in `spread`
    (inverse CDF: `percentile` of the table at a uniform draw); a skill not in it as
    `noisy_by_skill` with `sigmas`. One normal draw per task either way — the uniform
    is a standard normal's CDF — so a run draws the stream as every other noisy run
    does and `osdag.run.blocks` can tell where each block of runs starts."""
    from math import erf, sqrt

    def f(s: Start) -> float:
        q = spread.get(s.task.action)
        if q:
            u = 0.5 * (1.0 + erf(rng.gauss(0.0, 1.0) / sqrt(2.0)))
            return s.duration * max(0.1, percentile(list(q), 100.0 * u))
        return s.duration * max(0.1, 1.0 + rng.gauss(0.0, sigmas.get(s.task.action, 0.0) / 100.0))

    return f


def with_faults(p: float, rng: random.Random, perturb: Callable[[Start], float] | None = None,
                people: frozenset[str] = frozenset(), cost: float = FAULT_COST):
    """Fault injection for the dry run, as physics' `--faults P`: (perturb, outcome) for
    `simulate`. Each attempt of a `FAULTY` skill by a robot not in `people` (physics
    injects no fault into a person's task) fails with probability `p`, drawn from `rng`
    as it starts; its duration is `perturb`'s, × `cost` for a failed attempt — in
    physics the pick goes on to mid-lift, lets go and goes home
    (`benchmarks/physics_calibration.py` measures that against a clean attempt) — and
    `simulate` retries it while its `max_retries` last."""
    pending: dict[int, bool] = {}

    def start(s: Start) -> float:
        d = s.duration if perturb is None else perturb(s)
        fails = pending[s.task.id] = (s.task.action in FAULTY and s.robot not in people and p > 0
                                      and rng.random() < p)
        return d * cost if fails else d

    def outcome(s: Start, _now: float) -> str | None:
        return INJECTED if pending.pop(s.task.id, False) else None

    return start, outcome


def simulate(
    plan: Plan,
    policy: str | Policy = "online",
    *,
    perturb: Callable[[Start], float] | None = None,
    check_preconditions: bool = True,
    outcome: Callable[[Start, float], str | None] | None = None,
    on_start: Callable[[Start], None] | None = None,
    max_retries: int = 0,
    feed=None,
    realtime: float | None = None,
    durations: Timed | None = None,
    clock: Callable[[], Clock] | None = None,
) -> Schedule:
    """Run `plan` under `policy` (a name or a `Policy`) on a discrete-event clock;
    return the schedule it gives.

    `outcome(start, now)` may judge each task as it ends: None for done, else the
    reason it failed (a person answering at a terminal, an injected fault). A failed
    task is retried up to `max_retries` times, then dropped with what depends on it.
    `on_start(start)` is told of every dispatch (e.g. to show it to a person).
    `perturb(start)` gives a started task's duration instead of `start.duration` (noise).
    `feed` (an `osdag.run.events.Feed`) is told every start, end and instant, for the
    live view. `realtime` paces the clock at that many simulated seconds per wall second
    (None: as fast as it goes); time spent waiting on `outcome` (a person) does not count.
    `durations` (a `Timed`): each task's duration from that source instead of its skill
    model (before `perturb`), and its zone share; `extra["durations"]` says which
    model timed the run ("manifest" without). `clock` makes the event clock (default
    `osdag.run.clock.Clock`, SimPy's Environment; `Paced` with `realtime`).
    """
    # the collector paused for the run (`osdag.files.bulk`), unless a live run, which
    # may wait on a person for minutes
    with gc_paused(realtime is None):
        env = clock() if clock is not None else default_clock()() if realtime is None else Paced(realtime)
        d = Dispatcher(plan, make_policy(policy), check_preconditions=check_preconditions)
        rows: dict[int, ScheduledTask] = {}
        retried: list[ScheduledTask] = []

        # Every instant is kept on a 1e-9 grid (`end` is rounded when a task starts), and
        # the dispatcher is told that grid value, never the clock's float sum now + delay,
        # which can miss it by one unit in the last place and split one instant into two.
        complete, peek = d.complete, env.peek

        def on_done(value) -> None:
            s, end = value
            why = None if outcome is None else outcome(s, end)
            if realtime is not None and outcome is not None:
                env.resync()  # waiting on the outcome (a person) is not simulated time
            if why is None:
                complete(s.task.id, end)
            else:
                retry = d.attempts[s.task.id] <= max_retries
                d.fail(s.task.id, end, why, retry=retry)
                row = rows[s.task.id]
                row.status, row.note = ("retried" if retry else "failed"), why
                if retry:
                    retried.append(row)
            if feed is not None:
                feed.ended(s.task.id, end, "done" if why is None else rows[s.task.id].status, why)
            if round(peek(), _GRID) > end:  # the last completion of this instant
                decide(end)

        zones = ZoneBook(plan, None if durations is None else durations.zones)
        zoned = bool(zones.windows or zones.per_task)  # else every wait is 0: not asked
        dispatch, attempts, schedule = d.dispatch, d.attempts, env.schedule

        def decide(now: float) -> None:
            at = env.now  # the clock's own time of this instant (its float sum, not `now`)
            for s in dispatch(now):
                if durations is not None:
                    s = durations.start(s)
                dur = s.duration if perturb is None else perturb(s)
                # as in physics, a robot that comes to a zone another robot works over waits
                # there, inside its task (`core.zones`)
                if zoned:
                    end = round(now + zones.wait(s.task, s.robot, d.world, now, dur) + dur, _GRID)
                else:
                    end = round(now + dur, _GRID)
                tid = s.task.id
                rows[tid] = ScheduledTask(tid, s.robot, now, end, "done", attempts[tid])
                if feed is not None:
                    feed.started(s, attempts[tid], end)
                if on_start is not None:
                    on_start(s)
                schedule(max(0.0, end - at), (s, end))
            if feed is not None:
                feed.sync(d, now)

        decide(0.0)
        env.run(on_done)
        sched = Schedule(plan.name, d.policy.name, sorted(rows.values(), key=lambda t: t.id))
        sched.retried = retried
        if not d.all_done:
            sched.blocked = [{"id": b.task.id, "reason": b.reason} for b in d.blocked()]
        sched.unmet_goals = d.world.unmet_goals()
        sched.extra["durations"] = "manifest" if durations is None else durations.model
        finish = getattr(d.policy, "finish", None)  # e.g. `optimal` adds its proven bound
        if finish is not None:
            finish(sched)
        return sched


@dataclass(frozen=True)
class Distribution:
    runs: int
    mean: float
    p50: float
    p95: float
    minimum: float
    maximum: float
    incomplete: int  # runs that did not finish every task
    makespans: tuple[float, ...] = field(default=(), repr=False)  # every run's, in run order
    faulted: int = 0  # attempts failed by an injected fault, over all runs
    finished: tuple[bool, ...] = field(default=(), repr=False)  # whether each run finished every task

    def summary(self) -> dict:
        """The numbers, without the lists of every run's makespan and finish."""
        return {k: v for k, v in asdict(self).items() if k not in ("makespans", "finished")}

    def finished_makespans(self) -> list[float]:
        """What the statistics are over (`over_finished`)."""
        return over_finished(self.makespans, self.finished)


def over_finished(makespans, finished) -> list[float]:
    """The makespans of the runs that finished every task, or every run's when none
    did (an incomplete run's makespan is when it stopped, not a finish)."""
    return [x for x, ok in zip(makespans, finished) if ok] or list(makespans)


def percentile(xs: list[float], q: float) -> float:
    """Linear-interpolated percentile, q in [0, 100].

    >>> percentile([1.0, 2.0, 3.0, 4.0], 50)
    2.5
    """
    s = sorted(xs)
    if not s:
        raise ValueError("no values")
    k = (len(s) - 1) * q / 100.0
    lo = int(k)
    hi = min(lo + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def streams(seed: int) -> tuple[random.Random, random.Random]:
    """A Monte Carlo's two random streams for `seed`: the durations' noise, the faults."""
    import random

    return random.Random(seed), random.Random(f"osdag-faults-{seed}")


def noisy_hooks(plan: Plan, noise_pct: float | str, seed: int, *, faults: float = 0.0,
                max_retries: int = FAULT_RETRIES, fault_cost: float = FAULT_COST,
                durations: Timed | None = None,
                rngs: tuple[random.Random, random.Random] | None = None) -> dict:
    """The `simulate` keywords of a Monte Carlo run seeded by `seed`: its noise
    (`noise_pct` %, or `CALIBRATED`) and, with `faults`, its injected pick failures
    (their own random stream, so adding them leaves the noise draws as they were). The
    hooks hold their random streams: run after run they draw on (`monte_carlo`); fresh
    hooks for each seed make each run a function of its seed alone (`osdag sweep`). With
    `durations` that carry a measured spread (kinematic), `CALIBRATED` draws that spread.
    `rngs`: the two streams to draw from (default `streams(seed)`)."""
    rng, fault_rng = rngs or streams(seed)
    if noise_pct == CALIBRATED and durations is not None and durations.spread:
        perturb = noisy_by_quantiles(durations.spread, durations.noise_pct, rng)  # the source's own shape
    elif noise_pct == CALIBRATED and durations is not None and durations.noise_pct:
        perturb = noisy_by_skill(durations.noise_pct, rng)  # the source's own spread about its times
    elif noise_pct == CALIBRATED:
        perturb = noisy_by_skill(skill_noise(plan), rng)
    else:
        perturb = noisy(float(noise_pct), rng)
    if not faults:
        return {"perturb": perturb}
    people = frozenset(r.id for r in plan.scene.robots if r.kind == "human")
    start, outcome = with_faults(faults, fault_rng, perturb, people, fault_cost)
    return {"perturb": start, "outcome": outcome, "max_retries": max_retries}


def noisy_runs(plan: Plan, policy: str | Policy, hooks: dict, runs: int, *, durations: Timed | None = None,
               progress: Callable[[int], None] | None = None) -> tuple[list, list, int]:
    """`runs` dry runs, one after the other, drawing on `hooks`' streams (`noisy_hooks`):
    every run's makespan, whether it finished, and the attempts that failed."""
    spans, finished, faulted = [], [], 0
    for i in range(runs):
        s = simulate(plan, policy, durations=durations, **hooks)
        spans.append(s.makespan)
        finished.append(s.complete)
        faulted += len(s.retried) + sum(t.status == "failed" for t in s.tasks)
        if progress:
            progress(i + 1)
    return spans, finished, faulted


def monte_carlo(
    plan: Plan,
    policy: str | Policy = "online",
    *,
    noise_pct: float | str,
    runs: int,
    seed: int = 0,
    progress: Callable[[int], None] | None = None,
    faults: float = 0.0,
    max_retries: int = FAULT_RETRIES,
    fault_cost: float = FAULT_COST,
    durations: Timed | None = None,
    workers: int = 1,
) -> Distribution:
    """`runs` dry runs with every duration scaled by (1 + Normal(0, noise_pct/100));
    `noise_pct=CALIBRATED`: each skill's own σ (`skill_noise`; with `durations`, that
    source's own `noise_pct` where it has one); `faults`: each pick
    attempt fails with that probability and is retried up to `max_retries` times
    (`with_faults`; the faults are drawn from their own random stream, so adding them
    leaves the noise draws as they were), a run whose task fails for good counts as
    incomplete. The mean,
    percentiles and extremes are over the runs that finished every task (over all runs
    when none did: an incomplete run's makespan is when it stopped, not a finish);
    `makespans` keeps every run's.

    `workers` > 1: the runs go to that many local processes in blocks, through the sweep
    engine's pool (`osdag.run.blocks`), with the same draws, so the same numbers."""
    import statistics

    if workers > 1:
        from osdag.run.blocks import block_runs

        spans, finished, faulted, _ = block_runs(
            plan, policy, noise_pct=noise_pct, runs=runs, seed=seed, progress=progress, faults=faults,
            max_retries=max_retries, fault_cost=fault_cost, durations=durations, workers=workers)
    else:
        hooks = noisy_hooks(plan, noise_pct, seed, faults=faults, max_retries=max_retries,
                            fault_cost=fault_cost, durations=durations)
        spans, finished, faulted = noisy_runs(plan, policy, hooks, runs, durations=durations, progress=progress)
    done = over_finished(spans, finished)
    return Distribution(
        runs=runs,
        mean=statistics.fmean(done),
        p50=percentile(done, 50),
        p95=percentile(done, 95),
        minimum=min(done),
        maximum=max(done),
        incomplete=finished.count(False),
        makespans=tuple(spans),
        faulted=faulted,
        finished=tuple(finished),
    )
