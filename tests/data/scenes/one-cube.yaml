# One arm, one cube, one bowl: the smallest planning problem, for tests that drive a real
# (small) model through the whole loop.
osdag: 1
name: one-cube
robots:
  - {id: arm_a, manifest: ../../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
objects:
  - {id: red_cube, kind: cube, color: red, position: [0.35, -0.35, 0.02]}
  - {id: red_bowl, kind: bowl, color: red, position: [0.15, -0.15, 0.03]}
goal:
  - {object: red_cube, in: red_bowl}
