# Naval mine countermeasures (§6.2-6.3, Figures 6.2-6.4)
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
# (`local_search`: the 40 x 40 ft cells, two camera ranges wide, within 80 ft of where it
# was deployed; four cells, 16 % of the area, from this corner), then, still hearing no
# one, the rings of cells around it, one cell spacing wider each, and identifies what its
# own camera finds; the mission cannot complete (§6.3).
scenario: 1
name: naval-mcm
mission:
  version: 1
  name: naval-mcm
  world: {width: 200, height: 200}
  capabilities: [SIDE_SCAN_SONAR, CAMERA]
  robots:
    - {id: UUV1, capabilities: [SIDE_SCAN_SONAR], speed: 3.0, start: [4, 10]}
    - {id: UUV2, capabilities: [SIDE_SCAN_SONAR], speed: 3.0, start: [7, 10]}
    - {id: UUV3, capabilities: [SIDE_SCAN_SONAR], speed: 3.0, start: [10, 10]}
    - {id: UUV4, capabilities: [SIDE_SCAN_SONAR], speed: 3.0, start: [10, 4]}
    - {id: CR1, capabilities: [CAMERA], speed: 1.5, start: [4, 4]}
    - {id: CR2, capabilities: [CAMERA], speed: 1.5, start: [7, 4]}
  tasks:
    - {id: 0, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 9.1]}}
    - {id: 1, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 9.1]}}
    - {id: 2, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 9.1]}}
    - {id: 3, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 9.1]}}
    - {id: 4, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 9.1]}}
    - {id: 5, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 9.1]}}
    - {id: 6, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 9.1]}}
    - {id: 7, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 9.1]}}
    - {id: 8, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 9.1]}}
    - {id: 9, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 9.1]}}
    - {id: 10, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 9.1]}}
    - {id: 11, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 27.3]}}
    - {id: 12, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 27.3]}}
    - {id: 13, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 27.3]}}
    - {id: 14, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 27.3]}}
    - {id: 15, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 27.3]}}
    - {id: 16, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 27.3]}}
    - {id: 17, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 27.3]}}
    - {id: 18, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 27.3]}}
    - {id: 19, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 27.3]}}
    - {id: 20, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 27.3]}}
    - {id: 21, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 27.3]}}
    - {id: 22, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 45.5]}}
    - {id: 23, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 45.5]}}
    - {id: 24, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 45.5]}}
    - {id: 25, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 45.5]}}
    - {id: 26, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 45.5]}}
    - {id: 27, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 45.5]}}
    - {id: 28, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 45.5]}}
    - {id: 29, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 45.5]}}
    - {id: 30, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 45.5]}}
    - {id: 31, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 45.5]}}
    - {id: 32, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 45.5]}}
    - {id: 33, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 63.6]}}
    - {id: 34, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 63.6]}}
    - {id: 35, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 63.6]}}
    - {id: 36, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 63.6]}}
    - {id: 37, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 63.6]}}
    - {id: 38, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 63.6]}}
    - {id: 39, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 63.6]}}
    - {id: 40, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 63.6]}}
    - {id: 41, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 63.6]}}
    - {id: 42, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 63.6]}}
    - {id: 43, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 63.6]}}
    - {id: 44, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 81.8]}}
    - {id: 45, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 81.8]}}
    - {id: 46, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 81.8]}}
    - {id: 47, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 81.8]}}
    - {id: 48, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 81.8]}}
    - {id: 49, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 81.8]}}
    - {id: 50, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 81.8]}}
    - {id: 51, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 81.8]}}
    - {id: 52, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 81.8]}}
    - {id: 53, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 81.8]}}
    - {id: 54, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 81.8]}}
    - {id: 55, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 100.0]}}
    - {id: 56, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 100.0]}}
    - {id: 57, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 100.0]}}
    - {id: 58, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 100.0]}}
    - {id: 59, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 100.0]}}
    - {id: 60, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 100.0]}}
    - {id: 61, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 100.0]}}
    - {id: 62, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 100.0]}}
    - {id: 63, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 100.0]}}
    - {id: 64, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 100.0]}}
    - {id: 65, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 100.0]}}
    - {id: 66, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 118.2]}}
    - {id: 67, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 118.2]}}
    - {id: 68, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 118.2]}}
    - {id: 69, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 118.2]}}
    - {id: 70, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 118.2]}}
    - {id: 71, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 118.2]}}
    - {id: 72, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 118.2]}}
    - {id: 73, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 118.2]}}
    - {id: 74, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 118.2]}}
    - {id: 75, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 118.2]}}
    - {id: 76, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 118.2]}}
    - {id: 77, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 136.4]}}
    - {id: 78, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 136.4]}}
    - {id: 79, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 136.4]}}
    - {id: 80, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 136.4]}}
    - {id: 81, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 136.4]}}
    - {id: 82, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 136.4]}}
    - {id: 83, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 136.4]}}
    - {id: 84, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 136.4]}}
    - {id: 85, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 136.4]}}
    - {id: 86, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 136.4]}}
    - {id: 87, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 136.4]}}
    - {id: 88, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 154.5]}}
    - {id: 89, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 154.5]}}
    - {id: 90, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 154.5]}}
    - {id: 91, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 154.5]}}
    - {id: 92, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 154.5]}}
    - {id: 93, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 154.5]}}
    - {id: 94, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 154.5]}}
    - {id: 95, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 154.5]}}
    - {id: 96, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 154.5]}}
    - {id: 97, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 154.5]}}
    - {id: 98, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 154.5]}}
    - {id: 99, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 172.7]}}
    - {id: 100, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 172.7]}}
    - {id: 101, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 172.7]}}
    - {id: 102, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 172.7]}}
    - {id: 103, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 172.7]}}
    - {id: 104, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 172.7]}}
    - {id: 105, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 172.7]}}
    - {id: 106, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 172.7]}}
    - {id: 107, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 172.7]}}
    - {id: 108, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 172.7]}}
    - {id: 109, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 172.7]}}
    - {id: 110, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [9.1, 190.9]}}
    - {id: 111, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [27.3, 190.9]}}
    - {id: 112, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [45.5, 190.9]}}
    - {id: 113, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [63.6, 190.9]}}
    - {id: 114, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [81.8, 190.9]}}
    - {id: 115, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [100.0, 190.9]}}
    - {id: 116, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [118.2, 190.9]}}
    - {id: 117, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [136.4, 190.9]}}
    - {id: 118, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [154.5, 190.9]}}
    - {id: 119, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [172.7, 190.9]}}
    - {id: 120, type: VISIT, reqcap: [SIDE_SCAN_SONAR], relinfo: {location: [190.9, 190.9]}}
