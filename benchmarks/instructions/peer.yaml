# Instructions in the styles of other groups' tabletop benchmarks, written before
# any rule that reads them (issue 23): CLIPort and GenSim task templates
# ("put the red blocks in a yellow bowl", "pack the ... in the box", color-ordered
# insertion), SayCan requests ("I'm done with ..., can you ..."), Code-as-Policies
# tabletop prompts ("put the blocks in their matching bowls"), VIMA ("Put the red
# block into the green tray", "same texture as") and Ravens packing. Written
# fresh over this project's scenes, not copied from those benchmarks.
category: peer
cases:
  - id: peer-d1
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: put the yellow blocks in a blue bowl
    judge:
      goal:
        - {object: yellow_cube, in: blue_bowl}
      untouched: [red_cube, blue_cube, green_cube]
  - id: peer-d2
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: put all the blocks in the bowls with matching colors.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: peer-d3
    split: dev
    scene: scenes/desk.yaml
    instruction: pack the toy car in the box
    judge:
      goal:
        - {object: toy_car, in: box}
  - id: peer-d4
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put the red block into the green tray.
    judge:
      goal:
        - {object: red_block, in: green_tray}
      untouched: [blue_block, green_block, yellow_block]
  - id: peer-d5
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: I'm done with the cup, can you put it in the drawer?
    judge:
      goal:
        - {object: cup, in: drawer}
      untouched: [red_cube, apple, banana]
  - id: peer-t1
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: put the red blocks in a yellow bowl
    judge:
      goal:
        - {object: red_cube, in: yellow_bowl}
      untouched: [blue_cube, green_cube, yellow_cube]
  - id: peer-t2
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: put the blocks in their matching bowls
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: peer-t3
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: place the purple block in the bowl that has the same color as the orange block
    judge:
      goal:
        - {object: purple_cube, in: orange_bowl}
      untouched: [orange_cube, red_cube, blue_cube, green_cube, yellow_cube]
  - id: peer-t4
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: place the blocks into the bowls of the same color in the order red, blue, green, yellow
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      order: [[red_cube, blue_cube], [blue_cube, green_cube], [green_cube, yellow_cube]]
  - id: peer-t5
    split: test
    scene: scenes/kitchen.yaml
    instruction: I'm hungry, can you put the apple and the banana on the plate?
    judge:
      goal:
        - {object: apple, in: plate}
        - {object: banana, in: plate}
      untouched: [pear, cup, red_cube]
  - id: peer-t6
    split: test
    scene: scenes/desk.yaml
    instruction: pack all the cubes in the box
    judge:
      goal:
        - {object: red_cube, in: box}
        - {object: blue_cube, in: box}
        - {object: green_cube, in: box}
  - id: peer-t7
    split: test
    scene: scenes/blocks.yaml
    instruction: put the blue blocks in a red tray
    judge:
      goal:
        - {object: blue_block, in: red_tray}
      untouched: [red_block, green_block, yellow_block]
  - id: peer-t8
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Put all objects with the same texture as the green bowl into it.
    judge:
      goal:
        - {object: green_cube, in: green_bowl}
      untouched: [red_cube, blue_cube, yellow_cube, purple_cube, orange_cube]
  - id: peer-t9
    split: test
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the fruits in the box.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
      untouched: [cup]
  - id: peer-t10
    split: test
    scene: scenes/kitchen.yaml
    instruction: move the cup to the box and the pear to the bowl
    judge:
      goal:
        - {object: cup, in: box}
        - {object: pear, in: bowl}
      untouched: [apple, banana, red_cube]
  - id: peer-t11
    split: test
    scene: scenes/chain3.yaml
    instruction: put the blue blocks in a white bowl
    judge:
      goal:
        - {object: blue_cube, in: bowl}
      untouched: [red_cube, green_cube, yellow_cube]
  - id: peer-t12
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: insert each block into the bowl matching its color, except the green one
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
      untouched: [green_cube]
  - id: peer-t13
    split: test
    scene: scenes/handoff2.yaml
    instruction: Can you bring the apple over to the basket?
    judge:
      goal:
        - {object: apple, in: basket}
      untouched: [cup, banana]
  - id: peer-t14
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: "Clean up the table: put the fruit in the drawer and shut it."
    judge:
      goal:
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [red_cube, cup]
  - id: peer-t15
    split: test
    scene: scenes/desk.yaml
    instruction: put the red block in the blue bowl and the blue block in the red bowl
    judge:
      goal:
        - {object: red_cube, in: blue_bowl}
        - {object: blue_cube, in: red_bowl}
      untouched: [green_cube]
  # Round 2 dev cases (issue 23), written before any rule that reads them: typos,
  # politeness, corrections, "the rest", relative clauses, landmarks, order words,
  # who does what, counts, things that are not there.
  - id: peer-d6
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "put the blue blocks in a green bowl"
    judge:
      goal:
        - {object: blue_cube, in: green_bowl}
      untouched: [red_cube, green_cube, yellow_cube]
  - id: peer-d7
    split: dev
    scene: scenes/blocks.yaml
    instruction: "place the green block on the yellow tray"
    judge:
      goal:
        - {object: green_block, in: yellow_tray}
  - id: peer-d8
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: "How would you put the red block in the blue bowl?"
    judge:
      goal:
        - {object: red_cube, in: blue_bowl}
  - id: peer-d9
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: "move the block closest to the purple bowl into it"
    judge:
      goal:
        - {object: orange_cube, in: purple_bowl}
  - id: peer-d10
    split: dev
    scene: scenes/desk.yaml
    instruction: "Put all objects with the same color as the red bowl into it."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: apple, in: red_bowl}
        - {object: toy_car, in: red_bowl}
  - id: peer-d11
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: "bring the green cube to the green bowl"
    judge:
      goal:
        - {object: green_cube, in: green_bowl}
  - id: peer-d12
    split: dev
    scene: scenes/desk.yaml
    instruction: "put the fruits in the bowl that is blue"
    judge:
      goal:
        - {object: apple, in: blue_bowl}
        - {object: banana, in: blue_bowl}
  - id: peer-d13
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "put all the blocks in their matching bowls; the bowls stay where they are"
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  # round 3 (h23dev): more dev cases in other groups' styles, other constructions —
  # pick-and-place with two verbs, SayCan "put ... away ... for me", a side phrase
  # with "stack ... onto", a superlative ("furthest from arm_a"), Ravens "pack",
  # GenSim "the bowl with the same color", SayCan "bring ... over to" (a hand-over)
  - id: peer-d14
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: pick the green block and place it in the yellow bowl.
    judge:
      goal:
        - {object: green_cube, in: yellow_bowl}
  - id: peer-d15
    split: dev
    scene: scenes/desk.yaml
    instruction: Could you put the apple away in the basket for me?
    judge:
      goal:
        - {object: apple, in: basket}
  - id: peer-d16
    split: dev
    scene: scenes/blocks.yaml
    instruction: stack the blocks on arm_b's side onto the red tray
    judge:
      goal:
        - {object: green_block, in: red_tray}
        - {object: yellow_block, in: red_tray}
      untouched: [red_block, blue_block]
  - id: peer-d17
    split: dev
    scene: scenes/desk.yaml
    instruction: put the cube that is furthest from arm_a into the blue bowl
    judge:
      goal:
        - {object: green_cube, in: blue_bowl}
      untouched: [red_cube, blue_cube]
  - id: peer-d18
    split: dev
    scene: scenes/kitchen.yaml
    instruction: pack the pear and the cup into the box
    judge:
      goal:
        - {object: pear, in: box}
        - {object: cup, in: box}
  - id: peer-d19
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: place the purple block in the bowl with the same color
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
  - id: peer-d20
    split: dev
    scene: scenes/handoff2.yaml
    instruction: Can you bring the banana over to the basket?
    judge:
      goal:
        - {object: banana, in: basket}
