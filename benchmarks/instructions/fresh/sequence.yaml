# The fresh held-out split (issue 23, round 2): Order words in odd places: start with, after that, when, last.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: sequence
cases:
  - id: sequence-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Start with the green cube, then sort the others into their bowls too."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      order: [[green_cube, red_cube], [green_cube, blue_cube], [green_cube, yellow_cube]]
  - id: sequence-f2
    split: fresh
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Banana into the box, cup after that."
    judge:
      goal:
        - {object: banana, in: box}
        - {object: cup, in: box}
      order: [[banana, cup]]
  - id: sequence-f3
    split: fresh
    scene: ../scenes/kitchen.yaml
    instruction: "When the pear is in the bowl, put the red cube in the bowl as well."
    judge:
      goal:
        - {object: pear, in: bowl}
        - {object: red_cube, in: bowl}
      order: [[pear, red_cube]]
  - id: sequence-f4
    split: fresh
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Sort the cubes, doing purple first and orange last."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
      order: [[purple_cube, red_cube], [purple_cube, blue_cube], [purple_cube, green_cube], [purple_cube, yellow_cube], [purple_cube, orange_cube], [red_cube, orange_cube], [blue_cube, orange_cube], [green_cube, orange_cube], [yellow_cube, orange_cube]]
