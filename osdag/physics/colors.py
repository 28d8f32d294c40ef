"""Colours (RGB, 0–1) of a rendered world: by the scene's colour names, else by kind.

Only pictures use them (`osdag execute --record`); they have no physical effect.
"""

from __future__ import annotations

#: object colours by the scene's colour names
COLORS = {
    "red": (0.85, 0.12, 0.10), "green": (0.15, 0.65, 0.20), "blue": (0.12, 0.30, 0.85),
    "yellow": (0.95, 0.82, 0.10), "orange": (0.95, 0.50, 0.08), "purple": (0.55, 0.20, 0.70),
    "white": (0.92, 0.92, 0.92), "black": (0.08, 0.08, 0.08), "brown": (0.50, 0.32, 0.16),
    "pink": (0.95, 0.55, 0.70), "grey": (0.55, 0.55, 0.55), "gray": (0.55, 0.55, 0.55),
}
#: colours of what has no colour in the scene, by kind (and of the built furniture)
KIND_COLORS = {"apple": (0.80, 0.10, 0.10), "banana": (0.95, 0.85, 0.20), "cup": (0.90, 0.90, 0.95),
               "drawer": (0.55, 0.38, 0.22), "support": (0.62, 0.58, 0.52), "stand": (0.45, 0.45, 0.50)}
#: anything else
DEFAULT_COLOR = (0.75, 0.75, 0.75)
GROUND = (0.40, 0.34, 0.28)
TABLE = (0.78, 0.70, 0.58)
HANDLE = (0.25, 0.25, 0.28)


def color_of(name: str | None, kind: str) -> tuple[float, float, float]:
    """The colour of an object named `name` (the scene's `color`) of kind `kind`.

    >>> color_of("Red", "cube")
    (0.85, 0.12, 0.1)
    >>> color_of(None, "banana")
    (0.95, 0.85, 0.2)
    """
    return COLORS.get((name or "").lower(), KIND_COLORS.get(kind, DEFAULT_COLOR))
