# Fig. 7.4 and 7.5 (§7.3): an interrelated mission for three robots with different
# capabilities. Push a box (any robot: all have bumpers), then carry a cylindrical object
# to its destination (only a robot with a gripper: a PICKUP and its DELIVER), then
# inspect the area (only a robot with a camera): each hard-depends on the one before, as
# in Fig. 7.5's graph. Every task consumes one unit of a robot's capacity (reqcs 1).
# The allocation follows the costs and the critical task list (Algorithm 9, §7.2.1):
# the box lies nearest the gripper robot R1, but the PICKUP and DELIVER are critical for
# R1 (P_ct = 1/1: no other robot can do them) and its capacity of 2 is reserved for
# them, so its own cost of the push carries the reservation penalty and it leaves the
# box to the others; of those, the camera robot R2 (capacity 2, one unit reserved for
# its critical INSPECT) is nearer than the bumper-only R3 and pushes the box on cost.
# Positions and capacities are ours.
scenario: 1
name: fig7-4
mission:
  version: 1
  name: fig7-4
  world: {width: 5.0, height: 5.0}
  capabilities: [BUMPER, GRIPPER, CAMERA]
  robots:
    - {id: R1, capabilities: [BUMPER, GRIPPER], speed: 0.1, start: [1.2, 2.0], capacity: 2}
    - {id: R2, capabilities: [BUMPER, CAMERA], speed: 0.1, start: [1.0, 3.2], capacity: 2}
    - {id: R3, capabilities: [BUMPER], speed: 0.1, start: [0.3, 2.5], capacity: 2}
  tasks:
    - {id: 0, type: MOVE, reqcap: [BUMPER],
       relinfo: {object: box1, location: [1.5, 2.5], destination: [3.0, 2.5], reqcs: 1}}
    - {id: 1, type: PICKUP, reqcap: [GRIPPER], deplist: [H0],
       relinfo: {object: cyl1, location: [2.0, 1.0], reqcs: 1}}
    - {id: 2, type: DELIVER, reqcap: [GRIPPER], deplist: [H1],
       relinfo: {object: cyl1, destination: [4.0, 1.5], reqcs: 1}}
    - {id: 3, type: INSPECT, reqcap: [CAMERA], deplist: [H2],
       relinfo: {location: [4.0, 4.0], reqcs: 1}}
world:
  items:
    - {id: cyl1, at: [2.0, 1.0]}
  boxes:
    - {id: box1, at: [1.5, 2.5], size: [0.2, 0.2], mass: 0.05, mu: 0.5}
bodies: {radius: 0.035, max_force: 0.5, sensor_range: 0.3}
radio: {baud: 9600, buffer_bytes: 1024, frame_bytes: 32, latency: 0.02}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
time_limit: 600
