"""The dispatcher's schedules stay the same, bit for bit, while its insides change.

`tests/data/schedules.json` holds the schedules the dispatcher gave (at commit 'scale:
schedules of 56 random plans kept', before the scale work of issue 25's round 3) for 56
random plans of benchmarks/scale.py's shapes — long chains, random long-range DAGs,
fan-out/fan-in, handoff chains with the shipped skills' preconditions, many robots — with
ties made common (durations of 1, 2 or 3 s in half of them), some tasks left to the
scheduler (`robot: any`), under four policies. Each schedule is every task's robot,
start and end (floats compared exactly) and the order of the rows; with it the plan's
CRC, so a change to the generator says so instead of failing as a schedule change.

Regenerate only for a change that is meant to change schedules:
`python tests/test_schedules_kept.py --write` (and say why in the commit).
"""

from __future__ import annotations

import json
import random
import sys
import zlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT))

import scale  # noqa: E402

KEPT = Path(__file__).resolve().parent / "data" / "schedules.json"
POLICIES = ("online", "critical-path", "fixed", "sequential")


def cases() -> list[tuple[str, str, int, int | None, int, bool, float]]:
    """(name, shape, tasks, robots, seed, ties, share of `robot: any`) for each plan."""
    rng = random.Random(25)
    out = []
    for shape in scale.SHAPES:
        for k in range(9 if shape != "handoff" else 11):
            # a handoff plan's 50 chains end with their cubes put down at 200 tasks
            n = rng.choice((20, 40, 80, 160)) if shape != "handoff" else rng.choice((200, 400))
            robots = None if shape == "handoff" else rng.choice((2, 3, 5, 8)) if shape != "robots" else 40
            ties = k % 2 == 0 and shape != "handoff"
            anyone = 0.0 if shape == "handoff" or k % 3 else 0.25
            out.append((f"{shape}-{k}", shape, n, robots, 1000 + k, ties, anyone))
    return out


def write_case(folder: Path, case) -> Path:
    name, shape, n, robots, seed, ties, anyone = case
    path, _ = scale.write_shape(folder, shape, n, seed=seed, robots=robots)
    if ties or anyone:
        rng = random.Random(seed)
        plan = json.loads(path.read_text())
        for t in plan["tasks"]:
            if ties:
                t["duration"] = float(rng.choice((1, 2, 3)))
            if anyone and rng.random() < anyone:
                t["robot"] = "any"
        path.write_text(json.dumps(plan))
    return path


def schedule_of(path: Path, policy: str) -> dict:
    from osdag.files.load import load_plan
    from osdag.run.sim import simulate

    s = simulate(load_plan(path), policy)
    return {"rows": [[t.id, t.robot, t.start, t.end, t.status] for t in s.tasks],
            "blocked": s.blocked, "makespan": s.makespan}


def _crc(path: Path) -> int:
    return zlib.crc32(path.read_bytes())


def make(tmp: Path) -> dict:
    out = {}
    for case in cases():
        path = write_case(tmp / case[0], case)
        policy = POLICIES[len(out) % len(POLICIES)]
        out[case[0]] = {"policy": policy, "crc": _crc(path), **schedule_of(path, policy)}
    return out


def test_the_kept_schedules_cover_every_shape_and_policy():
    kept = json.loads(KEPT.read_text())
    assert len(kept) == len(cases()) == 56
    assert {k.split("-")[0] for k in kept} == set(scale.SHAPES)
    assert {v["policy"] for v in kept.values()} == set(POLICIES)
    # ties are common where durations are 1–3 s: many tasks end at once (what ordering decides)
    ends = [r[3] for v in kept.values() for r in v["rows"]]
    assert len(ends) - len(set(ends)) > 1000


@pytest.mark.parametrize("case", cases(), ids=lambda c: c[0])
def test_the_dispatcher_gives_the_kept_schedule(tmp_path, case):
    expected = json.loads(KEPT.read_text())[case[0]]
    path = write_case(tmp_path, case)
    assert _crc(path) == expected["crc"], "the plan generator changed (benchmarks/scale.py): regenerate the file"
    got = schedule_of(path, expected["policy"])
    assert got["rows"] == expected["rows"]
    assert got["blocked"] == expected["blocked"] and got["makespan"] == expected["makespan"]


if __name__ == "__main__" and sys.argv[1:] == ["--write"]:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        data = make(Path(d))
    KEPT.parent.mkdir(exist_ok=True)
    KEPT.write_text(json.dumps(data, separators=(",", ":")) + "\n")
    print(f"wrote {KEPT} ({len(data)} schedules)")
