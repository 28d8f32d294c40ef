"""The Python API as a user meets it: docs/api.md runs, errors are typed, import is cheap."""

from __future__ import annotations

import doctest

import pytest

import osdag

from conftest import ROOT


def test_docs_api_md_runs(monkeypatch, no_user_llm_settings):
    # the page's examples, from the repository root, with none of the user's LLM settings
    monkeypatch.chdir(ROOT)
    res = doctest.testfile(str(ROOT / "docs" / "api.md"), module_relative=False,
                           optionflags=doctest.ELLIPSIS, raise_on_error=False)
    assert res.attempted > 40 and res.failed == 0, res


def test_every_public_name_resolves_and_errors_share_one_root():
    for name in osdag.__all__:
        assert getattr(osdag, name) is not None
    for e in ("FileError", "PlanError", "ValidationError", "SchedulingError", "PhysicsError", "LLMError"):
        assert issubclass(getattr(osdag, e), osdag.OsdagError)
    assert issubclass(osdag.ValidationError, osdag.PlanError)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        osdag.nope  # noqa: B018


def test_simulate_of_a_plan_with_an_unknown_robot_names_the_task(workspace):
    # the case: simulate(load_plan(p)) used to raise a bare KeyError: 'arm_z'
    path = workspace / "plans" / "typo.yaml"
    path.write_text((workspace / "plans" / "task1.yaml").read_text().replace(
        "{id: 3, robot: arm_b", "{id: 3, robot: arm_z"))
    plan = osdag.load_plan(path)
    for check in (True, False):
        with pytest.raises(osdag.PlanError) as e:
            osdag.simulate(plan, check=check)
        (p,) = e.value.problems
        assert (p.file, p.task, p.line) == (str(path), 3, 10)  # line 1 names the schema
        assert p.message == "unknown robot 'arm_z' (the scene has arm_a, arm_b)"
