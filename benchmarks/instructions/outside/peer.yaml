# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Other groups' tabletop benchmark styles over these scenes: CLIPort and GenSim templates,
# SayCan and Code-as-Policies prompts, VIMA, Ravens, ALFRED step lists, TEACh dialogue.
category: peer
cases:
  - id: peer-o1
    split: outside
    scene: ../scenes/blocks.yaml
    instruction: "put the blue blocks in a yellow tray"
    judge:
      goal:
        - {object: blue_block, in: yellow_tray}
  - id: peer-o2
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "How would you put the banana in the drawer?"
    judge:
      goal:
        - {object: banana, in: drawer}
  - id: peer-o3
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "put the blocks in their corresponding bowls"
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
  - id: peer-o4
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "move the yellow block into the bowl that is the farthest from it"
    judge:
      goal:
        - {object: yellow_cube, in: red_bowl}
  - id: peer-o5
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Put the brown object into the box."
    judge:
      goal:
        - {object: teddy, in: box}
  - id: peer-o6
    split: outside
    scene: ../../../examples/scenes/task4.yaml
    instruction: "pack all the objects into the container"
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
  - id: peer-o7
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Pick up the apple. Carry it over to the box. Drop the apple in the box."
    judge:
      goal:
        - {object: apple, in: box}
  - id: peer-o8
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Commander: hello! Follower: hi, what's my task? Commander: the red cube and the blue cube both go in the red bowl. Follower: ok, anything else? Commander: no, that's all."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: red_bowl}
      untouched: [green_cube]
  - id: peer-o9
    split: outside
    scene: ../scenes/blocks.yaml
    instruction: "Place the green block in the tray with the same colour as the blue block."
    judge:
      goal:
        - {object: green_block, in: blue_tray}
