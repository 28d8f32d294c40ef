"""Limits: how big, how deep and how large anything OSDAG reads may be, in one table.

Every limit is checked before the memory or time it protects is spent: a file's bytes
while it is read, YAML nodes while the document is composed (not after), a plan's
task count before its schema check, an importer's header before a single task is
built. Each refusal names the file and the limit. `docs/limits.md` is this table in
words; a test holds the two equal.
"""

from __future__ import annotations

import os


def _env_int(name: str, default: int) -> int:
    """The variable's whole number above 0; else the default, said on stderr (not silently)."""
    raw = os.environ.get(name)
    if raw is None:
        return default
    try:
        v = int(raw.replace("_", "").replace(",", ""))
    except ValueError:
        v = 0
    if v > 0:
        return v
    import sys

    sys.stderr.write(f"osdag: {name}={raw!r} is not a whole number above 0: ignored, the limit stays "
                     f"{default:,}\n")
    return default


#: bytes of one file (plan, scene, manifest, importer input); `OSDAG_MAX_FILE_BYTES`
MAX_FILE_BYTES = _env_int("OSDAG_MAX_FILE_BYTES", 128 * 1024 * 1024)
#: tasks of one plan (and of one imported instance)
MAX_TASKS = 1_000_000
#: robots of one scene (and machines / processors of one imported instance)
MAX_ROBOTS = 10_000
#: objects of one scene
MAX_OBJECTS = 1_000_000
#: YAML nodes of one document, counted while it is composed (about 390 bytes each:
#: ~1.2 GB at the limit; a plan takes ~14 per task, so ~200,000 tasks; use JSON above)
MAX_YAML_NODES = 3_000_000
#: characters of one line of a YAML file, and of one JSON text (an id, a label, a key),
#: checked before parsing: a token that long is no id or label (a task depending on
#: 30,000 others still fits its `dependencies: [...]` on one line)
MAX_LINE_CHARS = 256 * 1024
#: JSON values of one document, bounded from its commas and brackets before parsing
MAX_JSON_VALUES = 16_000_000
#: nesting of lists and mappings
MAX_DEPTH = 64
#: the largest integer in any file: 2**53 - 1, the last one every JSON reader keeps exact
MAX_INT = 2**53 - 1
#: seconds: a task's `duration`, a skill's `base`; seconds per metre: `per_metre`
MAX_SECONDS = 1e9
#: metres: any coordinate, any reach
MAX_METRES = 1e6
#: a robot's `speed` factor lies in [1/MAX_SPEED, MAX_SPEED]
MAX_SPEED = 1e6
#: `osdag simulate --runs`
MAX_RUNS = 1_000_000
#: `--noise`, percent
MAX_NOISE_PCT = 1000.0
#: `--time-limit`, seconds (one day)
MAX_TIME_LIMIT = 86_400.0
#: bytes of one answer from a model server (its HTTP body once inflated), refused while
#: it is read or inflated: a 10,000-task answer is about 1.5 MB
MAX_ANSWER_BYTES = 16 * 1024 * 1024
