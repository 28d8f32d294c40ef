"""What OSDAG ships works wherever it is installed: `osdag examples DIR` writes a folder
whose relative paths work from anywhere, `osdag bench` runs the shipped scenarios from
any folder, `--version` and `--help` say what they should, and the wheel's
force-include carries every part the code looks up."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

from typer.testing import CliRunner

from osdag import __version__
from osdag.cli.app import app
from osdag.shipped import EXAMPLE_PARTS, shipped

ROOT = Path(__file__).resolve().parents[1]


def run(args):
    r = CliRunner().invoke(app, args)
    assert r.exception is None or isinstance(r.exception, SystemExit), r.exception
    return r


def test_examples_writes_a_folder_that_runs_from_anywhere(tmp_path, monkeypatch):
    dest = tmp_path / "my-cell"
    r = run(["examples", str(dest)])
    assert r.exit_code == 0, r.output
    assert "wrote" in r.output and "cd " in r.output
    for rel in ("plans/task1.yaml", "plans/human-robot.yaml", "examples/scenes/task5.yaml",
                "robots/arm.yaml", "robots/human.yaml", "skills/pick.yaml", "formats.md"):
        assert (dest / rel).is_file(), rel
    # the copy is byte for byte what ships
    assert (dest / "plans" / "task5.yaml").read_bytes() == (ROOT / "plans" / "task5.yaml").read_bytes()
    # run from another folder: every path inside is relative to its own file
    monkeypatch.chdir(tmp_path)
    r = run(["simulate", str(dest / "plans" / "task5.yaml"), "--json"])
    assert r.exit_code == 0, r.output
    assert abs(json.loads(r.output)["makespan"] - 22.569377795) < 1e-6
    # an edit in the copy is what runs (the skills beside robots/ win over the shipped ones)
    pick = dest / "skills" / "pick.yaml"
    pick.write_text(pick.read_text().replace("base: 2.0", "base: 12.0"))
    r = run(["simulate", str(dest / "plans" / "task1.yaml"), "--json"])
    assert r.exit_code == 0 and json.loads(r.output)["makespan"] > 11.23 + 10


def test_examples_never_overwrites_without_force(tmp_path):
    dest = tmp_path / "cell"
    mine = dest / "plans" / "task1.yaml"
    mine.parent.mkdir(parents=True)
    mine.write_text("my edits\n")
    r = run(["examples", str(dest)])
    assert r.exit_code == 1
    assert r.output.strip() == f"{mine}: already exists; nothing was written (--force overwrites)"
    assert mine.read_text() == "my edits\n" and [p.name for p in dest.rglob("*")] == ["plans", "task1.yaml"]
    r = run(["examples", str(dest), "--force"])
    assert r.exit_code == 0 and mine.read_bytes() == (ROOT / "plans" / "task1.yaml").read_bytes()
    r = run(["examples", str(dest)])
    assert r.exit_code == 1 and "plans/human-robot.yaml: already exists (and " in r.output


def test_bench_runs_the_shipped_scenarios_from_any_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no plans/ here
    r = run(["bench", "--json"])
    assert r.exit_code == 0, r.output
    rows = json.loads(r.output)
    assert [row["plan"].split("-")[0] for row in rows] == ["task1", "task2", "task3", "task4", "task5"]
    t5 = rows[-1]
    assert abs(t5["online"] - 22.569377795) < 1e-6 and abs(t5["fixed"] - 34.466201868) < 1e-6
    # a folder with its own plans/ benches those; its plan names a scene of its own
    # (plans/ beside scenes/: the folder above plans/ is the workspace, no marker needed)
    (tmp_path / "plans").mkdir()
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "task1.yaml").write_text(
        (ROOT / "examples" / "scenes" / "task1.yaml").read_text().replace("../../robots", str(ROOT / "robots")))
    (tmp_path / "plans" / "task9.yaml").write_text(
        (ROOT / "plans" / "task1.yaml").read_text().replace("../examples/scenes/task1.yaml", "../scenes/task1.yaml"))
    r = run(["bench", "--json"])
    assert r.exit_code == 0, r.output
    assert [row["file"] for row in json.loads(r.output)] == ["plans/task9.yaml"]


def test_version_and_help():
    r = run(["--version"])
    assert r.exit_code == 0 and r.output.strip() == f"osdag {__version__}"
    r = run(["--help"])
    assert r.exit_code == 0
    for words in ("osdag examples my-cell", "osdag simulate plans/task1.yaml", "formats.md", "Exit codes"):
        assert words in r.output, words


def test_the_wheel_carries_every_part_the_code_looks_up():
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())
    include = cfg["tool"]["hatch"]["build"]["targets"]["wheel"]["force-include"]
    for part in ("schemas", "skills") + EXAMPLE_PARTS:
        assert include.get(part) == f"osdag/_data/{part}", part
        assert shipped(part).exists(), part
    assert cfg["project"]["version"] == __version__
