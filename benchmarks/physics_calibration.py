"""Calibration: does `simulate` (with the measured skill models) predict `execute`?

Runs `osdag.physics.calibrate.calibrate` over the five scenario plans and prints the
models and, per plan, the physics makespan, the predicted one and the error: with the
shared refined models (OUT/skills), with the plain per-task least-squares fit, and with
the per-scene models (OUT/PLAN/skills). Target (issue 5): within 10% on each plan.

Run: python benchmarks/physics_calibration.py [-o OUT] [plans...]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from osdag.files.load import load_plan
from osdag.physics.calibrate import calibrate, table


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("plans", nargs="*")
    ap.add_argument("-o", "--out", default=None)
    a = ap.parse_args()
    paths = a.plans or sorted(str(p) for p in (Path(__file__).resolve().parents[1] / "plans").glob("task*.yaml"))
    out = Path(a.out) if a.out else Path(tempfile.mkdtemp(prefix="osdag-cal-"))
    res = calibrate([load_plan(p) for p in paths], out)
    print(table(res))
    print(f"\nskill manifests written under {out}")


if __name__ == "__main__":
    main()
