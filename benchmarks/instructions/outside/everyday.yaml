# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Everyday speech: typos, slang, other words for things, a non-native speaker, a chatty user.
category: everyday
cases:
  - id: everyday-o1
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "can u chuck the teddy bear in the baskt"
    judge:
      goal:
        - {object: teddy, in: basket}
  - id: everyday-o2
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Would you mind popping the banana onto the plate for me? Cheers!"
    judge:
      goal:
        - {object: banana, in: plate}
  - id: everyday-o3
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Put the mug in the blue bowl."
    judge:
      goal:
        - {object: cup, in: blue_bowl}
  - id: everyday-o4
    split: outside
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Please you put teh aple and also the bananna inside of the box."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
      untouched: [cup]
  - id: everyday-o5
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Tidy the cubes away into the box."
    judge:
      goal:
        - {object: red_cube, in: box}
        - {object: blue_cube, in: box}
        - {object: green_cube, in: box}
  - id: everyday-o6
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Morning! Bit of a mess in here, isn't it. Anyway, what I actually need is just the red cube in the bowl, if that's ok with you."
    judge:
      goal:
        - {object: red_cube, in: bowl}
  - id: everyday-o7
    split: outside
    scene: ../scenes/twodrawers.yaml
    instruction: "Can you stick the spoon in whichever drawer is already open?"
    judge:
      goal:
        - {object: spoon, in: bottom_drawer}
      untouched: [top_drawer]
