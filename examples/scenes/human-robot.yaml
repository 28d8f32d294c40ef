# yaml-language-server: $schema=../../schemas/scene.schema.json
# The human-robot experiment: Task 1 with a person (robots/human.yaml) in
# place of arm_b. The person sorts the cubes on their half of the table.
osdag: 1
name: human-robot
robots:
  - {id: arm_a, manifest: ../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: worker, manifest: ../../robots/human.yaml, base: [0.0, 0.5, 0.0]}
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
