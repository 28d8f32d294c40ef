# Three robots: parallel sorting (task 2's table) and a row of three arms.
category: three
cases:
  - id: three-d1
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the red, green and purple cubes into their bowls.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
  - id: three-d2
    split: dev
    scene: scenes/chain3.yaml
    instruction: Put the green cube into the box.
    judge:
      goal:
        - {object: green_cube, in: box}
  - id: three-d3
    split: dev
    scene: scenes/chain3.yaml
    instruction: Put the red cube into the bowl and the yellow cube into the basket.
    judge:
      goal:
        - {object: red_cube, in: bowl}
        - {object: yellow_cube, in: basket}
  - id: three-d4
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the orange cube into the red bowl.
    judge:
      goal:
        - {object: orange_cube, in: red_bowl}
  - id: three-t1
    split: test
    scene: scenes/chain3.yaml
    instruction: Put the blue cube in the box, the green cube in the bowl and the yellow cube in the box too.
    judge:
      goal:
        - {object: blue_cube, in: box}
        - {object: green_cube, in: bowl}
        - {object: yellow_cube, in: box}
  - id: three-t2
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Sort the yellow and the purple cubes by colour.
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
  - id: three-t3
    split: test
    scene: scenes/chain3.yaml
    instruction: Put the red cube and the blue cube into the basket.
    judge:
      goal:
        - {object: red_cube, in: basket}
        - {object: blue_cube, in: basket}
  - id: three-t4
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the blue cube in the green bowl and the green cube in the blue bowl.
    judge:
      goal:
        - {object: blue_cube, in: green_bowl}
        - {object: green_cube, in: blue_bowl}
  - id: three-t5
    split: test
    scene: scenes/chain3.yaml
    instruction: Put every cube into the box.
    judge:
      goal:
        - {object: red_cube, in: box}
        - {object: blue_cube, in: box}
        - {object: green_cube, in: box}
        - {object: yellow_cube, in: box}
  # Round 2 dev cases (issue 23), written before any rule that reads them: typos,
  # politeness, corrections, "the rest", relative clauses, landmarks, order words,
  # who does what, counts, things that are not there.
  - id: three-d5
    split: dev
    scene: scenes/chain3.yaml
    instruction: "Move the red cube over to the basket."
    judge:
      goal:
        - {object: red_cube, in: basket}
  - id: three-d6
    split: dev
    scene: scenes/chain3.yaml
    instruction: "Put the yellow cube in the bowl and the blue cube in the box."
    judge:
      goal:
        - {object: yellow_cube, in: bowl}
        - {object: blue_cube, in: box}
  - id: three-d7
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: "arm_c, sort the purple and orange cubes into their bowls."
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
      by: {purple_cube: arm_c, orange_cube: arm_c}
  - id: three-d8
    split: dev
    scene: scenes/chain3.yaml
    instruction: "All the cubes except the green one into the box."
    judge:
      goal:
        - {object: red_cube, in: box}
        - {object: blue_cube, in: box}
        - {object: yellow_cube, in: box}
      untouched: [green_cube]
  - id: three-d9
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: "Green cube to the orange bowl, orange cube to the green bowl."
    judge:
      goal:
        - {object: green_cube, in: orange_bowl}
        - {object: orange_cube, in: green_bowl}
  # round 3 (h23dev): an agent by vocative + "yourself", "let arm_c do it"
  - id: three-d10
    split: dev
    scene: scenes/chain3.yaml
    instruction: arm_b, put the green cube in the box yourself.
    judge:
      goal:
        - {object: green_cube, in: box}
      by: {green_cube: arm_b}
  - id: three-d11
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: The purple cube goes to the purple bowl; let arm_c do it.
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
      by: {purple_cube: arm_c}
