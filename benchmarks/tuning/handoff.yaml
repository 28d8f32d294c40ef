# my own sentences (h23c, round 2b): handoffs the instruction asks for — "give/hand/pass X
# to ROBOT", "to the other arm", "arm_a hands X to arm_b, and arm_b puts it …" — and a
# robot named to place what it cannot reach ("have arm_b put the apple …": planned as a
# handoff from the one robot that reaches it, where the scene has a handoff point).
# Written before the rules that read them. task4: the apple and the cup lie on arm_a's
# half, the banana on arm_b's, the box between the arms (both reach it); handoff points
# by default. task2: three arms, so "the other arm" could be either of two.
category: handoff
cases:
  - {id: t-ho1, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Give the apple to the other arm and put it in the box", judge: {goal: [{object: apple, in: box}], by: {apple: arm_b}}}
  - {id: t-ho2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Hand the apple to arm_b and put it in the box.", judge: {goal: [{object: apple, in: box}], by: {apple: arm_b}}}
  - {id: t-ho3, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Pass the cup to arm_b, then put it in the box.", judge: {goal: [{object: cup, in: box}], by: {cup: arm_b}}}
  - {id: t-ho4, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Give the banana to the other arm and have it put the banana in the box.", judge: {goal: [{object: banana, in: box}], by: {banana: arm_a}}}
  - {id: t-ho5, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Hand the apple over to arm_b and put it into the box.", judge: {goal: [{object: apple, in: box}], by: {apple: arm_b}}}
  - {id: t-ho6, split: dev, scene: ../../examples/scenes/task2.yaml, instruction: "Give the red cube to the other arm and put it in the green bowl.", judge: {expect: question, phrase: the other arm}}
  - {id: t-ho7, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "arm_a hands the apple to arm_b, and arm_b puts it in the box.", judge: {goal: [{object: apple, in: box}], by: {apple: arm_b}}}
  - {id: t-ho8, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "arm_a passes the cup to arm_b and arm_b places it in the box.", judge: {goal: [{object: cup, in: box}], by: {cup: arm_b}}}
  - {id: t-ho9, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "arm_b hands the banana to arm_a, then arm_a puts it in the box.", judge: {goal: [{object: banana, in: box}], by: {banana: arm_a}}}
  - {id: t-ho10, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Have arm_b put the apple in the box.", judge: {goal: [{object: apple, in: box}], by: {apple: arm_b}}}
  - {id: t-ho11, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "arm_b should put the cup in the box.", judge: {goal: [{object: cup, in: box}], by: {cup: arm_b}}}
  - {id: t-ho12, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Let arm_a put the banana in the box.", judge: {goal: [{object: banana, in: box}], by: {banana: arm_a}}}
  - {id: t-ho13, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Give the apple to arm_c and put it in the box.", judge: {expect: question, phrase: arm_c}}
