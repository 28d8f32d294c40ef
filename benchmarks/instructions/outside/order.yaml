# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Order words anywhere in the sentence: first, then, before, after, last of all.
category: order
cases:
  - id: order-o1
    split: outside
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Banana in the box first, then the cup, apple last."
    judge:
      goal:
        - {object: banana, in: box}
        - {object: cup, in: box}
        - {object: apple, in: box}
      order: [[banana, cup], [cup, apple]]
  - id: order-o2
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Do the yellow cube before the red one, each into the bowl of its colour."
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
        - {object: red_cube, in: red_bowl}
      order: [[yellow_cube, red_cube]]
  - id: order-o3
    split: outside
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Put the cup in the drawer after the banana."
    judge:
      goal:
        - {object: banana, in: drawer}
        - {object: cup, in: drawer}
      order: [[banana, cup]]
  - id: order-o4
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "The pear goes onto the plate, but only after you've put the apple there."
    judge:
      goal:
        - {object: apple, in: plate}
        - {object: pear, in: plate}
      order: [[apple, pear]]
  - id: order-o5
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Last of all the teddy; before that, the spoon and the banana. All three into the basket."
    judge:
      goal:
        - {object: spoon, in: basket}
        - {object: banana, in: basket}
        - {object: teddy, in: basket}
      order: [[spoon, teddy], [banana, teddy]]
