category: revise
cases:
  - {id: t-re1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the green bowl, I mean the blue bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-re2, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the green bowl. Oops, make that the yellow bowl.", judge: {goal: [{object: red_cube, in: yellow_bowl}]}}
  - {id: t-re3, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box. Wait, no, the banana.", judge: {goal: [{object: banana, in: box}], untouched: [apple]}}
  - {id: t-re4, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple and the cup in the box. Actually, forget the cup.", judge: {goal: [{object: apple, in: box}], untouched: [cup]}}
  - {id: t-re5, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the blue cube in the red bowl, or rather the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}]}}
  - {id: t-re6, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the green cube in the red bowl - correction, in the yellow bowl.", judge: {goal: [{object: green_cube, in: yellow_bowl}]}}
  - {id: t-re7, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the cup in the box. On second thought, put the banana in instead.", judge: {goal: [{object: banana, in: box}], untouched: [cup]}}
  - {id: t-re8, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box. Hmm, the cup too.", judge: {goal: [{object: apple, in: box}, {object: cup, in: box}]}}
  - {id: t-re9, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the yellow cube in the blue bowl... no, in the red bowl.", judge: {goal: [{object: yellow_cube, in: red_bowl}]}}
  - {id: t-re10, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the banana in the box. Cancel that, put the apple in the box.", judge: {goal: [{object: apple, in: box}], untouched: [banana]}}
