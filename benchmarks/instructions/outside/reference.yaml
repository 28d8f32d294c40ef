# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Referring expressions: nearest, the other, the rest, pronouns across sentences, who does what.
category: reference
cases:
  - id: reference-o1
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Take the cube that's closest to the green bowl and put it in there."
    judge:
      goal:
        - {object: green_cube, in: green_bowl}
  - id: reference-o2
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Put the apple in the bowl and the other red thing on the plate."
    judge:
      goal:
        - {object: apple, in: bowl}
        - {object: red_cube, in: plate}
  - id: reference-o3
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "I'd like arm_b, not arm_a, to put the cup into the bowl."
    judge:
      goal:
        - {object: cup, in: bowl}
      by: {cup: arm_b}
  - id: reference-o4
    split: outside
    scene: ../../../examples/scenes/human-robot.yaml
    instruction: "The worker takes the green cube and puts it in the yellow bowl. After that the robot puts the red one in the blue bowl."
    judge:
      goal:
        - {object: green_cube, in: yellow_bowl}
        - {object: red_cube, in: blue_bowl}
      order: [[green_cube, red_cube]]
      by: {green_cube: worker, red_cube: arm_a}
  - id: reference-o5
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Put the yellow cube in whichever bowl is closest to the red cube."
    judge:
      goal:
        - {object: yellow_cube, in: red_bowl}
  - id: reference-o6
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Green cube in the box, and the other cubes in the basket."
    judge:
      goal:
        - {object: green_cube, in: box}
        - {object: red_cube, in: basket}
        - {object: blue_cube, in: basket}
