# yaml-language-server: $schema=../schemas/plan.schema.json
# Three arms, two cubes each, all independent: the work splits three ways.
osdag: 1
name: task2-cubes-three-robots
instruction: Put each cube into the bowl of the same colour.
scene: ../examples/scenes/task2.yaml
tasks:
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}
  - {id: 3, robot: arm_b, action: pick, object: green_cube, dependencies: []}
  - {id: 4, robot: arm_b, action: place, object: green_cube, destination: green_bowl, dependencies: [3]}
  - {id: 5, robot: arm_c, action: pick, object: purple_cube, dependencies: []}
  - {id: 6, robot: arm_c, action: place, object: purple_cube, destination: purple_bowl, dependencies: [5]}
  - {id: 7, robot: arm_a, action: pick, object: blue_cube, dependencies: []}
  - {id: 8, robot: arm_a, action: place, object: blue_cube, destination: blue_bowl, dependencies: [7]}
  - {id: 9, robot: arm_b, action: pick, object: yellow_cube, dependencies: []}
  - {id: 10, robot: arm_b, action: place, object: yellow_cube, destination: yellow_bowl, dependencies: [9]}
  - {id: 11, robot: arm_c, action: pick, object: orange_cube, dependencies: []}
  - {id: 12, robot: arm_c, action: place, object: orange_cube, destination: orange_bowl, dependencies: [11]}
