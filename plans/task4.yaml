# yaml-language-server: $schema=../schemas/plan.schema.json
# The order is a chain of places: apple, then banana, then cup. The picks are
# free, so arm_b picks the banana while arm_a places the apple, and arm_a
# picks the cup while arm_b places the banana.
osdag: 1
name: task4-ordered-packing
instruction: Put the apple, then the banana, then the cup into the box, in that order.
scene: ../examples/scenes/task4.yaml
tasks:
  - {id: 1, robot: arm_a, action: pick, object: apple, dependencies: []}
  - {id: 2, robot: arm_a, action: place, object: apple, destination: box, dependencies: [1]}
  - {id: 3, robot: arm_b, action: pick, object: banana, dependencies: []}
  - {id: 4, robot: arm_b, action: place, object: banana, destination: box, dependencies: [2, 3]}
  - {id: 5, robot: arm_a, action: pick, object: cup, dependencies: []}
  - {id: 6, robot: arm_a, action: place, object: cup, destination: box, dependencies: [4, 5]}
