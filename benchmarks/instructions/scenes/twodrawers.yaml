# Instruction benchmark: a cabinet with two drawers at the +x end, both in reach
# of both arms: the top drawer is closed, the bottom one open. A cup, a plate
# and a few things lie on the table. No goal.
osdag: 1
name: twodrawers
robots:
  - {id: arm_a, manifest: ../../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
objects:
  - {id: top_drawer, kind: drawer, position: [0.55, 0.0, 0.35], state: {open: false}}
  - {id: bottom_drawer, kind: drawer, position: [0.55, 0.0, 0.1], state: {open: true}}
  - {id: cup, kind: cup, color: white, position: [0.1, -0.25, 0.05]}
  - {id: plate, kind: plate, color: white, position: [-0.3, 0.0, 0.01]}
  - {id: apple, kind: apple, color: red, position: [-0.3, -0.35, 0.04]}
  - {id: spoon, kind: spoon, position: [0.2, 0.4, 0.01]}
  - {id: red_cube, kind: cube, color: red, position: [-0.25, 0.35, 0.02]}
# robots with no declared handoff point may hand over at the midpoint of their bases
handoff_defaults: true
