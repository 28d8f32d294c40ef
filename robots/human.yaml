# yaml-language-server: $schema=../schemas/robot.schema.json
# A person working at the table beside the robots (the paper's human-robot
# experiment). Shorter comfortable reach than the arm, and somewhat slower
# at these scripted motions: speed multiplies every skill duration.
osdag: 1
name: human
kind: human
reach: 0.7
skills: [pick, place, handoff, open, close]
speed: 1.3
