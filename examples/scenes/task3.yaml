# yaml-language-server: $schema=../../schemas/scene.schema.json
# Task 3: clear the table into a drawer. The drawer is in a small cabinet
# standing at the +x end of the table, between the two arms; it starts closed.
# Its position is the drawer's opening (the handle), which both arms reach.
osdag: 1
name: task3
robots:
  - {id: arm_a, manifest: ../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
objects:
  - {id: drawer, kind: drawer, position: [0.55, 0.0, 0.15], state: {open: false}}
  # arm_a's half
  - {id: red_cube, kind: cube, color: red, position: [-0.3, -0.3, 0.02]}
  - {id: cup, kind: cup, position: [0.1, -0.25, 0.05]}
  # arm_b's half
  - {id: apple, kind: apple, color: red, position: [-0.25, 0.3, 0.04]}
  - {id: banana, kind: banana, color: yellow, position: [0.1, 0.3, 0.02]}
goal:
  - {object: red_cube, in: drawer}
  - {object: cup, in: drawer}
  - {object: apple, in: drawer}
  - {object: banana, in: drawer}
  - {object: drawer, state: {open: false}}
# robots with no declared handoff point may hand over at the midpoint of their bases
handoff_defaults: true
