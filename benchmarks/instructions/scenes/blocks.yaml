# Instruction benchmark: task 1's table with other words for things: blocks
# instead of cubes, trays instead of bowls. Each block lies on one arm's half;
# the trays are near the middle, where both arms reach them. No goal.
osdag: 1
name: blocks
robots:
  - {id: arm_a, manifest: ../../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
objects:
  - {id: red_block, kind: block, color: red, position: [0.35, -0.35, 0.02]}
  - {id: blue_block, kind: block, color: blue, position: [-0.35, -0.3, 0.02]}
  - {id: green_block, kind: block, color: green, position: [0.35, 0.3, 0.02]}
  - {id: yellow_block, kind: block, color: yellow, position: [-0.3, 0.35, 0.02]}
  - {id: red_tray, kind: tray, color: red, position: [0.15, -0.15, 0.01]}
  - {id: blue_tray, kind: tray, color: blue, position: [-0.2, -0.1, 0.01]}
  - {id: green_tray, kind: tray, color: green, position: [0.2, 0.1, 0.01]}
  - {id: yellow_tray, kind: tray, color: yellow, position: [-0.15, 0.15, 0.01]}
# robots with no declared handoff point may hand over at the midpoint of their bases
handoff_defaults: true
