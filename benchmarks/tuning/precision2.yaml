# my own sentences: more places where a skipped word would write a wrong plan
category: precision2
cases:
  - {id: t-p1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put one cube in each bowl.", judge: {expect: question, phrase: cube}}
  - {id: t-p2, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Don't put the red cube in the blue bowl; put it in the green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}]}}
  - {id: t-p3, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put 2 cubes in the blue bowl.", judge: {expect: question, phrase: "2"}}
  - {id: t-p4, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes in the bowls.", judge: {expect: question, phrase: cube}}
  - {id: t-p5, split: dev, scene: ../../examples/scenes/task3.yaml, instruction: "Put the cup in the drawer and leave the drawer open.", judge: {goal: [{object: cup, in: drawer}, {object: drawer, state: {open: true}}]}}
  - {id: t-p6, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl twice.", judge: {expect: question, phrase: twice}}
  - {id: t-p7, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put half of the things in the box.", judge: {expect: question, phrase: half}}
  - {id: t-p8, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put every cube except one in the red bowl.", judge: {expect: question, phrase: except one}}
  - {id: t-p9, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box if the banana is not in it.", judge: {expect: question, phrase: if}}
  - {id: t-p10, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl, and never the green cube.", judge: {goal: [{object: red_cube, in: blue_bowl}], untouched: [green_cube]}}
  - {id: t-p11, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box, then take the banana.", judge: {expect: question, phrase: banana}}
  - {id: t-p12, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl and swap the other two.", judge: {expect: question, phrase: swap}}
  - {id: t-p13, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put all the cubes in the blue bowl except for the ones that are already sorted.", judge: {expect: question, phrase: already}}
  - {id: t-p14, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box, and the banana in the box beforehand.", judge: {goal: [{object: banana, in: box}, {object: apple, in: box}], order: [[banana, apple]]}}
  - {id: t-p15, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the three cubes that are not green in the green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}, {object: blue_cube, in: green_bowl}, {object: yellow_cube, in: green_bowl}], untouched: [green_cube]}}
