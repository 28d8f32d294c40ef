# The outside held-out split (issue 23, round 3): written as people outside the team write.
# Not for tuning: score with `osdag eval --split outside`. The reader's author never reads this file.
# Requests whose right answer is a question naming the phrase: ambiguous references,
# things or places or robots the scene lacks, counts the words leave open, contradictions,
# a robot asked for what it cannot reach, a reference only the speaker can resolve.
category: question
cases:
  - id: question-o1
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Put the cube in the green bowl."
    judge: {expect: question, phrase: [cube]}
  - id: question-o2
    split: outside
    scene: ../scenes/twodrawers.yaml
    instruction: "apple goes in the drawer, thanks"
    judge: {expect: question, phrase: [drawer]}
  - id: question-o3
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Drop the banana into the bowl."
    judge: {expect: question, phrase: [bowl]}
  - id: question-o4
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Put the red thing in the box."
    judge: {expect: question, phrase: [red thing]}
  - id: question-o5
    split: outside
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Sort a couple of the cubes."
    judge: {expect: question, phrase: [couple]}
  - id: question-o6
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Put some of the toys in the basket."
    judge: {expect: question, phrase: [some]}
  - id: question-o7
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Put the pink cube in the red bowl."
    judge: {expect: question, phrase: [pink]}
  - id: question-o8
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Can the cup go in the fridge?"
    judge: {expect: question, phrase: [fridge]}
  - id: question-o9
    split: outside
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Pack the orange into the box as well as the banana."
    judge: {expect: question, phrase: [orange]}
  - id: question-o10
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Put the knife in the basket."
    judge: {expect: question, phrase: [knife]}
  - id: question-o11
    split: outside
    scene: ../scenes/twodrawers.yaml
    instruction: "Put the red cube in the left drawer."
    judge: {expect: question, phrase: [left drawer]}
  - id: question-o12
    split: outside
    scene: ../scenes/blocks.yaml
    instruction: "Place the purple block on the green tray."
    judge: {expect: question, phrase: [purple]}
  - id: question-o13
    split: outside
    scene: ../scenes/handoff2.yaml
    instruction: "Put the pear in the basket."
    judge: {expect: question, phrase: [pear]}
  - id: question-o14
    split: outside
    scene: ../scenes/chain3.yaml
    instruction: "Have arm_d put the yellow cube in the basket."
    judge: {expect: question, phrase: [arm_d]}
  - id: question-o15
    split: outside
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Put the spoon in the drawer."
    judge: {expect: question, phrase: [spoon]}
  - id: question-o16
    split: outside
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Put three of the cubes in the blue bowl."
    judge: {expect: question, phrase: [three]}
  - id: question-o17
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Put the pear in the box and keep the pear where it is."
    judge: {expect: question, phrase: [pear]}
  - id: question-o18
    split: outside
    scene: ../../../examples/scenes/human-robot.yaml
    instruction: "Have the robot put the green cube in the green bowl."
    judge: {expect: question, phrase: [robot, arm_a, green cube]}
  - id: question-o19
    split: outside
    scene: ../../../examples/scenes/task5.yaml
    instruction: "Put the cubes in the bowl."
    judge: {expect: question, phrase: [bowl]}
  - id: question-o20
    split: outside
    scene: ../scenes/desk.yaml
    instruction: "Put the blue cube in the green bowl."
    judge: {expect: question, phrase: [green bowl]}
  - id: question-o21
    split: outside
    scene: ../scenes/kitchen.yaml
    instruction: "Put the fruit on the plate, except the one I don't like."
    judge: {expect: question, phrase: ["don't like", do not like, one i]}
