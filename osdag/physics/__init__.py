"""Physics execution: the same plan, run by real (simulated) robots in SAPIEN.

What each object kind is made of, the drawer's and the stands' dimensions, is
`osdag.shapes` (pure data the dry run reads too: a container's depth).

The parts, by concern:

* `geometry` — quaternions and headings (pure math);
* `urdf` — finding, rewriting and loading a robot's URDF;
* `arm` — one arm: joints, drives, gripper, IK;
* `world` — `PhysicsWorld`: the bodies, the clock, and the questions skills ask (poses,
  contacts, "is it in", free spots, work zones, unmet goals);
* `build` — an osdag `Scene` made into a `PhysicsWorld`, one builder per shape;
* `colors`, `render`, `record` — pictures (`--record`), with no physical effect;
* `motion`, `lines`, `choose`, `share` — collision-aware joint motion, planned straight
  lines, the choice of a grasp and a set-down spot, arms that wait for each other;
* `skills` — the skill handlers, step-wise state machines whose durations emerge from
  the physics clock and whose outcomes are judged from the physics state;
* `human` — a person's tasks in a physics run;
* `execute` — `PhysicsRun`: the dispatcher core driven by the handlers, all robots in
  one world, one tick at a time; `execute()` returns a `PhysicsResult`;
* `calibrate` — skill duration models measured in physics; `cli` — the commands.

The entry points: `osdag.physics.execute.execute(plan)` (a `PhysicsResult`) and
`summary`, `osdag.physics.calibrate.calibrate`, `osdag.cli.physics.register(app)`.

Nothing here imports sapien at module import time: the core installs without the
`sapien` extra, and these modules import it only when a world is built.
"""
