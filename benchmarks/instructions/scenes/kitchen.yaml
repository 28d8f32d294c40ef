# Instruction benchmark: a kitchen corner, two arms facing each other across a
# table. The drawer (closed) stands at the +x end where both arms reach it; the
# box, the bowl, the cup and the plate are in reach of both; the apple and the
# pear lie on arm_a's half, the banana and the red cube on arm_b's. No goal: the
# benchmark's cases say what is wanted.
osdag: 1
name: kitchen
robots:
  - {id: arm_a, manifest: ../../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
objects:
  - {id: drawer, kind: drawer, position: [0.55, 0.0, 0.15], state: {open: false}}
  - {id: box, kind: box, position: [0.3, 0.0, 0.05]}
  - {id: bowl, kind: bowl, color: white, position: [-0.4, 0.0, 0.03]}
  - {id: apple, kind: apple, color: red, position: [-0.3, -0.35, 0.04]}
  - {id: pear, kind: pear, color: green, position: [0.35, -0.3, 0.04]}
  - {id: cup, kind: cup, color: blue, position: [0.1, -0.25, 0.05]}
  - {id: banana, kind: banana, color: yellow, position: [-0.25, 0.35, 0.02]}
  - {id: plate, kind: plate, color: white, position: [-0.1, 0.3, 0.01]}
  - {id: red_cube, kind: cube, color: red, position: [0.4, 0.4, 0.02]}
# robots with no declared handoff point may hand over at the midpoint of their bases
handoff_defaults: true
