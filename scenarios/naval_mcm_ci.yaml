# Naval mine countermeasures (§6.2-6.3, Figures 6.2-6.4),
# CI-sized: a 100 x 100 area with 25 waypoints and six objects (naval_mcm.yaml is the
# thesis's 200 x 200 with 121).
# World units are feet. The VISIT tasks are the known waypoints: with `mcm: {variant:
# regions}` (§6.2.1-6.2.2) each UUV (side-scan sonar) cuts the waypoints it believes
# unvisited into one REGION task per UUV it believes active (Eq. 6.1), the regions are
# auctioned, and a UUV visits its region's waypoints in Eq. 6.2 order; a UUV crash or
# arrival makes them cut anew. `variant: waypoints` makes each VISIT a task instead.
# UUVs detect mine-like objects within 30 ft without identifying them; each contact
# becomes an online IDENTIFY task (the `discover` rules, §4.2) that the UUV broadcasts
# and the crawlers execute with their cameras (20 ft; a crawler's camera also finds
# mines by itself), surveying each location for `dwell` seconds (§6.2.3). Mine
# positions are unknown to the robots. UUV3 fails and UUV4 is released late from the
# deployment area (scenario 3, Figure 6.4). Positions are ours.
# With --loss 1 nothing is communicated: every UUV visits every waypoint, and each
# crawler, hearing no one and told of no contact, searches its small area by itself
# (`local_search`: the 40 x 40 ft cells within 40 ft of where it was deployed; one cell,
# 16 % of the area as in naval_mcm.yaml), then, still hearing no one, the rings of cells
# around it, one cell spacing wider each, and identifies what its own camera finds; the
# mission cannot complete (§6.3).
scenario: 1
name: naval-mcm-ci
mission:
  version: 1
  name: naval-mcm-ci
  world: {width: 100, height: 100}
  capabilities: [SIDE_SCAN_SONAR, CAMERA]
  robots:
    - {id: UUV1, capabilities: [SIDE_SCAN_SONAR], speed: 3.0, start: [4, 10]}
    - {id: UUV2, capabilities: [SIDE_SCAN_SONAR], speed: 3.0, start: [7, 10]}
    - {id: UUV3, capabilities: [SIDE_SCAN_SONAR], speed: 3.0, start: [10, 10]}
    - {id: UUV4, capabilities: [SIDE_SCAN_SONAR], speed: 3.0, start: [10, 4]}
    - {id: CR1, capabilities: [CAMERA], speed: 1.5, start: [4, 4]}
    - {id: CR2, capabilities: [CAMERA], speed: 1.5, start: [7, 4]}
  tasks:
    - {id: 0, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [10.0, 10.0]}}
    - {id: 1, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [30.0, 10.0]}}
    - {id: 2, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [50.0, 10.0]}}
    - {id: 3, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [70.0, 10.0]}}
    - {id: 4, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [90.0, 10.0]}}
    - {id: 5, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [10.0, 30.0]}}
    - {id: 6, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [30.0, 30.0]}}
    - {id: 7, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [50.0, 30.0]}}
    - {id: 8, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [70.0, 30.0]}}
    - {id: 9, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [90.0, 30.0]}}
    - {id: 10, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [10.0, 50.0]}}
    - {id: 11, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [30.0, 50.0]}}
    - {id: 12, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [50.0, 50.0]}}
    - {id: 13, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [70.0, 50.0]}}
    - {id: 14, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [90.0, 50.0]}}
    - {id: 15, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [10.0, 70.0]}}
    - {id: 16, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [30.0, 70.0]}}
    - {id: 17, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [50.0, 70.0]}}
    - {id: 18, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [70.0, 70.0]}}
    - {id: 19, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [90.0, 70.0]}}
    - {id: 20, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [10.0, 90.0]}}
    - {id: 21, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [30.0, 90.0]}}
    - {id: 22, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [50.0, 90.0]}}
    - {id: 23, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [70.0, 90.0]}}
    - {id: 24, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [90.0, 90.0]}}
world:
  mines:
    - {id: m0, at: [14, 12], kind: mine}
    - {id: m1, at: [77.4, 15.6], kind: mine}
    - {id: m2, at: [39.6, 49.5], kind: mine}
    - {id: m3, at: [39.1, 93.1], kind: mine}
    - {id: m4, at: [72.5, 77.8], kind: mine}
    - {id: c5, at: [82.1, 47.6], kind: mine_like}
    - {id: c6, at: [23.4, 86.5], kind: mine_like}
reach: {VISIT: 6, IDENTIFY: 6}
sensors: {SIDE_SCAN_SONAR: 30, CAMERA: 20}
discover:
  - {sensed: contact, type: IDENTIFY, reqcap: [CAMERA]}
  - {sensed: mine, type: IDENTIFY, reqcap: [CAMERA]}
  - {sensed: mine_like, type: IDENTIFY, reqcap: [CAMERA]}
mcm: {variant: regions, dwell: 10, local_search: 40}
bodies: {radius: 1.0, max_force: 4.0, mass: 1.0, sensor_range: 30}
# The thesis's radio: 9600 baud, 1 KiB buffers. Before the frugal bucket brigade every
# robot re-broadcast every task it knew achieved each `rebroadcast` seconds and this
# radio dropped most of it (docs/radio-budget.md).
radio: {range_m: 150, loss: 0.0, latency: 0.02, baud: 9600, frame_bytes: 32, buffer_bytes: 1024}
timing: {silence: 10, holder_timeout: 12, beacon: 2, rebroadcast: 10}
faults:
  - {kind: crash, robot: UUV3, at: 38}
  - {kind: arrive, robot: UUV4, at: 60}
time_limit: 1200
tick: 0.2
dt: 0.1
