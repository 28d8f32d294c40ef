# my own sentences: landmarks, sides, order said other ways, peer-benchmark templates.
# task1 positions (x, y): red_cube (.35,-.35) blue_cube (-.35,-.3) green_cube (.35,.3)
# yellow_cube (-.3,.35); red_bowl (.15,-.15) blue_bowl (-.2,-.1) green_bowl (.2,.1)
# yellow_bowl (-.15,.15); arm_a at y=-.5, arm_b at y=+.5 (arm_a's side: y<0).
# nearest the red bowl: red_cube .28 m, next green_cube .49; green bowl: green_cube .25,
# next red_cube .47; yellow bowl: yellow_cube .25, next blue_cube .49.
category: spatial
cases:
  - {id: t-sp1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube nearest the red bowl into the yellow bowl.", judge: {goal: [{object: red_cube, in: yellow_bowl}]}}
  - {id: t-sp2, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube closest to the green bowl in the blue bowl.", judge: {goal: [{object: green_cube, in: blue_bowl}]}}
  - {id: t-sp3, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cube beside the yellow bowl into the red bowl.", judge: {goal: [{object: yellow_cube, in: red_bowl}]}}
  - {id: t-sp4, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes on arm_a's side into the green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}, {object: blue_cube, in: green_bowl}]}}
  - {id: t-sp5, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the cubes on arm_b's side into their own bowls.", judge: {goal: [{object: green_cube, in: green_bowl}, {object: yellow_cube, in: yellow_bowl}]}}
  - {id: t-sp6, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Place the green block in the bowl closest to it.", judge: {goal: [{object: green_cube, in: green_bowl}]}}
  - {id: t-sp7, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Pick up the red block and place it in the blue bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-sp8, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "put the blocks in the bowls with matching colors", judge: {goal: [{object: red_cube, in: red_bowl}, {object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}, {object: yellow_cube, in: yellow_bowl}]}}
  - {id: t-sp9, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "put all the blocks in their matching colored bowls", judge: {goal: [{object: red_cube, in: red_bowl}, {object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}, {object: yellow_cube, in: yellow_bowl}]}}
  - {id: t-sp10, split: dev, scene: ../instructions/scenes/desk.yaml, instruction: "pack all the red objects into the box", judge: {goal: [{object: red_cube, in: box}, {object: apple, in: box}, {object: toy_car, in: box}]}}
  - {id: t-sp11, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the cup, the apple and the banana into the box in that order.", judge: {goal: [{object: cup, in: box}, {object: apple, in: box}, {object: banana, in: box}], order: [[cup, apple], [apple, banana]]}}
  - {id: t-sp12, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "First the cup, then the apple, then the banana: all into the box.", judge: {goal: [{object: cup, in: box}, {object: apple, in: box}, {object: banana, in: box}], order: [[cup, apple], [apple, banana]]}}
  - {id: t-sp13, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "The cup goes in the box after the banana.", judge: {goal: [{object: banana, in: box}, {object: cup, in: box}], order: [[banana, cup]]}}
  - {id: t-sp14, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the banana in the box last, and the apple and the cup before it.", judge: {goal: [{object: apple, in: box}, {object: cup, in: box}, {object: banana, in: box}], order: [[apple, banana], [cup, banana]]}}
  - {id: t-sp15, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl. Correction: the green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}]}}
  - {id: t-sp16, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl; change that to the yellow bowl.", judge: {goal: [{object: red_cube, in: yellow_bowl}]}}
  - {id: t-sp17, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the cup in the box, actually make it the apple.", judge: {goal: [{object: apple, in: box}], untouched: [cup]}}
  - {id: t-sp18, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box... sorry, I meant the banana.", judge: {goal: [{object: banana, in: box}], untouched: [apple]}}
  - {id: t-sp19, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl. No! The green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}]}}
  - {id: t-sp20, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Move the red cube into the blue bowl, then the green cube into the yellow bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}, {object: green_cube, in: yellow_bowl}], order: [[red_cube, green_cube]]}}
  - {id: t-sp21, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl, and put the remaining cubes in the green bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}, {object: blue_cube, in: green_bowl}, {object: green_cube, in: green_bowl}, {object: yellow_cube, in: green_bowl}]}}
  - {id: t-sp22, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the blue cube in the yellow bowl; all other cubes stay where they are.", judge: {goal: [{object: blue_cube, in: yellow_bowl}]}}
  - {id: t-sp23, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Only move the red cube and the green cube: red into the green bowl, green into the red bowl.", judge: {goal: [{object: red_cube, in: green_bowl}, {object: green_cube, in: red_bowl}]}}
  - {id: t-sp24, split: dev, scene: ../../examples/scenes/human-robot.yaml, instruction: "The robot should sort the cubes on its side, and the worker the cubes on the other side.", judge: {goal: [{object: red_cube, in: red_bowl}, {object: blue_cube, in: blue_bowl}, {object: green_cube, in: green_bowl}, {object: yellow_cube, in: yellow_bowl}], by: {red_cube: arm_a, blue_cube: arm_a, green_cube: worker, yellow_cube: worker}}}
