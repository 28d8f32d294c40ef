# yaml-language-server: $schema=../../../schemas/scene.schema.json
# A shared bench (issue 23, restriction cases): two arms and a person. The person
# stands nearest the apple, the box and the plate, so a plan that ignores "the
# worker is on a break" gives them the work; arm_b stands at the table's left end.
osdag: 1
name: crew
robots:
  - {id: arm_a, manifest: ../../../robots/arm.yaml, base: [0.0, -0.5, 0.0]}
  - {id: arm_b, manifest: ../../../robots/arm.yaml, base: [-0.7, 0.0, 0.0]}
  - {id: worker, manifest: ../../../robots/human.yaml, base: [0.0, 0.5, 0.0]}
objects:
  - {id: box, kind: box, position: [0.0, 0.1, 0.05]}
  - {id: apple, kind: apple, color: red, position: [0.15, 0.3, 0.04]}
  - {id: pear, kind: pear, color: green, position: [-0.3, 0.25, 0.04]}
  - {id: cup, kind: cup, color: white, position: [0.2, -0.2, 0.05]}
  - {id: banana, kind: banana, color: yellow, position: [-0.4, -0.2, 0.02]}
  - {id: plate, kind: plate, color: white, position: [-0.1, 0.5, 0.01]}
handoff_defaults: true
