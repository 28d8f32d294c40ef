# my own sentences: phrases restricted by a robot, and restrictions the reader cannot read
# (written and tried just before the rule for them, in the same sitting)
category: robots
cases:
  - {id: t-ro1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes that arm_b can reach into the red bowl.", judge: {goal: [{object: green_cube, in: red_bowl}, {object: yellow_cube, in: red_bowl}]}}
  - {id: t-ro2, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put arm_a's cubes in the green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}, {object: blue_cube, in: green_bowl}]}}
  - {id: t-ro3, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes closest to arm_a into the yellow bowl.", judge: {goal: [{object: red_cube, in: yellow_bowl}, {object: blue_cube, in: yellow_bowl}]}}
  - {id: t-ro4, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes on the side of arm_a into the yellow bowl.", judge: {goal: [{object: red_cube, in: yellow_bowl}, {object: blue_cube, in: yellow_bowl}]}}
  - {id: t-ro5, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube closest to arm_b into the yellow bowl.", judge: {expect: question, phrase: cube}}
  - {id: t-ro6, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes lying by the window in the red bowl.", judge: {expect: question, phrase: lying by the window}}
  - {id: t-ro7, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes near arm_a in the green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}, {object: blue_cube, in: green_bowl}]}}
