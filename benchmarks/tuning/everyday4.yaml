# my own sentences (round 3), written before the rules: wrappers and tags around a plain
# command (greetings, thanks, asides) change nothing; the command is planned
category: everyday4
cases:
  - {id: t-r3e1, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Hey there! Put the apple in the box.", judge: {goal: [{object: apple, in: box}], untouched: [banana, cup]}}
  - {id: t-r3e2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "I would really appreciate it if you put the banana in the box.", judge: {goal: [{object: banana, in: box}], untouched: [apple, cup]}}
  - {id: t-r3e3, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the cup in the box, that would be great.", judge: {goal: [{object: cup, in: box}], untouched: [apple, banana]}}
  - {id: t-r3e4, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Okay, so here is what I need: the red cube goes in the blue bowl.", judge: {goal: [{object: red_cube, in: blue_bowl}]}}
  - {id: t-r3e5, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Quick task for you: put the green cube into the red bowl. Thank you so much!", judge: {goal: [{object: green_cube, in: red_bowl}]}}
  - {id: t-r3e6, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Do me a favour and put the apple in the box.", judge: {goal: [{object: apple, in: box}], untouched: [banana, cup]}}
  - {id: t-r3e7, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "When you have a moment, put the yellow cube in the green bowl.", judge: {goal: [{object: yellow_cube, in: green_bowl}]}}
  - {id: t-r3e8, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the banana in the box, it's getting messy in here.", judge: {goal: [{object: banana, in: box}], untouched: [apple, cup]}}
  - {id: t-r3e9, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Your job: move the blue cube into the yellow bowl.", judge: {goal: [{object: blue_cube, in: yellow_bowl}]}}
  - {id: t-r3e10, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "I need the cup in the box, please and thank you.", judge: {goal: [{object: cup, in: box}], untouched: [apple, banana]}}
  - {id: t-r3e11, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Be a dear and put the red cube in the green bowl.", judge: {goal: [{object: red_cube, in: green_bowl}]}}
  - {id: t-r3e12, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box, then we're done for today.", judge: {goal: [{object: apple, in: box}], untouched: [banana, cup]}}
  - {id: t-r3e13, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "On the left side, put the red cube in the blue bowl.", judge: {expect: question, phrase: left}}
  - {id: t-r3e14, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Whenever you are ready, put the banana in the box.", judge: {goal: [{object: banana, in: box}], untouched: [apple, cup]}}
  - {id: t-r3e15, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the green cube in the yellow bowl, no rush.", judge: {goal: [{object: green_cube, in: yellow_bowl}]}}
  - {id: t-r3e16, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box, but check it is clean first.", judge: {expect: question, phrase: clean}}
