# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# A few things named among many that must stay where they are.
category: distractor
cases:
  - id: distractor-o1
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Put the banana in the red bowl."
    judge:
      goal:
        - {object: banana, in: red_bowl}
  - id: distractor-o2
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Could you set the cup down on the plate?"
    judge:
      goal:
        - {object: cup, in: plate}
  - id: distractor-o3
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "The toy car goes in the box. Leave the rest alone."
    judge:
      goal:
        - {object: toy_car, in: box}
  - id: distractor-o4
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "pear -> bowl"
    judge:
      goal:
        - {object: pear, in: bowl}
