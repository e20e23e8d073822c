# A Navy homeland security mission (§6.4, Figures 6.5-6.8): three AUVs protect the
# deployment ship at (50, 5) by searching the harbour in three regions (COVER) and by a
# spiral search with a deadline around a reported contact (SEARCH, §5.4). A hostile
# diver loops through the harbour; the first AUV whose camera sees it creates an online
# INTERCEPT task (the `discover` rule), auctioned on the expected time to intercept
# (Table 6.2) and achieved when an AUV catches the diver. The diver's weapon damages
# the AUVs that come within 8 ft; each damaged AUV gets a REPAIR task at the ship, which
# costs any other AUV a penalty so the damaged one does it. World units are feet;
# positions are ours. The regions keep 3 ft off the world's edge: a sweep point on the
# edge itself is never reached (GoTo has no stall check).
scenario: 1
name: homeland-security
mission:
  version: 1
  name: homeland-security
  world: {width: 100, height: 100}
  capabilities: [SIDE_SCAN_SONAR, CAMERA]
  robots:
    - {id: R1, capabilities: [SIDE_SCAN_SONAR, CAMERA], speed: 3.0, start: [45, 5]}
    - {id: R2, capabilities: [SIDE_SCAN_SONAR, CAMERA], speed: 3.0, start: [50, 5]}
    - {id: R3, capabilities: [SIDE_SCAN_SONAR, CAMERA], speed: 3.0, start: [55, 5]}
  tasks:
    - {id: 0, type: COVER, reqcap: [SIDE_SCAN_SONAR],
       relinfo: {area: [[3, 10], [33, 10], [33, 97], [3, 97]]}}
    - {id: 1, type: COVER, reqcap: [SIDE_SCAN_SONAR],
       relinfo: {area: [[33, 10], [67, 10], [67, 97], [33, 97]]}}
    - {id: 2, type: COVER, reqcap: [SIDE_SCAN_SONAR],
       relinfo: {area: [[67, 10], [97, 10], [97, 97], [67, 97]]}}
    - {id: 3, type: SEARCH, reqcap: [CAMERA], deplist: [S0, S1, S2],
       relinfo: {location: [50, 30]}}
world:
  divers:
    - {id: diver1, path: [[80, 90], [20, 60], [60, 40]], speed: 1.0, weapon_range: 8}
discover:
  - {sensed: diver, type: INTERCEPT, reqcap: [CAMERA]}
reach: {REPAIR: 4}
search_deadline: 40
sensors: {SIDE_SCAN_SONAR: 30, CAMERA: 20}
bodies: {radius: 1.0, max_force: 4.0, mass: 1.0, sensor_range: 10}
radio: {range_m: 150, loss: 0.0, latency: 0.02, baud: 9600, frame_bytes: 32, buffer_bytes: 1024}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
time_limit: 900
tick: 0.2
dt: 0.1
