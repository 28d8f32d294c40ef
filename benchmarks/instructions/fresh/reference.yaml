# The fresh held-out split (issue 23, round 2): References: next to, the rest, each other's, who does what, counts.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: reference
cases:
  - id: reference-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Put the cube next to the red bowl into the blue bowl."
    judge:
      goal:
        - {object: red_cube, in: blue_bowl}
  - id: reference-f2
    split: fresh
    scene: ../scenes/blocks.yaml
    instruction: "Put the blue block on the red tray and the rest on the green tray."
    judge:
      goal:
        - {object: blue_block, in: red_tray}
        - {object: red_block, in: green_tray}
        - {object: green_block, in: green_tray}
        - {object: yellow_block, in: green_tray}
  - id: reference-f3
    split: fresh
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Purple and orange cubes: into each other's bowls, please."
    judge:
      goal:
        - {object: purple_cube, in: orange_bowl}
        - {object: orange_cube, in: purple_bowl}
  - id: reference-f4
    split: fresh
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Put the apple in the box and leave everything else alone."
    judge:
      goal:
        - {object: apple, in: box}
      untouched: [cup, banana]
  - id: reference-f5
    split: fresh
    scene: ../../../examples/scenes/human-robot.yaml
    instruction: "You do the red cube and let the worker do the green one, both into their matching bowls."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: green_cube, in: green_bowl}
      by: {red_cube: arm_a, green_cube: worker}
  - id: reference-f6
    split: fresh
    scene: ../scenes/desk.yaml
    instruction: "The three cubes go in the box, and the two fruits in the basket."
    judge:
      goal:
        - {object: red_cube, in: box}
        - {object: blue_cube, in: box}
        - {object: green_cube, in: box}
        - {object: apple, in: basket}
        - {object: banana, in: basket}
