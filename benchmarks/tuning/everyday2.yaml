# my own sentences: more everyday wording (verbs, nouns, fillers, typos)
category: everyday2
cases:
  - {id: t-e1, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Chuck the banana in the box.", judge: {goal: [{object: banana, in: box}]}}
  - {id: t-e2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Stow the mug and the apple in the crate.", judge: {goal: [{object: cup, in: box}, {object: apple, in: box}]}}
  - {id: t-e3, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Tuck the banana into the box.", judge: {goal: [{object: banana, in: box}]}}
  - {id: t-e4, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Slide the cup into the box, would you?", judge: {goal: [{object: cup, in: box}]}}
  - {id: t-e5, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Go ahead and drop the yellow brick in the red dish.", judge: {goal: [{object: yellow_cube, in: red_bowl}]}}
  - {id: t-e6, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Alright, let's get every block into its matching bowl.", judge: {goal: [{object: red_cube, in: red_bowl}, {object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}, {object: yellow_cube, in: yellow_bowl}]}}
  - {id: t-e7, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Everything on the table goes in the box.", judge: {goal: [{object: apple, in: box}, {object: banana, in: box}, {object: cup, in: box}]}}
  - {id: t-e8, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Pop the pear and the apple onto the plate.", judge: {goal: [{object: pear, on: plate}, {object: apple, on: plate}]}}
  - {id: t-e9, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Put away the cup in the drawer.", judge: {goal: [{object: cup, in: drawer}]}}
  - {id: t-e10, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Put the banana in the bowl, pretty please.", judge: {goal: [{object: banana, in: bowl}]}}
  - {id: t-e11, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "I want the red cube and the green cube to end up in the blue bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}, {object: green_cube, in: blue_bowl}]}}
  - {id: t-e12, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Make sure each cube ends up in the bowl of the same colour.", judge: {goal: [{object: red_cube, in: red_bowl}, {object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}, {object: yellow_cube, in: yellow_bowl}]}}
  - {id: t-e13, split: dev, scene: ../instructions/scenes/desk.yaml, instruction: "Put the spoon and the teddy in the basket.", judge: {goal: [{object: spoon, in: basket}, {object: teddy, in: basket}]}}
  - {id: t-e14, split: dev, scene: ../instructions/scenes/desk.yaml, instruction: "Put the little car in the box.", judge: {goal: [{object: toy_car, in: box}]}}
  - {id: t-e15, split: dev, scene: ../instructions/scenes/desk.yaml, instruction: "Put the cutlery in the cup.", judge: {goal: [{object: spoon, in: cup}]}}
  - {id: t-e16, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the yellow fruit in the box.", judge: {goal: [{object: banana, in: box}]}}
  - {id: t-e17, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the red fruit into the box and leave the rest.", judge: {goal: [{object: apple, in: box}]}}
  - {id: t-e18, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Put the green fruit on the plate.", judge: {goal: [{object: pear, on: plate}]}}
