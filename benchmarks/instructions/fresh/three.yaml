# The fresh held-out split (issue 23, round 2): Three arms in a row: passes along the line.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: three
cases:
  - id: three-f1
    split: fresh
    scene: ../scenes/chain3.yaml
    instruction: "Take the blue cube across to the basket."
    judge:
      goal:
        - {object: blue_cube, in: basket}
  - id: three-f2
    split: fresh
    scene: ../scenes/chain3.yaml
    instruction: "Put the yellow cube in the bowl."
    judge:
      goal:
        - {object: yellow_cube, in: bowl}
  - id: three-f3
    split: fresh
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Put the orange cube in the green bowl and the red cube in the purple bowl."
    judge:
      goal:
        - {object: orange_cube, in: green_bowl}
        - {object: red_cube, in: purple_bowl}
  - id: three-f4
    split: fresh
    scene: ../scenes/chain3.yaml
    instruction: "Put the red and blue cubes in the box."
    judge:
      goal:
        - {object: red_cube, in: box}
        - {object: blue_cube, in: box}
