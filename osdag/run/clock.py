"""The dry run's discrete-event clock: a heap of (time, order, value), nothing else.

The dry run needs only timed events with one handler each — a started task's end — and
the time of the next one; no processes, resources or interrupts. SimPy's `Environment`
did that job through its general event machinery (an event object, a callbacks list, a
priority per event, and importing it costs ~60 ms, a third of `osdag simulate`'s
start). `Clock` keeps SimPy's ordering exactly — events by time, then in the order they
were scheduled; an event's time is `now + delay` as SimPy adds it — so a run gives the
same schedule, bit for bit: `SimPyClock` is the same interface on SimPy's own
`Environment` (what the dry run ran on before), tests/test_clock.py compares the two
on many random plans, and `OSDAG_CLOCK=simpy` (or `simulate(clock=SimPyClock)`) runs
the dry run on SimPy.

    >>> c = Clock(); seen = []
    >>> c.schedule(2.0, "b"); c.schedule(1.0, "a"); c.schedule(2.0, "c")
    >>> c.run(lambda v: seen.append((c.now, v))); seen
    [(1.0, 'a'), (2.0, 'b'), (2.0, 'c')]
"""

from __future__ import annotations

import time
from heapq import heappop, heappush
from itertools import count
from typing import Any, Callable

INF = float("inf")


class Clock:
    """Timed events, each handed to one handler when the clock reaches it."""

    def __init__(self) -> None:
        self.now = 0.0
        self._queue: list[tuple[float, int, Any]] = []
        self._order = count()

    def schedule(self, delay: float, value: Any) -> None:
        """An event `delay` seconds from now (never negative) carrying `value`."""
        if delay < 0:
            raise ValueError(f"negative delay {delay}")
        heappush(self._queue, (self.now + delay, next(self._order), value))

    def peek(self) -> float:
        """The time of the next event (infinity when there is none)."""
        return self._queue[0][0] if self._queue else INF

    def run(self, handler: Callable[[Any], None]) -> None:
        """Hand each event's value to `handler`, in order, until none is left (the
        handler may schedule more)."""
        queue = self._queue
        while queue:
            self.now, _, value = heappop(queue)
            handler(value)

    def resync(self) -> None:
        """Nothing to do: this clock is not paced (`Paced` is)."""


class Paced(Clock):
    """A clock that steps no faster than `speed` simulated seconds per wall second
    (the live view)."""

    def __init__(self, speed: float) -> None:
        super().__init__()
        self.speed = speed
        self.resync()

    def resync(self) -> None:
        """From now on, pace from this instant (time spent outside the clock is lost)."""
        self.origin = (self.now, time.monotonic())

    def run(self, handler: Callable[[Any], None]) -> None:
        queue = self._queue
        while queue:
            due = self.origin[1] + (queue[0][0] - self.origin[0]) / self.speed
            while (wait := due - time.monotonic()) > 0:
                time.sleep(min(wait, 0.25))
            self.now, _, value = heappop(queue)
            handler(value)


class SimPyClock:
    """The same clock on SimPy's `Environment`: each event a `timeout` whose one
    callback hands its value on (the reference `Clock` is checked against)."""

    def __init__(self) -> None:
        import simpy

        self.env = simpy.Environment()
        self.handler: Callable[[Any], None] | None = None

    @property
    def now(self) -> float:
        return self.env.now

    def schedule(self, delay: float, value: Any) -> None:
        ev = self.env.timeout(delay, value=value)
        ev.callbacks.append(self._hand_on)

    def _hand_on(self, ev) -> None:
        self.handler(ev.value)  # type: ignore[misc]

    def peek(self) -> float:
        return self.env.peek()

    def run(self, handler: Callable[[Any], None]) -> None:
        self.handler = handler
        self.env.run()

    def resync(self) -> None:
        """Nothing to do: not paced."""


def default_clock() -> Callable[[], Any]:
    """`Clock`, or `SimPyClock` when the environment says OSDAG_CLOCK=simpy."""
    import os

    return SimPyClock if os.environ.get("OSDAG_CLOCK", "").strip().lower() == "simpy" else Clock
