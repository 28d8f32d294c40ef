"""The command line: one Typer app (`app`) with commands registered by each area."""
