# A cluttered table: a few things are named, the rest must stay put.
category: distractor
cases:
  - id: distract-d1
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the red cube into the red bowl.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
  - id: distract-d2
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the banana and the apple into the box.
    judge:
      goal:
        - {object: banana, in: box}
        - {object: apple, in: box}
  - id: distract-d3
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the teddy bear in the basket.
    judge:
      goal:
        - {object: teddy, in: basket}
  - id: distract-d4
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the blue cube in the blue bowl and the spoon in the box.
    judge:
      goal:
        - {object: blue_cube, in: blue_bowl}
        - {object: spoon, in: box}
  - id: distract-t1
    split: test
    scene: scenes/desk.yaml
    instruction: Put the cup into the basket.
    judge:
      goal:
        - {object: cup, in: basket}
  - id: distract-t2
    split: test
    scene: scenes/desk.yaml
    instruction: Put the green cube in the box and the toy car in the basket.
    judge:
      goal:
        - {object: green_cube, in: box}
        - {object: toy_car, in: basket}
  - id: distract-t3
    split: test
    scene: scenes/desk.yaml
    instruction: Put the apple in the red bowl and the banana in the blue bowl.
    judge:
      goal:
        - {object: apple, in: red_bowl}
        - {object: banana, in: blue_bowl}
  - id: distract-t4
    split: test
    scene: scenes/desk.yaml
    instruction: Put the spoon and the teddy bear into the box.
    judge:
      goal:
        - {object: spoon, in: box}
        - {object: teddy, in: box}
  - id: distract-t5
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the red cube into the box.
    judge:
      goal:
        - {object: red_cube, in: box}
