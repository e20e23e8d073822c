# The reference scenario of `make demo`: the MTRP mission of examples/missions/mtrp_3x10.yaml
# (3 robots, 10 targets, 5 m x 5 m, §5.5.3) with 70 mm Khepera-like robots on the
# thesis's radio (9600 baud, 1 KiB buffers, §5.5.4). The robots plan by the default
# insertion rule (docs/mission-format.md); R2 fails at t = 18 s, on its way to its second
# target: the others find its task uncertain and re-do it (Plan B, §4.8).
scenario: 1
name: reference
description: MTRP 3x10 with R2 crashing at 18 s.
mission: ../examples/missions/mtrp_3x10.yaml
bodies: {radius: 0.035, max_force: 0.5, sensor_range: 0.3}
radio: {baud: 9600, buffer_bytes: 1024, frame_bytes: 32, latency: 0.02}
timing: {silence: 10, holder_timeout: 12, beacon: 4, heartbeat: 4}
faults:
  - {kind: crash, robot: R2, at: 18}
time_limit: 900
