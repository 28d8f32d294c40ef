category: who
cases:
  - {id: t-wh1, split: dev, scene: ../../examples/scenes/human-robot.yaml, instruction: "The worker puts the yellow cube in the yellow bowl and the robot puts the red cube in the red bowl.", judge: {goal: [{object: yellow_cube, in: yellow_bowl}, {object: red_cube, in: red_bowl}], by: {yellow_cube: worker, red_cube: arm_a}}}
  - {id: t-wh2, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Have arm_b put the green cube in the green bowl.", judge: {goal: [{object: green_cube, in: green_bowl}], by: {green_cube: arm_b}}}
  - {id: t-wh3, split: dev, scene: ../../examples/scenes/human-robot.yaml, instruction: "Let the person put the green cube in the green bowl.", judge: {goal: [{object: green_cube, in: green_bowl}], by: {green_cube: worker}}}
  - {id: t-wh4, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "arm_a should put the red cube in the red bowl.", judge: {goal: [{object: red_cube, in: red_bowl}], by: {red_cube: arm_a}}}
