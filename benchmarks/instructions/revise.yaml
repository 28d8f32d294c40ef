# Corrections and retractions, written before any rule that reads them (issue 23):
# the speaker changes their mind mid-sentence or in a second sentence; only the
# last word counts, and what was retracted must stay where it is.
category: revise
cases:
  - id: revise-d1
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the green cube in the red bowl, no wait, the yellow bowl.
    judge:
      goal:
        - {object: green_cube, in: yellow_bowl}
      untouched: [red_cube, blue_cube, yellow_cube]
  - id: revise-d2
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the cup in the box. Actually no, put the apple in instead.
    judge:
      goal:
        - {object: apple, in: box}
      untouched: [cup, banana]
  - id: revise-d3
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the blue cube, sorry, the red cube, in the basket.
    judge:
      goal:
        - {object: red_cube, in: basket}
      untouched: [blue_cube, green_cube]
  - id: revise-d4
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the orange cube in the green bowl, no, in the orange one.
    judge:
      goal:
        - {object: orange_cube, in: orange_bowl}
      untouched: [green_cube, red_cube, yellow_cube, blue_cube, purple_cube]
  - id: revise-t1
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the apple in the drawer (scratch that, the banana) and close the drawer.
    judge:
      goal:
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [apple, red_cube, cup]
  - id: revise-t2
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the purple cube in the orange bowl. No, I meant the purple bowl.
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
      untouched: [orange_cube, red_cube, blue_cube, green_cube, yellow_cube]
  - id: revise-t3
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the pear on the plate, or rather in the bowl.
    judge:
      goal:
        - {object: pear, in: bowl}
      untouched: [apple, banana, cup, red_cube]
  - id: revise-t4
    split: test
    scene: scenes/blocks.yaml
    instruction: Move the yellow block onto the green tray... actually, make that the blue tray.
    judge:
      goal:
        - {object: yellow_block, in: blue_tray}
      untouched: [red_block, blue_block, green_block]
  - id: revise-t5
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the red and blue cubes in the green bowl. Wait, not the blue one, leave it.
    judge:
      goal:
        - {object: red_cube, in: green_bowl}
      untouched: [blue_cube, green_cube, yellow_cube]
  - id: revise-t6
    split: test
    scene: scenes/handoff2.yaml
    instruction: Put the cup in the box, no sorry, in the basket.
    judge:
      goal:
        - {object: cup, in: basket}
      untouched: [apple, banana]
  - id: revise-t7
    split: test
    scene: scenes/desk.yaml
    instruction: Put the teddy in the box. Never mind the teddy, put the toy car in the box.
    judge:
      goal:
        - {object: toy_car, in: box}
      untouched: [teddy]
  - id: revise-t8
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the banana in the drawer... on second thought, put it on the plate.
    judge:
      goal:
        - {object: banana, in: plate}
      untouched: [drawer, apple, pear, cup, red_cube]
  # Round 2 dev cases (issue 23), written before any rule that reads them: typos,
  # politeness, corrections, "the rest", relative clauses, landmarks, order words,
  # who does what, counts, things that are not there.
  - id: revise-d5
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "Put the red cube in the blue bowl - wait, I meant the green bowl."
    judge:
      goal:
        - {object: red_cube, in: green_bowl}
      untouched: [blue_cube, green_cube, yellow_cube]
  - id: revise-d6
    split: dev
    scene: scenes/kitchen.yaml
    instruction: "Put the pear in the box. Scratch that, put it on the plate."
    judge:
      goal:
        - {object: pear, in: plate}
      untouched: [apple, cup, banana, red_cube]
  - id: revise-d7
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: "Put the apple and the cup in the box. Actually, leave the cup."
    judge:
      goal:
        - {object: apple, in: box}
      untouched: [cup, banana]
  - id: revise-d8
    split: dev
    scene: scenes/desk.yaml
    instruction: "Put the teddy in the basket, no, the box."
    judge:
      goal:
        - {object: teddy, in: box}
  - id: revise-d9
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: "Put the purple cube in the red bowl. Sorry, I mean the orange cube."
    judge:
      goal:
        - {object: orange_cube, in: red_bowl}
      untouched: [purple_cube, red_cube, blue_cube, green_cube, yellow_cube]
  - id: revise-d10
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: "Put the banana in the drawer and close it. Actually don't close it."
    judge:
      goal:
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: true}}
      untouched: [red_cube, cup, apple]
  - id: revise-d11
    split: dev
    scene: scenes/blocks.yaml
    instruction: "Green block onto the red tray... make that the yellow tray."
    judge:
      goal:
        - {object: green_block, in: yellow_tray}
      untouched: [red_block, blue_block, yellow_block]
  - id: revise-d12
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "Put all the cubes in their bowls. Oh, except the yellow one, leave that."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
      untouched: [yellow_cube]
  # round 3 (h23dev): more dev cases, each a different way of taking something back —
  # "on second thought, make it", "not X, Y", "or rather", "wait, not the pear",
  # "forget the cup", "correction:", "change of plan", a whole command dropped
  # ("never mind, leave it"), "only do the first part", a reason given with it
  - id: revise-d13
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the blue cube in the green bowl. Hmm, on second thought, make it the yellow bowl.
    judge:
      goal:
        - {object: blue_cube, in: yellow_bowl}
      untouched: [red_cube, green_cube, yellow_cube]
  - id: revise-d14
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the spoon in the box, not the box, the basket.
    judge:
      goal:
        - {object: spoon, in: basket}
  - id: revise-d15
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the yellow cube in the green bowl, or rather in the purple one.
    judge:
      goal:
        - {object: yellow_cube, in: purple_bowl}
      untouched: [red_cube, blue_cube, green_cube, purple_cube, orange_cube]
  - id: revise-d16
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Move the apple and the pear to the bowl. Wait, not the pear.
    judge:
      goal:
        - {object: apple, in: bowl}
      untouched: [pear, cup, banana, red_cube]
  - id: revise-d17
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the banana in the box. Oh, and the cup too. No, forget the cup.
    judge:
      goal:
        - {object: banana, in: box}
      untouched: [cup, apple]
  - id: revise-d18
    split: dev
    scene: scenes/desk.yaml
    instruction: 'Put the teddy bear in the basket. Correction: the toy car, not the teddy bear.'
    judge:
      goal:
        - {object: toy_car, in: basket}
      untouched: [teddy]
  - id: revise-d19
    split: dev
    scene: scenes/blocks.yaml
    instruction: 'Blue block on the red tray. Change of plan: put it on the green tray instead.'
    judge:
      goal:
        - {object: blue_block, in: green_tray}
      untouched: [red_block, green_block, yellow_block]
  - id: revise-d20
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the cup in the drawer and leave it open. Actually, close it after all.
    judge:
      goal:
        - {object: cup, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [red_cube, apple, banana]
  - id: revise-d21
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the cup on the plate; no, I want it in the box.
    judge:
      goal:
        - {object: cup, in: box}
      untouched: [apple, pear, banana, red_cube]
  - id: revise-d22
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the red and the green cube in the blue bowl. Sorry, the red and the yellow cube.
    judge:
      goal:
        - {object: red_cube, in: blue_bowl}
        - {object: yellow_cube, in: blue_bowl}
      untouched: [green_cube, blue_cube]
  - id: revise-d23
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the orange cube in the orange bowl. Never mind, leave it; put the purple cube in the purple bowl.
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
      untouched: [orange_cube, red_cube, yellow_cube, blue_cube, green_cube]
  - id: revise-d24
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the apple in the red bowl, no wait, the blue bowl is closer, use that one.
    judge:
      goal:
        - {object: apple, in: blue_bowl}
  - id: revise-d25
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Put the spoon into the top drawer. Hmm, the bottom one would be better.
    judge:
      goal:
        - {object: spoon, in: bottom_drawer}
      untouched: [cup, plate, apple, red_cube]
  - id: revise-d26
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the purple cube in the orange bowl, then the orange cube in the purple bowl. Actually, only do the first part.
    judge:
      goal:
        - {object: purple_cube, in: orange_bowl}
      untouched: [orange_cube, red_cube, blue_cube, green_cube, yellow_cube]
  # round 3 (h23dev), batch 3: "ugh, no, the pear" then restated, a rhetorical
  # question inside a correction, "actually, just the banana", an addition ("put
  # the cup in as well"), "I got the colour wrong: ...", "Scratch the second part",
  # a contrastive "not on the green one"
  - id: revise-d27
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the apple in the box... ugh, no, the pear. The pear goes in the box.
    judge:
      goal:
        - {object: pear, in: box}
      untouched: [apple]
  - id: revise-d28
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the yellow cube in the blue bowl. Wait, the blue bowl? No, the green one.
    judge:
      goal:
        - {object: yellow_cube, in: green_bowl}
  - id: revise-d29
    split: dev
    scene: scenes/desk.yaml
    instruction: Move the spoon and the banana to the red bowl; actually, just the banana.
    judge:
      goal:
        - {object: banana, in: red_bowl}
      untouched: [spoon]
  - id: revise-d30
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the apple in the drawer. Oh, put the cup in as well. And then close it.
    judge:
      goal:
        - {object: apple, in: drawer}
        - {object: cup, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [red_cube, banana]
  - id: revise-d31
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: 'Green cube into the green bowl. Ah, I got the colour wrong: the yellow bowl.'
    judge:
      goal:
        - {object: green_cube, in: yellow_bowl}
  - id: revise-d32
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the banana on the plate and the cup in the box. Scratch the second part.
    judge:
      goal:
        - {object: banana, in: plate}
      untouched: [cup]
  - id: revise-d33
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put the green block on the yellow tray, not on the green one.
    judge:
      goal:
        - {object: green_block, in: yellow_tray}
