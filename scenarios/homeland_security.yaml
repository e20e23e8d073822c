# A Navy homeland security mission (§6.4, Figures 6.5-6.8), with the thesis's three AUVs.
# The mission starts as one Search task (reqno 1) over the harbour in front of the
# deployment ship at (50, 5) (Fig. 6.5). No robot takes it alone: its interest points are
# cut into one instance task per AUV able to search (Search 1-3 of Fig. 6.6; Eq. 6.1,
# 6.2), auctioned like the MCM survey's regions, and each AUV searches its own. A hostile
# diver loops through the harbour; the first AUV whose camera sees it creates an online
# INTERCEPT task (the `discover` rule), auctioned on the expected time to intercept
# (Table 6.2) and achieved when an AUV catches the diver. The diver's weapon has one
# shot, at the first AUV within 8 ft (Fig. 6.7: R2 is shot): the damaged AUV gives its
# instance up and returns to the ship for a REPAIR task. Whenever an AUV leaves the
# search (damaged, intercepting) or comes back to it, the instances are cut anew over
# what is still unsearched among the AUVs searching. The radio is the thesis's (9600
# baud, 1 KiB buffers). World units are feet; positions are ours.
scenario: 1
name: homeland-security
mission:
  version: 1
  name: homeland-security
  world: {width: 100, height: 100}
  capabilities: [SIDE_SCAN_SONAR, CAMERA]
  robots:
    - {id: R1, capabilities: [SIDE_SCAN_SONAR, CAMERA], speed: 3.0, start: [40, 5]}
    - {id: R2, capabilities: [SIDE_SCAN_SONAR, CAMERA], speed: 3.0, start: [47, 5]}
    - {id: R3, capabilities: [SIDE_SCAN_SONAR, CAMERA], speed: 3.0, start: [54, 5]}
  tasks:
    - {id: 0, type: SEARCH, reqcap: [SIDE_SCAN_SONAR], reqno: 1,
       relinfo: {area: [[0, 10], [100, 10], [100, 90], [0, 90]]}}
world:
  divers:
    - {id: diver1, path: [[80, 90], [20, 60], [60, 40]], speed: 1.0, weapon_range: 8, shots: 1}
controllers: {SEARCH: search}
discover:
  - {sensed: diver, type: INTERCEPT, reqcap: [CAMERA]}
reach: {REPAIR: 4}
sensors: {SIDE_SCAN_SONAR: 30, CAMERA: 20}
bodies: {radius: 1.0, max_force: 4.0, mass: 1.0, sensor_range: 10}
radio: {range_m: 150, loss: 0.0, latency: 0.02, baud: 9600, frame_bytes: 32, buffer_bytes: 1024}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
time_limit: 900
tick: 0.2
dt: 0.1
