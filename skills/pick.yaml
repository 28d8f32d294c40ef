# yaml-language-server: $schema=../schemas/skill.schema.json
# Grasp an object: approach, close the gripper, lift.
# Duration grows with the distance from the robot base to the object.
osdag: 1
name: pick
needs_destination: false
duration:
  base: 2.0        # seconds
  per_metre: 2.0   # seconds per metre, base to object
preconditions: [hand_empty, object_reachable, object_free]
effects: [grasp]
