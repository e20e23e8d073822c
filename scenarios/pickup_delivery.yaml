# Pick-up and delivery with 20 tasks (Chapter 7; the 2 x 2 example mission is
# examples/missions/pickup_delivery.json): three carriers pick up ten parcels on the
# left of a 5 m x 5 m room and deliver them on the right. Each DELIVER hard-depends on
# its PICKUP; a PICKUP leaves the parcel in the gripper, and when another robot wins the
# DELIVER the holder puts the parcel down for it (sim/runner.py). Positions are ours.
scenario: 1
name: pickup-delivery-20
mission:
  version: 1
  name: pickup-delivery-20
  world: {width: 5.0, height: 5.0}
  capabilities: [GRIPPER]
  robots:
    - {id: C1, capabilities: [GRIPPER], speed: 0.15, start: [0.3, 1.0]}
    - {id: C2, capabilities: [GRIPPER], speed: 0.15, start: [0.3, 2.5]}
    - {id: C3, capabilities: [GRIPPER], speed: 0.15, start: [0.3, 4.0]}
  tasks:
    - {id: 0, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: p1, location: [2.23, 3.28]}}
    - {id: 1, type: DELIVER, reqcap: [GRIPPER], deplist: [H0],
       relinfo: {object: p1, destination: [4.23, 4.2]}}
    - {id: 2, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: p2, location: [1.07, 3.07]}}
    - {id: 3, type: DELIVER, reqcap: [GRIPPER], deplist: [H2],
       relinfo: {object: p2, destination: [4.45, 4.06]}}
    - {id: 4, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: p3, location: [1.63, 1.11]}}
    - {id: 5, type: DELIVER, reqcap: [GRIPPER], deplist: [H4],
       relinfo: {object: p3, destination: [3.66, 4.57]}}
    - {id: 6, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: p4, location: [0.79, 1.74]}}
    - {id: 7, type: DELIVER, reqcap: [GRIPPER], deplist: [H6],
       relinfo: {object: p4, destination: [4.52, 2.29]}}
    - {id: 8, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: p5, location: [0.98, 1.73]}}
    - {id: 9, type: DELIVER, reqcap: [GRIPPER], deplist: [H8],
       relinfo: {object: p5, destination: [4.45, 1.81]}}
    - {id: 10, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: p6, location: [1.37, 3.04]}}
    - {id: 11, type: DELIVER, reqcap: [GRIPPER], deplist: [H10],
       relinfo: {object: p6, destination: [4.29, 2.47]}}
    - {id: 12, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: p7, location: [0.75, 2.81]}}
    - {id: 13, type: DELIVER, reqcap: [GRIPPER], deplist: [H12],
       relinfo: {object: p7, destination: [3.06, 0.8]}}
    - {id: 14, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: p8, location: [0.94, 3.31]}}
    - {id: 15, type: DELIVER, reqcap: [GRIPPER], deplist: [H14],
       relinfo: {object: p8, destination: [3.45, 3.3]}}
    - {id: 16, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: p9, location: [0.89, 0.89]}}
    - {id: 17, type: DELIVER, reqcap: [GRIPPER], deplist: [H16],
       relinfo: {object: p9, destination: [3.04, 3.36]}}
    - {id: 18, type: PICKUP, reqcap: [GRIPPER], relinfo: {object: p10, location: [2.15, 1.32]}}
    - {id: 19, type: DELIVER, reqcap: [GRIPPER], deplist: [H18],
       relinfo: {object: p10, destination: [3.38, 0.45]}}
world:
  items:
    - {id: p1, at: [2.23, 3.28]}
    - {id: p2, at: [1.07, 3.07]}
    - {id: p3, at: [1.63, 1.11]}
    - {id: p4, at: [0.79, 1.74]}
    - {id: p5, at: [0.98, 1.73]}
    - {id: p6, at: [1.37, 3.04]}
    - {id: p7, at: [0.75, 2.81]}
    - {id: p8, at: [0.94, 3.31]}
    - {id: p9, at: [0.89, 0.89]}
    - {id: p10, at: [2.15, 1.32]}
bodies: {radius: 0.035, max_force: 0.5, sensor_range: 0.3}
radio: {baud: 9600, buffer_bytes: 1024, frame_bytes: 32, latency: 0.02}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
time_limit: 900
