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


def test_backend_none_is_one_choice_for_the_api_the_cli_and_the_environment(monkeypatch, no_user_llm_settings, capsys):
    """`none` (the reader alone) is named where planning takes a backend: the API plans with
    it, an unknown backend's message lists it, and OSDAG_LLM_BACKEND=none is `--backend none`;
    tools that need a model (eval's model arms) still call it unknown."""
    import osdag
    from osdag.llm.backends import LLMError, make_backend, settings

    p = osdag.plan("Put each cube in the bowl of its colour", ROOT / "examples/scenes/task1.yaml", backend="none")
    assert len(p.tasks) == 8 and p.provenance["backend"] == "none"
    with pytest.raises(osdag.NeedsAnswer) as e:
        osdag.plan("Put the cube in the bowl", ROOT / "examples/scenes/task1.yaml", backend="none")
    assert e.value.questions[0].phrase == "the cube"
    with pytest.raises(LLMError, match=r"tasks"):
        osdag.plan("Put the red cube in the red bowl", ROOT / "examples/scenes/task1.yaml", backend="none", mode="tasks")
    with pytest.raises(LLMError, match=r"known: ollama, openai, llamacpp, replay; or none"):
        settings(allow_none=True, backend="gpt")
    with pytest.raises(LLMError) as e2:
        settings(backend="none")
    assert "none" not in str(e2.value).split("known:")[1]
    monkeypatch.setenv("OSDAG_LLM_BACKEND", "None ")
    cfg = settings(allow_none=True)
    assert cfg["backend"] == "none" and make_backend(cfg) is None
