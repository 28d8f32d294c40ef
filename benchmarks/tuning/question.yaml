category: question
cases:
  - {id: t-q1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube in the red bowl.", judge: {expect: question, phrase: the cube}}
  - {id: t-q2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the pear in the box.", judge: {expect: question, phrase: pear}}
  - {id: t-q3, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put three of the cubes in the blue bowl.", judge: {expect: question, phrase: three}}
  - {id: t-q4, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple on the shelf.", judge: {expect: question, phrase: shelf}}
  - {id: t-q5, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the bowl.", judge: {expect: question, phrase: bowl}}
  - {id: t-q6, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the black cube in the green bowl.", judge: {expect: question, phrase: black}}
  - {id: t-q7, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the fridge.", judge: {expect: question, phrase: fridge}}
  - {id: t-q8, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl and in the green bowl.", judge: {expect: question, phrase: red cube}}
