# The fresh held-out split (issue 23, round 2): Everyday speech: typos, slang, politeness, other nouns.
# Written before anyone tuned on them; not for tuning: score with `osdag eval --split fresh`.
category: everyday
cases:
  - id: everyday-f1
    split: fresh
    scene: ../scenes/kitchen.yaml
    instruction: "Chuck the pear and the apple in the bowl pls"
    judge:
      goal:
        - {object: pear, in: bowl}
        - {object: apple, in: bowl}
  - id: everyday-f2
    split: fresh
    scene: ../../../examples/scenes/task4.yaml
    instruction: "Can u put teh cup in the box"
    judge:
      goal:
        - {object: cup, in: box}
  - id: everyday-f3
    split: fresh
    scene: ../scenes/desk.yaml
    instruction: "Pop the teddy and the car in the basket, ta."
    judge:
      goal:
        - {object: teddy, in: basket}
        - {object: toy_car, in: basket}
  - id: everyday-f4
    split: fresh
    scene: ../scenes/handoff2.yaml
    instruction: "The apple and the banana both go on the plate."
    judge:
      goal:
        - {object: apple, in: plate}
        - {object: banana, in: plate}
  - id: everyday-f5
    split: fresh
    scene: ../scenes/kitchen.yaml
    instruction: "Put the green fruit on the plate."
    judge:
      goal:
        - {object: pear, in: plate}
