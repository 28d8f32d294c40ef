"""Building and walking big structures without the cyclic garbage collector in the way.

Loading a plan of 100,000 tasks makes about a million objects that all stay alive;
validating and running it makes a few hundred thousand more. Python's cyclic collector
runs a full pass over every live object each time the long-lived ones have grown by a
quarter, so those stages spent about a third of their time in it (random shape, 100k
tasks: load 1.31 → 0.91 s, validate 1.40 → 0.93 s, the dry run 1.71 → 1.19 s CPU
without it), finding nothing: these structures hold no reference cycles to reclaim.
`paused_gc` (a decorator; `gc_paused()`, a block) turns the collector off for the length
of one such call and back on after
(reference counting frees everything as usual meanwhile; only garbage in cycles waits
for the next collection); a call inside another changes nothing, and a collector the
caller turned off stays off.

>>> import gc
>>> @paused_gc
... def busy():
...     return gc.isenabled()
>>> busy(), gc.isenabled()
(False, True)
"""

from __future__ import annotations

import contextlib
import functools
import gc
from typing import Callable, Iterator, TypeVar

F = TypeVar("F", bound=Callable)


@contextlib.contextmanager
def gc_paused(when: bool = True) -> Iterator[None]:
    """The collector off inside the block (`when` false: nothing changes)."""
    if not when or not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.enable()


def paused_gc(f: F) -> F:
    """`f`, run with the cyclic garbage collector off (see the module doc)."""

    @functools.wraps(f)
    def run(*args, **kwargs):
        with gc_paused():
            return f(*args, **kwargs)

    return run  # type: ignore[return-value]
