# yaml-language-server: $schema=../schemas/skill.schema.json
# Give the held object to another robot: the destination is the receiving
# robot's id; the object is released at the handoff point (the scene's
# `handoffs:` entry, else the midpoint of the two bases), where the receiver
# then picks it. Slower base time than a place: the hand-over is careful.
osdag: 1
name: handoff
needs_destination: true
duration:
  base: 2.5        # seconds
  per_metre: 1.0   # seconds per metre, base to handoff point
preconditions: [holding_object, destination_reachable, object_free]
effects: [release]
