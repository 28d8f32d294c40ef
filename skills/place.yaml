# yaml-language-server: $schema=../schemas/skill.schema.json
# Put the held object into/onto the destination (a bowl, a box, a drawer).
# Duration grows with the distance from the robot base to the destination.
osdag: 1
name: place
needs_destination: true
duration:
  base: 2.0        # seconds
  per_metre: 2.0   # seconds per metre, base to destination
preconditions: [holding_object, destination_reachable, destination_open, object_free]
effects: [release]
