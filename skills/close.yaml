# yaml-language-server: $schema=../schemas/skill.schema.json
# Close an articulated object (a drawer, a lid): push it shut.
osdag: 1
name: close
needs_destination: false
duration:
  base: 2.5        # seconds
  per_metre: 2.0   # seconds per metre, base to object
preconditions: [hand_empty, object_reachable, object_free]
effects: [close]
