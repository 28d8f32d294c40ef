# my own sentences: more corrections and references
category: revise2
cases:
  - {id: t-v1, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box - never mind, put it in the cup.", judge: {goal: [{object: apple, in: cup}]}}
  - {id: t-v2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the cup, no, actually in the box.", judge: {goal: [{object: apple, in: box}]}}
  - {id: t-v3, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the cup in the box. Hmm, no, put the apple there instead.", judge: {goal: [{object: apple, in: box}], untouched: [cup]}}
  - {id: t-v4, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube into the green bowl, or no, the yellow one.", judge: {goal: [{object: red_cube, in: yellow_bowl}]}}
  - {id: t-v5, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl. Wait, not the red cube, the green cube.", judge: {goal: [{object: green_cube, in: blue_bowl}], untouched: [red_cube]}}
  - {id: t-v6, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple and the banana in the box. On second thought, leave the banana out.", judge: {goal: [{object: apple, in: box}], untouched: [banana]}}
  - {id: t-v7, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the blue cube in the green bowl, not the red one.", judge: {goal: [{object: blue_cube, in: green_bowl}]}}
  - {id: t-v8, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple, um, the banana in the box.", judge: {goal: [{object: banana, in: box}], untouched: [apple]}}
  - {id: t-v9, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the yellow cube in the blue bowl, sorry I mean the red bowl.", judge: {goal: [{object: yellow_cube, in: red_bowl}]}}
  - {id: t-v10, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the yellow cube in the blue bowl... actually, make that the green bowl.", judge: {goal: [{object: yellow_cube, in: green_bowl}]}}
  - {id: t-v11, split: dev, scene: ../../examples/scenes/task3.yaml, instruction: "Put the cup and the apple in the drawer. Actually, not the apple.", judge: {goal: [{object: cup, in: drawer}], untouched: [apple]}}
  - {id: t-v12, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the banana in the box. Oh, and the apple as well.", judge: {goal: [{object: banana, in: box}, {object: apple, in: box}]}}
  - {id: t-v13, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the banana in the box. Forget it, put the cup in the box.", judge: {goal: [{object: cup, in: box}], untouched: [banana]}}
  - {id: t-v14, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box. Undo that. Put the banana in the box.", judge: {goal: [{object: banana, in: box}], untouched: [apple]}}
  - {id: t-v15, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube that's next to the red bowl into the blue bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-v16, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the one next to the green bowl in the red bowl.", judge: {goal: [{object: green_cube, in: red_bowl}]}}
  - {id: t-v17, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Put the apple in the box and the other fruit on the plate.", judge: {goal: [{object: apple, in: box}, {object: pear, on: plate}, {object: banana, on: plate}]}}
  - {id: t-v18, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put each of the cubes in its bowl.", judge: {goal: [{object: red_cube, in: red_bowl}, {object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}, {object: yellow_cube, in: yellow_bowl}]}}
  - {id: t-v19, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put both cubes on arm_b's side in the red bowl.", judge: {goal: [{object: green_cube, in: red_bowl}, {object: yellow_cube, in: red_bowl}]}}
  - {id: t-v20, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Take everything except the fruit and put it in the box.", judge: {goal: [{object: cup, in: box}, {object: red_cube, in: box}], untouched: [apple, pear, banana]}}
