# Requests whose right answer is a question, written before any rule that asks
# (issue 23): a reference that fits several objects, an object or place the
# scene lacks, a count the words leave open, a contradiction. The judge
# `{expect: question, phrase: P}` passes when the planner raises NeedsAnswer
# with a question whose phrase contains P (case-insensitive; a list: any of
# them) and writes no plan; any plan written for these is a wrong plan.
category: question
cases:
  - id: question-d1
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the cube in the red bowl.
    judge: {expect: question, phrase: cube}
  - id: question-d2
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the purple cube in the red bowl.
    judge: {expect: question, phrase: purple}
  - id: question-d3
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Set the cup on the top shelf.
    judge: {expect: question, phrase: shelf}
  - id: question-d4
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Sort two of the cubes into their bowls.
    judge: {expect: question, phrase: two}
  - id: question-d5
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the banana in the drawer and leave the banana where it is.
    judge: {expect: question, phrase: banana}
  - id: question-d6
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the cube in the basket.
    judge: {expect: question, phrase: cube}
  - id: question-d7
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the orange in the bowl.
    judge: {expect: question, phrase: orange}
  - id: question-t1
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Place the cube in the bowl, please.
    judge: {expect: question, phrase: [cube, bowl]}
  - id: question-t2
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the pink cube in the blue bowl.
    judge: {expect: question, phrase: pink}
  - id: question-t3
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the apple in the fridge.
    judge: {expect: question, phrase: fridge}
  - id: question-t4
    split: test
    scene: ../../examples/scenes/task4.yaml
    instruction: Put two of the things in the box.
    judge: {expect: question, phrase: two}
  - id: question-t5
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the cube on arm_a's side in the red bowl.
    judge: {expect: question, phrase: cube}
  - id: question-t6
    split: test
    scene: scenes/desk.yaml
    instruction: Put the fork in the basket.
    judge: {expect: question, phrase: fork}
  - id: question-t7
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the pear in the bowl and in the box.
    judge: {expect: question, phrase: [pear, bowl, box]}
  - id: question-t8
    split: test
    scene: scenes/blocks.yaml
    instruction: Put the block on the tray.
    judge: {expect: question, phrase: [block, tray]}
  - id: question-t9
    split: test
    scene: scenes/twodrawers.yaml
    instruction: Put the cup in the drawer.
    judge: {expect: question, phrase: drawer}
  - id: question-t10
    split: test
    scene: scenes/chain3.yaml
    instruction: Drop the cube into the basket.
    judge: {expect: question, phrase: cube}
  - id: question-t11
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the black cube in the orange bowl.
    judge: {expect: question, phrase: black}
  - id: question-t12
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put a few things on the plate.
    judge: {expect: question, phrase: few}
  - id: question-t13
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Put some of the cubes in the green bowl.
    judge: {expect: question, phrase: some}
  - id: question-t14
    split: test
    scene: scenes/desk.yaml
    instruction: Put the ball in the box.
    judge: {expect: question, phrase: ball}
  - id: question-t15
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the cup in the sink.
    judge: {expect: question, phrase: sink}
  - id: question-t16
    split: test
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the banana in the box, but don't touch the banana.
    judge: {expect: question, phrase: banana}
  - id: question-t17
    split: test
    scene: scenes/twodrawers.yaml
    instruction: Put the spoon in the middle drawer.
    judge: {expect: question, phrase: middle}
  - id: question-t18
    split: test
    scene: scenes/desk.yaml
    instruction: Put the red thing in the blue bowl.
    judge: {expect: question, phrase: red}
  - id: question-t19
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the blue cube in the bowl.
    judge: {expect: question, phrase: bowl}
  - id: question-t20
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the cup in the green bowl.
    judge: {expect: question, phrase: green}
  - id: question-t21
    split: test
    scene: scenes/blocks.yaml
    instruction: Put the three blocks on the red tray.
    judge: {expect: question, phrase: three}
  # Round 2 dev cases (issue 23), written before any rule that reads them: typos,
  # politeness, corrections, "the rest", relative clauses, landmarks, order words,
  # who does what, counts, things that are not there.
  - id: question-d8
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "Put the blue cube in the bowl."
    judge: {expect: question, phrase: bowl}
  - id: question-d9
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: "Put the orange in the box."
    judge: {expect: question, phrase: orange}
  - id: question-d10
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "Put a couple of the cubes in the green bowl."
    judge: {expect: question, phrase: couple}
  - id: question-d11
    split: dev
    scene: scenes/kitchen.yaml
    instruction: "Put the cup in the fridge."
    judge: {expect: question, phrase: fridge}
  - id: question-d12
    split: dev
    scene: scenes/desk.yaml
    instruction: "Put the red thing in the basket."
    judge: {expect: question, phrase: red thing}
  - id: question-d13
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: "Put the knife in the drawer."
    judge: {expect: question, phrase: knife}
  - id: question-d14
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: "Put the apple in the drawer."
    judge: {expect: question, phrase: drawer}
  - id: question-d15
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "Put the green cube in the blue bowl and the green cube in the red bowl."
    judge: {expect: question, phrase: green cube}
  - id: question-d16
    split: dev
    scene: scenes/blocks.yaml
    instruction: "Put the block on the tray."
    judge: {expect: question, phrase: [block, tray]}
  - id: question-d17
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: "Have the robot arm_c put the red cube in its bowl."
    judge: {expect: question, phrase: arm_c}
  - id: question-d18
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: "Put the pink cube in the purple bowl."
    judge: {expect: question, phrase: pink}
  - id: question-d19
    split: dev
    scene: scenes/handoff2.yaml
    instruction: "Put the cup in the bowl."
    judge: {expect: question, phrase: bowl}
  - id: question-d20
    split: dev
    scene: scenes/desk.yaml
    instruction: "Pleas put the fruit in the bowl."
    judge: {expect: question, phrase: bowl}
  # round 3 (h23dev): more dev cases whose right answer is a question naming the
  # phrase — a place the scene lacks (a box in task2, a middle drawer), one of two
  # bowls, "both cubes" where there is one, a count ("three of the cubes"), a robot
  # that cannot reach ("arm_a" in chain3), "the red one" among four red things, a
  # colour that is not there, a viewpoint word ("to the left of")
  - id: question-d21
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the red cube in the box.
    judge: {expect: question, phrase: box}
  - id: question-d22
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the green cube in the bowl.
    judge: {expect: question, phrase: bowl}
  - id: question-d23
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put both cubes on the plate.
    judge: {expect: question, phrase: cubes}
  - id: question-d24
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Move three of the blocks into the green bowl.
    judge: {expect: question, phrase: three}
  - id: question-d25
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Put the cup in the middle drawer.
    judge: {expect: question, phrase: middle}
  - id: question-d26
    split: dev
    scene: scenes/chain3.yaml
    instruction: Have arm_a put the yellow cube in the basket.
    judge: {expect: question, phrase: arm_a}
  - id: question-d27
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the red one in the box.
    judge: {expect: question, phrase: red one}
  - id: question-d28
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put the purple block on the red tray.
    judge: {expect: question, phrase: purple}
  - id: question-d29
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the cube to the left of the red bowl into it.
    judge: {expect: question, phrase: left}
  # Round 3, second part (h23dev2, after the new-user review 31): a robot restriction that
  # makes the job impossible (the right answer names the restricted agent or the object no
  # agent left can reach), self-contradictions, a place missing in a scene with non-ASCII
  # ids, and a "respectively" whose lists do not match. Phrases are chosen so that the
  # misreadings the review saw ("which objects are 'a handoff'", "there is no break here")
  # do not pass.
  - id: question-d30
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put each cube in the bowl of its colour, but arm_b is broken.
    judge: {expect: question, phrase: [arm_b, green cube, yellow cube]}
  - id: question-d31
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the red cube in the red bowl using arm_b only.
    judge: {expect: question, phrase: [arm_b, red cube]}
  - id: question-d32
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the red cube in the red bowl; arm_a must not move.
    judge: {expect: question, phrase: [arm_a, red cube]}
  - id: question-d33
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: Put each cube in the bowl of its colour, robots only.
    judge: {expect: question, phrase: [robots, worker, green cube, yellow cube]}
  - id: question-d34
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Leave arm_a out of it and put the cup in the box.
    judge: {expect: question, phrase: [arm_a, cup]}
  - id: question-d35
    split: dev
    scene: scenes/chain3.yaml
    instruction: arm_b is down for maintenance; put the green cube in the basket.
    judge: {expect: question, phrase: [arm_b, green cube]}
  - id: question-d36
    split: dev
    scene: scenes/crew.yaml
    instruction: arm_a is busy elsewhere, so put the cup in the box.
    judge: {expect: question, phrase: [arm_a, cup]}
  - id: question-d37
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: 'Nobody but arm_c may move anything: put the red cube in the red bowl.'
    judge: {expect: question, phrase: [arm_c, red cube]}
  - id: question-d38
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: 'The worker is on a break: put the green cube in the green bowl.'
    judge: {expect: question, phrase: [worker, green cube]}
  - id: question-d39
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the red cube in the red bowl without a handoff.
    judge: {expect: question, phrase: [without, red cube]}
  - id: question-d40
    split: dev
    scene: scenes/chain3.yaml
    instruction: 'Any arm but arm_b: put the green cube in the box.'
    judge: {expect: question, phrase: [arm_b, green cube]}
  - id: question-d41
    split: dev
    scene: scenes/handoff2.yaml
    instruction: The cup goes in the box, but arm_a is switched off.
    judge: {expect: question, phrase: [arm_a, box, cup]}
  - id: question-d42
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Let arm_b put the cup in the box, and don't let arm_b do anything.
    judge: {expect: question, phrase: arm_b}
  - id: question-d43
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the red cube in the red bowl. Do not put the red cube in the red bowl.
    judge: {expect: question, phrase: red cube}
  - id: question-d44
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the apple in the box, and make sure the apple stays where it is.
    judge: {expect: question, phrase: apple}
  - id: question-d45
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Close the drawer and leave it open.
    judge: {expect: question, phrase: [drawer, open]}
  - id: question-d46
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the banana in the basket, but the banana must not be moved.
    judge: {expect: question, phrase: banana}
  - id: question-d47
    split: dev
    scene: scenes/umlaut.yaml
    instruction: Put the würfel in the schale.
    judge: {expect: question, phrase: schale}
  - id: question-d48
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the red and blue cubes in the green, yellow and blue bowls respectively.
    judge: {expect: question, phrase: [respectively, bowls]}
  - id: question-d49
    split: dev
    scene: scenes/kitchen.yaml
    instruction: arm_b is broken; put the banana in the box.
    judge: {expect: question, phrase: [arm_b, banana]}
  - id: question-d50
    split: dev
    scene: scenes/desk.yaml
    instruction: 'Only arm_a may work: put the cup in the basket.'
    judge: {expect: question, phrase: [arm_a, cup]}
  - id: question-d51
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the apple in the box before the banana, and the banana before the apple.
    judge: {expect: question, phrase: [before, apple, banana]}
  - id: question-d52
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: The worker should put the red cube in the red bowl.
    judge: {expect: question, phrase: worker}
