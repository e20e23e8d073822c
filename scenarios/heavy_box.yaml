# A heavy box pushed by a two-robot coalition (§7.3): its ground friction (mu m g =
# 0.5 x 0.15 kg x 9.81 = 0.74 N) is more than one robot's 0.5 N motor and less than two.
scenario: 1
name: heavy-box
mission:
  version: 1
  name: heavy-box
  world: {width: 3.0, height: 3.0}
  capabilities: [BUMPER]
  robots:
    - {id: R1, capabilities: [BUMPER], speed: 0.1, start: [0.4, 1.2]}
    - {id: R2, capabilities: [BUMPER], speed: 0.1, start: [0.4, 1.8]}
  tasks:
    - {id: 0, type: MOVE, reqcap: [BUMPER], reqno: 2,
       relinfo: {object: box1, location: [1.0, 1.5], destination: [2.2, 1.5]}}
world:
  boxes:
    - {id: box1, at: [1.0, 1.5], size: [0.2, 0.2], mass: 0.15, mu: 0.5}
bodies: {radius: 0.035, max_force: 0.5, sensor_range: 0.3}
radio: {baud: 9600, buffer_bytes: 1024, frame_bytes: 32, latency: 0.02}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
time_limit: 300
