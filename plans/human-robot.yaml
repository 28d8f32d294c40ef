# yaml-language-server: $schema=../schemas/plan.schema.json
# Task 1 with a person: arm_a sorts its half, the worker (kind: human) the other.
osdag: 1
name: human-robot-cubes
instruction: Put each cube into the bowl of the same colour.
scene: ../examples/scenes/human-robot.yaml
tasks:
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}
  - {id: 3, robot: worker, action: pick, object: green_cube, dependencies: []}
  - {id: 4, robot: worker, action: place, object: green_cube, destination: green_bowl, dependencies: [3]}
  - {id: 5, robot: arm_a, action: pick, object: blue_cube, dependencies: []}
  - {id: 6, robot: arm_a, action: place, object: blue_cube, destination: blue_bowl, dependencies: [5]}
  - {id: 7, robot: worker, action: pick, object: yellow_cube, dependencies: []}
  - {id: 8, robot: worker, action: place, object: yellow_cube, destination: yellow_bowl, dependencies: [7]}
