# Containers inside containers: the inner move first, then the container moves.
category: nested
cases:
  - id: nested-d1
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the apple into the cup, then put the cup into the drawer.
    judge:
      goal:
        - {object: apple, in: cup}
        - {object: cup, in: drawer}
      order: [[apple, cup]]
  - id: nested-d2
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the red cube in the cup and then the cup in the drawer; close the drawer.
    judge:
      goal:
        - {object: red_cube, in: cup}
        - {object: cup, in: drawer}
        - {object: drawer, state: {open: false}}
      order: [[red_cube, cup]]
  - id: nested-d3
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the banana on the plate and then put the plate in the box.
    judge:
      goal:
        - {object: banana, in: plate}
        - {object: plate, in: box}
      order: [[banana, plate]]
  - id: nested-d4
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the spoon in the cup, then put the cup in the basket.
    judge:
      goal:
        - {object: spoon, in: cup}
        - {object: cup, in: basket}
      order: [[spoon, cup]]
  - id: nested-t1
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the pear in the bowl, then put the bowl into the drawer and leave the drawer open.
    judge:
      goal:
        - {object: pear, in: bowl}
        - {object: bowl, in: drawer}
        - {object: drawer, state: {open: true}}
      order: [[pear, bowl]]
  - id: nested-t2
    split: test
    scene: scenes/twodrawers.yaml
    instruction: Put the apple in the cup and put the cup into the bottom drawer.
    judge:
      goal:
        - {object: apple, in: cup}
        - {object: cup, in: bottom_drawer}
  - id: nested-t3
    split: test
    scene: scenes/desk.yaml
    instruction: Put the red cube into the red bowl, then put the red bowl in the box.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: red_bowl, in: box}
      order: [[red_cube, red_bowl]]
  - id: nested-t4
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the apple into the cup, then put the cup into the drawer.
    judge:
      goal:
        - {object: apple, in: cup}
        - {object: cup, in: drawer}
      order: [[apple, cup]]
  - id: nested-t5
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the red cube on the plate, and then the plate into the box.
    judge:
      goal:
        - {object: red_cube, in: plate}
        - {object: plate, in: box}
      order: [[red_cube, plate]]
  # round 3 (h23dev): more dev cases — a relative "which then goes", "load ... and
  # carry the plate over", "after putting" (a gerund), a passive "gets closed",
  # two sentences with "Now"
  - id: nested-d5
    split: dev
    scene: scenes/desk.yaml
    instruction: The spoon goes into the cup, which then goes into the box.
    judge:
      goal:
        - {object: spoon, in: cup}
        - {object: cup, in: box}
      order: [[spoon, cup]]
  - id: nested-d6
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Load the banana onto the plate and carry the plate over to the box.
    judge:
      goal:
        - {object: banana, in: plate}
        - {object: plate, in: box}
      order: [[banana, plate]]
  - id: nested-d7
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the cup in the box after putting the apple in the cup.
    judge:
      goal:
        - {object: apple, in: cup}
        - {object: cup, in: box}
      order: [[apple, cup]]
  - id: nested-d8
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: The apple goes into the cup first; the cup then goes into the drawer, and the drawer gets closed.
    judge:
      goal:
        - {object: apple, in: cup}
        - {object: cup, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [red_cube, banana]
      order: [[apple, cup]]
  - id: nested-d9
    split: dev
    scene: scenes/desk.yaml
    instruction: Drop the spoon in the cup. Now put the cup into the red bowl.
    judge:
      goal:
        - {object: spoon, in: cup}
        - {object: cup, in: red_bowl}
      order: [[spoon, cup]]
  # Round 3, second part (h23dev2, the new-user review's A5): the elided destination of a
  # chain is the container named before it; the container then moves with its load.
  - id: nested-d10
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the apple in the cup, then the banana, then put the cup in the box.
    judge:
      goal:
        - {object: apple, in: cup}
        - {object: banana, in: cup}
        - {object: cup, in: box}
      order: [[apple, banana], [apple, cup], [banana, cup]]
  - id: nested-d11
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the apple on the plate, and the pear too, then carry the plate to the box.
    judge:
      goal:
        - {object: apple, in: plate}
        - {object: pear, in: plate}
        - {object: plate, in: box}
      order: [[apple, plate], [pear, plate]]
  - id: nested-d12
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Put the cup on the plate, then the apple, and then slide the plate into the bottom drawer.
    judge:
      goal:
        - {object: cup, in: plate}
        - {object: apple, in: plate}
        - {object: plate, in: bottom_drawer}
      order: [[cup, apple], [cup, plate], [apple, plate]]
  - id: nested-d13
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the spoon in the red bowl, then the banana, then put the red bowl in the box.
    judge:
      goal:
        - {object: spoon, in: red_bowl}
        - {object: banana, in: red_bowl}
        - {object: red_bowl, in: box}
      order: [[spoon, banana], [spoon, red_bowl], [banana, red_bowl]]
