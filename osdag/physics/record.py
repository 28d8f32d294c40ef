"""Pictures of a physics run: camera frames (PNG) every few control ticks, and a GIF.

`Recorder(world, folder, fps)` adds a camera to a world built with `render=True` (see
`osdag.physics.render.render_available()`), looking at the table from above one long side; the
executor calls `tick()` after every control tick, and the recorder takes a picture
whenever `1 / fps` simulated seconds have passed. `close()` writes `run.gif` (with
Pillow, if installed; else the frames are all there is). Rendering reads the world and
never writes it, so a run gives the same schedule with and without a recorder.

PNG frames are written with Pillow when it is installed, else with a tiny zlib writer.
"""

from __future__ import annotations

import math
import struct
import zlib
from pathlib import Path
from typing import Any

#: frame size (pixels) of the PNG frames; the GIF is half that
WIDTH, HEIGHT = 640, 480


def _png(path: Path, rgb) -> None:
    """Write an (h, w, 3) uint8 array as a PNG (no Pillow needed)."""
    with open(path, "wb") as f:
        f.write(png_bytes(rgb))


def png_bytes(rgb) -> bytes:
    """An (h, w, 3) uint8 array as PNG bytes (no Pillow needed)."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def look_at(eye, target):
    """A SAPIEN camera pose at `eye` looking at `target` (camera x forward, z up)."""
    import numpy as np
    import sapien

    eye = np.asarray(eye, dtype=float)
    fwd = np.asarray(target, dtype=float) - eye
    fwd /= np.linalg.norm(fwd)
    left = np.cross([0.0, 0.0, 1.0], fwd)
    left /= np.linalg.norm(left)
    up = np.cross(fwd, left)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = fwd, left, up, eye
    return sapien.Pose(m)


class Recorder:
    """`folder=None`: no files, only `picture()` (e.g. for the live view's latest frame)."""

    def __init__(self, world: Any, folder: str | Path | None, fps: float = 10.0,
                 width: int = WIDTH, height: int = HEIGHT, gif: bool = True):
        if not getattr(world, "render", False):
            raise RuntimeError("the world was built without visual shapes (build(..., render=True))")
        self.world = world
        self.dir = Path(folder) if folder is not None else None
        if self.dir is not None:
            self.dir.mkdir(parents=True, exist_ok=True)
        self.every = max(1, int(round(1.0 / (fps * world.tick)))) if fps > 0 else 1
        self.fps = 1.0 / (self.every * world.tick)
        self.gif = gif
        self.frames: list[Path] = []
        self._small: list[Any] = []
        self._ticks = 0
        # the camera: over the middle of everything, from the side the robots leave most open
        pts = [o.position for o in world.scene.objects] + [r.base for r in world.scene.robots]
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
        span = max(max(xs) - min(xs), max(ys) - min(ys), 0.6)
        # look along the short side of the work area, so the long side fills the width
        along_x = (max(xs) - min(xs)) < (max(ys) - min(ys))
        d = 0.62 * span + 0.3
        eye = (cx - d, cy, 0.9 * d) if along_x else (cx, cy - d, 0.9 * d)
        target = (cx, cy, 0.05)
        s = world.sapien_scene
        self.camera = s.add_camera("osdag-recorder", width, height, math.radians(50), 0.02, 20.0)
        self.camera.entity.set_pose(look_at(eye, target))

    def picture(self):
        """The camera's view now: an (h, w, 3) uint8 array."""
        import numpy as np

        s = self.world.sapien_scene
        s.update_render()
        self.camera.take_picture()
        rgba = self.camera.get_picture("Color")
        return (np.clip(rgba[..., :3], 0.0, 1.0) * 255).astype(np.uint8)

    def snap(self) -> Path:
        rgb = self.picture()
        path = self.dir / f"frame_{len(self.frames):05d}.png"
        try:
            from PIL import Image
        except ImportError:
            Image = None
        if Image is None:
            _png(path, rgb)
        else:
            im = Image.fromarray(rgb)
            im.save(path)
            if self.gif:
                self._small.append(im.resize((rgb.shape[1] // 2, rgb.shape[0] // 2), Image.BILINEAR))
        self.frames.append(path)
        return path

    def tick(self) -> None:
        """Called after every control tick: a frame every `1 / fps` simulated seconds."""
        if self._ticks % self.every == 0:
            self.snap()
        self._ticks += 1

    def close(self) -> Path | None:
        """The last frame, and the GIF (Pillow only); returns the GIF's path, or None."""
        self.snap()
        if not self.gif or not self._small:
            return None
        out = self.dir / "run.gif"
        pal = [im.convert("P", palette=1, colors=128) for im in self._small]  # 1 = ADAPTIVE
        pal[0].save(out, save_all=True, append_images=pal[1:], duration=int(round(1000 / self.fps)),
                    loop=0, optimize=True)
        return out
