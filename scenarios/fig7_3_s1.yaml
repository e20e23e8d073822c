# Fig. 7.3, scenario 1 (§7.3): five robots in a 5 m x 5 m world on the thesis's radio.
# Two robots with grippers pick up two items and deliver them; two robots with bumpers
# each push a light box on its own, at the same time; the fifth robot (a camera, no
# gripper, no bumper) can do none of the tasks and stays idle. Positions are ours.
scenario: 1
name: fig7-3-s1
mission:
  version: 1
  name: fig7-3-s1
  world: {width: 5.0, height: 5.0}
  capabilities: [GRIPPER, BUMPER, CAMERA]
  robots:
    - {id: G1, capabilities: [GRIPPER], speed: 0.1, start: [0.5, 4.0]}
    - {id: G2, capabilities: [GRIPPER], speed: 0.1, start: [0.5, 3.0]}
    - {id: B1, capabilities: [BUMPER], speed: 0.1, start: [0.5, 1.8]}
    - {id: B2, capabilities: [BUMPER], speed: 0.1, start: [0.5, 0.8]}
    - {id: I1, capabilities: [CAMERA], speed: 0.1, start: [4.5, 4.5]}
  tasks:
    - {id: 0, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: item1, location: [1.5, 4.2]}}
    - {id: 1, type: DELIVER, reqcap: [GRIPPER], deplist: [H0],
       relinfo: {object: item1, destination: [4.0, 3.8]}}
    - {id: 2, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: item2, location: [1.5, 3.0]}}
    - {id: 3, type: DELIVER, reqcap: [GRIPPER], deplist: [H2],
       relinfo: {object: item2, destination: [4.0, 3.0]}}
    - {id: 4, type: MOVE, reqcap: [BUMPER],
       relinfo: {object: box1, location: [1.2, 1.8], destination: [3.5, 1.8]}}
    - {id: 5, type: MOVE, reqcap: [BUMPER],
       relinfo: {object: box2, location: [1.2, 0.8], destination: [3.5, 0.8]}}
world:
  items:
    - {id: item1, at: [1.5, 4.2]}
    - {id: item2, at: [1.5, 3.0]}
  boxes:
    - {id: box1, at: [1.2, 1.8], size: [0.2, 0.2], mass: 0.05, mu: 0.5}
    - {id: box2, at: [1.2, 0.8], size: [0.2, 0.2], mass: 0.05, mu: 0.5}
bodies: {radius: 0.035, max_force: 0.5, sensor_range: 0.3}
radio: {baud: 9600, buffer_bytes: 1024, frame_bytes: 32, latency: 0.02}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
time_limit: 600
