"""The dry run's discrete-event clock: SimPy's `Environment`, as a queue of timed events.

The dry run needs only timed events with one handler each — a started task's end — and
the time of the next one; no processes, resources or interrupts. `Clock` is that
interface on SimPy: each event a `timeout` whose one callback hands its value on, so
events come by time, then in the order they were scheduled (SimPy's ordering), and an
event's time is `now + delay` as SimPy adds it. `Paced` is the same clock stepping no
faster than a given speed (the live view). SimPy is imported when a clock is made, not
when this module is, so commands that run no dry run do not pay for it.

    >>> c = Clock(); seen = []
    >>> c.schedule(2.0, "b"); c.schedule(1.0, "a"); c.schedule(2.0, "c")
    >>> c.run(lambda v: seen.append((c.now, v))); seen
    [(1.0, 'a'), (2.0, 'b'), (2.0, 'c')]
"""

from __future__ import annotations

import time
from typing import Any, Callable

__all__ = ["Clock", "Paced", "default_clock"]


class Clock:
    """Timed events on SimPy's `Environment`, each handed to one handler when the clock
    reaches it."""

    def __init__(self) -> None:
        import simpy

        self.env = simpy.Environment()
        self.handler: Callable[[Any], None] | None = None
        self.peek = self.env.peek  # SimPy's own, not a call through this class (once per event)

    @property
    def now(self) -> float:
        return self.env.now

    def schedule(self, delay: float, value: Any) -> None:
        """An event `delay` seconds from now (never negative) carrying `value`."""
        if delay < 0:
            raise ValueError(f"negative delay {delay}")
        self.env.timeout(delay, value=value).callbacks.append(self._hand_on)

    def _hand_on(self, ev) -> None:
        self.handler(ev.value)  # type: ignore[misc]

    def peek(self) -> float:
        """The time of the next event (infinity when there is none)."""
        return self.env.peek()

    def run(self, handler: Callable[[Any], None]) -> None:
        """Hand each event's value to `handler`, in order, until none is left (the
        handler may schedule more)."""
        self.handler = handler
        self.env.run()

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
        self.handler = handler
        env, inf = self.env, float("inf")
        while (t := env.peek()) != inf:
            due = self.origin[1] + (t - self.origin[0]) / self.speed
            while (wait := due - time.monotonic()) > 0:
                time.sleep(min(wait, 0.25))
            env.step()


def default_clock() -> Callable[[], Clock]:
    """What `simulate` makes its clock with when it is not paced: `Clock`."""
    return Clock
