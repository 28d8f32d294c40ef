# Reference in everyday words, written before any rule that reads it (issue 23):
# "the rest", "the others", "everything else", reciprocals ("each other's"),
# spatial references (next to, nearest, on arm_b's side), counts that agree with
# a list, and who does what (`by`: the agent that puts the object in its place).
category: reference
cases:
  - id: reference-d1
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the banana on the plate and everything else into the box.
    judge:
      goal:
        - {object: banana, in: plate}
        - {object: apple, in: box}
        - {object: pear, in: box}
        - {object: cup, in: box}
        - {object: red_cube, in: box}
  - id: reference-d2
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: The blue and yellow cubes go in each other's bowls.
    judge:
      goal:
        - {object: blue_cube, in: yellow_bowl}
        - {object: yellow_cube, in: blue_bowl}
      untouched: [red_cube, green_cube]
  - id: reference-d3
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the cube lying next to the blue bowl into the red bowl.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
      untouched: [blue_cube, green_cube, yellow_cube, purple_cube, orange_cube]
  - id: reference-d4
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: The person should put the green cube in its bowl; the robot takes care of the blue one.
    judge:
      goal:
        - {object: green_cube, in: green_bowl}
        - {object: blue_cube, in: blue_bowl}
      untouched: [red_cube, yellow_cube]
      by: {green_cube: worker, blue_cube: arm_a}
  - id: reference-d5
    split: dev
    scene: scenes/desk.yaml
    instruction: "Put two things in the box: the spoon and the cup."
    judge:
      goal:
        - {object: spoon, in: box}
        - {object: cup, in: box}
  - id: reference-t1
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the cubes on arm_b's side in the red bowl.
    judge:
      goal:
        - {object: green_cube, in: red_bowl}
        - {object: yellow_cube, in: red_bowl}
      untouched: [red_cube, blue_cube]
  - id: reference-t2
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: Red and green swap bowls, each going into the other's; leave the rest alone.
    judge:
      goal:
        - {object: red_cube, in: green_bowl}
        - {object: green_cube, in: red_bowl}
      untouched: [blue_cube, yellow_cube, purple_cube, orange_cube]
  - id: reference-t3
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the cube nearest the purple bowl into it.
    judge:
      goal:
        - {object: red_cube, in: purple_bowl}
      untouched: [purple_cube, blue_cube, yellow_cube, green_cube, orange_cube]
  - id: reference-t4
    split: test
    scene: scenes/kitchen.yaml
    instruction: Put the fruit next to the plate into the bowl.
    judge:
      goal:
        - {object: banana, in: bowl}
      untouched: [apple, pear]
  - id: reference-t5
    split: test
    scene: scenes/desk.yaml
    instruction: Everything on arm_a's side that isn't a cube goes into the basket.
    judge:
      goal:
        - {object: banana, in: basket}
        - {object: spoon, in: basket}
        - {object: teddy, in: basket}
      untouched: [red_cube, blue_cube]
  - id: reference-t6
    split: test
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the apple in the box, and then the others too.
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
        - {object: cup, in: box}
      order: [[apple, banana], [apple, cup]]
  - id: reference-t7
    split: test
    scene: ../../examples/scenes/human-robot.yaml
    instruction: Let the person sort the cubes on their side; the robot handles the red one only.
    judge:
      goal:
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: yellow_bowl}
        - {object: red_cube, in: red_bowl}
      untouched: [blue_cube]
      by: {green_cube: worker, yellow_cube: worker, red_cube: arm_a}
  - id: reference-t8
    split: test
    scene: ../../examples/scenes/task1.yaml
    instruction: Have arm_b put the red cube in the yellow bowl.
    judge:
      goal:
        - {object: red_cube, in: yellow_bowl}
      untouched: [blue_cube, green_cube, yellow_cube]
      by: {red_cube: arm_b}
  - id: reference-t9
    split: test
    scene: scenes/blocks.yaml
    instruction: Move the two blocks on arm_a's side onto the yellow tray.
    judge:
      goal:
        - {object: red_block, in: yellow_tray}
        - {object: blue_block, in: yellow_tray}
      untouched: [green_block, yellow_block]
  - id: reference-t10
    split: test
    scene: scenes/chain3.yaml
    instruction: Put the cube nearest the basket into it, and the other cubes into the bowl.
    judge:
      goal:
        - {object: yellow_cube, in: basket}
        - {object: red_cube, in: bowl}
        - {object: blue_cube, in: bowl}
        - {object: green_cube, in: bowl}
  - id: reference-t11
    split: test
    scene: scenes/twodrawers.yaml
    instruction: Put the cup in the closed drawer and the apple in the other one.
    judge:
      goal:
        - {object: cup, in: top_drawer}
        - {object: apple, in: bottom_drawer}
      untouched: [spoon, red_cube]
  - id: reference-t12
    split: test
    scene: ../../examples/scenes/task3.yaml
    instruction: Put all the things into the drawer except the cube, and shut it.
    judge:
      goal:
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
        - {object: drawer, state: {open: false}}
      untouched: [red_cube]
  - id: reference-t13
    split: test
    scene: ../../examples/scenes/task2.yaml
    instruction: "Sort three of the cubes by colour: the red, the blue and the green ones."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: blue_bowl}
        - {object: green_cube, in: green_bowl}
      untouched: [yellow_cube, purple_cube, orange_cube]
  - id: reference-t14
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put each of the cubes on arm_b's side in its own bowl, and leave the rest.
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: orange_cube, in: orange_bowl}
      untouched: [red_cube, blue_cube, purple_cube]
  # Round 2 dev cases (issue 23), written before any rule that reads them: typos,
  # politeness, corrections, "the rest", relative clauses, landmarks, order words,
  # who does what, counts, things that are not there.
  - id: reference-d6
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "Put the red cube in the red bowl and the rest of the cubes in the green bowl."
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: green_bowl}
        - {object: green_cube, in: green_bowl}
        - {object: yellow_cube, in: green_bowl}
  - id: reference-d7
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "Yellow cube goes in the blue bowl; the others stay put."
    judge:
      goal:
        - {object: yellow_cube, in: blue_bowl}
      untouched: [red_cube, blue_cube, green_cube]
  - id: reference-d8
    split: dev
    scene: scenes/blocks.yaml
    instruction: "Put the red block on the blue tray and all the other blocks on the yellow tray."
    judge:
      goal:
        - {object: red_block, in: blue_tray}
        - {object: blue_block, in: yellow_tray}
        - {object: green_block, in: yellow_tray}
        - {object: yellow_block, in: yellow_tray}
  - id: reference-d9
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: "Swap them round: the red and green cubes go into each other's bowls."
    judge:
      goal:
        - {object: red_cube, in: green_bowl}
        - {object: green_cube, in: red_bowl}
      untouched: [blue_cube, yellow_cube]
  - id: reference-d10
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: "Put the cube nearest the orange bowl into the purple bowl."
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
      untouched: [red_cube, blue_cube, green_cube, yellow_cube, orange_cube]
  - id: reference-d11
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: "The cube sitting beside the yellow bowl goes into the green bowl."
    judge:
      goal:
        - {object: green_cube, in: green_bowl}
      untouched: [red_cube, blue_cube, yellow_cube, purple_cube, orange_cube]
  - id: reference-d12
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: "Let the worker handle the yellow cube and arm_a the red one, each into its own bowl."
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
        - {object: red_cube, in: red_bowl}
      untouched: [blue_cube, green_cube]
      by: {yellow_cube: worker, red_cube: arm_a}
  - id: reference-d13
    split: dev
    scene: scenes/kitchen.yaml
    instruction: "Let arm_b put the cup in the box."
    judge:
      goal:
        - {object: cup, in: box}
      untouched: [apple, pear, banana, red_cube]
      by: {cup: arm_b}
  - id: reference-d14
    split: dev
    scene: scenes/kitchen.yaml
    instruction: "Put the fruit that is yellow on the plate."
    judge:
      goal:
        - {object: banana, in: plate}
      untouched: [apple, pear, cup, red_cube]
  - id: reference-d15
    split: dev
    scene: scenes/desk.yaml
    instruction: "Put the three cubes in the basket."
    judge:
      goal:
        - {object: red_cube, in: basket}
        - {object: blue_cube, in: basket}
        - {object: green_cube, in: basket}
  - id: reference-d16
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: "Put both fruits in the box and leave the cup."
    judge:
      goal:
        - {object: apple, in: box}
        - {object: banana, in: box}
      untouched: [cup]
  # round 3 (h23dev): more dev cases, each a different construction — free relatives
  # ("whichever"), state ("the drawer that is open"), reach ("that arm_a can reach"),
  # a passive with its agent, pronouns across sentences, negated colour lists,
  # a distributive "nearest to it", kind plurals ("both toys")
  - id: reference-d17
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Whichever cube is closest to arm_b, put it in the red bowl.
    judge:
      goal:
        - {object: yellow_cube, in: red_bowl}
      untouched: [red_cube, blue_cube, green_cube]
  - id: reference-d18
    split: dev
    scene: scenes/desk.yaml
    instruction: The thing right next to the banana goes in the box.
    judge:
      goal:
        - {object: spoon, in: box}
      untouched: [banana, red_cube]
  - id: reference-d19
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Take the fruit from arm_a's side of the table and put it in the bowl.
    judge:
      goal:
        - {object: apple, in: bowl}
        - {object: pear, in: bowl}
      untouched: [banana, cup, red_cube]
  - id: reference-d20
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: There is a cube right beside the yellow bowl. Put that cube into the blue bowl.
    judge:
      goal:
        - {object: green_cube, in: blue_bowl}
      untouched: [red_cube, blue_cube, yellow_cube, purple_cube, orange_cube]
  - id: reference-d21
    split: dev
    scene: scenes/desk.yaml
    instruction: Both toys go in the basket.
    judge:
      goal:
        - {object: teddy, in: basket}
        - {object: toy_car, in: basket}
      untouched: [red_cube, blue_cube, green_cube, apple, banana, cup, spoon]
  - id: reference-d22
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put the blocks that are on arm_a's side onto the green tray.
    judge:
      goal:
        - {object: red_block, in: green_tray}
        - {object: blue_block, in: green_tray}
      untouched: [green_block, yellow_block]
  - id: reference-d23
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Every cube that arm_a can reach goes into the purple bowl.
    judge:
      goal:
        - {object: red_cube, in: purple_bowl}
        - {object: blue_cube, in: purple_bowl}
        - {object: purple_cube, in: purple_bowl}
      untouched: [yellow_cube, green_cube, orange_cube]
  - id: reference-d24
    split: dev
    scene: scenes/kitchen.yaml
    instruction: See the pear? Put it in the bowl. Then the apple goes in with it.
    judge:
      goal:
        - {object: pear, in: bowl}
        - {object: apple, in: bowl}
      untouched: [cup, banana, red_cube]
      order: [[pear, apple]]
  - id: reference-d25
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the cube that isn't red, blue or green into the red bowl.
    judge:
      goal:
        - {object: yellow_cube, in: red_bowl}
      untouched: [red_cube, blue_cube, green_cube]
  - id: reference-d26
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Pick up the purple cube and the cube nearest to it, and put both of them in the orange bowl.
    judge:
      goal:
        - {object: purple_cube, in: orange_bowl}
        - {object: blue_cube, in: orange_bowl}
      untouched: [red_cube, green_cube, yellow_cube, orange_cube]
  - id: reference-d27
    split: dev
    scene: scenes/desk.yaml
    instruction: 'The two cubes on arm_a''s side: the red one to the red bowl, the blue one to the basket.'
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
        - {object: blue_cube, in: basket}
      untouched: [green_cube]
  - id: reference-d28
    split: dev
    scene: scenes/blocks.yaml
    instruction: Move each block onto the tray nearest to it.
    judge:
      goal:
        - {object: red_block, in: red_tray}
        - {object: blue_block, in: blue_tray}
        - {object: green_block, in: green_tray}
        - {object: yellow_block, in: yellow_tray}
  - id: reference-d29
    split: dev
    scene: scenes/kitchen.yaml
    instruction: The cup should be put in the bowl by arm_b.
    judge:
      goal:
        - {object: cup, in: bowl}
      untouched: [apple, pear, banana, red_cube]
      by: {cup: arm_b}
  - id: reference-d30
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: You put the red cube in the green bowl, and the worker will do the yellow one, same bowl.
    judge:
      goal:
        - {object: red_cube, in: green_bowl}
        - {object: yellow_cube, in: green_bowl}
      untouched: [blue_cube, green_cube]
      by: {red_cube: arm_a, yellow_cube: worker}
  - id: reference-d31
    split: dev
    scene: ../../examples/scenes/task4.yaml
    instruction: Put the thing that's closest to the box into it.
    judge:
      goal:
        - {object: cup, in: box}
      untouched: [apple, banana]
  - id: reference-d32
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Put the cup in whichever drawer is open.
    judge:
      goal:
        - {object: cup, in: bottom_drawer}
      untouched: [plate, apple, spoon, red_cube]
  - id: reference-d33
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: 'The closed drawer: put the apple in it.'
    judge:
      goal:
        - {object: apple, in: top_drawer}
      untouched: [cup, plate, spoon, red_cube]
  # round 3 (h23dev), batch 3: colour as the class with an exception, "the two
  # cubes closest to arm_c each into the bowl right next to it", a plural pronoun
  # across sentences, a vocative agent at the end, "the block nearest the ... tray
  # on it", "nobody but arm_c can reach", "the former ... the latter", "the same place"
  - id: reference-d34
    split: dev
    scene: scenes/desk.yaml
    instruction: Put every red thing except the bowl into the box.
    judge:
      goal:
        - {object: red_cube, in: box}
        - {object: apple, in: box}
        - {object: toy_car, in: box}
      untouched: [red_bowl]
  - id: reference-d35
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the two cubes closest to arm_c each into the bowl right next to it.
    judge:
      goal:
        - {object: purple_cube, in: orange_bowl}
        - {object: orange_cube, in: purple_bowl}
      untouched: [red_cube, blue_cube, green_cube, yellow_cube]
  - id: reference-d36
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Take the red and blue cubes. Put them both in the green bowl.
    judge:
      goal:
        - {object: red_cube, in: green_bowl}
        - {object: blue_cube, in: green_bowl}
      untouched: [green_cube, yellow_cube]
  - id: reference-d37
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the cup on the plate yourself, arm_a.
    judge:
      goal:
        - {object: cup, in: plate}
      by: {cup: arm_a}
  - id: reference-d38
    split: dev
    scene: scenes/blocks.yaml
    instruction: Put the block nearest the yellow tray on it, and the block nearest the red tray on that one.
    judge:
      goal:
        - {object: yellow_block, in: yellow_tray}
        - {object: red_block, in: red_tray}
      untouched: [blue_block, green_block]
  - id: reference-d39
    split: dev
    scene: scenes/chain3.yaml
    instruction: The cube nobody but arm_c can reach goes in the basket.
    judge:
      goal:
        - {object: yellow_cube, in: basket}
      untouched: [red_cube, blue_cube, green_cube]
  - id: reference-d40
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Take the pear and the apple; put the former in the bowl and the latter on the plate.
    judge:
      goal:
        - {object: pear, in: bowl}
        - {object: apple, in: plate}
  - id: reference-d41
    split: dev
    scene: scenes/desk.yaml
    instruction: Put the banana in the box and the spoon in the same place.
    judge:
      goal:
        - {object: banana, in: box}
        - {object: spoon, in: box}
  # Round 3, second part (h23dev2, after the new-user review 31): robot restrictions in
  # several constructions — by negation ("without", "must not move", "don't let ... touch"),
  # by "only", by state ("is broken / being serviced / offline / busy / switched off"), by
  # the person ("on a break", "robots only", "keep the person out of this"), by exclusion
  # ("nobody but", "no robot but", "any arm except"). `not_by`: agents that do no task at
  # all (nor take a hand-over); `only_by`: every task on that object is that agent's (no
  # hand-over). In each case the agents left reach the job (checked by hand and by test).
  - id: reference-d42
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: arm_b is broken, so put the apple and the banana in the drawer.
    judge:
      goal:
        - {object: apple, in: drawer}
        - {object: banana, in: drawer}
      not_by: [arm_b]
  - id: reference-d43
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the banana in the drawer without using arm_b.
    judge:
      goal:
        - {object: banana, in: drawer}
      not_by: [arm_b]
  - id: reference-d44
    split: dev
    scene: scenes/kitchen.yaml
    instruction: arm_a is being serviced. Put the cup in the box.
    judge:
      goal:
        - {object: cup, in: box}
      not_by: [arm_a]
  - id: reference-d45
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: arm_a is offline today; the cup goes in the bottom drawer.
    judge:
      goal:
        - {object: cup, in: bottom_drawer}
      not_by: [arm_a]
  - id: reference-d46
    split: dev
    scene: scenes/kitchen.yaml
    instruction: 'Only arm_b should work: set the cup on the plate.'
    judge:
      goal:
        - {object: cup, in: plate}
      not_by: [arm_a]
  - id: reference-d47
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: 'Robots only: put the red cube and the blue cube in the green bowl.'
    judge:
      goal:
        - {object: red_cube, in: green_bowl}
        - {object: blue_cube, in: green_bowl}
      not_by: [worker]
  - id: reference-d48
    split: dev
    scene: scenes/crew.yaml
    instruction: The worker is on a break; put the apple in the box.
    judge:
      goal:
        - {object: apple, in: box}
      not_by: [worker]
  - id: reference-d49
    split: dev
    scene: scenes/crew.yaml
    instruction: 'Robots only, please: put the apple and the pear in the box.'
    judge:
      goal:
        - {object: apple, in: box}
        - {object: pear, in: box}
      not_by: [worker]
  - id: reference-d50
    split: dev
    scene: scenes/crew.yaml
    instruction: 'Keep the person out of this: the pear goes on the plate.'
    judge:
      goal:
        - {object: pear, in: plate}
      not_by: [worker]
  - id: reference-d51
    split: dev
    scene: scenes/crew.yaml
    instruction: Nobody but arm_b should move anything; put the banana and the pear in the box.
    judge:
      goal:
        - {object: banana, in: box}
        - {object: pear, in: box}
      not_by: [arm_a, worker]
  - id: reference-d52
    split: dev
    scene: scenes/crew.yaml
    instruction: Only the worker may handle the apple; put it on the plate.
    judge:
      goal:
        - {object: apple, in: plate}
      only_by: {apple: worker}
  - id: reference-d53
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: arm_a is busy with something else. Put the plate in the top drawer.
    judge:
      goal:
        - {object: plate, in: top_drawer}
      not_by: [arm_a]
  - id: reference-d54
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: 'Use only arm_a: put the red cube and the blue cube in the yellow bowl.'
    judge:
      goal:
        - {object: red_cube, in: yellow_bowl}
        - {object: blue_cube, in: yellow_bowl}
      not_by: [arm_b]
  - id: reference-d55
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the yellow cube in the red bowl using arm_b only.
    judge:
      goal:
        - {object: yellow_cube, in: red_bowl}
      not_by: [arm_a]
  - id: reference-d56
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: Put the cup in the drawer; arm_a must not move.
    judge:
      goal:
        - {object: cup, in: drawer}
      not_by: [arm_a]
  - id: reference-d57
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Only arm_b may move the cup; put it in the bowl.
    judge:
      goal:
        - {object: cup, in: bowl}
      only_by: {cup: arm_b}
  - id: reference-d58
    split: dev
    scene: scenes/kitchen.yaml
    instruction: Put the plate in the box, and don't let arm_b touch anything.
    judge:
      goal:
        - {object: plate, in: box}
      not_by: [arm_b]
  - id: reference-d59
    split: dev
    scene: scenes/kitchen.yaml
    instruction: 'No robot but arm_a is to be used: put the pear and the cup on the plate.'
    judge:
      goal:
        - {object: pear, in: plate}
        - {object: cup, in: plate}
      not_by: [arm_b]
  - id: reference-d60
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: The worker is on a break, so arm_a puts the red cube in the yellow bowl.
    judge:
      goal:
        - {object: red_cube, in: yellow_bowl}
      by: {red_cube: arm_a}
      not_by: [worker]
  - id: reference-d61
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: Put the green cube in the red bowl without handing it over.
    judge:
      goal:
        - {object: green_cube, in: red_bowl}
      only_by: {green_cube: arm_b}
  - id: reference-d62
    split: dev
    scene: ../../examples/scenes/task1.yaml
    instruction: 'No hand-overs, please: the red cube goes in the green bowl.'
    judge:
      goal:
        - {object: red_cube, in: green_bowl}
      only_by: {red_cube: arm_a}
  - id: reference-d63
    split: dev
    scene: ../../examples/scenes/task2.yaml
    # nearest to the green cube (-0.55, 0.3): yellow_bowl 0.18 m, green_bowl 0.32 m
    instruction: Put the green cube in the nearest bowl.
    judge:
      goal:
        - {object: green_cube, in: yellow_bowl}
  - id: reference-d64
    split: dev
    scene: ../../examples/scenes/task2.yaml
    # closest to the red cube (-0.55, -0.3): blue_bowl 0.18 m, red_bowl 0.32 m
    instruction: Put the red cube into the closest bowl.
    judge:
      goal:
        - {object: red_cube, in: blue_bowl}
  - id: reference-d65
    split: dev
    scene: scenes/desk.yaml
    instruction: arm_b is switched off. Put the banana and the teddy bear in the basket.
    judge:
      goal:
        - {object: banana, in: basket}
        - {object: teddy, in: basket}
      not_by: [arm_b]
  - id: reference-d66
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: 'Any arm except arm_a can do it: put the apple in the drawer.'
    judge:
      goal:
        - {object: apple, in: drawer}
      not_by: [arm_a]
  - id: reference-d67
    split: dev
    scene: scenes/kitchen.yaml
    instruction: 'arm_b needs a rest, so you do it, arm_a: the cup goes on the plate.'
    judge:
      goal:
        - {object: cup, in: plate}
      by: {cup: arm_a}
      not_by: [arm_b]
  - id: reference-d68
    split: dev
    scene: ../../examples/scenes/human-robot.yaml
    instruction: arm_a is broken; the worker puts the yellow cube in the blue bowl.
    judge:
      goal:
        - {object: yellow_cube, in: blue_bowl}
      by: {yellow_cube: worker}
      not_by: [arm_a]
  - id: reference-d69
    split: dev
    scene: scenes/kitchen.yaml
    instruction: arm_a can't be used right now; put the cup in the bowl.
    judge:
      goal:
        - {object: cup, in: bowl}
      not_by: [arm_a]
  - id: reference-d70
    split: dev
    scene: ../../examples/scenes/task3.yaml
    instruction: 'Let arm_b do all of it: the cup and the apple go in the drawer.'
    judge:
      goal:
        - {object: cup, in: drawer}
        - {object: apple, in: drawer}
      not_by: [arm_a]
  - id: reference-d71
    split: dev
    scene: scenes/twodrawers.yaml
    instruction: Keep arm_b out of the way and put the plate in the bottom drawer.
    judge:
      goal:
        - {object: plate, in: bottom_drawer}
      not_by: [arm_b]
  - id: reference-d72
    split: dev
    scene: scenes/crew.yaml
    instruction: 'The person must not touch the pear: put it in the box.'
    judge:
      goal:
        - {object: pear, in: box}
      not_by: [worker]
