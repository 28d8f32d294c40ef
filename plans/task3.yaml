# yaml-language-server: $schema=../schemas/plan.schema.json
# arm_a opens the drawer first; every place into the drawer waits for that,
# and arm_a closes it once all four objects are in.
osdag: 1
name: task3-clear-table-drawer
instruction: "Clear the table: put everything into the drawer, then close it."
scene: ../examples/scenes/task3.yaml
tasks:
  - {id: 1, robot: arm_a, action: open, object: drawer, dependencies: []}
  - {id: 2, robot: arm_b, action: pick, object: apple, dependencies: []}
  - {id: 3, robot: arm_b, action: place, object: apple, destination: drawer, dependencies: [1, 2]}
  - {id: 4, robot: arm_a, action: pick, object: red_cube, dependencies: []}
  - {id: 5, robot: arm_a, action: place, object: red_cube, destination: drawer, dependencies: [1, 4]}
  - {id: 6, robot: arm_b, action: pick, object: banana, dependencies: []}
  - {id: 7, robot: arm_b, action: place, object: banana, destination: drawer, dependencies: [1, 6]}
  - {id: 8, robot: arm_a, action: pick, object: cup, dependencies: []}
  - {id: 9, robot: arm_a, action: place, object: cup, destination: drawer, dependencies: [1, 8]}
  - {id: 10, robot: arm_a, action: close, object: drawer, dependencies: [3, 5, 7, 9]}
