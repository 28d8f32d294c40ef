# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Requests whose layout needs a hand-over; the instruction does not say so (or says it loosely).
category: handoff
cases:
  - id: handoff-o1
    split: outside
    scene: ../../../examples/scenes/task5.yaml
    instruction: "Red cube into the red bowl, please."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
  - id: handoff-o2
    split: outside
    scene: ../scenes/handoff2.yaml
    instruction: "Can the apple go in the basket?"
    judge:
      goal:
        - {object: apple, in: basket}
  - id: handoff-o3
    split: outside
    scene: ../scenes/chain3.yaml
    instruction: "Move the red cube all the way over to the basket at the other end."
    judge:
      goal:
        - {object: red_cube, in: basket}
  - id: handoff-o4
    split: outside
    scene: ../scenes/handoff2.yaml
    instruction: "The blue cup belongs in the box; pass it over between the arms if you have to."
    judge:
      goal:
        - {object: cup, in: box}
