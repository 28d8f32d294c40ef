"""Scale: no stage of `osdag simulate` grows faster than n log n in the number of tasks.

Measured as a ratio within one run, so a slow or loaded machine slows both sizes alike:
the CPU time of each stage (load, validate, simulate, report: `benchmarks/scale.py`'s)
at 8n over its time at n, best of a few runs, for plan shapes that once hit quadratic
paths (long-range dependencies: a roll-forward view rebuilt per task; many robots:
per-robot passes over every task). n log n from 1,000 to 8,000 tasks is a ratio of
8 × log(8000)/log(1000) ≈ 10.4; the test allows twice that, which a quadratic part
weighing a sixth of a stage at 1,000 tasks already exceeds (the last test shows the
measure catching the quadratic path validation had). The numbers at 10k–100k are
`benchmarks/scale.py`'s.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))

import scale  # noqa: E402

SMALL, BIG = 1000, 8000
FACTOR = 2.0  # slack over n log n for a shared machine; quadratic is 8× more at 8×
NLOGN = BIG * math.log(BIG) / (SMALL * math.log(SMALL))


def _stages(path: Path, repeats: int) -> dict[str, float]:
    """Each stage's best CPU seconds over `repeats` runs."""
    best: dict[str, float] = {}
    for _ in range(repeats):
        for k, v in scale.stages(path).items():
            best[k] = min(best.get(k, math.inf), v)
    return best


def _ratios(tmp_path, shape: str, robots=None, repeats=(3, 2)) -> tuple[dict, dict]:
    t = {}
    for n, rep in zip((SMALL, BIG), repeats):
        path, _ = scale.write_shape(tmp_path / f"{shape}{n}", shape, n, robots=robots and n // robots)
        t[n] = _stages(path, rep)
    return {k: t[BIG][k] / max(t[SMALL][k], 1e-3) for k in t[BIG]}, t


@pytest.fixture(autouse=True)
def cpu_clock(monkeypatch):
    monkeypatch.setattr(scale, "CLOCK", time.process_time)


@pytest.mark.parametrize("shape,robots", [("random", None), ("robots", 4)])
def test_no_stage_grows_faster_than_n_log_n(tmp_path, shape, robots):
    ratio, t = _ratios(tmp_path, shape, robots)
    fast = {k: round(r, 1) for k, r in ratio.items() if r > FACTOR * NLOGN}
    assert not fast, (f"{shape}: stages × {BIG // SMALL} tasks took × {fast} the time (n log n: "
                      f"×{NLOGN:.1f}, allowed ×{FACTOR * NLOGN:.1f}); seconds: {t}")


def test_the_measure_catches_a_quadratic_path(tmp_path, monkeypatch):
    """With a roll-forward view rebuilt per lookup, as `handoff_problems` once had it,
    validation's ratio is past the limit (validation alone is timed: the rest is as above;
    the handoff shape, since a scene where nothing is handed over skips that pass)."""
    from osdag.core import rollforward
    from osdag.core.validate import validate
    from osdag.files.load import load_plan

    monkeypatch.setattr(rollforward.RollForward, "robot_of",
                        property(lambda self: {s.task.id: s.robot for s, _ in self.starts}))
    small, big = 400, 3200  # 8× as above: the quadratic path makes 3,200 take ~10 s alone
    t = {}
    for n, repeats in ((small, 2), (big, 1)):
        plan = load_plan(scale.write_shape(tmp_path / f"q{n}", "handoff", n)[0])  # (cubes handed on)
        t[n] = math.inf
        for _ in range(repeats):
            t0 = time.process_time()
            validate(plan)
            t[n] = min(t[n], time.process_time() - t0)
    assert t[big] / t[small] > FACTOR * big * math.log(big) / (small * math.log(small)), t


def test_a_fan_in_longer_than_a_line_is_read_and_a_text_that_long_is_refused(tmp_path, monkeypatch):
    """The fan shape's last task lists every other task: on one line of JSON that list
    passes MAX_LINE_CHARS at 100k tasks. Only a string that long is refused (the check
    once took the run after a key's closing quote for a string)."""
    from osdag.errors import OsdagError
    from osdag.files import limits
    from osdag.files.load import load_plan

    monkeypatch.setattr(limits, "MAX_LINE_CHARS", 1000)
    path, _ = scale.write_shape(tmp_path, "fan", 400)  # the last task's list: ~2,000 characters
    assert max(map(len, path.read_text().splitlines())) > 1000
    plan = load_plan(path)
    assert len(plan.tasks) == 400 and len(plan.tasks[-1].dependencies) == 398
    fan = path.read_text()
    escaped = fan.replace('"name": "', '"instruction": "say \\"go\\"", "name": "', 1)  # escapes: strings matched
    path.write_text(escaped)
    assert load_plan(path).instruction == 'say "go"'
    for text in (fan, escaped):
        path.write_text(text.replace('"robot": "r', '"robot": "' + "r" * 1500, 1))
        with pytest.raises(OsdagError, match="a text is longer than 1,000 characters"):
            load_plan(path)
