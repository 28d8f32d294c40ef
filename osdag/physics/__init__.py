"""Physics execution: the same plan, run by real (simulated) robots in SAPIEN.

`osdag.physics.scene` turns an osdag `Scene` into a SAPIEN world (supports, objects by
kind, a drawer articulation, robot arms from URDF); `osdag.physics.skills` holds the
skill handlers, small step-wise state machines whose durations emerge from the physics
clock and whose outcomes are judged from the physics state; `osdag.physics.execute`
drives the dispatcher core with them, all robots in one world, one step at a time.

Nothing here imports sapien at module import time: the core installs without the
`sapien` extra, and these modules import it only when a world is built.
"""

from __future__ import annotations

__all__ = ["execute"]


def execute(*args, **kwargs):
    """Run a plan in physics; see `osdag.physics.execute.execute`."""
    from osdag.physics.execute import execute as _execute

    return _execute(*args, **kwargs)
