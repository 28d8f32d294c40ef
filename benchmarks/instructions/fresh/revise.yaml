# The fresh held-out split (issue 23, round 2): Corrections and retractions.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: revise
cases:
  - id: revise-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Put the blue cube in the red bowl, or rather the yellow bowl."
    judge:
      goal:
        - {object: blue_cube, in: yellow_bowl}
  - id: revise-f2
    split: fresh
    scene: ../scenes/kitchen.yaml
    instruction: "Put the apple on the plate. Hmm, no, put the banana there instead."
    judge:
      goal:
        - {object: banana, in: plate}
      untouched: [apple]
  - id: revise-f3
    split: fresh
    scene: ../scenes/desk.yaml
    instruction: "Put the spoon in the basket, I mean the box."
    judge:
      goal:
        - {object: spoon, in: box}
  - id: revise-f4
    split: fresh
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Put the cup and the apple in the drawer - forget the apple."
    judge:
      goal:
        - {object: cup, in: drawer}
      untouched: [apple]
