# The fresh held-out split (issue 23, round 2): Other groups' benchmark styles over these scenes: CLIPort and GenSim templates, SayCan and Code-as-Policies prompts, VIMA, Ravens.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: peer
cases:
  - id: peer-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "put the green blocks in a red bowl"
    judge:
      goal:
        - {object: green_cube, in: red_bowl}
  - id: peer-f2
    split: fresh
    scene: ../../../examples/scenes/task2.yaml
    instruction: "put the orange blocks in a blue bowl"
    judge:
      goal:
        - {object: orange_cube, in: blue_bowl}
  - id: peer-f3
    split: fresh
    scene: ../scenes/blocks.yaml
    instruction: "place the blue block on the yellow tray"
    judge:
      goal:
        - {object: blue_block, in: yellow_tray}
  - id: peer-f4
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Can you put the green block into the blue bowl?"
    judge:
      goal:
        - {object: green_cube, in: blue_bowl}
  - id: peer-f5
    split: fresh
    scene: ../../../examples/scenes/task2.yaml
    instruction: "place the blue block in the bowl that is closest to it"
    judge:
      goal:
        - {object: blue_cube, in: red_bowl}
  - id: peer-f6
    split: fresh
    scene: ../../../examples/scenes/task5.yaml
    instruction: "move the yellow block into the bowl with the same color"
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
  - id: peer-f7
    split: fresh
    scene: ../scenes/desk.yaml
    instruction: "Put the yellow object into the basket."
    judge:
      goal:
        - {object: banana, in: basket}
  - id: peer-f8
    split: fresh
    scene: ../../../examples/scenes/task4.yaml
    instruction: "pack all items into the box"
    judge:
      goal:
        - {object: apple, in: box}
        - {object: cup, in: box}
        - {object: banana, in: box}
