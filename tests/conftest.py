"""Shared test helpers: the repository root, the spec vectors, a plan writer."""

from __future__ import annotations

import os
import shutil
import signal
from pathlib import Path

import pytest

# A run started in the background by a non-interactive shell (as CI may start it)
# inherits SIGINT ignored, and Python then never turns Ctrl-C into KeyboardInterrupt;
# the tests of Ctrl-C (the model's worker, the live view) need the usual handler, in
# this process and so in the processes it starts (a Python handler becomes the default
# action across exec, an ignored signal would stay ignored).
signal.signal(signal.SIGINT, signal.default_int_handler)

# a user's OSDAG_DURATIONS=kinematic must not change the makespans the tests work out
# by FORMATS.md's formula (tests/test_kinematic.py sets it where it tests it)
os.environ.pop("OSDAG_DURATIONS", None)

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"
VECTORS = SHARED / "spec" / "vectors"
LOCAL_VECTORS = Path(__file__).parent / "data" / "vectors"


def vector_root() -> Path:
    """The spec vectors: ../shared when present, else the copy kept in tests/data."""
    return VECTORS if VECTORS.is_dir() else LOCAL_VECTORS


@pytest.fixture
def workspace(tmp_path: Path) -> Path:
    """A folder with robots/, skills/ and examples/scenes/ copied from the repository,
    marked as an OSDAG workspace (osdag.toml) as the repository is."""
    for d in ("robots", "skills", "examples", "plans"):
        shutil.copytree(ROOT / d, tmp_path / d)
    shutil.copy(ROOT / "osdag.toml", tmp_path / "osdag.toml")
    return tmp_path


@pytest.fixture
def no_user_llm_settings(tmp_path, monkeypatch):
    """The LLM tests see none of the user's settings: no OSDAG_LLM_* / OLLAMA_HOST /
    OPENAI_* variables, a fresh HOME (no ~/.config/osdag/llm.yaml, no remembered
    structured-output modes in ~/.cache/osdag), and a working folder without an
    osdag-llm.yaml."""
    import os

    for k in list(os.environ):
        if k.startswith("OSDAG_LLM_"):
            monkeypatch.delenv(k)
    for k in ("OLLAMA_HOST", "OPENAI_BASE_URL", "OPENAI_API_KEY", "XDG_CACHE_HOME"):
        monkeypatch.delenv(k, raising=False)
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.chdir(tmp_path)
