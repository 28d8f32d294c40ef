# Instruction benchmark: three arms in a row along x, 0.9 m apart. arm_a reaches
# only the -x end, arm_c only the +x end, arm_b the middle; neighbours hand over
# at the midpoint between their bases, so something carried from one end to the
# other passes arm_a -> arm_b -> arm_c (two handoffs). No goal.
osdag: 1
name: chain3
robots:
  - {id: arm_a, manifest: ../../../robots/arm.yaml, base: [-0.9, 0.0, 0.0]}
  - {id: arm_b, manifest: ../../../robots/arm.yaml, base: [0.0, 0.0, 0.0]}
  - {id: arm_c, manifest: ../../../robots/arm.yaml, base: [0.9, 0.0, 0.0]}
objects:
  - {id: red_cube, kind: cube, color: red, position: [-1.3, 0.3, 0.02]}
  - {id: blue_cube, kind: cube, color: blue, position: [-1.2, -0.35, 0.02]}
  - {id: bowl, kind: bowl, color: white, position: [-1.3, 0.0, 0.03]}
  - {id: green_cube, kind: cube, color: green, position: [0.0, 0.5, 0.02]}
  - {id: box, kind: box, position: [0.3, -0.45, 0.05]}
  - {id: yellow_cube, kind: cube, color: yellow, position: [1.2, 0.4, 0.02]}
  - {id: basket, kind: basket, position: [1.3, 0.0, 0.05]}
# robots with no declared handoff point may hand over at the midpoint of their bases
handoff_defaults: true
