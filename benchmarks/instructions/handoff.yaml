# Moves the layout makes into hand-overs (no robot reaches both ends).
category: handoff
cases:
  - id: handoff-d1
    split: dev
    scene: scenes/handoff2.yaml
    instruction: Put the apple into the basket.
    judge:
      goal:
        - {object: apple, in: basket}
  - id: handoff-d2
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the red cube into the red bowl.
    judge:
      goal:
        - {object: red_cube, in: red_bowl}
  - id: handoff-d3
    split: dev
    scene: scenes/chain3.yaml
    instruction: Put the blue cube into the basket.
    judge:
      goal:
        - {object: blue_cube, in: basket}
  - id: handoff-d4
    split: dev
    scene: scenes/handoff2.yaml
    instruction: Put the cup into the box.
    judge:
      goal:
        - {object: cup, in: box}
  - id: handoff-t1
    split: test
    scene: scenes/handoff2.yaml
    instruction: Put the apple and the banana into the basket.
    judge:
      goal:
        - {object: apple, in: basket}
        - {object: banana, in: basket}
  - id: handoff-t2
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the yellow cube in the yellow bowl and the red cube in the red bowl.
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
        - {object: red_cube, in: red_bowl}
  - id: handoff-t3
    split: test
    scene: scenes/chain3.yaml
    instruction: Move the red cube to the basket and the yellow cube to the bowl.
    judge:
      goal:
        - {object: red_cube, in: basket}
        - {object: yellow_cube, in: bowl}
  - id: handoff-t4
    split: test
    scene: scenes/handoff2.yaml
    instruction: Put the banana on the plate, then put the cup in the box.
    judge:
      goal:
        - {object: banana, in: plate}
        - {object: cup, in: box}
      order: [[banana, cup]]
  - id: handoff-t5
    split: test
    scene: ../../examples/scenes/task5.yaml
    instruction: Put the yellow cube into its bowl.
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
  # round 3 (h23dev): a hand-over asked for in other words — "needs to end up in",
  # a question with "Hand it across if you must"
  - id: handoff-d5
    split: dev
    scene: scenes/handoff2.yaml
    instruction: The banana needs to end up in the basket.
    judge:
      goal:
        - {object: banana, in: basket}
  - id: handoff-d6
    split: dev
    scene: ../../examples/scenes/task5.yaml
    instruction: Could the yellow cube go in the yellow bowl? Hand it across if you must.
    judge:
      goal:
        - {object: yellow_cube, in: yellow_bowl}
  # Round 3, second part (h23dev2): hand-overs that only a robot restriction forces (the
  # excluded robot would reach both ends; the two left meet at their bases' midpoint).
  - id: handoff-d7
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: arm_c is offline. Put the purple cube in the purple bowl.
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
      not_by: [arm_c]
  - id: handoff-d8
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: Put the orange cube in the orange bowl without arm_c.
    judge:
      goal:
        - {object: orange_cube, in: orange_bowl}
      not_by: [arm_c]
  - id: handoff-d9
    split: dev
    scene: ../../examples/scenes/task2.yaml
    instruction: 'No robot but arm_a and arm_b may work today: sort the purple and orange cubes into their bowls.'
    judge:
      goal:
        - {object: purple_cube, in: purple_bowl}
        - {object: orange_cube, in: orange_bowl}
      not_by: [arm_c]
  - id: handoff-d10
    split: dev
    scene: scenes/crew.yaml
    instruction: The person has gone home, so let the robots put the apple on the plate.
    judge:
      goal:
        - {object: apple, in: plate}
      not_by: [worker]
  - id: handoff-d11
    split: dev
    scene: scenes/crew.yaml
    instruction: No humans, please — the apple goes on the plate.
    judge:
      goal:
        - {object: apple, in: plate}
      not_by: [worker]
