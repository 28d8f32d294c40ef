# yaml-language-server: $schema=../../schemas/scene.schema.json
# Task 2: the cube sorting of task 1 with three arms: arm_a and arm_b on
# the long sides, arm_c at the +x end. Each arm sorts the two cubes of its
# own corner of the table.
osdag: 1
name: task2
robots:
  - {id: arm_a, manifest: ../../robots/arm.yaml, base: [-0.3, -0.55, 0.0]}
  - {id: arm_b, manifest: ../../robots/arm.yaml, base: [-0.3, 0.55, 0.0]}
  - {id: arm_c, manifest: ../../robots/arm.yaml, base: [0.75, 0.0, 0.0]}
objects:
  # arm_a's corner
  - {id: red_cube, kind: cube, color: red, position: [-0.55, -0.3, 0.02]}
  - {id: red_bowl, kind: bowl, color: red, position: [-0.25, -0.2, 0.03]}
  - {id: blue_cube, kind: cube, color: blue, position: [-0.05, -0.45, 0.02]}
  - {id: blue_bowl, kind: bowl, color: blue, position: [-0.45, -0.15, 0.03]}
  # arm_b's corner
  - {id: green_cube, kind: cube, color: green, position: [-0.55, 0.3, 0.02]}
  - {id: green_bowl, kind: bowl, color: green, position: [-0.25, 0.2, 0.03]}
  - {id: yellow_cube, kind: cube, color: yellow, position: [-0.05, 0.45, 0.02]}
  - {id: yellow_bowl, kind: bowl, color: yellow, position: [-0.45, 0.15, 0.03]}
  # arm_c's end
  - {id: purple_cube, kind: cube, color: purple, position: [0.45, -0.3, 0.02]}
  - {id: purple_bowl, kind: bowl, color: purple, position: [0.4, 0.1, 0.03]}
  - {id: orange_cube, kind: cube, color: orange, position: [0.45, 0.3, 0.02]}
  - {id: orange_bowl, kind: bowl, color: orange, position: [0.4, -0.1, 0.03]}
goal:
  - {object: red_cube, in: red_bowl}
  - {object: blue_cube, in: blue_bowl}
  - {object: green_cube, in: green_bowl}
  - {object: yellow_cube, in: yellow_bowl}
  - {object: purple_cube, in: purple_bowl}
  - {object: orange_cube, in: orange_bowl}
# robots with no declared handoff point may hand over at the midpoint of their bases
handoff_defaults: true
