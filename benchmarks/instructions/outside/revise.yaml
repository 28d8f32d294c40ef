# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Corrections and retractions, in the same sentence or the next.
category: revise
cases:
  - id: revise-o1
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Put the red cube in the blue bowl - no, sorry, in the green bowl."
    judge:
      goal:
        - {object: red_cube, in: green_bowl}
  - id: revise-o2
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Put the spoon in the box. Actually, make that the basket."
    judge:
      goal:
        - {object: spoon, in: basket}
      untouched: [box]
  - id: revise-o3
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Put the apple in the drawer. Hmm, on second thought, leave the apple and put the pear there instead."
    judge:
      goal:
        - {object: pear, in: drawer}
      untouched: [apple]
  - id: revise-o4
    split: outside
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Pack the cup and the banana into the box... scratch the cup, just the banana."
    judge:
      goal:
        - {object: banana, in: box}
      untouched: [cup]
  - id: revise-o5
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Blue cube to the yellow bowl, green cube to the red bowl. Wait, I mixed them up: the green cube goes into the yellow bowl and the blue cube into the red one."
    judge:
      goal:
        - {object: green_cube, in: yellow_bowl}
        - {object: blue_cube, in: red_bowl}
  - id: revise-o6
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Put the apple and the banana in the red bowl. Oh, and not the banana after all."
    judge:
      goal:
        - {object: apple, in: red_bowl}
      untouched: [banana]
