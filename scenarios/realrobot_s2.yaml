# Real-robot Scenario 2 of §5.5.4 (Figures 5.25-5.29): three Khepera II robots (70 mm,
# 5 cm/s) divide six fixed targets in a 2 m x 2 m arena; R3 fails right after achieving its first task.
# The thesis gives no coordinates; these are ours.
scenario: 1
name: realrobot-s2
mission:
  version: 1
  name: realrobot-s2
  # Pinned to the selection these figures were made with (DPTSS over the simulator's
  # own costs), not the default insertion rule (docs/mission-format.md).
  bid: dptss
  world: {width: 2.0, height: 2.0}
  robots:
    - {id: R1, speed: 0.05, start: [0.2, 0.2]}
    - {id: R2, speed: 0.05, start: [1.0, 0.15]}
    - {id: R3, speed: 0.05, start: [1.8, 0.2]}
  tasks:
    - {id: 0, type: VISIT, relinfo: {location: [0.6, 0.9]}}
    - {id: 1, type: VISIT, relinfo: {location: [0.5, 1.5]}}
    - {id: 2, type: VISIT, relinfo: {location: [1.0, 1.7]}}
    - {id: 3, type: VISIT, relinfo: {location: [1.5, 1.4]}}
    - {id: 4, type: VISIT, relinfo: {location: [1.6, 0.8]}}
    - {id: 5, type: VISIT, relinfo: {location: [1.1, 0.4]}}
bodies: {radius: 0.035, max_force: 0.5, sensor_range: 0.3}
radio: {baud: 9600, buffer_bytes: 1024, frame_bytes: 32, latency: 0.02}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
faults:
  - {kind: crash, robot: R3, after_tasks: 1}
time_limit: 400
