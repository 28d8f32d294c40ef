"""llm/ reads the world from core: no new private copy of where things are or what each
hand holds. Two copies remain (the compiler's `_Builder`, the tasks decoder's `Hands`):
this list may only shrink, and `meaning.of_plan` (the checks' and the judge's reading of a
plan) goes through the roll-forward."""

from __future__ import annotations

import ast

from conftest import ROOT

LLM = ROOT / "osdag" / "llm"
#: attributes that hold a world: where each object is, what each robot holds
WORLD_ATTRS = {"where", "holding", "hands", "held", "handed", "in_hand", "positions"}
#: the copies still to go (issue 23, item 4)
KNOWN = {("compile.py", "_Builder"), ("hands.py", "Hands")}


def world_classes() -> set[tuple[str, str]]:
    out = set()
    for path in sorted(LLM.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for cls in [n for n in ast.walk(tree) if isinstance(n, ast.ClassDef)]:
            for node in ast.walk(cls):
                if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                        and node.value.id == "self" and isinstance(node.ctx, ast.Store) and node.attr in WORLD_ATTRS:
                    out.add((path.name, cls.name))
    return out


def test_no_new_copy_of_the_world_in_llm():
    found = world_classes()
    assert found <= KNOWN, f"a new copy of the world in llm/: {sorted(found - KNOWN)} (use osdag.core.world)"


def test_the_known_copies_are_still_there_or_the_list_shrinks():
    # when one goes, take it off KNOWN so it cannot come back
    assert world_classes() == KNOWN


def test_of_plan_reads_the_roll_forward():
    src = (LLM / "meaning.py").read_text(encoding="utf-8")
    fn = next(n for n in ast.walk(ast.parse(src)) if isinstance(n, ast.FunctionDef) and n.name == "of_plan")
    names = {a.name for n in ast.walk(fn) if isinstance(n, ast.ImportFrom) for a in n.names}
    assert "roll_forward" in names


def test_no_module_of_llm_over_500_lines():
    # backends.py is issue 24's to split (its HTTP side is being hardened there)
    long = {p.name: n for p in LLM.glob("*.py")
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > 500 and p.name != "backends.py"}
    assert long == {}
