# my own sentences (round 3), written before the rules: words a reading may not consume
# (a restriction, a relation, a count, a side, a condition) must be asked, never dropped;
# and manner words that change nothing must not stop a plan
category: precision3
cases:
  - {id: t-r3p1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes that arm_b cannot reach in the red bowl.", judge: {expect: question, phrase: cannot}}
  - {id: t-r3p2, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes on the left side in the blue bowl.", judge: {expect: question, phrase: left}}
  - {id: t-r3p3, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube on the right into the green bowl.", judge: {expect: question, phrase: right}}
  - {id: t-r3p4, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put every cube but one in the red bowl.", judge: {expect: question, phrase: but one}}
  - {id: t-r3p5, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box when the cup is empty.", judge: {expect: question, phrase: when}}
  - {id: t-r3p6, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl, but only after lunch.", judge: {expect: question, phrase: lunch}}
  - {id: t-r3p7, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes which are far from the bowls into the red bowl.", judge: {expect: question, phrase: far}}
  - {id: t-r3p8, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl upside down.", judge: {expect: question, phrase: upside}}
  - {id: t-r3p9, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Move the cube that is closest to the edge into the red bowl.", judge: {expect: question, phrase: edge}}
  - {id: t-r3p10, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl slowly.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-r3p11, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Carefully put the green cube in the yellow bowl.", judge: {goal: [{object: green_cube, in: yellow_bowl}]}}
  - {id: t-r3p12, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box, the one with the lid.", judge: {expect: question, phrase: lid}}
  - {id: t-r3p13, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes in the red bowl, except the ones arm_a can reach.", judge: {goal: [{object: green_cube, in: red_bowl}, {object: yellow_cube, in: red_bowl}], untouched: [red_cube, blue_cube]}}
  - {id: t-r3p14, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl, but only if it fits.", judge: {expect: question, phrase: if}}
  - {id: t-r3p15, split: dev, scene: ../instructions/scenes/desk.yaml, instruction: "Put the toys that are brown into the basket.", judge: {goal: [{object: teddy, in: basket}], untouched: [toy_car]}}
  - {id: t-r3p16, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl for the second time.", judge: {expect: question, phrase: second}}
  - {id: t-r3p17, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in whichever bowl is empty.", judge: {expect: question, phrase: empty}}
  - {id: t-r3p18, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Put the fruit that is green on the plate.", judge: {goal: [{object: pear, in: plate}], untouched: [apple, banana]}}
  - {id: t-r3p19, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Put the fruit on the counter in the box.", judge: {expect: question, phrase: counter}}
  - {id: t-r3p20, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl, then the other cube on arm_a's side in the green bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}, {object: blue_cube, in: green_bowl}], order: [[red_cube, blue_cube]]}}
  - {id: t-r3p21, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube in the middle into the red bowl.", judge: {expect: question, phrase: middle}}
  - {id: t-r3p22, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes that arm_b can't reach into the yellow bowl.", judge: {expect: question, phrase: "can't"}}
  - {id: t-r3p23, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube into the blue bowl without spilling anything.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-r3p24, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box as fast as you can.", judge: {goal: [{object: apple, in: box}]}}
  - {id: t-r3p25, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube arm_a picked up last time in the red bowl.", judge: {expect: question, phrase: time}}
  - {id: t-r3p26, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put only two cubes in the green bowl.", judge: {expect: question, phrase: two}}
  - {id: t-r3p27, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the bowl beside it.", judge: {goal: [{object: red_cube, in: red_bowl}]}}
  - {id: t-r3p28, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box and the cup in the box too, unless it is heavy.", judge: {expect: question, phrase: unless}}
