# my own impossible or ambiguous requests: the right answer is a question naming the phrase
category: question2
cases:
  - {id: t-qq1, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the blocks in the bowl.", judge: {expect: question, phrase: bowl}}
  - {id: t-qq2, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the pear in the box.", judge: {expect: question, phrase: pear}}
  - {id: t-qq3, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Stack the cubes.", judge: {expect: question, phrase: stack}}
  - {id: t-qq4, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the apple on the table.", judge: {expect: question, phrase: table}}
  - {id: t-qq5, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Bring me the apple.", judge: {expect: question, phrase: me}}
  - {id: t-qq6, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Throw away the banana.", judge: {expect: question, phrase: away}}
  - {id: t-qq7, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the blue cube in the red box.", judge: {expect: question, phrase: box}}
  - {id: t-qq8, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Give the worker the red cube.", judge: {expect: question, phrase: worker}}
  - {id: t-qq9, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the cup in the drawer.", judge: {expect: question, phrase: drawer}}
  - {id: t-qq10, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the biggest cube in the red bowl.", judge: {expect: question, phrase: biggest}}
  - {id: t-qq11, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put a cube in the red bowl.", judge: {expect: question, phrase: cube}}
  - {id: t-qq12, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put some cubes in the red bowl.", judge: {expect: question, phrase: cubes}}
  - {id: t-qq13, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the red bowl and the red cube in the blue bowl.", judge: {expect: question, phrase: red cube}}
  - {id: t-qq14, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the orange cube in the blue bowl.", judge: {expect: question, phrase: orange}}
  - {id: t-qq15, split: dev, scene: ../../examples/scenes/task3.yaml, instruction: "Put the cup in the box.", judge: {expect: question, phrase: box}}
  - {id: t-qq16, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Put the red cube in the blue bowl and leave the red cube where it is.", judge: {expect: question, phrase: red cube}}
  - {id: t-qq17, split: dev, scene: ../../examples/scenes/task1.yaml, instruction: "Sort three of the cubes.", judge: {expect: question, phrase: three}}
  - {id: t-qq18, split: dev, scene: ../../examples/scenes/task4.yaml, instruction: "Put the fruit in the basket.", judge: {expect: question, phrase: basket}}
