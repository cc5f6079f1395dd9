# TsdMapper parameters (truncated signed distance grid, scans registered against the field).
# map_frame, save_prefix, base_frame and initial_pose come from the launch arguments.

# Cell edge (m), in (0.001, 1]; 2.5 cm keeps walls within one cell at 23 KB per square metre.
cell_size: 0.025
# Half width of the truncation band around a surface, in cells (>= 1).
truncation_cells: 4
# Returns beyond this range (m) are not integrated: far returns are sparse and noisy.
max_range: 30.0
# Free space cleared (m) along beams without a return (glass edges, open doors, the sky).
free_range: 10.0
# A registered scan is integrated when the sensor moved this far (m) ...
integrate_distance: 0.05
# ... or turned this much (rad) since the last integrated one.
integrate_angle: 0.05
# Registration corrections beyond this (m) are rejected as implausible jumps; the pose keeps
# the prediction and the map is not updated from that scan.
max_jump: 0.3
# Root mean square residual (m) of a fit still called good; worse fits are rejected too.
max_rms: 0.05
# Localization mode: when the scans of the last 10 fits have less than this share of their
# points on the map's surfaces (0.97 to 0.99 while tracking the museum, 0.8 at 0.4 m off), the
# mapper reports itself lost.
lost_inlier_share: 0.9
# Odometry frame; the mapper then publishes map->odom and predicts from odometry.
odom_frame: odom
# Correct the odometry by its scale, turn scale and turn per metre, measured while the scan alone
# fixes the pose (rooms, not corridors); shown in the Mapper diagnostic.
calibrate_odometry: true
# The calibrated odometry's noise per step (standard deviations, like amcl's odom_alpha): how
# firmly its prediction holds the fit, most of all along corridors. Position: share of the
# metres driven; yaw: share of the radians turned plus rad per metre driven. The defaults are
# the emulator's odometry; a robot whose odometry slips needs larger ones. A turn per metre the
# fits see the odometry miss beyond odom_turn_per_metre_noise widens the yaw's noise by twice
# that excess (diagnostics: "Odometry turn missed lately"). Each in [0, 1].
odom_translation_noise: 0.02
odom_turn_noise: 0.02
odom_turn_per_metre_noise: 0.002
# Seconds a scan waits for its odometry in tf (the first 5 scans, and all once odometry was
# seen; after that a scan without odometry is dropped and counted).
odom_wait: 0.1
# Rebuild the map from the post-filter's history (its poses and final labels) after every
# classification run: phantoms out, surfaces and objects behind glass in.
refine_from_history: true
# Seconds between map, map_metadata and trajectory messages (> 0).
map_period: 1.0
