# my own sentences (round 3, third set), tried on the reader before any rule for them
# (the two that failed are written here first)
category: sequence5
cases:
  - {id: t-r3q1, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "The apple goes in the box, and the cup goes in after the apple.", judge: {goal: [{object: apple, in: box}, {object: cup, in: box}], order: [[apple, cup]]}}
  - {id: t-r3q2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Only once the cup is in the box should you put the apple in.", judge: {goal: [{object: cup, in: box}, {object: apple, in: box}], order: [[cup, apple]]}}
  - {id: t-r3q3, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the banana in the box, but not before the apple.", judge: {goal: [{object: banana, in: box}, {object: apple, in: box}], order: [[apple, banana]]}}
  - {id: t-r3q4, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the cup in the box last, after the banana and the apple.", judge: {goal: [{object: cup, in: box}, {object: banana, in: box}, {object: apple, in: box}], order: [[banana, cup], [apple, cup]]}}
  - {id: t-r3q5, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple in the box and then, once it is in, the banana.", judge: {goal: [{object: apple, in: box}, {object: banana, in: box}], order: [[apple, banana]]}}
  - {id: t-r3q6, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "The banana must be the last thing you put in the box; put the apple and the banana in the box.", judge: {goal: [{object: apple, in: box}, {object: banana, in: box}], order: [[apple, banana]]}}
