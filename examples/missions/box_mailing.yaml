# The box-mailing mission of Sariel (2007), §4.2, Figures 4.2-4.3, Tables 4.1-4.2.
#
# Two boxes are moved to a stamping machine and dropped there in a given order; the
# room is cleaned once both boxes have been moved. Box 1 is heavy, so moving and
# dropping it needs two robots (reqno 2). The robots start on the left of a
# 5 m x 5 m room; the thesis gives no coordinates, the positions below are ours.
#
# Capability codes of Table 4.2: 1 = BUMPER, 2 = GRIPPER, 3 = BRUSH (the order of
# `capabilities`). Dependencies use the thesis shorthand: H<id> hard, S<id> soft.
version: 1
name: box-mailing
description: Move two boxes to the stamping machine, drop them in order, clean the room.
world: {width: 5.0, height: 5.0}
capabilities: [BUMPER, GRIPPER, BRUSH]

robots:                                 # Table 4.1
  - id: R1
    capabilities: [BUMPER, GRIPPER]
    speed: 0.1
    start: [0.5, 1.5]
  - id: R2
    capabilities: [BUMPER, GRIPPER, BRUSH]
    speed: 0.1
    start: [0.5, 2.5]
  - id: R3
    capabilities: [BUMPER, GRIPPER]
    speed: 0.1
    start: [0.5, 3.5]

tasks:                                  # Table 4.2
  - id: 0
    type: MOVE
    reqcap: [BUMPER, GRIPPER]
    reqno: 2
    relinfo:                            # location of object 1 and the final destination
      object: box1
      location: [2.0, 1.0]
      destination: [4.2, 2.5]
  - id: 1
    type: MOVE
    reqcap: [BUMPER, GRIPPER]
    deplist: [S0]
    reqno: 1
    relinfo:                            # location of object 2 and the final destination
      object: box2
      location: [2.0, 4.0]
      destination: [4.2, 2.5]
  - id: 2
    type: DROP
    reqcap: [BUMPER, GRIPPER]
    deplist: [H0]
    reqno: 2
    relinfo:                            # location of object 1 (moved by task 0)
      object: box1
      location: [4.2, 2.5]
  - id: 3
    type: DROP
    reqcap: [BUMPER, GRIPPER]
    deplist: [H1, H2]
    reqno: 1
    relinfo:                            # location of object 2 (moved by task 1)
      object: box2
      location: [4.2, 2.5]
  - id: 4
    type: CLEAN
    reqcap: [BRUSH]
    deplist: [H0, H1]
    reqno: 1
    relinfo:                            # cleaned portion of the environment: the room
      area: [[0.0, 0.0], [5.0, 0.0], [5.0, 5.0], [0.0, 5.0]]
    precinfo: {state: available}
