# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Sequences told as a story: start with, when it's in, once that's done, finishing with.
category: sequence
cases:
  - id: sequence-o1
    split: outside
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Start with the cup. When it's in the box, do the apple."
    judge:
      goal:
        - {object: cup, in: box}
        - {object: apple, in: box}
      order: [[cup, apple]]
      untouched: [banana]
  - id: sequence-o2
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Once the green cube is in the basket, put the red cube in there too."
    judge:
      goal:
        - {object: green_cube, in: basket}
        - {object: red_cube, in: basket}
      order: [[green_cube, red_cube]]
  - id: sequence-o3
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Put the banana in the box after you've put the apple on the plate."
    judge:
      goal:
        - {object: apple, in: plate}
        - {object: banana, in: box}
      order: [[apple, banana]]
  - id: sequence-o4
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Sort the cubes into the matching bowls, finishing with the red one."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      order: [[blue_cube, red_cube], [green_cube, red_cube], [yellow_cube, red_cube]]
  - id: sequence-o5
    split: outside
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Get the banana into the drawer, and once that's done, the apple."
    judge:
      goal:
        - {object: banana, in: drawer}
        - {object: apple, in: drawer}
      order: [[banana, apple]]
