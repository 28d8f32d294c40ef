# Drawers left open or closed at the end.
category: drawer
cases:
  - id: drawer-d1
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the banana into the drawer and leave the drawer open.
    judge:
      goal:
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: true}}
  - id: drawer-d2
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Put the cup in the top drawer and close it.
    judge:
      goal:
        - {object: cup, in: top_drawer}
        - {object: top_drawer, state: {open: false}}
  - id: drawer-d3
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Put the spoon into the bottom drawer, then close the bottom drawer.
    judge:
      goal:
        - {object: spoon, in: bottom_drawer}
        - {object: bottom_drawer, state: {open: false}}
  - id: drawer-d4
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Open the drawer.
    judge:
      goal:
        - {object: drawer, state: {open: true}}
  - id: drawer-t1
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the apple and the cup into the drawer, and keep the drawer open afterwards.
    judge:
      goal:
        - {object: apple, in: drawer}
        - {object: cup, in: drawer}
        - {object: drawer, state: {open: true}}
  - id: drawer-t2
    split: test
    scene: scenes/twodrawers.yaml
    instruction: Put the red cube into the top drawer but don't close it.
    judge:
      goal:
        - {object: red_cube, in: top_drawer}
        - {object: top_drawer, state: {open: true}}
  - id: drawer-t3
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the pear in the drawer, then shut the drawer.
    judge:
      goal:
        - {object: pear, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: drawer-t4
    split: test
    scene: scenes/twodrawers.yaml
    instruction: Close the bottom drawer.
    judge:
      goal:
        - {object: bottom_drawer, state: {open: false}}
  - id: drawer-t5
    split: test
    scene: scenes/twodrawers.yaml
    instruction: Put the plate in the bottom drawer and leave both drawers as they are.
    judge:
      goal:
        - {object: plate, in: bottom_drawer}
        - {object: top_drawer, state: {open: false}}
        - {object: bottom_drawer, state: {open: true}}
  # round 3 (h23dev): more dev cases — a state change alone on one of two drawers,
  # "leave it that way", "don't close it afterwards", a drawer by its state
  # ("the drawer that's open ... the other one"), a question form with "then shut it"
  - id: drawer-d5
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Push the bottom drawer shut, please.
    judge:
      goal:
        - {object: bottom_drawer, state: {open: false}}
  - id: drawer-d6
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Open the drawer, put the pear inside and leave it that way.
    judge:
      goal:
        - {object: pear, in: drawer}
        - {object: drawer, state: {open: true}}
  - id: drawer-d7
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Put the apple in the top drawer but don't close it afterwards.
    judge:
      goal:
        - {object: apple, in: top_drawer}
        - {object: top_drawer, state: {open: true}}
  - id: drawer-d8
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Shut the drawer that's open, then open the other one.
    judge:
      goal:
        - {object: bottom_drawer, state: {open: false}}
        - {object: top_drawer, state: {open: true}}
  - id: drawer-d9
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Could you get the red cube and the apple into the drawer, then shut it?
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: apple, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [cup, banana]
  # Round 3, second part (h23dev2): "put X in" with its destination left out — the drawer
  # just opened.
  - id: drawer-d10
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Open the drawer, put the cup in, and close it.
    judge:
      goal:
        - {object: cup, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: drawer-d11
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Open the top drawer and drop the apple in, then the spoon, then shut it.
    judge:
      goal:
        - {object: apple, in: top_drawer}
        - {object: spoon, in: top_drawer}
        - {object: top_drawer, state: {open: false}}
      order: [[apple, spoon]]
