# A room with a glass pane (a niche 1.1 m behind it) and a mirror, as in the first experiment
# of Koch et al. (2016). Metres, map frame.
name: experiment1
segments:
  - {from: [0, 0], to: [3, 0], material: wall}
  - {from: [3, 0], to: [4.5, 0], material: glass}
  - {from: [4.5, 0], to: [8, 0], material: wall}
  - {from: [3, 0], to: [3, -1.1], material: wall}
  - {from: [3, -1.1], to: [4.5, -1.1], material: paper}
  - {from: [4.5, -1.1], to: [4.5, 0], material: wall}
  - {from: [8, 0], to: [8, 6], material: wall}
  - {from: [8, 6], to: [5.5, 6], material: wall}
  - {from: [5.5, 6], to: [4, 6], material: mirror}
  - {from: [4, 6], to: [0, 6], material: wall}
  - {from: [0, 6], to: [0, 0], material: wall}
  # a pillar in the room
  - {from: [6.0, 3.0], to: [6.4, 3.0], material: paper}
  - {from: [6.4, 3.0], to: [6.4, 3.4], material: paper}
  - {from: [6.4, 3.4], to: [6.0, 3.4], material: paper}
  - {from: [6.0, 3.4], to: [6.0, 3.0], material: paper}
sensor: {x: 0.1, y: 0.0, yaw: 0.0}
trajectory:
  speed: 0.4
  loop: true
  waypoints: [[1.5, 2.0], [5.0, 2.0], [5.0, 4.2], [1.5, 4.2]]
seed: 1
