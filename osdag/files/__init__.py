"""Files: reading and writing OSDAG's documents.

Safe YAML/JSON reading with line numbers (`load`), the fast schema check compiled from
`schemas/` (`conform`), writing plans back (`save`) and importers of public scheduling
benchmarks (`importers`). Nothing here schedules or simulates.
"""
