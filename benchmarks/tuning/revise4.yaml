# my own sentences (round 3): retractions in the middle of a command with other markers.
# Written and tried on the reader BEFORE the rule, but committed with it (same sitting):
# whoops / brackets / 'that is' / pardon / apologies wrote 5 wrong plans before it.
category: revise4
cases:
  - {id: t-r3v21, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube, sorry, the blue cube, in the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v22, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube, er, the blue cube into the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v23, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube, or rather the blue cube, in the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v24, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube, uh, I mean the blue cube, in the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v25, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube, whoops, the blue cube, in the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v26, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube (sorry, the blue cube) in the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v27, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the green bowl, sorry, the yellow bowl.", judge: {goal: [{object: red_cube, in: yellow_bowl}]}}
  - {id: t-r3v28, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the green - no, the yellow bowl.", judge: {goal: [{object: red_cube, in: yellow_bowl}]}}
  - {id: t-r3v29, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube, no sorry, the blue cube, in the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v30, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Place the red cube — oops, I meant the blue cube — in the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v31, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube, that is, the blue cube, in the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v32, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Kindly put the red cube, pardon, the blue cube, into the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v33, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube, apologies, the blue cube, in the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v34, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube, dang, the blue cube, in the green bowl.", judge: {expect: question, phrase: dang}}
