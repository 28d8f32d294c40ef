# yaml-language-server: $schema=../schemas/plan.schema.json
# Two hand-overs, one each way, plus two direct cubes per arm. Ids follow the
# LLM's narrative (the hand-overs first), so the `fixed` order makes each arm
# wait for its incoming cube; `online` lets it sort its own cube meanwhile.
osdag: 1
name: task5-cubes-handoff
instruction: Put each cube into the bowl of the same colour; hand a cube over when its bowl is out of reach.
scene: ../examples/scenes/task5.yaml
tasks:
  # red cube: arm_a -> arm_b
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: handoff, object: red_cube, destination: arm_b, dependencies: [1]}
  - {id: 3, robot: arm_b, action: pick, object: red_cube, dependencies: [2]}
  - {id: 4, robot: arm_b, action: place, object: red_cube, destination: red_bowl, dependencies: [3]}
  # yellow cube: arm_b -> arm_a
  - {id: 5, robot: arm_b, action: pick, object: yellow_cube, dependencies: []}
  - {id: 6, robot: arm_b, action: handoff, object: yellow_cube, destination: arm_a, dependencies: [5]}
  - {id: 7, robot: arm_a, action: pick, object: yellow_cube, dependencies: [6]}
  - {id: 8, robot: arm_a, action: place, object: yellow_cube, destination: yellow_bowl, dependencies: [7]}
  # direct cubes
  - {id: 9, robot: arm_a, action: pick, object: blue_cube, dependencies: []}
  - {id: 10, robot: arm_a, action: place, object: blue_cube, destination: blue_bowl, dependencies: [9]}
  - {id: 11, robot: arm_b, action: pick, object: green_cube, dependencies: []}
  - {id: 12, robot: arm_b, action: place, object: green_cube, destination: green_bowl, dependencies: [11]}
  - {id: 13, robot: arm_a, action: pick, object: purple_cube, dependencies: []}
  - {id: 14, robot: arm_a, action: place, object: purple_cube, destination: purple_bowl, dependencies: [13]}
  - {id: 15, robot: arm_b, action: pick, object: orange_cube, dependencies: []}
  - {id: 16, robot: arm_b, action: place, object: orange_cube, destination: orange_bowl, dependencies: [15]}
