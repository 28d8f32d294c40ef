"""The ranges of a run's settings — duration noise, random seed, CP-SAT's time limit —
checked in one place for the command line (`osdag simulate --noise/--seed/--time-limit`,
a usage error) and the Python API (`osdag.simulate(noise=…, seed=…, time_limit=…)`,
an `OsdagError`). The bounds are those of `osdag.files.limits` (docs/limits.md).

>>> noise_pct("10"), seed(3), time_limit(5)
(10.0, 3, 5.0)
>>> noise_pct(float("nan"))
Traceback (most recent call last):
...
osdag.errors.OsdagError: osdag: noise must be a finite percentage from 0 to 1000, not nan
"""

from __future__ import annotations

import math
from typing import Any

from osdag.errors import OsdagError
from osdag.files.limits import MAX_INT, MAX_NOISE_PCT, MAX_TIME_LIMIT

__all__ = ["noise_pct", "seed", "time_limit", "MIN_TIME_LIMIT"]

#: seconds: the least `--time-limit` CP-SAT is given
MIN_TIME_LIMIT = 0.01


def _number(value: Any) -> float | None:
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return None
    return None


def noise_pct(value: Any, name: str = "noise", *, calibrated: bool = False) -> float | str:
    """σ in percent of each duration, 0 to MAX_NOISE_PCT (or, where `calibrated`, the word
    `calibrated`: each skill's measured σ)."""
    if calibrated and isinstance(value, str) and value.strip().lower() == "calibrated":
        return "calibrated"
    v = _number(value)
    if v is None or not (math.isfinite(v) and 0.0 <= v <= MAX_NOISE_PCT):
        finite = " finite" if v is not None and not math.isfinite(v) else ""
        word = " or 'calibrated'" if calibrated else ""
        shown = repr(value) if isinstance(value, str) else value
        raise OsdagError(f"{name} must be a{finite} percentage from 0 to {MAX_NOISE_PCT:g}{word}, not {shown}")
    return v


def seed(value: Any, name: str = "seed") -> int:
    """A random seed: a whole number from 0 to MAX_INT (as a sweep's seeds, and exact in JSON)."""
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= MAX_INT:
        shown = repr(value) if isinstance(value, str) else value
        raise OsdagError(f"{name} must be a whole number from 0 to {MAX_INT:,}, not {shown}")
    return value


def time_limit(value: Any, name: str = "time_limit") -> float:
    """Seconds CP-SAT may search: MIN_TIME_LIMIT to MAX_TIME_LIMIT."""
    v = _number(value) if not isinstance(value, str) else None
    if v is None or not (math.isfinite(v) and MIN_TIME_LIMIT <= v <= MAX_TIME_LIMIT):
        shown = repr(value) if isinstance(value, str) else value
        raise OsdagError(f"{name} must be a finite number of seconds from {MIN_TIME_LIMIT:g} to "
                         f"{MAX_TIME_LIMIT:g}, not {shown}")
    return v
