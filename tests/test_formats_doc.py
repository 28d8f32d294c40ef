"""docs/formats.md, the users' reference, keeps up with the code: every field of every
JSON Schema is in the section of its file kind, every exit code the CLI can return is
in the exit-code table, every precondition/effect name and every policy is described;
the README links it, and the installed package ships it."""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "formats.md").read_text(encoding="utf-8")
SECTION_OF = {"plan": "Plan", "scene": "Scene", "robot": "Robot manifest", "skill": "Skill manifest",
              "sweep": "Sweep"}


def section(title: str) -> str:
    """The text under the `## title...` heading, up to the next `## `."""
    m = re.search(rf"^## {re.escape(title)}\b.*?$(.*?)(?=^## |\Z)", DOC, re.M | re.S)
    assert m, f"docs/formats.md has no section '## {title}'"
    return m.group(1)


def fields(schema: dict, prefix: str = "") -> set[str]:
    """Every property name in a schema, nested ones as `parent.child` too."""
    out: set[str] = set()

    def walk(node, parent: str) -> None:
        if isinstance(node, dict):
            for name, sub in (node.get("properties") or {}).items():
                out.add(name)
                if parent:
                    out.add(f"{parent}.{name}")
                walk(sub, name)
            for key in ("items", "additionalProperties"):
                if isinstance(node.get(key), dict):
                    walk(node[key], parent)
            for key in ("oneOf", "anyOf", "allOf"):
                for sub in node.get(key) or []:
                    walk(sub, parent)
            for sub in (node.get("$defs") or {}).values():
                walk(sub, "")

    walk(schema, prefix)
    return out


@pytest.mark.parametrize("kind", sorted(SECTION_OF))
def test_every_schema_field_is_documented_in_its_section(kind):
    schema = json.loads((ROOT / "schemas" / f"{kind}.schema.json").read_text())
    names = {f for f in fields(schema) if "." not in f} | {f for f in fields(schema) if f.startswith("duration.")}
    text = section(SECTION_OF[kind])
    missing = sorted(n for n in names if f"`{n}`" not in text)
    assert not missing, f"docs/formats.md, section {SECTION_OF[kind]}: no row for {missing}"


def test_the_field_walk_finds_nested_fields():
    # a second look at the walk: fields that only appear nested are found
    plan = fields(json.loads((ROOT / "schemas" / "plan.schema.json").read_text()))
    scene = fields(json.loads((ROOT / "schemas" / "scene.schema.json").read_text()))
    assert {"dependencies", "duration", "robot", "provenance"} <= plan
    assert {"manifest", "base", "from", "to", "in", "state", "color"} <= scene


HELPERS = {"_die": 1, "_fail": 1, "fail": 1}  # CLI helpers: (message/problems, code)


def exit_codes() -> dict[int, list[str]]:
    """Every integer exit status written in the package's command-line modules (those
    that import typer): typer.Exit(N), sys.exit(N), the failure helpers' codes and
    their `code` defaults."""
    found: dict[int, list[str]] = {}

    def add(n, where):
        if isinstance(n, int) and not isinstance(n, bool):
            found.setdefault(n, []).append(where)

    for path in sorted((ROOT / "osdag").rglob("*.py")):
        source = path.read_text(encoding="utf-8")
        if not re.search(r"^\s*import typer\b", source, re.M):
            continue
        tree = ast.parse(source)
        rel = str(path.relative_to(ROOT))
        for node in ast.walk(tree):
            if isinstance(node, ast.Call):
                f = node.func
                name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
                if name in ("Exit", "exit") and node.args:
                    args = node.args[:1]
                elif name in HELPERS:
                    args = node.args[HELPERS[name]:]
                else:
                    continue
                args = list(args) + [k.value for k in node.keywords if k.arg == "code"]
                for a in args:
                    for c in ast.walk(a):
                        if isinstance(c, ast.Constant):
                            add(c.value, f"{rel}:{node.lineno}")
            elif isinstance(node, ast.FunctionDef) and node.name in HELPERS:
                a = node.args
                for arg, default in zip(a.args[len(a.args) - len(a.defaults):], a.defaults):
                    if arg.arg == "code" and isinstance(default, ast.Constant):
                        add(default.value, f"{rel}:{node.lineno}")
    return found


def test_every_exit_code_of_the_cli_is_in_the_table():
    from osdag.cli import exits

    codes = exit_codes()
    for name in ("OK", "INPUT", "USAGE", "SHORT", "INTERNAL", "INTERRUPTED"):  # the named ones
        codes.setdefault(getattr(exits, name), []).append(f"osdag/cli/exits.py: {name}")
    assert {0, 1, 2, 3, 4, 130} <= set(codes), codes
    table = section("Exit codes")
    documented = {int(n) for n in re.findall(r"^\| `(\d+)` \|", table, re.M)}
    missing = {c: codes[c] for c in codes if c not in documented}
    assert not missing, f"exit codes used but not in docs/formats.md: {missing}"


def test_every_vocabulary_name_and_policy_is_described():
    from osdag.policies.registry import POLICIES
    from osdag.core.world import VOCABULARY

    vocab = section("Preconditions and effects")
    for name, (kind, _meaning) in VOCABULARY.items():
        assert re.search(rf"^\| `{name}` \| {kind} \|", vocab, re.M), f"{name} ({kind}) not in the table"
    policies = section("Scheduling policies")
    for name in POLICIES:
        assert re.search(rf"^\| `{re.escape(name)}`", policies, re.M), f"policy {name} not in the table"


def test_the_readme_links_the_reference_and_never_the_shared_folder():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "docs/formats.md" in readme
    assert "shared folder" not in readme and "../shared" not in readme
    assert "../shared" not in DOC


def test_the_package_ships_the_reference():
    from osdag.shipped import shipped

    assert shipped("docs/formats.md").read_text(encoding="utf-8") == DOC
