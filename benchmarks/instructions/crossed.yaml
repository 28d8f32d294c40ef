# Assignments that matching colours (or kinds) gets wrong.
category: crossed
cases:
  - id: cross-d1
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the red cube in the blue bowl and the blue cube in the red bowl.
    judge:
      goal:
        - {object: red_cube, in: blue_bowl}
        - {object: blue_cube, in: red_bowl}
  - id: cross-d2
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the green cube into the yellow bowl and the yellow cube into the green bowl.
    judge:
      goal:
        - {object: green_cube, in: yellow_bowl}
        - {object: yellow_cube, in: green_bowl}
  - id: cross-d3
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the purple cube in the orange bowl and the orange cube in the purple bowl.
    judge:
      goal:
        - {object: purple_cube, in: orange_bowl}
        - {object: orange_cube, in: purple_bowl}
  - id: cross-d4
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put the red block on the green tray and the green block on the red tray.
    judge:
      goal:
        - {object: red_block, in: green_tray}
        - {object: green_block, in: red_tray}
  - id: cross-t1
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: "Swap the colours: the red cube goes into the green bowl and the green cube into the red bowl."
    judge:
      goal:
        - {object: red_cube, in: green_bowl}
        - {object: green_cube, in: red_bowl}
  - id: cross-t2
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the blue cube in the purple bowl and the purple cube in the blue bowl.
    judge:
      goal:
        - {object: blue_cube, in: purple_bowl}
        - {object: purple_cube, in: blue_bowl}
  - id: cross-t3
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the yellow cube into the red bowl, and the red cube into the yellow bowl.
    judge:
      goal:
        - {object: yellow_cube, in: red_bowl}
        - {object: red_cube, in: yellow_bowl}
  - id: cross-t4
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: The blue cube belongs in the yellow bowl and the yellow cube in the blue bowl.
    judge:
      goal:
        - {object: blue_cube, in: yellow_bowl}
        - {object: yellow_cube, in: blue_bowl}
  - id: cross-t5
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the apple on the plate and the banana in the bowl.
    judge:
      goal:
        - {object: apple, in: plate}
        - {object: banana, in: bowl}
  # round 3 (h23dev): more dev cases — "and vice versa", a terse list with "to",
  # relative clauses for the colours ("the tray that's yellow"), "each ... into
  # the other one's bowl"
  - id: cross-d5
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: The yellow cube belongs in the green bowl and vice versa.
    judge:
      goal:
        - {object: yellow_cube, in: green_bowl}
        - {object: green_cube, in: yellow_bowl}
  - id: cross-d6
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Red cube to the yellow bowl, yellow cube to the red bowl.
    judge:
      goal:
        - {object: red_cube, in: yellow_bowl}
        - {object: yellow_cube, in: red_bowl}
  - id: cross-d7
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put the blue block on the tray that's yellow, and the yellow block on the tray that's blue.
    judge:
      goal:
        - {object: blue_block, in: yellow_tray}
        - {object: yellow_block, in: blue_tray}
  - id: cross-d8
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Put each of the purple and orange cubes into the other one's bowl.
    judge:
      goal:
        - {object: purple_cube, in: orange_bowl}
        - {object: orange_cube, in: purple_bowl}
  # Round 3, second part (h23dev2): "respectively" pairs two lists in order.
  - id: cross-d9
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the red and blue cubes in the blue and red bowls respectively.
    judge:
      goal:
        - {object: red_cube, in: blue_bowl}
        - {object: blue_cube, in: red_bowl}
  - id: cross-d10
    split: dev
    scene: scenes/blocks.yaml
    instruction: The green and yellow blocks go on the yellow and green trays, respectively.
    judge:
      goal:
        - {object: green_block, in: yellow_tray}
        - {object: yellow_block, in: green_tray}
  - id: cross-d11
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the apple, the pear and the cup in the bowl, the box and the drawer respectively.
    judge:
      goal:
        - {object: apple, in: bowl}
        - {object: pear, in: box}
        - {object: cup, in: drawer}
