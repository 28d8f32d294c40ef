# Instruction benchmark: a table too long for one arm. The basket and the cup are
# on arm_b's far side, the apple, the banana and the box on arm_a's; only the
# plate in the middle is in reach of both. Moving fruit into the basket needs a
# hand-over at the middle. No goal.
osdag: 1
name: handoff2
robots:
  - {id: arm_a, manifest: ../../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
objects:
  - {id: basket, kind: basket, position: [0.3, 0.55, 0.05]}
  - {id: cup, kind: cup, color: blue, position: [-0.4, 0.5, 0.05]}
  - {id: apple, kind: apple, color: red, position: [-0.2, -0.7, 0.04]}
  - {id: banana, kind: banana, color: yellow, position: [0.3, -0.6, 0.02]}
  - {id: box, kind: box, position: [-0.4, -0.45, 0.05]}
  - {id: plate, kind: plate, color: white, position: [0.0, 0.0, 0.01]}
# robots with no declared handoff point may hand over at the midpoint of their bases
handoff_defaults: true
