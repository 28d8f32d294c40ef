# my own drawer sentences in other styles (template-like, spoken, planner prompts)
category: drawer
cases:
  - {id: t-d1, split: dev, scene: ../../examples/scenes/task3.yaml, instruction: "Pull the drawer open, put the banana inside and push it closed.", judge: {goal: [{object: banana, in: drawer}, {object: drawer, state: {open: false}}]}}
  - {id: t-d2, split: dev, scene: ../../examples/scenes/task3.yaml, instruction: "open drawer. place apple in drawer. close drawer.", judge: {goal: [{object: apple, in: drawer}, {object: drawer, state: {open: false}}]}}
  - {id: t-d3, split: dev, scene: ../../examples/scenes/task3.yaml, instruction: "Put the red block in the drawer and leave it open.", judge: {goal: [{object: red_cube, in: drawer}, {object: drawer, state: {open: true}}]}}
  - {id: t-d4, split: dev, scene: ../instructions/scenes/twodrawers.yaml, instruction: "Put the spoon in the upper drawer.", judge: {goal: [{object: spoon, in: top_drawer}]}}
  - {id: t-d5, split: dev, scene: ../instructions/scenes/twodrawers.yaml, instruction: "Put the apple in the lower drawer and close it.", judge: {goal: [{object: apple, in: bottom_drawer}, {object: bottom_drawer, state: {open: false}}]}}
  - {id: t-d6, split: dev, scene: ../instructions/scenes/twodrawers.yaml, instruction: "Close the bottom drawer.", judge: {goal: [{object: bottom_drawer, state: {open: false}}]}}
  - {id: t-d7, split: dev, scene: ../instructions/scenes/twodrawers.yaml, instruction: "Open the top drawer and put the cup in it.", judge: {goal: [{object: cup, in: top_drawer}, {object: top_drawer, state: {open: true}}]}}
  - {id: t-d8, split: dev, scene: ../../examples/scenes/task3.yaml, instruction: "Store the fruit in the drawer, then shut the drawer.", judge: {goal: [{object: apple, in: drawer}, {object: banana, in: drawer}, {object: drawer, state: {open: false}}]}}
  - {id: t-d9, split: dev, scene: ../../examples/scenes/task3.yaml, instruction: "Put everything in the drawer and make sure the drawer ends up closed.", judge: {goal: [{object: red_cube, in: drawer}, {object: cup, in: drawer}, {object: apple, in: drawer}, {object: banana, in: drawer}, {object: drawer, state: {open: false}}]}}
  - {id: t-d10, split: dev, scene: ../instructions/scenes/kitchen.yaml, instruction: "Put the cup in the drawer and the pear in the bowl.", judge: {goal: [{object: cup, in: drawer}, {object: pear, in: bowl}]}}
