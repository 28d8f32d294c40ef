# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# The paper's tasks said another way: whole requests, other verbs, other spellings.
category: paraphrase
cases:
  - id: paraphrase-o1
    split: outside
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Match up every cube with the bowl of the same color."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: paraphrase-o2
    split: outside
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Tidy up by stowing the cube, the cup, the apple and the banana inside the drawer; don't leave the drawer open."
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: paraphrase-o3
    split: outside
    scene: ../../../examples/scenes/task4.yaml
    instruction: "The box needs the apple, the banana and the cup in it."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
  - id: paraphrase-o4
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Please organise the cubes so that each one sits in the bowl whose colour it shares."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
