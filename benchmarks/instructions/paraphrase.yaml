# The paper's tasks said in other words.
category: paraphrase
cases:
  - id: para-d1
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Sort the cubes into the bowls by colour.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: para-d2
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put all the items on the table in the drawer and shut it afterwards.
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: para-d3
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Every cube goes in its matching bowl.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: para-d4
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: "Pack the box: apple first, then the banana, and the cup last."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
      order: [[apple, banana], [banana, cup]]
  - id: para-t1
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Match each cube with the bowl of its colour.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: para-t2
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Drop every cube into the bowl whose colour it shares.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: para-t3
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: "Tidy up: everything on the table goes into the drawer; close the drawer when done."
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: para-t4
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Place each of the cubes in the same-coloured bowl.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: para-t5
    split: test
    scene: ../../examples/scenes/task4.yaml
    instruction: Into the box go the apple, the banana and the cup, one after the other in that order.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
      order: [[apple, banana], [banana, cup]]
  # round 3 (h23dev): more dev cases — a question form with "whose colour it
  # shares", "fill the box with everything", "give every cube a home", "get ...
  # off the table and into"
  - id: para-d5
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Could you tidy the cubes away, each into the bowl whose colour it shares?
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: para-d6
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Fill the box with everything on the table.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: cup, in: box}
        - {object: banana, in: box}
  - id: para-d7
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Give every cube a home in the bowl of the same colour.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: para-d8
    split: dev
    scene: scenes/desk.yaml
    instruction: Get the cubes off the table and into the basket.
    judge:
      goal:
        - {object: red_cube, in: basket}
        - {object: blue_cube, in: basket}
        - {object: green_cube, in: basket}
