"""The files OSDAG ships, wherever it is installed: schemas, skills, robots, plans, scenes.

In a source tree they lie beside the package (`schemas/`, `skills/`, `robots/`, `plans/`,
`examples/scenes/`, `docs/formats.md`); in an installed wheel they are inside it, under
`osdag/_data/` with the same layout (pyproject.toml's `force-include`), so the relative
paths inside them (`scene: ../examples/scenes/task1.yaml`, `manifest:
../../robots/arm.yaml`) work in both. `shipped(name)` is the one place that knows where;
`copy_examples(folder)` writes the editable copy `osdag examples` makes.

>>> (shipped("plans") / "task1.yaml").is_file()
True
>>> (shipped("examples") / "scenes" / "task1.yaml").is_file()
True
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["shipped", "EXAMPLE_PARTS", "copy_examples"]

_PACKAGE = Path(__file__).resolve().parent
#: What a user's folder gets from `osdag examples`: the shipped trees, the reference, and
#: `osdag.toml`, which marks the folder as one workspace (a sweep in examples/sweeps/
#: names the plans in plans/)
EXAMPLE_PARTS = ("plans", "examples", "robots", "skills", "docs/formats.md", "osdag.toml")


def shipped(name: str) -> Path:
    """The shipped file or folder `name` ("schemas", "skills", "robots", "plans",
    "examples", "docs/formats.md"): inside the installed wheel, else the source tree."""
    packaged = _PACKAGE / "_data" / name
    if packaged.exists():
        return packaged
    return _PACKAGE.parent / name


def _example_files() -> list[tuple[Path, Path]]:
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


def copy_examples(folder: Path | str, *, force: bool = False) -> list[Path]:
    """Write the shipped plans, scenes, robots and skills (and `formats.md`) into
    `folder`, keeping their layout so every relative path in them works; returns the
    files written. Unless `force`, raises FileExistsError whose `args[0]` lists the files
    that are already there, before anything is written."""
    folder = Path(folder)
    files = _example_files()
    if not files:
        raise FileNotFoundError(f"this installation of OSDAG ships no example files ({shipped('plans')})")
    if not force:
        there = [str(folder / rel) for _src, rel in files if (folder / rel).exists()]
        if there:
            raise FileExistsError(there)
    written = []
    for src, rel in files:
        dest = folder / rel
        dest.parent.mkdir(parents=True, exist_ok=True)
        tmp = dest.with_name(dest.name + ".tmp")
        tmp.write_bytes(src.read_bytes())
        tmp.replace(dest)
        written.append(dest)
    return written
