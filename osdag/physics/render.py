"""Whether this machine can render, and the render materials of a world that does.

`render_available()` probes SAPIEN's renderer once per process in a child process, so
that a driver that crashes cannot take this one down (`OSDAG_RENDER=0` says no without
probing); `material(rgb)` is the surface of a visual shape.
"""

from __future__ import annotations

import os

_RENDER: list[bool] = []


def render_available() -> bool:
    """Whether SAPIEN can render here (a GPU, or Mesa lavapipe). Probed once per process
    in a child process, so that a driver that crashes cannot take this one down;
    `OSDAG_RENDER=0` says no without probing."""
    if _RENDER:
        return _RENDER[0]
    ok = False
    if os.environ.get("OSDAG_RENDER", "1") != "0":
        import subprocess
        import sys

        code = ("import sapien; sapien.set_log_level('off'); r = sapien.render.RenderSystem(); "
                "print('render-ok', r.device.name if hasattr(r, 'device') else '')")
        try:
            p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
            ok = p.returncode == 0 and "render-ok" in p.stdout
        except (OSError, subprocess.SubprocessError):
            ok = False
    _RENDER.append(ok)
    return ok


def material(rgb):
    """A matte render material of colour `rgb`."""
    import sapien

    return sapien.render.RenderMaterial(base_color=[*rgb, 1.0], roughness=0.6, metallic=0.0)
