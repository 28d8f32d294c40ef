"""The docs' own `osdag plan` examples run as written on the shipped scenes (issue 23).

Every `osdag plan` and `osdag eval` command in a fenced code block of README.md and
docs/*.md is read out of the markdown (continued lines joined, `$ ` prompts and `#`
comments dropped) and:

* run, in a copy of the shipped workspace, when it needs no server: `--from-goal`,
  `--show-prompt`, the embedded model (`--backend llamacpp`: the reader, and Gemma 3 270M
  where the words leave something open), or a question the reader asks whatever the
  backend (the docs say "exit 5" or "question"). The exit status must be the one the
  docs give (0 unless they say otherwise), and a plan it writes must load with tasks;
* checked for its arguments only when it needs a server (ollama, the default, or an
  OpenAI-compatible one), or is an `osdag eval` (a benchmark run, not an example to
  wait for): every option must exist and take the value given, and the scene named
  must be a shipped file.
"""

from __future__ import annotations

import re
import shlex
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest
from typer.main import get_command
from typer.testing import CliRunner

from osdag.cli.app import app

from conftest import ROOT

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
COMMANDS = ("plan", "eval")
SERVERS = ("ollama", "openai")


@dataclass(frozen=True)
class Example:
    doc: str  # file:line
    args: tuple[str, ...]  # after `osdag`
    comment: str  # what the docs say beside it
    exit: int | None  # the exit status the docs give (None: they give none)
    shown: tuple[str, ...] = ()  # a shell session's output lines, as the docs show them

    @property
    def id(self) -> str:
        return f"{self.doc} osdag {' '.join(self.args)[:60]}"


def examples(path: Path) -> list[Example]:
    """Every `osdag plan`/`osdag eval` line of the fenced code blocks of `path`."""
    out: list[Example] = []
    lines = path.read_text(encoding="utf-8").splitlines()
    fenced, i = False, 0
    while i < len(lines):
        line, start = lines[i], i + 1
        i += 1
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        text = line.strip()
        if not fenced or not re.match(r"(\$ )?osdag \S", text):
            continue
        while text.endswith("\\") and i < len(lines):  # a command continued on the next line
            text = text[:-1] + " " + lines[i].strip()
            i += 1
        session = text.startswith("$ ")
        text = text.removeprefix("$ ")
        words = shlex.split(text, comments=True)
        if len(words) < 2 or words[1] not in COMMANDS:
            continue
        comment = _comment(text)
        m = re.search(r"\bexit (\d)\b", comment)
        code = int(m.group(1)) if m else None
        # a shell session: its output up to the next prompt, then `$ echo $?` and the status
        shown: list[str] = []
        for j in range(i, len(lines) - 1 if session else i):
            t = lines[j].strip()
            if t.startswith("```") or t.startswith("$ osdag"):
                break
            if t == "$ echo $?" and lines[j + 1].strip().isdigit():
                code = int(lines[j + 1].strip())
                break
            if not t.startswith("$ "):
                shown.append(t)
        out.append(Example(f"{path.relative_to(ROOT)}:{start}", tuple(words[1:]), comment, code,
                           tuple(x for x in shown if x)))
    return out


def _comment(text: str) -> str:
    """The `# ...` comment of a shell line (a `#` outside quotes, after a space)."""
    quote = None
    for n, ch in enumerate(text):
        if quote:
            quote = None if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (n == 0 or text[n - 1].isspace()):
            return text[n + 1:].strip()
    return ""


ALL = [e for d in DOCS for e in examples(d)]


def option(args, *names):
    for n, a in enumerate(args):
        for name in names:
            if a == name and n + 1 < len(args):
                return args[n + 1]
            if a.startswith(name + "="):
                return a.split("=", 1)[1]
    return None


def runs_here(e: Example) -> bool:
    """Does the example run with no server? (The docs' default backend is ollama.)"""
    if e.args[0] != "plan":
        return False
    backend = option(e.args, "--backend", "-b")
    if "--from-goal" in e.args or "--show-prompt" in e.args or backend == "llamacpp":
        return True
    # a question comes from the reader whatever the backend
    return backend not in ("openai",) and (e.exit == 5 or "question" in e.comment)


def parse_only(args) -> None:
    """Parse `osdag ARGS` as the CLI would, running nothing: a usage error raises."""
    root = get_command(app)
    with root.make_context("osdag", ["--help"], resilient_parsing=True) as parent:
        cmd = root.get_command(parent, args[0])
        assert cmd is not None, f"no command {args[0]!r}"
        cmd.make_context(args[0], list(args[1:]), parent=parent)


def test_the_docs_have_plan_examples_of_every_kind():
    # what the test checks exists: README's model example, docs/llm.md's question (exit 5)
    # and its JSON form, the goal compiler, the prompt, the tasks mode, an openai example
    docs = {e.doc.split(":")[0] for e in ALL if e.args[0] == "plan"}
    assert {"README.md", "docs/llm.md"} <= docs
    plans = [e for e in ALL if e.args[0] == "plan"]
    assert len(plans) >= 8, [e.id for e in plans]
    assert any(e.exit == 5 for e in plans) and any("--json" in e.args for e in plans)
    assert any("--from-goal" in e.args for e in plans) and any("--show-prompt" in e.args for e in plans)
    assert any(option(e.args, "--backend") == "openai" for e in plans)
    assert [e for e in ALL if e.args[0] == "eval"]
    assert any(e.shown for e in plans)  # docs/llm.md's shell session with its output


@pytest.mark.parametrize("e", ALL, ids=[e.id for e in ALL])
def test_every_example_parses_and_names_a_shipped_scene(e):
    parse_only(e.args)
    scene = option(e.args, "--scene", "-s")
    if scene:
        assert (ROOT / scene).is_file(), f"{e.doc}: no scene {scene}"


def _workspace(tmp: Path) -> Path:
    for d in ("examples", "robots", "skills"):
        shutil.copytree(ROOT / d, tmp / d)
    shutil.copy(ROOT / "osdag.toml", tmp / "osdag.toml")
    (tmp / "plans").mkdir()
    return tmp


HERE = [e for e in ALL if runs_here(e)]


@pytest.mark.parametrize("e", HERE, ids=[e.id for e in HERE])
def test_every_example_that_needs_no_server_runs_as_written(e, tmp_path, monkeypatch):
    from osdag.files.load import load_plan

    if option(e.args, "--backend", "-b") == "llamacpp" and "--show-prompt" not in e.args:
        pytest.importorskip("llama_cpp", reason="the embedded model needs the llm extra")
    monkeypatch.chdir(_workspace(tmp_path))
    r = CliRunner().invoke(app, list(e.args), env={"OSDAG_LLM_CONFIG": "", "OLLAMA_HOST": "127.0.0.1:9"})
    want = e.exit if e.exit is not None else (5 if "question" in e.comment else 0)
    assert "Traceback" not in r.output
    assert r.exit_code == want, f"{e.doc}: exit {r.exit_code}, the docs say {want}\n{r.output}"
    out = option(e.args, "-o", "--output")
    if want == 0 and out:
        plan = load_plan(tmp_path / out)
        assert plan.tasks, f"{e.doc}: {out} has no tasks"
    if want == 5:
        assert "question" in r.output and not (out and (tmp_path / out).exists())
    for said in e.shown:  # what a shell session in the docs shows it printing
        assert said in r.output, f"{e.doc}: the docs show {said!r}; it printed\n{r.output}"
