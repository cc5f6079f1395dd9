# A museum hall: glass cases with exhibits inside, a mirror wall, aluminium panels, pillars,
# driven around in a loop.
name: museum
segments:
  # outer walls with a mirror wall and two aluminium panels
  - {from: [0, 0], to: [20, 0], material: wall}
  - {from: [20, 0], to: [20, 4], material: wall}
  - {from: [20, 4], to: [20, 7], material: aluminium}
  - {from: [20, 7], to: [20, 12], material: wall}
  - {from: [20, 12], to: [13, 12], material: wall}
  - {from: [13, 12], to: [8, 12], material: mirror}
  - {from: [8, 12], to: [0, 12], material: wall}
  - {from: [0, 12], to: [0, 5], material: wall}
  - {from: [0, 5], to: [0, 3], material: aluminium}
  - {from: [0, 3], to: [0, 0], material: wall}
  # glass case 1 with an exhibit
  - {from: [4, 4], to: [7, 4], material: glass}
  - {from: [7, 4], to: [7, 5.5], material: glass}
  - {from: [7, 5.5], to: [4, 5.5], material: glass}
  - {from: [4, 5.5], to: [4, 4], material: glass}
  - {from: [5.0, 4.5], to: [6.0, 4.5], material: paper}
  - {from: [6.0, 4.5], to: [6.0, 5.0], material: paper}
  - {from: [6.0, 5.0], to: [5.0, 5.0], material: paper}
  - {from: [5.0, 5.0], to: [5.0, 4.5], material: paper}
  # glass case 2
  - {from: [12, 6.5], to: [15, 6.5], material: glass}
  - {from: [15, 6.5], to: [15, 8], material: glass}
  - {from: [15, 8], to: [12, 8], material: glass}
  - {from: [12, 8], to: [12, 6.5], material: glass}
  - {from: [13.2, 7.0], to: [13.8, 7.0], material: paper}
  - {from: [13.8, 7.0], to: [13.8, 7.5], material: paper}
  - {from: [13.8, 7.5], to: [13.2, 7.5], material: paper}
  - {from: [13.2, 7.5], to: [13.2, 7.0], material: paper}
  # pillars
  - {from: [9.8, 3.8], to: [10.2, 3.8], material: wall}
  - {from: [10.2, 3.8], to: [10.2, 4.2], material: wall}
  - {from: [10.2, 4.2], to: [9.8, 4.2], material: wall}
  - {from: [9.8, 4.2], to: [9.8, 3.8], material: wall}
  - {from: [9.8, 8.8], to: [10.2, 8.8], material: wall}
  - {from: [10.2, 8.8], to: [10.2, 9.2], material: wall}
  - {from: [10.2, 9.2], to: [9.8, 9.2], material: wall}
  - {from: [9.8, 9.2], to: [9.8, 8.8], material: wall}
sensor: {x: 0.1, y: 0.0, yaw: 0.0}
trajectory:
  speed: 0.5
  loop: true
  waypoints: [[2.5, 2.0], [17.5, 2.0], [17.5, 10.0], [2.5, 10.0]]
seed: 7
