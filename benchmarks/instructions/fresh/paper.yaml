# The fresh held-out split (issue 23, round 2): The paper's tasks in new words.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: paper
cases:
  - id: paper-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Sort the four cubes into the bowls that share their colour, passing cubes between the arms where needed."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: paper-f2
    split: fresh
    scene: ../scenes/kitchen.yaml
    instruction: "Load the box with the apple, the banana and the cup, in exactly that order."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
      order: [[apple, banana], [banana, cup]]
  - id: paper-f3
    split: fresh
    scene: ../../../examples/scenes/human-robot.yaml
    instruction: "The robot and the person together sort the cubes by colour."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
