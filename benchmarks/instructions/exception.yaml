# Everything but something: the excepted objects must stay where they are.
category: exception
cases:
  - id: except-d1
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Put everything except the banana into the box.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: cup, in: box}
      untouched: [banana]
  - id: except-d2
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put each cube into the bowl of the same colour, except the red one.
    judge:
      goal:
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      untouched: [red_cube]
  - id: except-d3
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put everything into the drawer but leave the cup where it is, then close the drawer.
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [cup]
  - id: except-d4
    split: dev
    scene: scenes/desk.yaml
    instruction: Put all the cubes into the box, but not the green one.
    judge:
      goal:
        - {object: red_cube, in: box}
        - {object: blue_cube, in: box}
      untouched: [green_cube]
  - id: except-t1
    split: test
    scene: ../../examples/scenes/task4.yaml
    instruction: Put everything in the box apart from the cup.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
      untouched: [cup]
  - id: except-t2
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Sort all the cubes by colour except the orange and the purple ones.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      untouched: [orange_cube, purple_cube]
  - id: except-t3
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Clear the table into the drawer, but do not touch the red cube, and close the drawer.
    judge:
      goal:
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [red_cube]
  - id: except-t4
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put every cube in its matching bowl except the blue cube.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
      untouched: [blue_cube]
  - id: except-t5
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put all the fruit in the box except the banana.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: pear, in: box}
      untouched: [banana]
  # round 3 (h23dev): more dev cases, other exception constructions — "all but",
  # "except for the one on arm_b's side", a fronted "apart from", "other than"
  # after the verb phrase, "not the banana though", a negated imperative first
  # ("Don't touch ...; everything else ..."), "leave ... alone and put the rest"
  - id: except-d5
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: All but the blue cube go in their matching bowls.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      untouched: [blue_cube]
  - id: except-d6
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the cubes into the box, except for the one on arm_b's side.
    judge:
      goal:
        - {object: red_cube, in: box}
        - {object: blue_cube, in: box}
      untouched: [green_cube]
  - id: except-d7
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Apart from the cup, everything goes in the box.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
      untouched: [cup]
  - id: except-d8
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Sort every cube into its bowl, other than the purple and orange ones.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      untouched: [purple_cube, orange_cube]
  - id: except-d9
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the fruit in the basket, not the banana though.
    judge:
      goal:
        - {object: apple, in: basket}
      untouched: [banana]
  - id: except-d10
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Don't touch the cup; everything else goes into the drawer, and close it afterwards.
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [cup]
  - id: except-d11
    split: dev
    scene: scenes/blocks.yaml
    instruction: Leave the red block alone and put the rest on the yellow tray.
    judge:
      goal:
        - {object: blue_block, in: yellow_tray}
        - {object: green_block, in: yellow_tray}
        - {object: yellow_block, in: yellow_tray}
      untouched: [red_block]
