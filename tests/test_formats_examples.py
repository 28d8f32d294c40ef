"""Every YAML example of docs/formats.md is valid as written (review-newuser-31 C1: the first
scene example put its handoff point out of both arms' reach, and the plan beside it named
cubes that scene lacked — 5 problems on copy-paste).

Each ```yaml block is read out of the markdown, written where its own relative paths point
(the plan's `scene: ../examples/scenes/task1.yaml` is the scene example; the scene's
`manifest: ../../robots/arm.yaml` the shipped robots) and checked as a user would:
`osdag validate` for a plan and a scene, `osdag sweep --list` for a sweep, the loader's
schema for a manifest."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from osdag.cli.app import app

from conftest import ROOT

DOC = (ROOT / "docs" / "formats.md").read_text(encoding="utf-8")
BLOCKS = [(DOC[:m.start()].count("\n") + 2, m.group(1)) for m in re.finditer(r"```ya?ml\n(.*?)```", DOC, re.S)]


def kind_of(text: str) -> str:
    keys = set(re.findall(r"^(\w+):", text, re.M))
    for kind, key in (("plan", "tasks"), ("scene", "robots"), ("sweep", "run"), ("robot", "reach"),
                      ("skill", "needs_destination")):
        if key in keys:
            return kind
    raise AssertionError(f"a YAML example of docs/formats.md of no known kind: {text[:80]!r}")


def test_formats_md_has_an_example_of_every_kind():
    assert {kind_of(t) for _, t in BLOCKS} == {"plan", "scene", "sweep", "robot", "skill"}


@pytest.fixture
def ws(tmp_path) -> Path:
    for d in ("robots", "skills", "plans"):
        shutil.copytree(ROOT / d, tmp_path / d)
    (tmp_path / "examples" / "scenes").mkdir(parents=True)
    (tmp_path / "examples" / "sweeps").mkdir(parents=True)
    shutil.copy(ROOT / "osdag.toml", tmp_path / "osdag.toml")
    scenes = [t for _, t in BLOCKS if kind_of(t) == "scene"]
    # the plan example names examples/scenes/task1.yaml: the scene example beside it
    (tmp_path / "examples" / "scenes" / "task1.yaml").write_text(scenes[0])
    return tmp_path


@pytest.mark.parametrize("line, text", BLOCKS, ids=[f"line{ln}" for ln, _ in BLOCKS])
def test_every_yaml_example_is_valid_as_written(ws, line, text):
    kind = kind_of(text)
    runner = CliRunner()
    if kind in ("plan", "scene"):
        where = ws / ("plans" if kind == "plan" else "examples/scenes") / f"doc-{line}.yaml"
        where.write_text(text)
        r = runner.invoke(app, ["validate", str(where)])
        assert r.exit_code == 0, f"docs/formats.md:{line}: the {kind} example is not valid:\n{r.output}"
    elif kind == "sweep":
        where = ws / "examples" / "sweeps" / f"doc-{line}.yaml"
        where.write_text(text)
        r = runner.invoke(app, ["sweep", str(where), "--list"])
        assert r.exit_code == 0, f"docs/formats.md:{line}: the sweep example is not valid:\n{r.output}"
        assert r.stdout.count('"row"') > 0
    else:
        from osdag.files.document import read_document
        from osdag.files.load import schema_problems

        where = ws / f"{kind}s" / f"doc-{line}.yaml"
        where.write_text(text)
        problems = schema_problems(read_document(where, kind), kind, str(where), where)
        assert problems == [], f"docs/formats.md:{line}: the {kind} example: {problems}"
