"""The package's shape: imports run one way, and the light parts stay light.

Layers, lowest first (DESIGN.md): `model`, `errors`, `shapes` → `files` → `core` → `policies` →
`run`, `physics`, `llm`, `analysis` → `cli` and the public API (`osdag/__init__.py`,
`osdag/api.py`). A module may import its own subpackage and anything in a lower
layer; between subpackages of one layer the imports may not form a cycle; nothing
imports a higher layer — lazy imports inside functions included, since they run too.
`core` (and everything below it) imports no adapter and no heavy library.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

from conftest import ROOT

PKG = ROOT / "osdag"

LAYER = {
    "model": 0, "errors": 0, "shipped": 0, "shapes": 0,
    "files": 1,
    "core": 2,
    "policies": 3, "sweep": 3,
    "run": 4, "physics": 4, "llm": 4, "analysis": 4, "live": 4,
    "cli": 5, "api": 5, "__main__": 5,
}
HEAVY = ("simpy", "sapien", "ortools", "matplotlib", "llama_cpp", "ollama", "openai", "typer", "rich", "ray")


def part_of(module: str) -> str:
    """`osdag.core.dispatch` → `core`; `osdag` itself (the package's `__init__`) → `api`."""
    parts = module.split(".")
    return "api" if len(parts) == 1 else parts[1]


def imports_of(path: Path, module: str) -> list[tuple[str, int]]:
    """Every module `path` imports, at the top or inside a function, with its line."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: from . import x, from .y import z
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                target = f"{base}.{node.module}" if node.module else base
                if not node.module:
                    out += [(f"{base}.{a.name}", node.lineno) for a in node.names]
                    continue
                out.append((target, node.lineno))
            else:
                out.append((node.module or "", node.lineno))
    return out


def modules(root: Path = PKG) -> dict[str, Path]:
    out = {}
    for p in sorted(root.rglob("*.py")):
        rel = p.relative_to(root.parent).with_suffix("")
        name = ".".join(rel.parts)
        out[name.removesuffix(".__init__")] = p
    return out


def violations(sources: dict[str, list[tuple[str, int]]]) -> list[str]:
    """Every broken rule, as sentences, for {module: [(imported module, line)]}."""
    out = []
    edges: dict[str, set[str]] = {}
    for mod, imps in sources.items():
        src = part_of(mod)
        for target, line in imps:
            top = target.split(".")[0]
            if LAYER.get(src, 9) <= LAYER["core"] and top in HEAVY:
                out.append(f"{mod}:{line}: {src} imports the heavy module {target}")
            if top != "osdag":
                continue
            dst = part_of(target)
            if dst == src:
                continue
            if dst not in LAYER:
                out.append(f"{mod}:{line}: imports {target}, which belongs to no layer")
                continue
            if LAYER[dst] > LAYER[src]:
                out.append(f"{mod}:{line}: {src} (layer {LAYER[src]}) imports {target} "
                           f"(layer {LAYER[dst]}, higher)")
            edges.setdefault(src, set()).add(dst)
    # cycles between subpackages (same-layer imports are allowed, cycles never)
    for start in sorted(edges):
        stack, seen = [(start, [start])], set()
        while stack:
            node, path = stack.pop()
            for nxt in sorted(edges.get(node, ())):
                if nxt == start:
                    out.append("import cycle: " + " → ".join(path + [start]))
                elif nxt not in seen:
                    seen.add(nxt)
                    stack.append((nxt, path + [nxt]))
    return sorted(set(out))


def test_imports_run_one_way_with_no_cycle():
    found = {m: imports_of(p, m) for m, p in modules().items()}
    unplaced = sorted({part_of(m) for m in found} - set(LAYER))
    assert not unplaced, f"subpackages without a layer: {unplaced} (add them to LAYER and DESIGN.md)"
    assert violations(found) == []


def test_the_checker_catches_each_kind_of_violation():
    # the rules above would pass vacuously if the checker saw nothing: feed it each case
    bad = {
        "osdag.core.dispatch": [("osdag.policies.registry", 3), ("simpy", 4)],
        "osdag.files.importers": [("osdag.policies.bounds", 5)],
        "osdag.core.world": [("osdag.physics.scene", 6)],
        "osdag.run.sim": [("osdag.analysis.report", 7)],
        "osdag.analysis.report": [("osdag.run.sim", 8)],
    }
    got = "\n".join(violations(bad))
    assert "osdag.core.dispatch:3: core (layer 2) imports osdag.policies.registry" in got
    assert "osdag.core.dispatch:4: core imports the heavy module simpy" in got
    assert "osdag.files.importers:5: files (layer 1) imports osdag.policies.bounds" in got
    assert "osdag.core.world:6: core (layer 2) imports osdag.physics.scene" in got
    assert "import cycle: analysis → run → analysis" in got
    # and relative imports are resolved to the module they name
    pkg = modules()
    assert ("osdag.physics.skills", ) in {(t,) for t, _ in imports_of(pkg["osdag.physics.execute"],
                                                                    "osdag.physics.execute")}


def _fresh(code: str) -> str:
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                       timeout=60, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert r.returncode == 0, r.stderr
    return r.stdout.strip()


def test_import_osdag_and_the_registry_load_nothing_heavy():
    out = _fresh(
        "import sys, osdag, osdag.policies.registry as reg\n"
        "names = reg.names()\n"
        "heavy = sorted(m for m in sys.modules if m.split('.')[0] in "
        f"{HEAVY + ('yaml', 'jsonschema')!r} or m in ('osdag.policies.heuristics', 'osdag.policies.optimal'))\n"
        "print(heavy, names)")
    assert out == "[] ['critical-path', 'fixed', 'online', 'optimal', 'rollout', 'sequential']"


def test_physics_cli_alone_knows_every_policy():
    # `osdag.cli.physics.register(app)` on its own, in a fresh interpreter: the policy
    # check must see critical-path (it used to be registered only as an import side
    # effect). --fps 0 is refused right after the policy check, so no physics runs.
    out = _fresh(
        "import typer\n"
        "from typer.testing import CliRunner\n"
        "from osdag.cli.physics import register\n"
        "app = typer.Typer(); register(app)\n"
        "r = CliRunner().invoke(app, ['execute', 'plans/task1.yaml', '--policy', 'critical-path', '--fps', '0'])\n"
        "print(r.exit_code, repr(r.output.strip()), type(r.exception).__name__)")
    assert out == "2 'osdag: --fps must be > 0, not 0.0' SystemExit"


def test_the_world_model_is_core_s_one_class():
    # σ (where each object is, what each hand holds) is `osdag.core.world.World`; no
    # other class in the package keeps both (the LLM layer's own guard, with the
    # attributes it forbids there, is tests/test_llm_world.py)
    def keeps(cls: ast.ClassDef) -> set[str]:
        names = {n.target.id for n in cls.body if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)}
        names |= {n.attr for n in ast.walk(cls) if isinstance(n, ast.Attribute) and isinstance(n.ctx, ast.Store)
                  and isinstance(n.value, ast.Name) and n.value.id == "self"}
        return names

    owners = []
    for mod, path in modules().items():
        for cls in [n for n in ast.walk(ast.parse(path.read_text(encoding="utf-8"))) if isinstance(n, ast.ClassDef)]:
            if {"where", "holding"} <= keeps(cls):
                owners.append(f"{mod}.{cls.name}")
    assert owners == ["osdag.core.world.World"]


def test_no_module_of_the_package_is_over_600_lines():
    # one concept per module: a module past 600 lines is two (issue 25); llm/ keeps to 500
    # (tests/test_llm_world.py)
    long = {str(p.relative_to(PKG)): n for p in sorted(PKG.rglob("*.py"))
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > 600}
    assert not long, long
