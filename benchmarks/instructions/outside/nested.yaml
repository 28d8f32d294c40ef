# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# A thing into a container, and that container into another.
category: nested
cases:
  - id: nested-o1
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Put the red cube into the bowl and then put the bowl in the box."
    judge:
      goal:
        - {object: red_cube, in: bowl}
        - {object: bowl, in: box}
      order: [[red_cube, bowl]]
  - id: nested-o2
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Pop the green cube in the blue bowl, then stick the whole bowl in the box."
    judge:
      goal:
        - {object: green_cube, in: blue_bowl}
        - {object: blue_bowl, in: box}
      order: [[green_cube, blue_bowl]]
  - id: nested-o3
    split: outside
    scene: ../scenes/twodrawers.yaml
    instruction: "Set the cup on the plate, and after that slide the plate with the cup on it into the bottom drawer."
    judge:
      goal:
        - {object: cup, in: plate}
        - {object: plate, in: bottom_drawer}
      order: [[cup, plate]]
  - id: nested-o4
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Drop the blue cube in the red bowl, and then put the red bowl inside the green bowl."
    judge:
      goal:
        - {object: blue_cube, in: red_bowl}
        - {object: red_bowl, in: green_bowl}
      order: [[blue_cube, red_bowl]]
