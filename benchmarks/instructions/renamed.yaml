# Other words for the kinds: blocks for cubes, trays or dishes for bowls, and back.
category: renamed
cases:
  - id: renamed-d1
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put each block on the tray of the same colour.
    judge:
      goal:
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
        - {object: green_block, in: green_tray}
        - {object: yellow_block, in: yellow_tray}
  - id: renamed-d2
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put each cube into the bowl of the same colour.
    judge:
      goal:
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
        - {object: green_block, in: green_tray}
        - {object: yellow_block, in: yellow_tray}
  - id: renamed-d3
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put each block into the tray of its colour.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: renamed-d4
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put the red block and the blue block onto their trays.
    judge:
      goal:
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
  - id: renamed-t1
    split: test
    scene: scenes/blocks.yaml
    instruction: Sort the cubes into the matching bowls.
    judge:
      goal:
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
        - {object: green_block, in: green_tray}
        - {object: yellow_block, in: yellow_tray}
  - id: renamed-t2
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the green block in the green container.
    judge:
      goal:
        - {object: green_cube, in: green_bowl}
  - id: renamed-t3
    split: test
    scene: scenes/blocks.yaml
    instruction: Put the yellow cube on the blue tray.
    judge:
      goal:
        - {object: yellow_block, in: blue_tray}
  - id: renamed-t4
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put every block into the dish of the same colour.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: renamed-t5
    split: test
    scene: scenes/blocks.yaml
    instruction: Put only the green block onto its tray.
    judge:
      goal:
        - {object: green_block, in: green_tray}
