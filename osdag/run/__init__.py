"""Run: executors that drive the dispatcher — the SimPy dry run and people in the loop."""
