"""Robot models: finding, rewriting and loading an arm's URDF.

SAPIEN needs a render device for `<visual>` tags, so a world that does not render
loads a copy of the URDF without them (`strip_visuals`, cached per file); mesh paths
are made absolute on the way. `load_arm` loads the model as one articulation or raises
an `OsdagError` naming the robot manifest, the robot and the reason.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from osdag.model import Robot

#: links of a robot model whose collision shapes are dropped (none by default: the
#: Panda's convex meshes cost little, and every link can meet another arm)
NO_COLLISION_LINKS: tuple[str, ...] = ()


def default_arm_urdf() -> Path:
    """The Franka Panda URDF (with meshes) shipped in the pybullet wheel."""
    try:
        import pybullet_data
    except ImportError as e:  # pragma: no cover - the extra installs it
        raise RuntimeError(
            "the default arm model needs the pybullet wheel (pip install 'osdag[sapien]')"
        ) from e
    return Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf"


_STRIPPED: dict[str, str] = {}


def strip_visuals(urdf: Path, no_collision: tuple[str, ...] = (), keep_visuals: bool = False) -> str:
    """A copy of `urdf` without `<visual>` tags (kept with `keep_visuals`, for a world
    that renders), without the `<collision>` tags of the links named in `no_collision`,
    with absolute mesh paths (cached)."""
    path = str(Path(urdf).resolve())
    key = path + "|" + ",".join(no_collision) + ("|visual" if keep_visuals else "")
    if key in _STRIPPED and os.path.exists(_STRIPPED[key]):
        return _STRIPPED[key]
    from xml.etree import ElementTree as ET

    tree = ET.parse(path)
    root = tree.getroot()
    here = os.path.dirname(path)
    for link in root.iter("link"):
        for v in [] if keep_visuals else list(link.findall("visual")):
            link.remove(v)
        if link.get("name") in no_collision:
            for v in list(link.findall("collision")):
                link.remove(v)
    for m in root.iter("mesh"):
        fn = m.get("filename", "")
        if fn.startswith("package://"):
            fn = fn[len("package://") :]
        if not os.path.isabs(fn):
            cand = os.path.join(here, fn)
            d = here
            while not os.path.exists(cand) and d != os.path.dirname(d):
                d = os.path.dirname(d)
                cand = os.path.join(d, fn)
            fn = cand
        m.set("filename", fn)
    fd, out = tempfile.mkstemp(prefix="osdag-", suffix=".urdf")
    with os.fdopen(fd, "wb") as f:
        tree.write(f)
    _STRIPPED[key] = out
    return out


def model_error(r: Robot, path: Path, reason: str):
    """An OsdagError naming the robot manifest, the robot and why its model is unusable."""
    from osdag.errors import OsdagError, Problem

    where = str(r.source) if r.source else (r.manifest_name or None)
    return OsdagError(Problem(where, f"robot {r.id}: model {path}: {reason}"))


def load_arm(loader, r: Robot, path: Path, *, keep_visuals: bool):
    """Load robot `r`'s URDF as one articulation, or raise an OsdagError saying why not
    (missing file, not XML, not loadable by SAPIEN, several or no articulations)."""
    from xml.etree.ElementTree import ParseError

    if not Path(path).is_file():
        raise model_error(r, path, "no such file")
    try:
        art = loader.load(strip_visuals(path, () if r.model else NO_COLLISION_LINKS,
                                        keep_visuals=keep_visuals))
    except ParseError as e:
        raise model_error(r, path, f"not a valid URDF (XML: {e})") from e
    except Exception as e:  # noqa: BLE001 - SAPIEN raises plain Exception / RuntimeError
        msg = " ".join(str(e).split()) or type(e).__name__  # one line
        raise model_error(r, path, f"cannot be loaded: {msg}") from e
    if isinstance(art, (list, tuple)):
        art = art[0] if len(art) == 1 else None
    if art is None or not hasattr(art, "get_active_joints"):
        raise model_error(r, path, "cannot be loaded: it holds no robot articulation")
    return art


def joint_limits(urdf) -> dict[str, tuple[float, float]]:
    """Each joint's (effort, velocity) limit as the URDF states it (N·m or N, rad/s or
    m/s); joints without a `<limit>` are left out. SAPIEN's loader does not apply them."""
    from xml.etree import ElementTree as ET

    out = {}
    for j in ET.parse(str(urdf)).getroot().iter("joint"):
        lim = j.find("limit")
        if lim is not None and lim.get("effort") and lim.get("velocity"):
            out[j.get("name")] = (float(lim.get("effort")), float(lim.get("velocity")))
    return out
