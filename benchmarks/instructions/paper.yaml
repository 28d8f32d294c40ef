# The paper's five tasks. test: the five scenes with the instructions of plans/taskN.yaml,
# verbatim; dev: those instructions on other scenes.
category: paper
cases:
  - id: paper-d1
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: Put each cube into the bowl of the same colour.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: paper-d2
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the apple, then the banana, then the cup into the box, in that order.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
      order: [[apple, banana], [banana, cup]]
  - id: paper-d3
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put each cube into the bowl of the same colour; hand a cube over when its bowl is out of reach.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: paper-t1
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Put each cube into the bowl of the same colour.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: paper-t2
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Put each cube into the bowl of the same colour.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: paper-t3
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: "Clear the table: put everything into the drawer, then close it."
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: paper-t4
    split: test
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the apple, then the banana, then the cup into the box, in that order.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
      order: [[apple, banana], [banana, cup]]
  - id: paper-t5
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put each cube into the bowl of the same colour; hand a cube over when its bowl is out of reach.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  # round 3 (h23dev): more dev cases on the paper's scenes in other words — a
  # hand-over said as "pass them across", "clear the table into", the person and
  # the robot sharing, a count, who does what ("with arm_c handling ...")
  - id: paper-d4
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Get every cube into the bowl that matches it; pass them across when the other arm has to finish.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: paper-d5
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Everything lying on the table goes away in the drawer, and then that drawer gets closed.
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: paper-d6
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: 'The person and the robot share the sorting: each cube to its own colour of bowl.'
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: paper-d7
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Put all three things in the box.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: cup, in: box}
        - {object: banana, in: box}
  - id: paper-d8
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Every cube to its bowl, with arm_c handling the purple and orange ones.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
      by: {purple_cube: arm_c, orange_cube: arm_c}
