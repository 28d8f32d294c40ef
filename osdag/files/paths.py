"""Workspaces and safe reading: which files a plan may name, and how they are read.

A plan names its scene, a scene its robot manifests, a manifest its skills and its
URDF model. Each of those paths must lie inside the plan's **workspace**:

* the nearest folder at or above the plan's folder that holds `.git` or `osdag.toml`
  (a repository, or a folder marked as an OSDAG project);
* else, when there is no such folder, the folder above the plan's own (the layout
  every OSDAG folder has: `plans/` beside `scenes/`, `robots/` and `skills/`);

plus the skills and robots OSDAG ships. Paths are judged after every symbolic link is
resolved, so a link inside the workspace that points outside it is outside. Leaving
the workspace takes an explicit `allow_outside=True` (`--allow-outside` on the command
line), so that a pull request cannot make CI read `/etc/shadow` by adding a link or a
`scene: ../../../../etc/...`.

Whatever the path, only regular files are read — not a FIFO (which would block for
ever), a device (`/dev/zero` never ends) or a directory — and the size limit is
enforced while reading, not from what `stat` reports.

>>> ws = Workspace(Path("/srv/proj"))
>>> ws.contains(Path("/srv/proj/plans/a.yaml")), ws.contains(Path("/srv/other/a.yaml"))
(True, False)
"""

from __future__ import annotations

import errno
import os
import stat
from dataclasses import dataclass, field
from pathlib import Path

from osdag.errors import FileError as OsdagError, Problem  # every error raised here is a FileError
from osdag.files.limits import MAX_FILE_BYTES

MARKERS = (".git", "osdag.toml")


def _shipped(name: str) -> Path | None:
    here = Path(__file__).resolve()
    for p in (here.parents[1] / "_data" / name, here.parents[2] / name):
        if p.is_dir():
            return p
    return None


def shipped_dirs() -> tuple[Path, ...]:
    """The folders OSDAG itself ships that any plan may use: skills/ and robots/."""
    return tuple(p.resolve() for p in (_shipped("skills"), _shipped("robots")) if p is not None)


def find_root(start: Path) -> Path | None:
    """The nearest folder at or above `start` holding `.git` or `osdag.toml`, if any."""
    d = Path(os.path.abspath(start))
    for folder in (d, *d.parents):
        for m in MARKERS:
            if os.path.lexists(folder / m):
                return folder
    return None


@dataclass(frozen=True)
class Workspace:
    """The folder a file's paths must stay inside (see the module docstring)."""

    root: Path
    allow_outside: bool = False
    marked: bool = True  # False: no .git / osdag.toml was found, the root is the folder above the file's
    extra: tuple[Path, ...] = field(default_factory=shipped_dirs)

    @classmethod
    def of(cls, path: Path | str, allow_outside: bool = False) -> "Workspace":
        """The workspace of the file `path` (a plan or a scene)."""
        folder = Path(os.path.abspath(path)).parent
        root = find_root(folder)
        return cls(Path(os.path.realpath(root or folder.parent)), allow_outside, root is not None)

    def contains(self, real: Path) -> bool:
        """Is the (already resolved) path inside the workspace or a shipped folder?"""
        for base in (self.root, *self.extra):
            if real == base or base in real.parents:
                return True
        return False

    def check(self, path: Path | str, what: str, referrer: str | None = None,
              ref: str | None = None, line: int | None = None) -> Path:
        """`path` resolved; an OsdagError when it lies outside and that is not allowed.

        `referrer` is the file that names it (the problem is reported there), `ref` the
        path as that file wrote it.
        """
        real = Path(os.path.realpath(path))
        if self.allow_outside or self.contains(real):
            return real
        shown = ref if ref is not None else str(path)
        lexical = Path(os.path.abspath(path))
        via = (f" leads through a symbolic link to {real}, which is" if self.contains(lexical)
               else " is")
        how = ("" if self.marked else
               "; with no .git or osdag.toml above it, the workspace is the folder above the "
               "plan's: put an osdag.toml in the project's top folder")
        raise OsdagError(Problem(
            referrer or str(path),
            f"{what} {shown}{via} outside the workspace {self.root}{how} "
            "(--allow-outside reads it anyway)",
            line=line,
        ))


# -- reading ----------------------------------------------------------------------------

_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def file_kind(mode: int) -> str:
    """'a regular file', 'a FIFO (named pipe)', 'a character device', ..."""
    if stat.S_ISREG(mode):
        return "a regular file"
    if stat.S_ISLNK(mode):
        return "a symbolic link"
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def read_bytes(path: Path | str, kind: str = "file", limit: int | None = None) -> bytes:
    """The bytes of a regular file, at most `limit` of them; OsdagError otherwise.

    The file is opened without blocking (a FIFO cannot hang the open), checked to be a
    regular file on the open descriptor (no race with a swap), and read in chunks up to
    the limit, so a file that grows while it is read is refused too.
    """
    limit = MAX_FILE_BYTES if limit is None else limit
    file = str(path)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise OsdagError(Problem(file, f"no such {kind}")) from None
    except IsADirectoryError:
        raise OsdagError(Problem(file, f"is a directory, not a {kind}")) from None
    except PermissionError:
        raise OsdagError(Problem(file, f"cannot read this {kind}: permission denied")) from None
    except OSError as e:
        if e.errno == errno.ELOOP:
            raise OsdagError(Problem(file, f"cannot read this {kind}: too many symbolic links")) from None
        raise OsdagError(Problem(file, f"cannot read this {kind}: {e.strerror}")) from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise OsdagError(Problem(file, f"is {file_kind(st.st_mode)}, not a regular file: "
                                           f"a {kind} must be a regular file"))
        if st.st_size > limit:
            raise OsdagError(Problem(file, f"file is {st.st_size:,} bytes, over the limit of {limit:,}"))
        chunks, total = [], 0
        while True:
            try:
                b = os.read(fd, min(1 << 20, limit + 1 - total))
            except BlockingIOError:  # pragma: no cover - regular files do not block
                continue
            if not b:
                break
            chunks.append(b)
            total += len(b)
            if total > limit:
                raise OsdagError(Problem(file, f"file grew past the limit of {limit:,} bytes while read"))
        return b"".join(chunks)
    except OSError as e:
        raise OsdagError(Problem(file, f"cannot read this {kind}: {e.strerror}")) from None
    finally:
        os.close(fd)


def read_text(path: Path | str, kind: str = "file", limit: int | None = None) -> str:
    """`read_bytes` decoded as UTF-8 (a BOM is dropped); OsdagError for other bytes."""
    raw = read_bytes(path, kind, limit)
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise OsdagError(Problem(str(path), f"not UTF-8 text (byte {e.start})")) from None
