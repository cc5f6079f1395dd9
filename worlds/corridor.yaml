# An office corridor 24 m long and 2.4 m wide: a mirror set flush into the south wall, a glass
# partition to an office on the north side, a polished aluminium door, a glass door at the east
# end with a lobby behind it. Driven to the end and back, so every element is passed twice at
# 1 to 1.4 m and seen at grazing incidence from far along the corridor.
name: corridor
segments:
  # south wall with a flush mirror and an aluminium door
  - {from: [0, 0], to: [6, 0], material: wall}
  - {from: [6, 0], to: [7.5, 0], material: mirror}
  - {from: [7.5, 0], to: [16, 0], material: wall}
  - {from: [16, 0], to: [17, 0], material: aluminium}
  - {from: [17, 0], to: [24, 0], material: wall}
  # east end: a glass door into a lobby
  - {from: [24, 0], to: [24, 0.7], material: wall}
  - {from: [24, 0.7], to: [24, 1.7], material: glass}
  - {from: [24, 1.7], to: [24, 2.4], material: wall}
  - {from: [24, 0], to: [27, 0], material: wall}
  - {from: [27, 0], to: [27, 2.4], material: wall}
  - {from: [27, 2.4], to: [24, 2.4], material: wall}
  # north wall with a glass partition to an office
  - {from: [24, 2.4], to: [14, 2.4], material: wall}
  - {from: [14, 2.4], to: [11, 2.4], material: glass}
  - {from: [11, 2.4], to: [0, 2.4], material: wall}
  - {from: [0, 2.4], to: [0, 0], material: wall}
  - {from: [11, 2.4], to: [11, 5.4], material: wall}
  - {from: [11, 5.4], to: [14, 5.4], material: wall}
  - {from: [14, 5.4], to: [14, 2.4], material: wall}
  # a desk in the office
  - {from: [12, 4.2], to: [13.2, 4.2], material: paper}
  - {from: [13.2, 4.2], to: [13.2, 4.8], material: paper}
  - {from: [13.2, 4.8], to: [12, 4.8], material: paper}
  - {from: [12, 4.8], to: [12, 4.2], material: paper}
  # a cabinet in the corridor
  - {from: [20, 2.0], to: [21, 2.0], material: wall}
  - {from: [21, 2.0], to: [21, 2.4], material: wall}
  - {from: [20, 2.4], to: [20, 2.0], material: wall}
sensor: {x: 0.1, y: 0.0, yaw: 0.0}
trajectory:
  speed: 0.5
  loop: true
  waypoints: [[1.5, 1.4], [22.5, 1.4], [22.5, 1.0], [1.5, 1.0]]
seed: 11
