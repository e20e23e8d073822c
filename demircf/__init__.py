"""DEMiR-CF: Distributed and Efficient Multi-Robot Cooperation Framework (Sariel, 2007)."""

__version__ = "0.1.0"
