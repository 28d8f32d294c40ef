# The fresh held-out split (issue 23, round 2): Other words for the kinds: cube/block, bowl/tray/dish.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: renamed
cases:
  - id: renamed-f1
    split: fresh
    scene: ../scenes/blocks.yaml
    instruction: "Put the red cube on the yellow dish."
    judge:
      goal:
        - {object: red_block, in: yellow_tray}
  - id: renamed-f2
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Place the green block on the blue tray."
    judge:
      goal:
        - {object: green_cube, in: blue_bowl}
  - id: renamed-f3
    split: fresh
    scene: ../scenes/blocks.yaml
    instruction: "Match each cube to the dish of its colour."
    judge:
      goal:
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
        - {object: green_block, in: green_tray}
        - {object: yellow_block, in: yellow_tray}
