"""The outside new-user review 31 (notes: review-newuser-31.md), one test per finding
fixed, each asserting what the user saw go wrong: a missing file in a `validate` list
silenced the others, the Python API took values the CLI refuses, …"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from osdag.cli.app import app

from conftest import ROOT

runner = CliRunner()
TASK1 = str(ROOT / "plans" / "task1.yaml")
SCENE1 = str(ROOT / "examples" / "scenes" / "task1.yaml")


def run(*args, env=None):
    r = runner.invoke(app, [str(a) for a in args], env=env)
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    return r


@pytest.fixture
def far_plan(workspace) -> Path:
    """task1's plan with one task given to a robot the scene lacks: one problem."""
    plan = workspace / "plans" / "typo.yaml"
    text = (workspace / "plans" / "task1.yaml").read_text()
    assert "robot: arm_b" in text
    plan.write_text(text.replace("robot: arm_b", "robot: arm_x", 1))
    return plan


# -- A7: every argument gets its problems; machine formats always print their document ----


@pytest.mark.parametrize("other", ["missing.yaml", "a-folder"])
def test_validate_reports_every_file_when_one_is_missing_or_a_folder(far_plan, other):
    (far_plan.parent / "a-folder").mkdir()
    missing = far_plan.parent / other
    r = run("validate", far_plan, missing)
    assert r.exit_code == 1
    assert "unknown robot 'arm_x'" in r.stderr  # the first file's problem, not dropped
    assert str(missing) in r.stderr
    said = "no such plan" if other == "missing.yaml" else "is a directory, not a plan"
    assert said in r.stderr


@pytest.mark.parametrize("other", ["missing.yaml", "a-folder"])
def test_validate_json_and_sarif_print_their_document_with_a_missing_file(far_plan, other):
    (far_plan.parent / "a-folder").mkdir()
    missing = far_plan.parent / other
    doc = json.loads(run("validate", far_plan, missing, "--json").stdout)
    assert doc["valid"] is False
    assert [f["file"] for f in doc["files"]] == [str(far_plan), str(missing)]
    assert {p["file"] for p in doc["problems"]} == {str(far_plan), str(missing)}
    sarif = json.loads(run("validate", far_plan, missing, "--format", "sarif").stdout)
    texts = [x["message"]["text"] for x in sarif["runs"][0]["results"]]
    assert any("arm_x" in t for t in texts) and len(texts) >= 2
