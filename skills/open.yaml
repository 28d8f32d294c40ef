# yaml-language-server: $schema=../schemas/skill.schema.json
# Open an articulated object (a drawer, a lid): grasp the handle, pull, let go.
osdag: 1
name: open
needs_destination: false
duration:
  base: 3.0        # seconds
  per_metre: 2.0   # seconds per metre, base to object
preconditions: [hand_empty, object_reachable, object_free]
effects: [open]
