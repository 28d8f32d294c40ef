# Some of the things, not all of them.
category: subset
cases:
  - id: subset-d1
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put only the green cube into the green bowl.
    judge:
      goal:
        - {object: green_cube, in: green_bowl}
  - id: subset-d2
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Sort just the red and the blue cubes into their bowls.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
  - id: subset-d3
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the fruit into the basket.
    judge:
      goal:
        - {object: apple, in: basket}
        - {object: banana, in: basket}
  - id: subset-d4
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: "Only the cubes on arm_b's side need sorting: green, orange and yellow into their bowls."
    judge:
      goal:
        - {object: green_cube, in: green_bowl}
        - {object: orange_cube, in: orange_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: subset-t1
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the yellow cube in its bowl and nothing else.
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
  - id: subset-t2
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Sort only the purple and orange cubes.
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: subset-t3
    split: test
    scene: scenes/desk.yaml
    instruction: Put the toys in the box.
    judge:
      goal:
        - {object: teddy, in: box}
        - {object: toy_car, in: box}
  - id: subset-t4
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put just the pear into the bowl.
    judge:
      goal:
        - {object: pear, in: bowl}
  - id: subset-t5
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Put only the apple and the banana into the drawer.
    judge:
      goal:
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
  # round 3 (h23dev): "Just sort the two cubes arm_c can reach", "Only ...;
  # nothing else moves"
  - id: subset-d5
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Just sort the two cubes arm_c can reach.
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
      untouched: [red_cube, blue_cube, green_cube, yellow_cube]
  - id: subset-d6
    split: dev
    scene: scenes/desk.yaml
    instruction: Only the blue cube goes in the basket; nothing else moves.
    judge:
      goal:
        - {object: blue_cube, in: basket}
