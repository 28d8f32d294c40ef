# The fresh held-out split (issue 23, round 2): A thing into a container that then goes into another.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: nested
cases:
  - id: nested-f1
    split: fresh
    scene: ../scenes/desk.yaml
    instruction: "Drop the spoon into the cup and put the cup in the box."
    judge:
      goal:
        - {object: spoon, in: cup}
        - {object: cup, in: box}
      order: [[spoon, cup]]
  - id: nested-f2
    split: fresh
    scene: ../scenes/twodrawers.yaml
    instruction: "Nest the spoon in the cup, then stow the cup in the open drawer."
    judge:
      goal:
        - {object: spoon, in: cup}
        - {object: cup, in: bottom_drawer}
      order: [[spoon, cup]]
  - id: nested-f3
    split: fresh
    scene: ../scenes/handoff2.yaml
    instruction: "Put the apple on the plate, then put the plate in the basket."
    judge:
      goal:
        - {object: apple, in: plate}
        - {object: plate, in: basket}
      order: [[apple, plate]]
