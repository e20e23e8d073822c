"""Layer 4, headless runs: the kinematic stand-in, the in-memory network, team runs, the
spec's invariants on real agents, the fuzz sandbox and its random schedules.

Imports the layers below it (`runtime`, `planning`, `mission`) and `generated`.
"""
