# Order in everyday words, written before any rule that reads it (issue 23):
# "start with", "... last", "once that's done", "afterwards", "before you ...",
# and "trade places" (two objects swap where they would go).
category: sequence
cases:
  - id: sequence-d1
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Pack the box, starting with the banana and finishing with the cup.
    judge:
      goal:
        - {object: banana, in: box}
        - {object: apple, in: box}
        - {object: cup, in: box}
      order: [[banana, apple], [banana, cup], [apple, cup]]
  - id: sequence-d2
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Sort the cubes by colour, red one last.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      order: [[blue_cube, red_cube], [green_cube, red_cube], [yellow_cube, red_cube]]
  - id: sequence-d3
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the cup in the drawer. Once that's done, put the apple in too, and close it afterwards.
    judge:
      goal:
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [red_cube, banana]
      order: [[cup, apple]]
  - id: sequence-t1
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Sort the cubes by colour, except that red and blue trade places.
    judge:
      goal:
        - {object: red_cube, in: blue_bowl}
        - {object: blue_cube, in: red_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: sequence-t2
    split: test
    scene: ../../examples/scenes/task4.yaml
    instruction: Before you put the apple in the box, put the cup in.
    judge:
      goal:
        - {object: cup, in: box}
        - {object: apple, in: box}
      untouched: [banana]
      order: [[cup, apple]]
  - id: sequence-t3
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: "Start with the orange cube, then do the rest: every cube into its own bowl."
    judge:
      goal:
        - {object: orange_cube, in: orange_bowl}
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
      order: [[orange_cube, red_cube], [orange_cube, blue_cube], [orange_cube, green_cube],
              [orange_cube, yellow_cube], [orange_cube, purple_cube]]
  - id: sequence-t4
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the apple in the bowl; afterwards, the pear goes in the box.
    judge:
      goal:
        - {object: apple, in: bowl}
        - {object: pear, in: box}
      untouched: [cup, banana, red_cube]
      order: [[apple, pear]]
  - id: sequence-t5
    split: test
    scene: scenes/desk.yaml
    instruction: Put the banana into the basket, and once it's in, add the spoon.
    judge:
      goal:
        - {object: banana, in: basket}
        - {object: spoon, in: basket}
      order: [[banana, spoon]]
  - id: sequence-t6
    split: test
    scene: scenes/blocks.yaml
    instruction: Put the green block on its tray last, after the other three are on theirs.
    judge:
      goal:
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
        - {object: yellow_block, in: yellow_tray}
        - {object: green_block, in: green_tray}
      order: [[red_block, green_block], [blue_block, green_block], [yellow_block, green_block]]
  - id: sequence-t7
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Open the drawer, put the red cube inside, and afterwards shut it.
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [cup, apple, banana]
  - id: sequence-t8
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the purple cube in its bowl first, then do the same with the blue one.
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
        - {object: blue_cube, in: blue_bowl}
      untouched: [red_cube, yellow_cube, green_cube, orange_cube]
      order: [[purple_cube, blue_cube]]
  - id: sequence-t9
    split: test
    scene: ../../examples/scenes/human-robot.yaml
    instruction: The yellow and green cubes trade bowls; the others go where their colour matches.
    judge:
      goal:
        - {object: yellow_cube, in: green_bowl}
        - {object: green_cube, in: yellow_bowl}
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
  # Round 2 dev cases (issue 23), written before any rule that reads them: typos,
  # politeness, corrections, "the rest", relative clauses, landmarks, order words,
  # who does what, counts, things that are not there.
  - id: sequence-d4
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "Put the green cube in its bowl, but do the blue one first."
    judge:
      goal:
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
      untouched: [red_cube, yellow_cube]
      order: [[blue_cube, green_cube]]
  - id: sequence-d5
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: "Before anything else put the apple in the box, then the cup and the banana."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: cup, in: box}
        - {object: banana, in: box}
      order: [[apple, cup], [apple, banana]]
  - id: sequence-d6
    split: dev
    scene: scenes/kitchen.yaml
    instruction: "Once the banana is on the plate, put the apple on it too."
    judge:
      goal:
        - {object: banana, in: plate}
        - {object: apple, in: plate}
      order: [[banana, apple]]
  - id: sequence-d7
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: "Open the drawer, put the cube in, and close it again."
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [cup, apple, banana]
  - id: sequence-d8
    split: dev
    scene: scenes/blocks.yaml
    instruction: "Last, the yellow block goes on the yellow tray; first the blue block on the blue tray."
    judge:
      goal:
        - {object: blue_block, in: blue_tray}
        - {object: yellow_block, in: yellow_tray}
      untouched: [red_block, green_block]
      order: [[blue_block, yellow_block]]
  - id: sequence-d9
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: "Sort the red and blue cubes, blue first."
    judge:
      goal:
        - {object: blue_cube, in: blue_bowl}
        - {object: red_cube, in: red_bowl}
      order: [[blue_cube, red_cube]]
  - id: sequence-d10
    split: dev
    scene: scenes/desk.yaml
    instruction: "After you've put the spoon in the cup, put the cup into the box."
    judge:
      goal:
        - {object: spoon, in: cup}
        - {object: cup, in: box}
      order: [[spoon, cup]]
  - id: sequence-d11
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: "Put the orange cube in the orange bowl and then, finally, the purple cube in the purple bowl."
    judge:
      goal:
        - {object: orange_cube, in: orange_bowl}
        - {object: purple_cube, in: purple_bowl}
      order: [[orange_cube, purple_cube]]
  # round 3 (h23dev): more dev cases, each a different construction — "last" said
  # first, "until", "only after", "before you close", ordinal lists, "after you
  # put ...", first/last around a free middle, sentence-by-sentence ellipsis,
  # "in the opposite order", "before either of them"
  - id: sequence-d12
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: The banana goes in the box last; before that, the cup and the apple.
    judge:
      goal:
        - {object: banana, in: box}
        - {object: cup, in: box}
        - {object: apple, in: box}
      order: [[cup, banana], [apple, banana]]
  - id: sequence-d13
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Start by putting the yellow cube in its bowl. When you're done with that, do the green cube.
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
        - {object: green_cube, in: green_bowl}
      untouched: [red_cube, blue_cube]
      order: [[yellow_cube, green_cube]]
  - id: sequence-d14
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Don't put the apple in the bowl until the pear is in there.
    judge:
      goal:
        - {object: pear, in: bowl}
        - {object: apple, in: bowl}
      untouched: [cup, banana, red_cube]
      order: [[pear, apple]]
  - id: sequence-d15
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the cup in the basket, but only after the apple is in it.
    judge:
      goal:
        - {object: apple, in: basket}
        - {object: cup, in: basket}
      order: [[apple, cup]]
  - id: sequence-d16
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Before you close the drawer, put the banana and the red cube in it.
    judge:
      goal:
        - {object: banana, in: drawer}
        - {object: red_cube, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [cup, apple]
  - id: sequence-d17
    split: dev
    scene: scenes/blocks.yaml
    instruction: 'Put each block on the tray of its colour in this order: green, yellow, blue, red.'
    judge:
      goal:
        - {object: green_block, in: green_tray}
        - {object: yellow_block, in: yellow_tray}
        - {object: blue_block, in: blue_tray}
        - {object: red_block, in: red_tray}
      order: [[green_block, yellow_block], [yellow_block, blue_block], [blue_block, red_block]]
  - id: sequence-d18
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: First the blue cube into the blue bowl, second the red cube into the red bowl, third the green cube into the green bowl.
    judge:
      goal:
        - {object: blue_cube, in: blue_bowl}
        - {object: red_cube, in: red_bowl}
        - {object: green_cube, in: green_bowl}
      untouched: [yellow_cube, purple_cube, orange_cube]
      order: [[blue_cube, red_cube], [red_cube, green_cube]]
  - id: sequence-d19
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the banana on the plate after you put the cup in the box.
    judge:
      goal:
        - {object: cup, in: box}
        - {object: banana, in: plate}
      untouched: [apple, pear, red_cube]
      order: [[cup, banana]]
  - id: sequence-d20
    split: dev
    scene: scenes/desk.yaml
    instruction: The spoon has to be in the cup before the cup goes in the box.
    judge:
      goal:
        - {object: spoon, in: cup}
        - {object: cup, in: box}
      order: [[spoon, cup]]
  - id: sequence-d21
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Every cube into its own bowl. Do the blue one first and the red one last; the other two whenever.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      order: [[blue_cube, green_cube], [blue_cube, yellow_cube], [blue_cube, red_cube],
              [green_cube, red_cube], [yellow_cube, red_cube]]
  - id: sequence-d22
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the apple on the plate. Next, the pear. Lastly the cup, also on the plate.
    judge:
      goal:
        - {object: apple, in: plate}
        - {object: pear, in: plate}
        - {object: cup, in: plate}
      untouched: [banana, red_cube]
      order: [[apple, pear], [pear, cup]]
  - id: sequence-d23
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the cup in the box and the pear in the box, but in the opposite order.
    judge:
      goal:
        - {object: cup, in: box}
        - {object: pear, in: box}
      untouched: [apple, banana, red_cube]
      order: [[pear, cup]]
  - id: sequence-d24
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Apple in the box, then banana in the box, but the cup has to go in before either of them.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
      order: [[cup, apple], [cup, banana], [apple, banana]]
  - id: sequence-d25
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Once the spoon is in the bottom drawer, the red cube can follow it.
    judge:
      goal:
        - {object: spoon, in: bottom_drawer}
        - {object: red_cube, in: bottom_drawer}
      untouched: [cup, plate, apple]
      order: [[spoon, red_cube]]
  # round 3 (h23dev), batch 3: "When that's finished, the banana ... at the very
  # end", "The moment ...", a perfect participle ("having first put"), "must not ...
  # before", "in that order" after a pair, two "after" clauses chained, "only then"
  - id: sequence-d26
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the apple in the box. When that's finished, the banana. The cup goes in at the very end.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
      order: [[apple, banana], [banana, cup]]
  - id: sequence-d27
    split: dev
    scene: scenes/kitchen.yaml
    instruction: The moment the cup is in the box, put the pear in the bowl.
    judge:
      goal:
        - {object: cup, in: box}
        - {object: pear, in: bowl}
      order: [[cup, pear]]
  - id: sequence-d28
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the teddy in the basket, having first put the toy car there.
    judge:
      goal:
        - {object: toy_car, in: basket}
        - {object: teddy, in: basket}
      order: [[toy_car, teddy]]
  - id: sequence-d29
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: The green cube must not go into its bowl before the yellow cube is in its own.
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
        - {object: green_cube, in: green_bowl}
      untouched: [red_cube, blue_cube]
      order: [[yellow_cube, green_cube]]
  - id: sequence-d30
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Do the purple cube, then the red one, into their bowls, in that order.
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
        - {object: red_cube, in: red_bowl}
      order: [[purple_cube, red_cube]]
  - id: sequence-d31
    split: dev
    scene: scenes/blocks.yaml
    instruction: Red block on the red tray after the green block is on the green tray, and the blue block on the blue tray after that.
    judge:
      goal:
        - {object: green_block, in: green_tray}
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
      untouched: [yellow_block]
      order: [[green_block, red_block], [red_block, blue_block]]
  - id: sequence-d32
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: First open the top drawer, and only then put the cup in it.
    judge:
      goal:
        - {object: cup, in: top_drawer}
        - {object: top_drawer, state: {open: true}}
  # Round 3, second part (h23dev2, after the new-user review 31, A5): an object without its
  # destination in a chain takes the destination said BEFORE it, not the next one.
  - id: sequence-d33
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the apple in the bowl, then the pear, then put the cup in the box.
    judge:
      goal:
        - {object: apple, in: bowl}
        - {object: pear, in: bowl}
        - {object: cup, in: box}
      order: [[apple, pear], [pear, cup]]
  - id: sequence-d34
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the red cube in the basket, then the blue cube, and then put the banana in the box.
    judge:
      goal:
        - {object: red_cube, in: basket}
        - {object: blue_cube, in: basket}
        - {object: banana, in: box}
      order: [[red_cube, blue_cube], [blue_cube, banana]]
  - id: sequence-d35
    split: dev
    scene: scenes/desk.yaml
    instruction: The red cube goes in the red bowl, then the blue cube, and after that the green one.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: red_bowl}
        - {object: green_cube, in: red_bowl}
      order: [[red_cube, blue_cube], [blue_cube, green_cube]]
  - id: sequence-d36
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the cup in the drawer first, then the apple, and close it.
    judge:
      goal:
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: drawer, state: {open: false}}
      order: [[cup, apple]]
  - id: sequence-d37
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the apple in the box, the pear next, and then the banana.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: pear, in: box}
        - {object: banana, in: box}
      order: [[apple, pear], [pear, banana]]
  - id: sequence-d38
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Pick up the cup and put it in the box, then do the same with the apple.
    judge:
      goal:
        - {object: cup, in: box}
        - {object: apple, in: box}
      order: [[cup, apple]]
  - id: sequence-d39
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put the red block on the blue tray and then the blue block, and afterwards put the green block on the yellow tray.
    judge:
      goal:
        - {object: red_block, in: blue_tray}
        - {object: blue_block, in: blue_tray}
        - {object: green_block, in: yellow_tray}
      order: [[red_block, blue_block], [blue_block, green_block]]
  - id: sequence-d40
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Put the apple in the bottom drawer, then the cup, then close the bottom drawer.
    judge:
      goal:
        - {object: apple, in: bottom_drawer}
        - {object: cup, in: bottom_drawer}
        - {object: bottom_drawer, state: {open: false}}
      order: [[apple, cup]]
  - id: sequence-d41
    split: dev
    scene: scenes/kitchen.yaml
    instruction: The banana goes on the plate, the red cube too, and then the cup in the box.
    judge:
      goal:
        - {object: banana, in: plate}
        - {object: red_cube, in: plate}
        - {object: cup, in: box}
      order: [[banana, cup], [red_cube, cup]]
  - id: sequence-d42
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the red cube in the blue bowl. Then the blue cube. Then the green cube in the yellow bowl.
    judge:
      goal:
        - {object: red_cube, in: blue_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: yellow_bowl}
      order: [[red_cube, blue_cube], [blue_cube, green_cube]]
  - id: sequence-d43
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the apple in the bowl and then do the same with the pear and the banana.
    judge:
      goal:
        - {object: apple, in: bowl}
        - {object: pear, in: bowl}
        - {object: banana, in: bowl}
      order: [[apple, pear], [apple, banana]]
