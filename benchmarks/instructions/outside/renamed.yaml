# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Blocks and trays instead of cubes and bowls (and a brick).
category: renamed
cases:
  - id: renamed-o1
    split: outside
    scene: ../scenes/blocks.yaml
    instruction: "Each block should sit on the tray that matches its colour."
    judge:
      goal:
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
        - {object: green_block, in: green_tray}
        - {object: yellow_block, in: yellow_tray}
  - id: renamed-o2
    split: outside
    scene: ../scenes/blocks.yaml
    instruction: "Place the yellow block onto the red tray."
    judge:
      goal:
        - {object: yellow_block, in: red_tray}
  - id: renamed-o3
    split: outside
    scene: ../scenes/blocks.yaml
    instruction: "Both the red and the blue blocks go onto the green tray."
    judge:
      goal:
        - {object: red_block, in: green_tray}
        - {object: blue_block, in: green_tray}
  - id: renamed-o4
    split: outside
    scene: ../scenes/blocks.yaml
    instruction: "Pick up the green brick and set it down on the yellow tray."
    judge:
      goal:
        - {object: green_block, in: yellow_tray}
