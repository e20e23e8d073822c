"""Layer 3, the robot: `RobotAgent`, its guards and spec operators, auctions, coalitions,
messages, hooks, the `Transport` seam, DPTSS and rough schedules, traces (chapter 4).

Imports `demircf.mission`, `demircf.planning` and `generated`; never the simulator.
"""
