# The fresh held-out split (issue 23, round 2): The right answer is a question naming the phrase: ambiguous, missing, open counts, contradictions (every style).
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: question
cases:
  - id: question-f1
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Drop the block into the green bowl."
    judge: {expect: question, phrase: block}
  - id: question-f2
    split: fresh
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Put the pear in the box."
    judge: {expect: question, phrase: pear}
  - id: question-f3
    split: fresh
    scene: ../scenes/kitchen.yaml
    instruction: "Put the banana in the cupboard."
    judge: {expect: question, phrase: cupboard}
  - id: question-f4
    split: fresh
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Sort a few of the cubes into their bowls."
    judge: {expect: question, phrase: few}
  - id: question-f5
    split: fresh
    scene: ../scenes/desk.yaml
    instruction: "Put the red one in the basket."
    judge: {expect: question, phrase: red}
  - id: question-f6
    split: fresh
    scene: ../scenes/blocks.yaml
    instruction: "Put the purple block on the green tray."
    judge: {expect: question, phrase: purple}
  - id: question-f7
    split: fresh
    scene: ../scenes/twodrawers.yaml
    instruction: "Put the spoon away in the drawer, please."
    judge: {expect: question, phrase: drawer}
  - id: question-f8
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "put the yellow blocks in a black bowl"
    judge: {expect: question, phrase: black}
  - id: question-f9
    split: fresh
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Bring me the apple."
    judge: {expect: question, phrase: me}
  - id: question-f10
    split: fresh
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Put the banana in the drawer and the banana on the plate."
    judge: {expect: question, phrase: [banana, plate]}
  - id: question-f11
    split: fresh
    scene: ../scenes/desk.yaml
    instruction: "Put the two cubes in the box."
    judge: {expect: question, phrase: two}
  - id: question-f12
    split: fresh
    scene: ../scenes/chain3.yaml
    instruction: "Move the cube to the basket, thanks."
    judge: {expect: question, phrase: cube}
  - id: question-f13
    split: fresh
    scene: ../../../examples/scenes/task2.yaml
    instruction: "Put the cube next to the bowl into the green bowl."
    judge: {expect: question, phrase: [cube, bowl]}
  - id: question-f14
    split: fresh
    scene: ../../../examples/scenes/task5.yaml
    instruction: "Put the grey cube in the red bowl."
    judge: {expect: question, phrase: grey}
  - id: question-f15
    split: fresh
    scene: ../scenes/kitchen.yaml
    instruction: "Put the spoon in the box."
    judge: {expect: question, phrase: spoon}
  - id: question-f16
    split: fresh
    scene: ../scenes/blocks.yaml
    instruction: "place the blocks in the brown box"
    judge: {expect: question, phrase: box}
  - id: question-f17
    split: fresh
    scene: ../../../examples/scenes/task1.yaml
    instruction: "Put the cube in the bowl."
    judge: {expect: question, phrase: [cube, bowl]}
  - id: question-f18
    split: fresh
    scene: ../../../examples/scenes/task3.yaml
    instruction: "Put the orange cube in the drawer."
    judge: {expect: question, phrase: orange}
