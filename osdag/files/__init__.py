"""Files: reading and writing OSDAG's documents, safely.

Where a plan may point and how files are read (`paths`: the workspace, regular files
only, the size cap), YAML/JSON into JSON-typed data (`document`), the fast schema check
compiled from `schemas/` (`conform`), files into the model (`load`), every limit in one
table (`limits`), atomic writes that never clobber an input, a link or a device
(`atomic`), plans written back (`save`) and importers of public scheduling benchmarks
(`importers`). Nothing here schedules or simulates.
"""
