# yaml-language-server: $schema=../schemas/robot.schema.json
# A tabletop manipulator like a Franka Emika Panda: about 0.85 m of reach
# from the base, a parallel gripper, one object in hand at a time.
osdag: 1
name: arm
kind: manipulator
reach: 0.85
skills: [pick, place, open, close, handoff]
speed: 1.0
