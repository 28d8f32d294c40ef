# The fresh held-out split (issue 23, round 2): Order words: before, then, after, only after.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: order
cases:
  - id: order-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Do the yellow cube before the green one: both into their own bowls."
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
        - {object: green_cube, in: green_bowl}
      order: [[yellow_cube, green_cube]]
  - id: order-f2
    split: fresh
    scene: ../scenes/kitchen.yaml
    instruction: "First the pear, then the apple, into the box."
    judge:
      goal:
        - {object: pear, in: box}
        - {object: apple, in: box}
      order: [[pear, apple]]
  - id: order-f3
    split: fresh
    scene: ../scenes/blocks.yaml
    instruction: "Put the red block on the red tray. Then put the blue block on the blue tray. Then the green block on the green tray."
    judge:
      goal:
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
        - {object: green_block, in: green_tray}
      order: [[red_block, blue_block], [blue_block, green_block]]
  - id: order-f4
    split: fresh
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Put the apple in the drawer, and only after that the banana; close the drawer at the end."
    judge:
      goal:
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
      order: [[apple, banana]]
