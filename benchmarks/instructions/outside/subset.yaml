# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Only some of the things: named, by a property, by a count.
category: subset
cases:
  - id: subset-o1
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Only do the red and the green cubes, into their matching bowls."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: green_cube, in: green_bowl}
      untouched: [blue_cube, yellow_cube]
  - id: subset-o2
    split: outside
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Put just the fruit in the drawer."
    judge:
      goal:
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
      untouched: [red_cube, cup]
  - id: subset-o3
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Just the 2 toys into the basket please, nothing else."
    judge:
      goal:
        - {object: teddy, in: basket}
        - {object: toy_car, in: basket}
  - id: subset-o4
    split: outside
    scene: ../../../examples/scenes/task5.yaml
    instruction: "For now only the blue, green, purple and orange cubes, each into its own bowl. Red and yellow can wait."
    judge:
      goal:
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
      untouched: [red_cube, yellow_cube]
  - id: subset-o5
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Could you put the fruit that isn't red on the plate?"
    judge:
      goal:
        - {object: banana, in: plate}
        - {object: pear, in: plate}
      untouched: [apple]
