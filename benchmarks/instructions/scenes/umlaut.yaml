# yaml-language-server: $schema=../../../schemas/scene.schema.json
# Ids outside ASCII (issue 23): a German and a French table. The reader must keep
# a word like "würfel" whole (not "w rfel") and match it to its id.
osdag: 1
name: umlaut
robots:
  - {id: arm_a, manifest: ../../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../../robots/arm.yaml, base: [0.0, 0.5, 0.0]}
objects:
  - {id: würfel, kind: cube, color: red, position: [0.3, -0.3, 0.02]}
  - {id: schüssel, kind: bowl, color: white, position: [0.15, -0.1, 0.03]}
  - {id: tasse, kind: cup, color: blue, position: [-0.3, 0.3, 0.05]}
  - {id: kästchen, kind: box, position: [-0.2, 0.05, 0.05]}
  - {id: théière, kind: teapot, color: green, position: [0.3, 0.35, 0.05]}
handoff_defaults: true
