# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Three robots: all of them, a named one, a chain along the table.
category: three
cases:
  - id: three-o1
    split: outside
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Sort all six cubes by colour."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: three-o2
    split: outside
    scene: ../scenes/chain3.yaml
    instruction: "Put the yellow cube in the box."
    judge:
      goal:
        - {object: yellow_cube, in: box}
  - id: three-o3
    split: outside
    scene: ../scenes/chain3.yaml
    instruction: "The green cube should end up in the bowl."
    judge:
      goal:
        - {object: green_cube, in: bowl}
  - id: three-o4
    split: outside
    scene: ../../../examples/scenes/task2.yaml
    instruction: "arm_c, please move the orange cube into the orange bowl and the purple cube into the purple bowl."
    judge:
      goal:
        - {object: orange_cube, in: orange_bowl}
        - {object: purple_cube, in: purple_bowl}
      by: {orange_cube: arm_c, purple_cube: arm_c}
