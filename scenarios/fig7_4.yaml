# Fig. 7.4 and 7.5 (§7.3): an interrelated mission for three robots with different
# capabilities. Push a box (any robot: all have bumpers), then carry a cylindrical object
# to its destination (only a robot with a gripper: a PICKUP and its DELIVER), then
# inspect the area (only a robot with a camera): each hard-depends on the one before, as
# in Fig. 7.5's graph. Any robot may push the box; it lies nearest the bumper-only R3,
# which takes it on cost (DPTSS over the simulator's costs, §4.5), and the gripper robot
# R1 and the camera robot R2 each take the tasks only they can do. Positions are ours.
scenario: 1
name: fig7-4
mission:
  version: 1
  name: fig7-4
  world: {width: 5.0, height: 5.0}
  capabilities: [BUMPER, GRIPPER, CAMERA]
  robots:
    - {id: R1, capabilities: [BUMPER, GRIPPER], speed: 0.1, start: [1.0, 1.5]}
    - {id: R2, capabilities: [BUMPER, CAMERA], speed: 0.1, start: [1.0, 3.5]}
    - {id: R3, capabilities: [BUMPER], speed: 0.1, start: [0.4, 2.5]}
  tasks:
    - {id: 0, type: MOVE, reqcap: [BUMPER],
       relinfo: {object: box1, location: [1.5, 2.5], destination: [3.0, 2.5]}}
    - {id: 1, type: PICKUP, reqcap: [GRIPPER], deplist: [H0],
       relinfo: {object: cyl1, location: [2.0, 1.0]}}
    - {id: 2, type: DELIVER, reqcap: [GRIPPER], deplist: [H1],
       relinfo: {object: cyl1, destination: [4.0, 1.5]}}
    - {id: 3, type: INSPECT, reqcap: [CAMERA], deplist: [H2],
       relinfo: {location: [4.0, 4.0]}}
world:
  items:
    - {id: cyl1, at: [2.0, 1.0]}
  boxes:
    - {id: box1, at: [1.5, 2.5], size: [0.2, 0.2], mass: 0.05, mu: 0.5}
bodies: {radius: 0.035, max_force: 0.5, sensor_range: 0.3}
radio: {baud: 9600, buffer_bytes: 1024, frame_bytes: 32, latency: 0.02}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
time_limit: 600
