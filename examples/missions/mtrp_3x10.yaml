# A Multiple Traveling Robot Problem (MTRP) instance like the thesis's experiments
# (Sariel 2007, §5.5.3): 3 robots explore 10 targets in a 5 m x 5 m world. The
# targets are independent, so there are no dependencies; every target needs one
# robot and no special capability. Target positions were drawn once, uniformly in
# [0.3, 4.7]^2 (seed 2007), and are fixed here.
version: 1
name: mtrp-3x10
description: Three robots visit ten independent targets.
world: {width: 5.0, height: 5.0}
capabilities: []

robots:
  - {id: R1, speed: 0.1, start: [0.5, 0.5]}
  - {id: R2, speed: 0.1, start: [2.5, 0.5]}
  - {id: R3, speed: 0.1, start: [4.5, 0.5]}

tasks:
  - {id: 0, type: VISIT, relinfo: {location: [1.19, 3.21]}}
  - {id: 1, type: VISIT, relinfo: {location: [4.11, 4.27]}}
  - {id: 2, type: VISIT, relinfo: {location: [4.07, 2.99]}}
  - {id: 3, type: VISIT, relinfo: {location: [3.39, 1.84]}}
  - {id: 4, type: VISIT, relinfo: {location: [2.71, 1.1]}}
  - {id: 5, type: VISIT, relinfo: {location: [4.39, 0.59]}}
  - {id: 6, type: VISIT, relinfo: {location: [2.37, 4.07]}}
  - {id: 7, type: VISIT, relinfo: {location: [2.86, 0.34]}}
  - {id: 8, type: VISIT, relinfo: {location: [0.63, 3.81]}}
  - {id: 9, type: VISIT, relinfo: {location: [1.47, 4.63]}}