world:
  mines:
    - {id: m0, at: [14, 12], kind: mine}
    - {id: m1, at: [152.3, 131.1], kind: mine}
    - {id: m2, at: [105.0, 57.6], kind: mine}
    - {id: m3, at: [71.2, 41.7], kind: mine}
    - {id: m4, at: [173.2, 47.8], kind: mine}
    - {id: m5, at: [150.1, 67.7], kind: mine}
    - {id: m6, at: [48.4, 143.8], kind: mine}
    - {id: m7, at: [152.3, 137.1], kind: mine}
    - {id: m8, at: [39.9, 136.5], kind: mine}
    - {id: m9, at: [185.6, 88.3], kind: mine}
    - {id: m10, at: [143.7, 170.5], kind: mine}
    - {id: m11, at: [92.1, 52.7], kind: mine}
    - {id: m12, at: [98.5, 125.3], kind: mine}
    - {id: c13, at: [37.0, 135.2], kind: mine_like}
    - {id: c14, at: [45.6, 111.3], kind: mine_like}
    - {id: c15, at: [147.9, 132.0], kind: mine_like}
    - {id: c16, at: [96.5, 127.3], kind: mine_like}
reach: {VISIT: 6, IDENTIFY: 6}
sensors: {SIDE_SCAN_SONAR: 30, CAMERA: 20}
discover:
  - {sensed: contact, type: IDENTIFY, reqcap: [CAMERA]}
  - {sensed: mine, type: IDENTIFY, reqcap: [CAMERA]}
  - {sensed: mine_like, type: IDENTIFY, reqcap: [CAMERA]}
mcm: {variant: regions, dwell: 10, local_search: 80}
bodies: {radius: 1.0, max_force: 4.0, mass: 1.0, sensor_range: 30}
# The thesis's radio: 9600 baud, 1 KiB buffers. Before the frugal bucket brigade every
# robot re-broadcast every task it knew achieved each `rebroadcast` seconds and this
# radio dropped most of it (docs/radio-budget.md).
radio: {range_m: 150, loss: 0.0, latency: 0.02, baud: 9600, frame_bytes: 32, buffer_bytes: 1024}
timing: {silence: 10, holder_timeout: 12, beacon: 2, rebroadcast: 10}
faults:
  - {kind: crash, robot: UUV3, at: 150}
  - {kind: arrive, robot: UUV4, at: 250}
time_limit: 3000
tick: 0.2
dt: 0.1
