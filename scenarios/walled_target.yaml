# A walled-in target (§5.5.3): target 2 lies inside a closed square of walls, so the
# robot that executes it finds no way there and reports it UNACHIEVABLE; the team
# finishes the other targets.
scenario: 1
name: walled-target
mission:
  version: 1
  name: walled-target
  world: {width: 5.0, height: 5.0}
  robots:
    - {id: R1, speed: 0.1, start: [0.5, 0.5]}
    - {id: R2, speed: 0.1, start: [4.5, 0.5]}
  tasks:
    - {id: 0, type: VISIT, relinfo: {location: [1.0, 4.0]}}
    - {id: 1, type: VISIT, relinfo: {location: [4.0, 4.0]}}
    - {id: 2, type: VISIT, relinfo: {location: [2.5, 2.5]}}
world:
  obstacles:
    - {rect: [2.0, 2.0, 3.0, 2.1]}
    - {rect: [2.0, 2.9, 3.0, 3.0]}
    - {rect: [2.0, 2.0, 2.1, 3.0]}
    - {rect: [2.9, 2.0, 3.0, 3.0]}
bodies: {radius: 0.035, max_force: 0.5, sensor_range: 0.3}
radio: {baud: 9600, buffer_bytes: 1024, frame_bytes: 32, latency: 0.02}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
time_limit: 300
