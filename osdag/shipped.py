"""The files OSDAG ships, wherever it is installed: schemas, skills, robots, plans, scenes.

In a source tree they lie beside the package (`schemas/`, `skills/`, `robots/`, `plans/`,
`examples/scenes/`, `docs/formats.md`); in an installed wheel they are inside it, under
`osdag/_data/` with the same layout (pyproject.toml's `force-include`), so the relative
paths inside them (`scene: ../examples/scenes/task1.yaml`, `manifest:
../../robots/arm.yaml`) work in both. `shipped(name)` is the one place that knows where;
`example_files()` lists what `osdag examples` copies (written by the CLI with the one
atomic, no-follow writer every output uses: `osdag.files.atomic.write_files`).

>>> (shipped("plans") / "task1.yaml").is_file()
True
>>> (shipped("examples") / "scenes" / "task1.yaml").is_file()
True
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["shipped", "EXAMPLE_PARTS", "example_files", "VERSION"]

#: the release (pyproject.toml's version; `osdag.__version__`): here, in the lowest layer,
#: so the CLI names it without importing the package's API (tests/test_architecture.py)
VERSION = "0.1.0"

_PACKAGE = Path(__file__).resolve().parent
#: What a user's folder gets from `osdag examples`: the shipped trees, the reference, and
#: `osdag.toml`, which marks the folder as one workspace (`osdag.files.paths`), so a scene
#: or a plan anywhere in it may name the robots and skills beside it, and a sweep in
#: examples/sweeps/ the plans in plans/.
EXAMPLE_PARTS = ("plans", "examples", "robots", "skills", "docs/formats.md", "osdag.toml")


def shipped(name: str) -> Path:
    """The shipped file or folder `name` ("schemas", "skills", "robots", "plans",
    "examples", "docs/formats.md"): inside the installed wheel, else the source tree."""
    packaged = _PACKAGE / "_data" / name
    if packaged.exists():
        return packaged
    return _PACKAGE.parent / name


def example_files() -> list[tuple[Path, Path]]:
    """(source, path relative to the user's folder) of every file `osdag examples` writes."""
    out = []
    for part in EXAMPLE_PARTS:
        src = shipped(part)
        if src.is_file():
            out.append((src, Path(Path(part).name)))  # the reference lands at the top
            continue
        for f in sorted(src.rglob("*")):
            if f.is_file() and f.suffix in (".yaml", ".yml", ".json", ".md", ".urdf") \
                    and "__pycache__" not in f.parts:
                out.append((f, Path(part) / f.relative_to(src)))
    return out
