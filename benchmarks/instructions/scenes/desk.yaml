# Instruction benchmark: a cluttered table. Cubes, fruit, a cup, a spoon and two
# toys lie around two bowls, a box and a basket near the middle (both arms reach
# those). Most cases name a few things and leave the rest. No goal.
osdag: 1
name: desk
robots:
  - {id: arm_a, manifest: ../../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
objects:
  - {id: red_cube, kind: cube, color: red, position: [0.35, -0.35, 0.02]}
  - {id: blue_cube, kind: cube, color: blue, position: [-0.35, -0.3, 0.02]}
  - {id: green_cube, kind: cube, color: green, position: [0.35, 0.3, 0.02]}
  - {id: apple, kind: apple, color: red, position: [-0.3, 0.35, 0.04]}
  - {id: banana, kind: banana, color: yellow, position: [0.1, -0.6, 0.02]}
  - {id: cup, kind: cup, color: white, position: [-0.1, 0.6, 0.05]}
  - {id: spoon, kind: spoon, position: [0.2, -0.7, 0.01]}
  - {id: teddy, kind: teddy bear, color: brown, position: [-0.45, -0.55, 0.05]}
  - {id: toy_car, kind: toy car, color: red, position: [-0.4, 0.7, 0.02]}
  - {id: box, kind: box, position: [0.3, 0.0, 0.05]}
  - {id: basket, kind: basket, position: [-0.3, 0.0, 0.05]}
  - {id: red_bowl, kind: bowl, color: red, position: [0.15, -0.15, 0.03]}
  - {id: blue_bowl, kind: bowl, color: blue, position: [-0.15, 0.15, 0.03]}
# robots with no declared handoff point may hand over at the midpoint of their bases
handoff_defaults: true
