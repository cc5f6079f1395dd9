# An exhibition hall 16 x 14 m: a glass display case (four short panes) with an object inside,
# a mirror on the far north wall seen only from several metres away, a free-standing mirror at
# an angle with a diffuse back, a clear plastic screen, a polished aluminium panel, pillars.
# Driven around the case in a loop at 2 to 4 m.
name: hall
segments:
  # outer walls: mirror on the far north wall, aluminium panel on the west wall
  - {from: [0, 0], to: [16, 0], material: wall}
  - {from: [16, 0], to: [16, 14], material: wall}
  - {from: [16, 14], to: [9, 14], material: wall}
  - {from: [9, 14], to: [7, 14], material: mirror}
  - {from: [7, 14], to: [0, 14], material: wall}
  - {from: [0, 14], to: [0, 8], material: wall}
  - {from: [0, 8], to: [0, 6.5], material: aluminium}
  - {from: [0, 6.5], to: [0, 0], material: wall}
  # the display case, 1.2 x 0.8 m, with an object inside
  - {from: [7.4, 5.6], to: [8.6, 5.6], material: glass}
  - {from: [8.6, 5.6], to: [8.6, 6.4], material: glass}
  - {from: [8.6, 6.4], to: [7.4, 6.4], material: glass}
  - {from: [7.4, 6.4], to: [7.4, 5.6], material: glass}
  - {from: [7.8, 5.85], to: [8.2, 5.85], material: paper}
  - {from: [8.2, 5.85], to: [8.2, 6.15], material: paper}
  - {from: [8.2, 6.15], to: [7.8, 6.15], material: paper}
  - {from: [7.8, 6.15], to: [7.8, 5.85], material: paper}
  # a free-standing mirror at an angle, its back diffuse
  - {from: [12.0, 2.0], to: [13.0, 3.0], material: mirror}
  - {from: [13.02, 2.98], to: [12.02, 1.98], material: wall}
  # a clear plastic screen with a bench behind it
  - {from: [3.0, 10.5], to: [5.0, 10.5], material: plastic}
  - {from: [3.2, 11.5], to: [4.8, 11.5], material: paper}
  # pillars
  - {from: [4.8, 3.8], to: [5.2, 3.8], material: wall}
  - {from: [5.2, 3.8], to: [5.2, 4.2], material: wall}
  - {from: [5.2, 4.2], to: [4.8, 4.2], material: wall}
  - {from: [4.8, 4.2], to: [4.8, 3.8], material: wall}
  - {from: [10.8, 8.8], to: [11.2, 8.8], material: wall}
  - {from: [11.2, 8.8], to: [11.2, 9.2], material: wall}
  - {from: [11.2, 9.2], to: [10.8, 9.2], material: wall}
  - {from: [10.8, 9.2], to: [10.8, 8.8], material: wall}
sensor: {x: 0.1, y: 0.0, yaw: 0.0}
trajectory:
  speed: 0.5
  loop: true
  waypoints: [[3.0, 2.0], [13.5, 5.0], [13.0, 9.5], [6.0, 10.0], [2.5, 6.5]]
seed: 13
