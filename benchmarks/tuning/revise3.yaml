# my own sentences (round 3), written before the rules: corrections and retractions anywhere
category: revise3
cases:
  - {id: t-r3v1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl, no wait, make that the green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}]}}
  - {id: t-r3v2, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl. Actually, put it in the yellow bowl instead.", judge: {goal: [{object: red_cube, in: yellow_bowl}]}}
  - {id: t-r3v3, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the blue cube, I mean the red cube, into the green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}], untouched: [blue_cube]}}
  - {id: t-r3v4, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the cup in the box. On second thought, put the apple in instead.", judge: {goal: [{object: apple, in: box}], untouched: [cup]}}
  - {id: t-r3v5, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the yellow cube in the red bowl, or rather the blue bowl.", judge: {goal: [{object: yellow_cube, in: blue_bowl}]}}
  - {id: t-r3v6, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the green cube in the red bowl. No, not the red bowl, the blue one.", judge: {goal: [{object: green_cube, in: blue_bowl}]}}
  - {id: t-r3v7, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the banana in the box. Hmm, actually make it the apple.", judge: {goal: [{object: apple, in: box}], untouched: [banana]}}
  - {id: t-r3v8, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the green bowl — sorry, I meant the blue cube.", judge: {goal: [{object: blue_cube, in: green_bowl}], untouched: [red_cube]}}
  - {id: t-r3v9, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple and the cup in the box; wait, not the cup.", judge: {goal: [{object: apple, in: box}], untouched: [cup]}}
  - {id: t-r3v10, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the yellow bowl. Correction: the green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}]}}
  - {id: t-r3v11, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the banana in the box. Forget what I said, put the cup in the box.", judge: {goal: [{object: cup, in: box}], untouched: [banana]}}
  - {id: t-r3v12, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the blue cube in the red bowl — make that the yellow bowl — and the green cube in the blue bowl.", judge: {goal: [{object: blue_cube, in: yellow_bowl}, {object: green_cube, in: blue_bowl}]}}
