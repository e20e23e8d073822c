"""Layer 1, the mission: tasks, robots, the world box, mission files and their schemas (§4.2).

Imports nothing of the project but `generated`.
"""
