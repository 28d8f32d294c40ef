# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Crossed assignments: a thing into a place of another colour.
category: crossed
cases:
  - id: crossed-o1
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "red cube -> yellow bowl; yellow cube -> red bowl"
    judge:
      goal:
        - {object: red_cube, in: yellow_bowl}
        - {object: yellow_cube, in: red_bowl}
  - id: crossed-o2
    split: outside
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Put the purple cube in the orange bowl and the orange one in the purple bowl."
    judge:
      goal:
        - {object: purple_cube, in: orange_bowl}
        - {object: orange_cube, in: purple_bowl}
  - id: crossed-o3
    split: outside
    scene: ../scenes/blocks.yaml
    instruction: "Swap them round: the green block belongs on the blue tray, and the blue block on the green tray."
    judge:
      goal:
        - {object: green_block, in: blue_tray}
        - {object: blue_block, in: green_tray}
  - id: crossed-o4
    split: outside
    scene: ../../../examples/scenes/task5.yaml
    instruction: "I want the blue cube in the green bowl and the green cube in the blue bowl, nothing else."
    judge:
      goal:
        - {object: blue_cube, in: green_bowl}
        - {object: green_cube, in: blue_bowl}
