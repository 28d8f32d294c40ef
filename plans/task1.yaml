# yaml-language-server: $schema=../schemas/plan.schema.json
# Each arm sorts the two cubes on its own half; the two arms work in parallel.
osdag: 1
name: task1-cubes-two-robots
instruction: Put each cube into the bowl of the same colour.
scene: ../examples/scenes/task1.yaml
tasks:
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}
  - {id: 3, robot: arm_b, action: pick, object: green_cube, dependencies: []}
  - {id: 4, robot: arm_b, action: place, object: green_cube, destination: green_bowl, dependencies: [3]}
  - {id: 5, robot: arm_a, action: pick, object: blue_cube, dependencies: []}
  - {id: 6, robot: arm_a, action: place, object: blue_cube, destination: blue_bowl, dependencies: [5]}
  - {id: 7, robot: arm_b, action: pick, object: yellow_cube, dependencies: []}
  - {id: 8, robot: arm_b, action: place, object: yellow_cube, destination: yellow_bowl, dependencies: [7]}
