# The fresh held-out split (issue 23, round 2): Only some of the things.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: subset
cases:
  - id: subset-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Only the blue cube needs to go in its bowl."
    judge:
      goal:
        - {object: blue_cube, in: blue_bowl}
  - id: subset-f2
    split: fresh
    scene: ../../../examples/scenes/task5.yaml
    instruction: "Just sort the red and yellow cubes."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: subset-f3
    split: fresh
    scene: ../scenes/kitchen.yaml
    instruction: "Put just the cup and the cube in the box."
    judge:
      goal:
        - {object: cup, in: box}
        - {object: red_cube, in: box}
