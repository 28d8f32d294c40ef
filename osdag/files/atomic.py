"""Writing outputs safely: whole files or nothing, never over what they should not be.

Every file OSDAG writes — `graph -o`, `simulate/compare --gantt`, `import -o`,
`calibrate --out`, `plan -o` — goes through `write_file` (or `write_files` for a set):

* **atomic**: the bytes go to a new temporary file beside the target, are flushed to
  disk, and the temporary file is renamed over the target. A kill, a full disk or a
  crash leaves the old file (or none), never half of a new one; two runs writing one
  file at once leave one complete file.
* **the mode is kept**: an existing 0664 file stays 0664 (and keeps its owner where
  the user may set it); a new file gets the usual 0666 less the umask.
* **inputs are safe**: a target that is one of the command's input files (the same
  file, whatever the path, hard links included) is refused.
* **no surprises**: a target that is a symbolic link is refused rather than followed
  or replaced (write to the link's target by name); a FIFO, a device, a socket or a
  directory is never replaced by a regular file.

Problems are `OsdagError`s naming the target, before anything is written.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path
from typing import Callable, Iterable, Union

from osdag.errors import FileError as OsdagError, Problem  # every error raised here is a FileError
from osdag.files.paths import file_kind

Content = Union[str, bytes, Callable[[object], None]]  # a callable writes to a binary file


def inputs_of(*things) -> list[Path]:
    """The files a loaded plan or scene was read from: the plan, its scene, the robot
    manifests, skills and models; paths given as such are kept."""
    out: list[Path] = []
    for x in things:
        if x is None:
            continue
        if isinstance(x, (str, Path)):
            out.append(Path(x))
            continue
        scene = getattr(x, "scene", None)
        if scene is not None:  # a Plan
            out += [p for p in (getattr(x, "source", None),) if p is not None]
            x = scene
        out += [p for p in (getattr(x, "source", None),) if p is not None]
        for r in getattr(x, "robots", ()):
            out += [p for p in (r.source, r.model) if p is not None]
        for sk in getattr(x, "skills", {}).values():
            if sk.source is not None:
                out.append(sk.source)
    return out


def _same_file(st: os.stat_result, inputs: Iterable[Path | str]) -> Path | None:
    for p in inputs:
        try:
            s = os.stat(p)
        except OSError:
            continue
        if (s.st_dev, s.st_ino) == (st.st_dev, st.st_ino):
            return Path(p)
    return None


def check_target(path: Path | str, inputs: Iterable[Path | str] = (), what: str = "output") -> os.stat_result | None:
    """The target's stat when it exists and may be replaced, None when it does not exist;
    an OsdagError when it must not be written."""
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return None
    except OSError as e:
        raise OsdagError(Problem(str(path), f"cannot write the {what}: {e.strerror}")) from None
    if stat.S_ISLNK(st.st_mode):
        raise OsdagError(Problem(str(path), f"is a symbolic link (to {os.readlink(path)}): OSDAG does "
                                            f"not write the {what} through links; name the target itself"))
    if not stat.S_ISREG(st.st_mode):
        raise OsdagError(Problem(str(path), f"is {file_kind(st.st_mode)}, not a regular file: "
                                            f"not replaced by the {what}"))
    same = _same_file(st, inputs)
    if same is not None:
        raise OsdagError(Problem(str(path), f"is an input of this command ({same}): refusing to "
                                            f"write the {what} over it; choose another path"))
    return st


def one_path_each(outputs: Iterable[tuple[str, Path | str | None]]) -> str | None:
    """Why two of the named outputs (option, path) would land in one file — the same
    path, or two names of one file (a link, `./x` and `x`) — or None when each has its
    own. One would silently replace the other, so a command refuses them up front."""
    seen: dict[str, str] = {}
    for option, path in outputs:
        if path is None:
            continue
        p = Path(path)
        key = os.path.realpath(p)
        try:
            st = os.stat(p)
            key = f"{st.st_dev}:{st.st_ino}"  # an existing file: its identity (hard links too)
        except OSError:
            pass
        if key in seen:
            return (f"{seen[key]} and {option} name one file ({p}): each output needs a path "
                    f"of its own, or one would replace the other")
        seen[key] = option
    return None


def _mkdirs(folder: Path, what: str) -> None:
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise OsdagError(Problem(str(folder), f"is not a folder: cannot write the {what} in it")) from None
    except OSError as e:
        raise OsdagError(Problem(str(folder), f"cannot create the folder for the {what}: {e.strerror}")) from None


def _stage(path: Path, content: Content, st: os.stat_result | None, what: str) -> Path:
    """Write `content` to a new temporary file beside `path`; return its path."""
    _mkdirs(path.parent, what)
    for _ in range(100):
        tmp = path.parent / f".{path.name}.{os.urandom(4).hex()}.tmp"
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0), 0o666)
            break
        except FileExistsError:
            continue
        except OSError as e:
            raise OsdagError(Problem(str(path), f"cannot write the {what}: {e.strerror}")) from None
    else:  # pragma: no cover
        raise OsdagError(Problem(str(path), f"cannot write the {what}: no free temporary name"))
    try:
        if st is not None and hasattr(os, "fchmod"):
            os.fchmod(fd, stat.S_IMODE(st.st_mode))
            try:
                os.fchown(fd, st.st_uid, st.st_gid)
            except (PermissionError, AttributeError):
                pass
        with os.fdopen(fd, "wb") as f:
            if callable(content):
                content(f)
            else:
                f.write(content.encode("utf-8") if isinstance(content, str) else content)
            f.flush()
            os.fsync(f.fileno())
    except BaseException as e:
        tmp.unlink(missing_ok=True)
        if isinstance(e, OSError):
            why = "the disk is full" if e.errno == errno.ENOSPC else e.strerror or str(e)
            raise OsdagError(Problem(str(path), f"cannot write the {what}: {why}; "
                                                "nothing was changed")) from None
        raise
    return tmp


def _commit(tmp: Path, path: Path, what: str) -> None:
    try:
        os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise OsdagError(Problem(str(path), f"cannot write the {what}: {e.strerror}")) from None
    try:  # the rename itself on disk
        dfd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
    except OSError:
        pass


def write_file(path: Path | str, content: Content, *, inputs: Iterable[Path | str] = (),
               what: str = "output") -> Path:
    """Write `content` (text, bytes, or a function writing to a binary file) to `path`,
    atomically and safely (see the module docstring); return the path."""
    path = Path(path)
    inputs = list(inputs)
    st = check_target(path, inputs, what)
    _commit(_stage(path, content, st, what), path, what)
    return path


def write_files(items: list[tuple[Path, Content]], *, inputs: Iterable[Path | str] = (),
                what: str = "output", base: Path | str | None = None) -> list[Path]:
    """Several files, each atomic: all are checked, then all staged, then all renamed, so
    a refusal or a full disk changes none of them. Folders between `base` (the folder the
    user named) and each file must not be symbolic links either."""
    inputs = list(inputs)
    targets = [(Path(p), c) for p, c in items]
    if base is not None:
        for p, _ in targets:
            for folder in p.parents:
                if folder == Path(base) or Path(base) not in folder.parents:
                    break
                if folder.is_symlink():
                    raise OsdagError(Problem(str(folder), f"is a symbolic link: OSDAG does not write "
                                                          f"the {what} through links"))
    stats, refused = [], []
    for p, _ in targets:  # every refusal at once, not the first the order met
        try:
            stats.append(check_target(p, inputs, what))
        except OsdagError as e:
            refused += e.problems
    if refused:
        raise OsdagError(refused)
    staged: list[tuple[Path, Path]] = []
    try:
        for (p, c), st in zip(targets, stats):
            staged.append((_stage(p, c, st, what), p))
    except BaseException:
        for tmp, _ in staged:
            tmp.unlink(missing_ok=True)
        raise
    for tmp, p in staged:
        _commit(tmp, p, what)
    return [p for p, _ in targets]
