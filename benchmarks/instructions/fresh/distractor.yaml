# The fresh held-out split (issue 23, round 2): A cluttered desk: a few things named, the rest stay (SayCan-style requests, plain speech).
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: distractor
cases:
  - id: distractor-f1
    split: fresh
    scene: ../scenes/desk.yaml
    instruction: "Pick up the spoon and drop it in the basket."
    judge:
      goal:
        - {object: spoon, in: basket}
  - id: distractor-f2
    split: fresh
    scene: ../scenes/desk.yaml
    instruction: "Put the toy car in the blue bowl."
    judge:
      goal:
        - {object: toy_car, in: blue_bowl}
  - id: distractor-f3
    split: fresh
    scene: ../scenes/desk.yaml
    instruction: "Can you move the cup into the basket?"
    judge:
      goal:
        - {object: cup, in: basket}
