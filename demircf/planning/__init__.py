"""Layer 2, planning: costs, routes, team plans, survey regions, objectives (§5.2, §6.2).

Imports `demircf.mission` only (and `generated`).
"""
