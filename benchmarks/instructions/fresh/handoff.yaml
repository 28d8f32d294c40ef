# The fresh held-out split (issue 23, round 2): Out of one arm's reach: the arms must pass the object.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: handoff
cases:
  - id: handoff-f1
    split: fresh
    scene: ../../../examples/scenes/task5.yaml
    instruction: "Put the yellow cube in the yellow bowl."
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
  - id: handoff-f2
    split: fresh
    scene: ../scenes/handoff2.yaml
    instruction: "The cup should end up in the box."
    judge:
      goal:
        - {object: cup, in: box}
  - id: handoff-f3
    split: fresh
    scene: ../scenes/handoff2.yaml
    instruction: "Move the banana to the basket and the cup to the box."
    judge:
      goal:
        - {object: banana, in: basket}
        - {object: cup, in: box}
