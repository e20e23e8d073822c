# MTRP 3 robots x 10 targets in a 5 m x 5 m world with 70 mm robots (§5.5.3), no faults.
scenario: 1
name: mtrp-3x10
mission: ../examples/missions/mtrp_3x10.yaml
bodies: {radius: 0.035, max_force: 0.5, sensor_range: 0.3}
radio: {baud: 9600, buffer_bytes: 1024, frame_bytes: 32, latency: 0.02}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
time_limit: 600
