# yaml-language-server: $schema=../../schemas/scene.schema.json
# Task 4: pack the apple, then the banana, then the cup into the box.
# The box sits between the arms (both reach it); the apple and the cup lie on
# arm_a's half, the banana on arm_b's.
osdag: 1
name: task4
robots:
  - {id: arm_a, manifest: ../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
objects:
  - {id: box, kind: box, position: [0.3, 0.0, 0.05]}
  - {id: apple, kind: apple, color: red, position: [-0.3, -0.35, 0.04]}
  - {id: cup, kind: cup, position: [0.35, -0.4, 0.05]}
  - {id: banana, kind: banana, color: yellow, position: [-0.25, 0.35, 0.02]}
goal:
  - {object: apple, in: box}
  - {object: banana, in: box}
  - {object: cup, in: box}
# robots with no declared handoff point may hand over at the midpoint of their bases
handoff_defaults: true
