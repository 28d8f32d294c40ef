"""The paper's makespan table (Table 2) on the five shipped scenarios.

    python benchmarks/paper_table.py [PLANS_DIR]

Prints, per scenario, the online / fixed / sequential dry-run makespans and the
reduction online scheduling gives over the fixed order, beside the paper's numbers —
the same table as `osdag bench`.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from osdag.analysis.bench import bench, format_table, scenario_files  # noqa: E402

if __name__ == "__main__":
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "plans"
    print(format_table(bench(scenario_files(folder))))
