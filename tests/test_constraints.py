"""The dependency set is recorded and used: constraints.txt pins every requirement of
pyproject.toml (core and every extra) to a version its range allows; the README's two
set-up commands and CI install with it; scripts/lock.sh, which makes it, is valid sh."""

from __future__ import annotations

import re
import subprocess
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
packaging = pytest.importorskip("packaging.requirements")
from packaging.requirements import Requirement  # noqa: E402
from packaging.utils import canonicalize_name  # noqa: E402


def pins() -> dict[str, str]:
    out = {}
    for n, line in enumerate((ROOT / "constraints.txt").read_text().splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"([A-Za-z0-9_.\-]+)==(\S+)", line)
        assert m, f"constraints.txt:{n}: not NAME==VERSION: {line!r}"
        out[canonicalize_name(m.group(1))] = m.group(2)
    return out


def test_every_requirement_is_pinned_within_its_range():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = list(project["dependencies"])
    for extra in project.get("optional-dependencies", {}).values():
        reqs += extra
    have = pins()
    problems = []
    for text in reqs:
        r = Requirement(text)
        name = canonicalize_name(r.name)
        if name == "osdag":  # `all` names the other extras
            continue
        if name not in have:
            problems.append(f"{r.name} is not in constraints.txt")
        elif not r.specifier.contains(have[name], prereleases=True):
            problems.append(f"{r.name}=={have[name]} is outside {r.specifier}")
    assert not problems, "; ".join(problems) + " (run: sh scripts/lock.sh)"
    assert "osdag" not in have


def test_the_readme_has_two_setup_commands_and_both_use_the_constraints():
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"## Two commands.*?```bash\n(.*?)```", readme, re.S).group(1)
    commands = [ln for ln in block.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    assert len(commands) == 2, commands
    assert all(c.startswith("pip install -e '.[") and " -c constraints.txt && " in c for c in commands)
    ci = (ROOT / ".ci" / "run").read_text()
    assert re.search(r"pip install .*-e '\.\[all,test\]' -c constraints\.txt", ci)


def test_the_lock_script_is_valid_sh():
    r = subprocess.run(["sh", "-n", str(ROOT / "scripts" / "lock.sh")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
