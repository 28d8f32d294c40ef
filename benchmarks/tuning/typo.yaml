category: typo
cases:
  - {id: t-ty1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put teh red cueb in the bleu bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-ty2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the appel and the bananna in the box.", judge: {goal: [{object: apple, in: box}, {object: banana, in: box}]}}
  - {id: t-ty3, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Plase put the grene cube into the yellow bowl", judge: {goal: [{object: green_cube, in: yellow_bowl}]}}
  - {id: t-ty4, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "put evry cube in the bowl of its colour", judge: {goal: [{object: red_cube, in: red_bowl}, {object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}, {object: yellow_cube, in: yellow_bowl}]}}
  - {id: t-ty5, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the cup int the box.", judge: {goal: [{object: cup, in: box}]}}
