# Order words: then, first, after, before, finally.
category: order
cases:
  - id: order-d1
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: First put the cup in the box, then the apple, then the banana.
    judge:
      goal:
        - {object: cup, in: box}
        - {object: apple, in: box}
        - {object: banana, in: box}
      order: [[cup, apple], [apple, banana]]
  - id: order-d2
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the blue cube in the blue bowl after the red cube is in the red bowl.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
      order: [[red_cube, blue_cube]]
  - id: order-d3
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the banana on the plate, then put the apple on the plate.
    judge:
      goal:
        - {object: banana, in: plate}
        - {object: apple, in: plate}
      order: [[banana, apple]]
  - id: order-d4
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the cup into the drawer before the apple, then close the drawer.
    judge:
      goal:
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: drawer, state: {open: false}}
      order: [[cup, apple]]
  - id: order-t1
    split: test
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the banana into the box first, after that the cup, and finally the apple.
    judge:
      goal:
        - {object: banana, in: box}
        - {object: cup, in: box}
        - {object: apple, in: box}
      order: [[banana, cup], [cup, apple]]
  - id: order-t2
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the yellow cube in the yellow bowl, then the green cube in the green bowl.
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
        - {object: green_cube, in: green_bowl}
      order: [[yellow_cube, green_cube]]
  - id: order-t3
    split: test
    scene: scenes/kitchen.yaml
    instruction: Before you put the pear in the bowl, put the apple in the bowl.
    judge:
      goal:
        - {object: apple, in: bowl}
        - {object: pear, in: bowl}
      order: [[apple, pear]]
  - id: order-t4
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: "Sort the cubes by colour: the red cube first and the orange cube last."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
      order: [[red_cube, blue_cube], [red_cube, green_cube], [red_cube, yellow_cube], [red_cube, purple_cube],
              [red_cube, orange_cube], [blue_cube, orange_cube], [green_cube, orange_cube],
              [yellow_cube, orange_cube], [purple_cube, orange_cube]]
  - id: order-t5
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the banana into the drawer, then the apple, then close the drawer.
    judge:
      goal:
        - {object: banana, in: drawer}
        - {object: apple, in: drawer}
        - {object: drawer, state: {open: false}}
      order: [[banana, apple]]
