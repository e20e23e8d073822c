# The box-mailing mission (Tables 4.1-4.2, examples/missions/box_mailing.yaml): box 1
# is heavy (two robots push it), box 2 light; both go to the stamping machine, are
# dropped there in order, and the room is cleaned with the brush.
scenario: 1
name: box-mailing
mission: ../examples/missions/box_mailing.yaml
world:
  boxes:
    - {id: box1, at: [2.0, 1.0], size: [0.2, 0.2], mass: 0.15, mu: 0.5}
    - {id: box2, at: [2.0, 4.0], size: [0.15, 0.15], mass: 0.05, mu: 0.5}
bodies: {radius: 0.035, max_force: 0.5, sensor_range: 1.0}
radio: {baud: 9600, buffer_bytes: 1024, frame_bytes: 32, latency: 0.02}
timing: {silence: 10, holder_timeout: 12, beacon: 2}
time_limit: 900
