# A straight track along a wall with one sample opening (1.2 m of glass) and an aisle 0.5 m
# wide behind it, after the paper's drive-by experiments.
name: drive_by_glass_05
segments:
  - {from: [0, 0], to: [5, 0], material: wall}
  - {from: [5, 0], to: [6.2, 0], material: glass}
  - {from: [6.2, 0], to: [12, 0], material: wall}
  - {from: [5, 0], to: [5, -0.5], material: wall}
  - {from: [5, -0.5], to: [6.2, -0.5], material: paper}
  - {from: [6.2, -0.5], to: [6.2, 0], material: wall}
  - {from: [0, 0], to: [0, 3], material: wall}
  - {from: [12, 0], to: [12, 3], material: wall}
  - {from: [0, 3], to: [12, 3], material: wall}
sensor: {x: 0.1, y: 0.0, yaw: 0.0}
trajectory:
  speed: 0.4
  waypoints: [[1.0, 1.0], [11.0, 1.0]]
seed: 1
