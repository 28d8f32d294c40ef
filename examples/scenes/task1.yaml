# yaml-language-server: $schema=../../schemas/scene.schema.json
# Task 1: two arms face each other across a table (origin at the table
# centre, z = 0 on the table top). Each cube lies within reach (0.85 m) of
# one arm only, the one on its half, so the plan assigns every cube by reach.
osdag: 1
name: task1
robots:
  - {id: arm_a, manifest: ../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
objects:
  # arm_a's half (y < 0)
  - {id: red_cube, kind: cube, color: red, position: [0.35, -0.35, 0.02]}
  - {id: red_bowl, kind: bowl, color: red, position: [0.15, -0.15, 0.03]}
  - {id: blue_cube, kind: cube, color: blue, position: [-0.35, -0.3, 0.02]}
  - {id: blue_bowl, kind: bowl, color: blue, position: [-0.2, -0.1, 0.03]}
  # arm_b's half (y > 0)
  - {id: green_cube, kind: cube, color: green, position: [0.35, 0.3, 0.02]}
  - {id: green_bowl, kind: bowl, color: green, position: [0.2, 0.1, 0.03]}
  - {id: yellow_cube, kind: cube, color: yellow, position: [-0.3, 0.35, 0.02]}
  - {id: yellow_bowl, kind: bowl, color: yellow, position: [-0.15, 0.15, 0.03]}
goal:
  - {object: red_cube, in: red_bowl}
  - {object: blue_cube, in: blue_bowl}
  - {object: green_cube, in: green_bowl}
  - {object: yellow_cube, in: yellow_bowl}
# robots with no declared handoff point may hand over at the midpoint of their bases
handoff_defaults: true
