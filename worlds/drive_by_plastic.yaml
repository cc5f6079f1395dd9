# A straight track along a wall with one sample opening (1.2 m of plastic) and an aisle 1.1 m
# wide behind it, after the paper's drive-by experiments.
name: drive_by_plastic
segments:
  - {from: [0, 0], to: [5, 0], material: wall}
  - {from: [5, 0], to: [6.2, 0], material: plastic}
  - {from: [6.2, 0], to: [12, 0], material: wall}
  - {from: [5, 0], to: [5, -1.1], material: wall}
  - {from: [5, -1.1], to: [6.2, -1.1], material: paper}
  - {from: [6.2, -1.1], to: [6.2, 0], material: wall}
  - {from: [0, 0], to: [0, 3], material: wall}
  - {from: [12, 0], to: [12, 3], material: wall}
  - {from: [0, 3], to: [12, 3], material: wall}
sensor: {x: 0.1, y: 0.0, yaw: 0.0}
trajectory:
  speed: 0.4
  waypoints: [[1.0, 1.0], [11.0, 1.0]]
seed: 1
