# yaml-language-server: $schema=../../schemas/sweep.schema.json
# Three policies × two noise levels × five seeds on two shipped plans: 60 dry runs,
# a few seconds.   osdag sweep examples/sweeps/policies.yaml -o /tmp/policies
osdag: 1
name: policies
description: online vs fixed vs sequential scheduling under duration noise
run: simulate
plans: [../../plans/task1.yaml, ../../plans/task5.yaml]
axes:
  policy: [online, fixed, sequential]
  noise: [0, 10]
  seed: {from: 0, count: 5}
