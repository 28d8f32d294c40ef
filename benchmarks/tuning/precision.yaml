# my own sentences where skipping a word would write a wrong plan: the right answer is
# the plan the words say, or a question (never a guess)
category: precision
cases:
  - {id: t-pr1, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Instead of the banana, put the apple in the box.", judge: {goal: [{object: apple, in: box}], untouched: [banana]}}
  - {id: t-pr2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple rather than the banana in the box.", judge: {goal: [{object: apple, in: box}], untouched: [banana]}}
  - {id: t-pr3, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put neither the cup nor the banana in the box, only the apple.", judge: {goal: [{object: apple, in: box}], untouched: [cup, banana]}}
  - {id: t-pr4, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Don't put the cup in the box; put the banana there.", judge: {goal: [{object: banana, in: box}], untouched: [cup]}}
  - {id: t-pr5, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box and juggle the cup.", judge: {expect: question, phrase: juggle}}
  - {id: t-pr6, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box, but not before the banana is in it.", judge: {goal: [{object: banana, in: box}, {object: apple, in: box}], order: [[banana, apple]]}}
  - {id: t-pr7, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl, but not the green cube.", judge: {goal: [{object: red_cube, in: blue_bowl}], untouched: [green_cube]}}
  - {id: t-pr8, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube into the blue bowl without moving the yellow cube.", judge: {goal: [{object: red_cube, in: blue_bowl}], untouched: [yellow_cube]}}
  - {id: t-pr9, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl after the green cube goes into the yellow bowl.", judge: {goal: [{object: green_cube, in: yellow_bowl}, {object: red_cube, in: blue_bowl}], order: [[green_cube, red_cube]]}}
  - {id: t-pr10, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "The last cube to go in should be the red one: put every cube into its own bowl.", judge: {goal: [{object: red_cube, in: red_bowl}, {object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}, {object: yellow_cube, in: yellow_bowl}], order: [[blue_cube, red_cube], [green_cube, red_cube], [yellow_cube, red_cube]]}}
  - {id: t-pr11, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box, then the banana, and the cup last of all.", judge: {goal: [{object: apple, in: box}, {object: banana, in: box}, {object: cup, in: box}], order: [[apple, banana], [banana, cup]]}}
  - {id: t-pr12, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube and the blue cube in the green bowl, the blue one first.", judge: {goal: [{object: red_cube, in: green_bowl}, {object: blue_cube, in: green_bowl}], order: [[blue_cube, red_cube]]}}
  - {id: t-pr13, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box unless the cup is already there.", judge: {goal: [{object: apple, in: box}], untouched: [cup]}}
  - {id: t-pr14, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl and the green cube in the same bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}, {object: green_cube, in: blue_bowl}]}}
  - {id: t-pr15, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl, and the green one in the same place.", judge: {goal: [{object: red_cube, in: blue_bowl}, {object: green_cube, in: blue_bowl}]}}
  - {id: t-pr16, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box and then put the banana on top of it.", judge: {goal: [{object: apple, in: box}, {object: banana, in: box}], order: [[apple, banana]]}}
  - {id: t-pr17, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Move only one cube: the yellow one, into the red bowl.", judge: {goal: [{object: yellow_cube, in: red_bowl}]}}
  - {id: t-pr18, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put two cubes in the blue bowl.", judge: {expect: question, phrase: two cubes}}
  - {id: t-pr19, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple next to the box.", judge: {expect: question, phrase: next to}}
  - {id: t-pr20, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple under the box.", judge: {expect: question, phrase: under}}
