# The fresh held-out split (issue 23, round 2): Exceptions in other words: apart from, but, other than, bar.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: exception
cases:
  - id: exception-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Sort all the cubes apart from the blue one."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      untouched: [blue_cube]
  - id: exception-f2
    split: fresh
    scene: ../scenes/kitchen.yaml
    instruction: "Put every piece of fruit in the box but not the banana."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: pear, in: box}
      untouched: [banana]
  - id: exception-f3
    split: fresh
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Every cube but the orange and purple ones goes in its own bowl."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      untouched: [orange_cube, purple_cube]
  - id: exception-f4
    split: fresh
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Everything into the box bar the cup."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
      untouched: [cup]
