# The fresh held-out split (issue 23, round 2): Whole-task paraphrases.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: paraphrase
cases:
  - id: paraphrase-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Every block into the bowl that matches it."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: paraphrase-f2
    split: fresh
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Clear the table into the drawer and close it."
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: paraphrase-f3
    split: fresh
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Load up the box with everything on the table."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: cup, in: box}
        - {object: banana, in: box}
