# everyday words: synonyms, verbs people use, politeness, categories of things
category: everyday
cases:
  - {id: t-ev1, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Could you please pop the apple into the box?", judge: {goal: [{object: apple, in: box}]}}
  - {id: t-ev2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "I'd like the banana in the box, thanks.", judge: {goal: [{object: banana, in: box}]}}
  - {id: t-ev3, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put all the fruit into the box.", judge: {goal: [{object: apple, in: box}, {object: banana, in: box}]}}
  - {id: t-ev4, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Put the fruits on the plate.", judge: {goal: [{object: apple, on: plate}, {object: pear, on: plate}, {object: banana, on: plate}]}}
  - {id: t-ev5, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Kindly place the red block in the blue dish.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-ev6, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Can you get the green cube into the yellow bowl for me?", judge: {goal: [{object: green_cube, in: yellow_bowl}]}}
  - {id: t-ev7, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Please move the blue cube to the green bowl.", judge: {goal: [{object: blue_cube, in: green_bowl}]}}
  - {id: t-ev8, split: dev, scene: ../../examples/scenes/task2.yaml, instruction: "Put the cubes with warm colours into the box of matching colour.", judge: {expect: question, phrase: box}}
  - {id: t-ev9, split: dev, scene: ../instructions/scenes/desk.yaml, instruction: "Put the toys in the basket.", judge: {goal: [{object: teddy, in: basket}, {object: toy_car, in: basket}]}}
  - {id: t-ev10, split: dev, scene: ../instructions/scenes/desk.yaml, instruction: "Throw the teddy bear into the box.", judge: {goal: [{object: teddy, in: box}]}}
  - {id: t-ev11, split: dev, scene: ../../examples/scenes/task2.yaml, instruction: "Put the cool-coloured cubes in their own bowls.", judge: {goal: [{object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}, {object: purple_cube, in: purple_bowl}]}}
  - {id: t-ev12, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Would you mind putting the cup in the box?", judge: {goal: [{object: cup, in: box}]}}
  - {id: t-ev13, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Stick the mug in the drawer.", judge: {goal: [{object: cup, in: drawer}]}}
  - {id: t-ev14, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Each cube goes in the bowl that has the same colour.", judge: {goal: [{object: red_cube, in: red_bowl}, {object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}, {object: yellow_cube, in: yellow_bowl}]}}
  - {id: t-ev15, split: dev, scene: ../instructions/scenes/handoff2.yaml, instruction: "Set the fruit down on the plate.", judge: {goal: [{object: apple, on: plate}, {object: banana, on: plate}]}}
  - {id: t-ev16, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "I need the yellow cube in the red bowl, please.", judge: {goal: [{object: yellow_cube, in: red_bowl}]}}
