# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Drawers: open, shut, which one, left open or closed afterwards.
category: drawer
cases:
  - id: drawer-o1
    split: outside
    scene: ../scenes/twodrawers.yaml
    instruction: "Open up the top drawer for me."
    judge:
      goal:
        - {object: top_drawer, state: {open: true}}
  - id: drawer-o2
    split: outside
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Put the red cube in the drawer and leave the drawer open afterwards."
    judge:
      goal:
        - {object: red_cube, in: drawer}
        - {object: drawer, state: {open: true}}
  - id: drawer-o3
    split: outside
    scene: ../scenes/twodrawers.yaml
    instruction: "Put the cup in the top drawer and close it again."
    judge:
      goal:
        - {object: cup, in: top_drawer}
        - {object: top_drawer, state: {open: false}}
  - id: drawer-o4
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Stash the apple and the pear in the drawer, then close it up."
    judge:
      goal:
        - {object: apple, in: drawer}
        - {object: pear, in: drawer}
        - {object: drawer, state: {open: false}}
  - id: drawer-o5
    split: outside
    scene: ../scenes/twodrawers.yaml
    instruction: "Close the drawer that's open and open the one that's closed."
    judge:
      goal:
        - {object: bottom_drawer, state: {open: false}}
        - {object: top_drawer, state: {open: true}}
