# The fresh held-out split (issue 23, round 2): Drawers: open, shut, which one.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: drawer
cases:
  - id: drawer-f1
    split: fresh
    scene: ../scenes/twodrawers.yaml
    instruction: "Shut the lower drawer, please."
    judge:
      goal:
        - {object: bottom_drawer, state: {open: false}}
  - id: drawer-f2
    split: fresh
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Shut the drawer once the banana and the apple are inside."
    judge:
      goal:
        - {object: banana, in: drawer}
        - {object: apple, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: drawer-f3
    split: fresh
    scene: ../scenes/twodrawers.yaml
    instruction: "Put the red cube into the drawer that is open."
    judge:
      goal:
        - {object: red_cube, in: bottom_drawer}
      untouched: [top_drawer]
