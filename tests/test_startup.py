"""Start-up: what `osdag simulate` of a small plan imports (by sys.modules, not by time).

The time itself is measured in benchmarks/startup.py; these tests keep out of the
command's start what it does not need, so a later import cannot creep back in unseen.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# what `osdag simulate plans/task1.yaml` must not import: the heavy libraries (each is
# 50–500 ms), Typer's optional pieces (rich, pydantic: Typer's coercion adapter),
# and osdag's modules of other commands and outputs the run did not ask for
HEAVY = ("numpy", "matplotlib", "rich", "pydantic", "jsonschema", "networkx", "sapien",
         "ortools", "ray", "ollama", "openai", "llama_cpp", "PIL", "scipy")
NOT_NEEDED = ("osdag.llm", "osdag.physics", "osdag.live", "osdag.sweep", "osdag.cli.check",
              "osdag.cli.llm", "osdag.cli.physics", "osdag.cli.sched", "osdag.cli.sweep",
              "osdag.cli.validate", "osdag.analysis.export", "osdag.analysis.compare",
              "osdag.analysis.bench", "osdag.analysis.jobs", "osdag.files.importers",
              "osdag.policies.heuristics", "osdag.policies.optimal", "osdag.run.human",
              "osdag.run.blocks", "osdag.api")

# runs the real entry point (`python -m osdag`), then lists the modules it left loaded
_PROBE = """
import atexit, json, sys
_OUT = sys.argv[1]
def _dump():
    with open(_OUT, "w") as f:
        json.dump(sorted(sys.modules), f)
atexit.register(_dump)
sys.argv = ["osdag"] + sys.argv[2:]
import runpy
runpy.run_module("osdag", run_name="__main__", alter_sys=True)
"""


def _modules(tmp_path: Path, *args: str) -> tuple[int, list[str], str]:
    out = tmp_path / "modules.json"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    r = subprocess.run([sys.executable, "-c", _PROBE, str(out), *args], cwd=ROOT, env=env,
                       capture_output=True, text=True, timeout=120)
    return r.returncode, json.loads(out.read_text()), r.stdout


def _unwanted(modules: list[str]) -> list[str]:
    return [m for m in modules if m.split(".")[0] in HEAVY or m.startswith(NOT_NEEDED)]


def test_simulate_of_a_small_plan_imports_only_what_its_run_needs(tmp_path):
    rc, modules, stdout = _modules(tmp_path, "simulate", "plans/task1.yaml")
    assert rc == 0 and "makespan" in stdout  # it ran the dry run and printed its report
    assert "simpy" in modules and "osdag.run.sim" in modules  # the probe sees the run's imports
    assert _unwanted(modules) == []


def test_the_probe_sees_an_import_that_a_command_makes(tmp_path):
    # the same probe on `validate`, whose command module is osdag.cli.validate and which
    # reads columns through osdag.cli.check: so an empty list above is not the probe's blindness
    rc, modules, _ = _modules(tmp_path, "validate", "plans/task1.yaml")
    assert rc == 0
    assert {"osdag.cli.validate", "osdag.cli.check"} <= set(_unwanted(modules))


def test_the_schema_checks_are_kept_between_runs_and_a_stale_entry_is_not_used(tmp_path, monkeypatch):
    import marshal

    from osdag.files import conform

    monkeypatch.setattr(conform, "_cache_folder", lambda: str(tmp_path))
    monkeypatch.setattr(sys, "dont_write_bytecode", False)
    schema = {"type": "object", "required": ["id"],
              "properties": {"id": {"type": "integer", "minimum": 1},
                             "name": {"type": "string", "pattern": "^[a-z]+$"},
                             "kind": {"enum": ["a", "b"]}}}

    def answers(s):
        conform._CACHE.clear()
        return [conform.conforms(s, d) for d in (
            {"id": 1}, {"id": 0}, {"name": "x"}, {"id": 2, "name": "Ab"}, {"id": 2, "name": "ab"},
            {"id": 3, "kind": "c"}, {"id": 3, "kind": "b"})]

    expected = [True, False, False, False, True, False, True]  # by hand from the schema
    assert answers(schema) == expected  # built, then written
    [kept] = tmp_path.iterdir()
    assert answers(schema) == expected  # read back: the pattern and the enum come back too
    # the file is used: a kept entry edited to accept everything is what answers ...
    stamp, entry, source, code, plain, tables = marshal.loads(kept.read_bytes())
    lax = "def check(v):\n    return True\n"
    kept.write_bytes(marshal.dumps((stamp, "check", lax, compile(lax, "<t>", "exec"), plain, [])))
    assert answers(schema) == [True] * 7
    # ... but not for another schema text, nor once this module changed (its size, time)
    kept.write_bytes(marshal.dumps(((repr({"other": 1}),) + stamp[1:], "check", lax,
                                    compile(lax, "<t>", "exec"), plain, [])))
    assert answers(schema) == expected
    kept.write_bytes(marshal.dumps(((stamp[0], stamp[1] + 1, stamp[2]), "check", lax,
                                    compile(lax, "<t>", "exec"), plain, [])))
    assert answers(schema) == expected
    kept.write_bytes(b"not marshal")  # a torn or foreign file: built again, not an error
    assert answers(schema) == expected
    monkeypatch.setattr(conform, "_cache_folder", lambda: str(tmp_path / "file" / "x"))
    (tmp_path / "file").write_text("")  # a folder that cannot be made: built each time
    assert answers(schema) == expected
