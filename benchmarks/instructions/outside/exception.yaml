# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Exceptions of every kind: apart from, but not, with the exception of, leaving out, don't touch, other than.
category: exception
cases:
  - id: exception-o1
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Everything into its own-colour bowl apart from the yellow cube, that one stays put."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
      untouched: [yellow_cube]
  - id: exception-o2
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Put all the fruit but the pear in the box."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
      untouched: [pear]
  - id: exception-o3
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Could you put every cube into the box, with the exception of the blue one?"
    judge:
      goal:
        - {object: red_cube, in: box}
        - {object: green_cube, in: box}
      untouched: [blue_cube]
  - id: exception-o4
    split: outside
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Sort the cubes by colour, leaving out purple and orange."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      untouched: [purple_cube, orange_cube]
  - id: exception-o5
    split: outside
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Put everything in the box, just don't touch the cup."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
      untouched: [cup]
  - id: exception-o6
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Every toy and every cube into the basket, other than the red cube."
    judge:
      goal:
        - {object: teddy, in: basket}
        - {object: toy_car, in: basket}
        - {object: blue_cube, in: basket}
        - {object: green_cube, in: basket}
      untouched: [red_cube]
