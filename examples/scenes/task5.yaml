# yaml-language-server: $schema=../../schemas/scene.schema.json
# Task 5: cube sorting that needs hand-overs. The red cube lies on arm_a's
# half but its bowl on arm_b's; the yellow cube the other way round. Neither
# arm reaches across (0.85 m), so each of those cubes is handed over above the
# table centre. The blue and purple cubes stay on arm_a's half, the green and
# orange ones on arm_b's.
osdag: 1
name: task5
robots:
  - {id: arm_a, manifest: ../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
objects:
  - {id: red_cube, kind: cube, color: red, position: [0.4, -0.45, 0.02]}
  - {id: red_bowl, kind: bowl, color: red, position: [0.4, 0.45, 0.03]}
  - {id: yellow_cube, kind: cube, color: yellow, position: [-0.4, 0.45, 0.02]}
  - {id: yellow_bowl, kind: bowl, color: yellow, position: [-0.4, -0.45, 0.03]}
  - {id: blue_cube, kind: cube, color: blue, position: [0.1, -0.8, 0.02]}
  - {id: blue_bowl, kind: bowl, color: blue, position: [-0.15, -0.2, 0.03]}
  - {id: green_cube, kind: cube, color: green, position: [-0.1, 0.8, 0.02]}
  - {id: green_bowl, kind: bowl, color: green, position: [0.15, 0.2, 0.03]}
  - {id: purple_cube, kind: cube, color: purple, position: [0.3, -0.7, 0.02]}
  - {id: purple_bowl, kind: bowl, color: purple, position: [0.2, -0.25, 0.03]}
  - {id: orange_cube, kind: cube, color: orange, position: [-0.3, 0.7, 0.02]}
  - {id: orange_bowl, kind: bowl, color: orange, position: [-0.2, 0.25, 0.03]}
handoffs:
  # one point per direction, 25 cm above the table, so two hand-overs never share a spot
  - {from: arm_a, to: arm_b, position: [0.2, 0.0, 0.25]}
  - {from: arm_b, to: arm_a, position: [-0.2, 0.0, 0.25]}
goal:
  - {object: red_cube, in: red_bowl}
  - {object: yellow_cube, in: yellow_bowl}
  - {object: blue_cube, in: blue_bowl}
  - {object: green_cube, in: green_bowl}
  - {object: purple_cube, in: purple_bowl}
  - {object: orange_cube, in: orange_bowl}
