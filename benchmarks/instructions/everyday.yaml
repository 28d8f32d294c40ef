# Everyday wording, written before any rule that reads it (issue 23): synonyms
# (block, brick, dish, mug, fruit, warm and cool colours, "little car"), verbs
# people use (stash, pop, box, drop, tidy away), typos, relative clauses and
# plural "things". Every judge was checked by hand against its scene file.
category: everyday
cases:
  - id: everyday-d1
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Drop each block into the dish of the same colour.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: everyday-d2
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Stash the fruit in the box.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
      untouched: [cup]
  - id: everyday-d3
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the warm-coloured cubes in their own bowls.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: orange_cube, in: orange_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      untouched: [blue_cube, green_cube, purple_cube]
  - id: everyday-d4
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Box the apple and the pear.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: pear, in: box}
      untouched: [cup, banana, red_cube]
  - id: everyday-d5
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put teh banana in the drawer and close it.
    judge:
      goal:
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [red_cube, cup, apple]
  - id: everyday-d6
    split: dev
    scene: scenes/desk.yaml
    instruction: The cube that is green goes in the box.
    judge:
      goal:
        - {object: green_cube, in: box}
      untouched: [red_cube, blue_cube]
  - id: everyday-t1
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Could you pop the yelow cube into the blue bowl?
    judge:
      goal:
        - {object: yellow_cube, in: blue_bowl}
      untouched: [red_cube, blue_cube, green_cube]
  - id: everyday-t2
    split: test
    scene: ../../examples/scenes/task4.yaml
    instruction: Tidy the fruit away into the box and leave the mug alone.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
      untouched: [cup]
  - id: everyday-t3
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: All the cool-coloured cubes go in their matching bowls.
    judge:
      goal:
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
      untouched: [red_cube, orange_cube, yellow_cube]
  - id: everyday-t4
    split: test
    scene: scenes/kitchen.yaml
    instruction: Stash the cup and the red cube in the drawer, then shut it.
    judge:
      goal:
        - {object: cup, in: drawer}
        - {object: red_cube, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [apple, pear, banana]
  - id: everyday-t5
    split: test
    scene: scenes/blocks.yaml
    instruction: Set every brick down on the tray that matches it.
    judge:
      goal:
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
        - {object: green_block, in: green_tray}
        - {object: yellow_block, in: yellow_tray}
  - id: everyday-t6
    split: test
    scene: scenes/desk.yaml
    instruction: Put the teddy bear and the little car in the basket.
    judge:
      goal:
        - {object: teddy, in: basket}
        - {object: toy_car, in: basket}
  - id: everyday-t7
    split: test
    scene: scenes/kitchen.yaml
    instruction: The fruit that is green goes on the plate.
    judge:
      goal:
        - {object: pear, in: plate}
      untouched: [apple, banana]
  - id: everyday-t8
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Pleese put the aple and the cup into the drawer.
    judge:
      goal:
        - {object: apple, in: drawer}
        - {object: cup, in: drawer}
      untouched: [red_cube, banana]
  - id: everyday-t9
    split: test
    scene: scenes/desk.yaml
    instruction: Put the things on the table that are red into the red bowl.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: apple, in: red_bowl}
        - {object: toy_car, in: red_bowl}
      untouched: [blue_cube, green_cube, banana, cup, spoon, teddy]
  - id: everyday-t10
    split: test
    scene: scenes/handoff2.yaml
    instruction: Set the fruit on the plate.
    judge:
      goal:
        - {object: apple, in: plate}
        - {object: banana, in: plate}
      untouched: [cup]
  - id: everyday-t11
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Sort the blocks by colour, all but the red and yellow ones.
    judge:
      goal:
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
      untouched: [red_cube, yellow_cube]
  - id: everyday-t12
    split: test
    scene: scenes/twodrawers.yaml
    instruction: Stash the spoon in the drawer that's already open.
    judge:
      goal:
        - {object: spoon, in: bottom_drawer}
      untouched: [top_drawer, cup, apple, red_cube]
  - id: everyday-t13
    split: test
    scene: scenes/kitchen.yaml
    instruction: Pop the cube in the bowl and the cup in the box.
    judge:
      goal:
        - {object: red_cube, in: bowl}
        - {object: cup, in: box}
      untouched: [apple, pear, banana]
  # Round 2 dev cases (issue 23), written before any rule that reads them: typos,
  # politeness, corrections, "the rest", relative clauses, landmarks, order words,
  # who does what, counts, things that are not there.
  - id: everyday-d7
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "could you pls put the yelow cube into the grean bowl, thx"
    judge:
      goal:
        - {object: yellow_cube, in: green_bowl}
      untouched: [red_cube, blue_cube, green_cube]
  - id: everyday-d8
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: "Tidy up: everything goes in the box."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: cup, in: box}
        - {object: banana, in: box}
  - id: everyday-d9
    split: dev
    scene: scenes/kitchen.yaml
    instruction: "Chuck the red block in the bowl."
    judge:
      goal:
        - {object: red_cube, in: bowl}
  - id: everyday-d10
    split: dev
    scene: scenes/desk.yaml
    instruction: "Put the stuffed bear and the toy car in the basket."
    judge:
      goal:
        - {object: teddy, in: basket}
        - {object: toy_car, in: basket}
  - id: everyday-d11
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: "Pop the apple in the drawer and shut it."
    judge:
      goal:
        - {object: apple, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [red_cube, cup, banana]
  - id: everyday-d12
    split: dev
    scene: scenes/kitchen.yaml
    instruction: "Could you put the mug on the plate?"
    judge:
      goal:
        - {object: cup, in: plate}
  - id: everyday-d13
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: "The spoon belongs in the top drawer."
    judge:
      goal:
        - {object: spoon, in: top_drawer}
  - id: everyday-d14
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: "Match each cube with its bowl, please."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: everyday-d15
    split: dev
    scene: scenes/desk.yaml
    instruction: "Put the fruit and the spoon in the basket."
    judge:
      goal:
        - {object: apple, in: basket}
        - {object: banana, in: basket}
        - {object: spoon, in: basket}
  - id: everyday-d16
    split: dev
    scene: scenes/handoff2.yaml
    instruction: "Stick the apple on the plate, would you?"
    judge:
      goal:
        - {object: apple, in: plate}
  # round 3 (h23dev): more dev cases in other registers — a request to "someone",
  # a need stated first, non-native word order ("cube of yellow colour"), arrow
  # shorthand, a complaint that names the right place, a long chatty conditional,
  # "would ya", a phrasal verb ("tuck ... away")
  - id: everyday-d17
    split: dev
    scene: scenes/desk.yaml
    instruction: Can someone get the banana into the basket? Cheers.
    judge:
      goal:
        - {object: banana, in: basket}
  - id: everyday-d18
    split: dev
    scene: scenes/kitchen.yaml
    instruction: I need the cup off the table, stick it in the drawer for me.
    judge:
      goal:
        - {object: cup, in: drawer}
      untouched: [apple, pear, banana, red_cube]
  - id: everyday-d19
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Please you put cube of yellow colour inside the bowl of green colour.
    judge:
      goal:
        - {object: yellow_cube, in: green_bowl}
      untouched: [red_cube, blue_cube, green_cube]
  - id: everyday-d20
    split: dev
    scene: scenes/blocks.yaml
    instruction: yellow blk -> blue tray
    judge:
      goal:
        - {object: yellow_block, in: blue_tray}
      untouched: [red_block, blue_block, green_block]
  - id: everyday-d21
    split: dev
    scene: scenes/desk.yaml
    instruction: The apple's in the wrong place, it belongs in the blue bowl.
    judge:
      goal:
        - {object: apple, in: blue_bowl}
  - id: everyday-d22
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Hi! So, I'm tidying up, and if you could grab the apple and drop it in the box that'd be great, thanks a lot.
    judge:
      goal:
        - {object: apple, in: box}
      untouched: [cup, banana]
  - id: everyday-d23
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Get the red cube into the box, would ya
    judge:
      goal:
        - {object: red_cube, in: box}
  - id: everyday-d24
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Tuck the spoon away in the bottom drawer.
    judge:
      goal:
        - {object: spoon, in: bottom_drawer}
  # round 3 (h23dev), batch 3: no articles ("put apple in drawer pls"), a hedge
  # ("if that's ok"), a reason after the request, "Box everything up", a verbless
  # list with "quick as you can", a formal register ("Kindly ... atop")
  - id: everyday-d25
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: put apple in drawer pls
    judge:
      goal:
        - {object: apple, in: drawer}
  - id: everyday-d26
    split: dev
    scene: scenes/kitchen.yaml
    instruction: The banana should go on the plate, if that's ok.
    judge:
      goal:
        - {object: banana, in: plate}
  - id: everyday-d27
    split: dev
    scene: scenes/desk.yaml
    instruction: Could you please move the toy car into the box? It's in the way.
    judge:
      goal:
        - {object: toy_car, in: box}
  - id: everyday-d28
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Box everything up.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: cup, in: box}
        - {object: banana, in: box}
  - id: everyday-d29
    split: dev
    scene: scenes/handoff2.yaml
    instruction: Banana on the plate, apple in the box, quick as you can.
    judge:
      goal:
        - {object: banana, in: plate}
        - {object: apple, in: box}
  - id: everyday-d30
    split: dev
    scene: scenes/blocks.yaml
    instruction: Kindly place the red block atop the blue tray.
    judge:
      goal:
        - {object: red_block, in: blue_tray}
