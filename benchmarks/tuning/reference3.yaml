# my own sentences (round 3), written before the rules: reference and everyday wording
category: reference3
cases:
  - {id: t-r3f1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube closest to the red bowl in it.", judge: {goal: [{object: red_cube, in: red_bowl}]}}
  - {id: t-r3f2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box, and put the banana in there as well.", judge: {goal: [{object: apple, in: box}, {object: banana, in: box}], untouched: [cup]}}
  - {id: t-r3f3, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl and the blue one in the red one.", judge: {goal: [{object: red_cube, in: blue_bowl}, {object: blue_cube, in: red_bowl}]}}
  - {id: t-r3f4, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Take the apple and the banana and put both in the box.", judge: {goal: [{object: apple, in: box}, {object: banana, in: box}], untouched: [cup]}}
  - {id: t-r3f5, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Could you chuck the banana into the box for me?", judge: {goal: [{object: banana, in: box}], untouched: [apple, cup]}}
  - {id: t-r3f6, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Pop the apple and the cup in the box, cheers.", judge: {goal: [{object: apple, in: box}, {object: cup, in: box}], untouched: [banana]}}
  - {id: t-r3f7, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Get the red block into the blue dish.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-r3f8, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "I'd like the apple in the box please.", judge: {goal: [{object: apple, in: box}], untouched: [banana, cup]}}
  - {id: t-r3f9, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "The banana needs to go in the box.", judge: {goal: [{object: banana, in: box}], untouched: [apple, cup]}}
  - {id: t-r3f10, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "The green cube should end up in the red bowl, and the red cube in the green one.", judge: {goal: [{object: green_cube, in: red_bowl}, {object: red_cube, in: green_bowl}]}}
  - {id: t-r3f11, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the cup in the box. Then put the apple in it as well.", judge: {goal: [{object: cup, in: box}, {object: apple, in: box}], order: [[cup, apple]]}}
  - {id: t-r3f12, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Move the yellow cube into the bowl that has the same colour as the green cube.", judge: {goal: [{object: yellow_cube, in: green_bowl}]}}
  - {id: t-r3f13, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Would you mind putting the apple and the banana in the box?", judge: {goal: [{object: apple, in: box}, {object: banana, in: box}], untouched: [cup]}}
  - {id: t-r3f14, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Each cube should go in the bowl of its colour, except the yellow one.", judge: {goal: [{object: red_cube, in: red_bowl}, {object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}], untouched: [yellow_cube]}}
