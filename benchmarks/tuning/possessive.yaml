# my own sentences: a thing's holder said as a possessive or "of", colour relatives
# (written and tried just before the rule for them, in the same sitting)
category: possessive
cases:
  - {id: t-po1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Move the red cube to the bowl of the blue cube.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-po2, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube into the blue cube's bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-po3, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube whose colour is green in the bowl whose colour is red.", judge: {goal: [{object: green_cube, in: red_bowl}]}}
  - {id: t-po4, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube of colour yellow in the red bowl.", judge: {goal: [{object: yellow_cube, in: red_bowl}]}}
