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
  # Round 3, second part (h23dev2, the new-user review's B5): ids outside ASCII, kept whole,
  # and the same words typed without their accents.
  - id: renamed-d5
    split: dev
    scene: scenes/umlaut.yaml
    instruction: Put the würfel in the schüssel.
    judge:
      goal:
        - {object: würfel, in: schüssel}
  - id: renamed-d6
    split: dev
    scene: scenes/umlaut.yaml
    instruction: Put the tasse in the kästchen and the würfel in the schüssel.
    judge:
      goal:
        - {object: tasse, in: kästchen}
        - {object: würfel, in: schüssel}
  - id: renamed-d7
    split: dev
    scene: scenes/umlaut.yaml
    instruction: Put the théière in the kästchen.
    judge:
      goal:
        - {object: théière, in: kästchen}
  - id: renamed-d8
    split: dev
    scene: scenes/umlaut.yaml
    instruction: put the wurfel in the schussel please
    judge:
      goal:
        - {object: würfel, in: schüssel}
  - id: renamed-d9
    split: dev
    scene: scenes/umlaut.yaml
    instruction: Put the red cube in the bowl.
    judge:
      goal:
        - {object: würfel, in: schüssel}
  - id: renamed-d10
    split: dev
    scene: scenes/umlaut.yaml
    instruction: The teapot goes into the kästchen, the cup as well.
    judge:
      goal:
        - {object: théière, in: kästchen}
        - {object: tasse, in: kästchen}
