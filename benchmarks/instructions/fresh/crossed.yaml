# The fresh held-out split (issue 23, round 2): Two objects trade places (plain speech, a CLIPort-style lowercase template, VIMA-like short sentences).
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: crossed
cases:
  - id: crossed-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Swap the contents: red cube to the yellow bowl, yellow cube to the red bowl."
    judge:
      goal:
        - {object: red_cube, in: yellow_bowl}
        - {object: yellow_cube, in: red_bowl}
  - id: crossed-f2
    split: fresh
    scene: ../../../examples/scenes/task5.yaml
    instruction: "put the purple block in the green bowl and the green block in the purple bowl"
    judge:
      goal:
        - {object: purple_cube, in: green_bowl}
        - {object: green_cube, in: purple_bowl}
  - id: crossed-f3
    split: fresh
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Red cube into the orange bowl. Orange cube into the red bowl."
    judge:
      goal:
        - {object: red_cube, in: orange_bowl}
        - {object: orange_cube, in: red_bowl}
