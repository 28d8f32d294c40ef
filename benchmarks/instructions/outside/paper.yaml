# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# The paper's five tasks and the human-robot experiment, asked for in other words.
category: paper
cases:
  - id: paper-o1
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "all 4 cubes -> matching bowls pls"
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: paper-o2
    split: outside
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Clear everything off the table into the drawer, and shut it when you're finished."
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: paper-o3
    split: outside
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Apple goes in the box first, then the banana, and the cup has to be the last one in."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
      order: [[apple, banana], [banana, cup]]
  - id: paper-o4
    split: outside
    scene: ../../../examples/scenes/task5.yaml
    instruction: "Every cube has to end up in the bowl that has its colour. A couple of them are on the wrong side of the table, so the arms will need to pass those across."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
  - id: paper-o5
    split: outside
    scene: ../../../examples/scenes/human-robot.yaml
    instruction: "The worker sorts the green and yellow cubes into the bowls of the same colour, and arm_a does the same with the red and the blue ones."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
      by: {green_cube: worker, yellow_cube: worker, red_cube: arm_a, blue_cube: arm_a}
