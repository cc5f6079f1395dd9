# PreFilter (Mirror Detector) parameters. Every key is also a dynamic_reconfigure parameter
# (cfg/PreFilter.cfg), so it can be tuned live with rqt_reconfigure. Defaults: Koch et al. 2016.

# The pre-filter needs no pose: its ClassifiedScan leaves fixed_frame empty. Only the typed
# surfaces the post-filter publishes are placed in a scan's frame with the best pose tf has at
# once (never waited for): at the stamp, else the latest map->odom over this odometry frame.
odom_frame: odom
# Seconds a scan waits for its odometry in tf once odometry was seen, only while typed surfaces
# are known (odometry comes from the robot, not from the chain). Range 0 .. 1.
odom_wait: 0.05
# Last minus first echo of a beam (m) above which the first echo marks a reflective surface.
# Range 0.005 .. 5.0.
echo_difference: 0.05
# A return with no neighbour within this distance (m; grows with beam distance and range) is
# NOISE. Range 0.005 .. 1.0.
sparse_threshold: 0.05
# Beams searched on each side for such a neighbour. Range 1 .. 10.
sparse_window: 3
# A return without such a neighbour is kept when it continues the line through returns of the
# neighbouring beams and that line meets its beam at this angle (rad) or more: a wall at grazing
# incidence. A depth jump, its mixed pixels included, meets the beam at less. Range 0 .. 1.5.
continuity_angle: 0.07
# RANSAC line inlier distance (m). Range 0.005 .. 1.0.
ransac_threshold: 0.04
# RANSAC iterations per line. Range 1 .. 100000.
ransac_iterations: 100
# Candidate points needed to attempt a line fit. Range 2 .. 10000.
ransac_min_points: 20
# Inliers a surface segment needs to count. Range 2 .. 10000.
min_surface_points: 40
# Half width (m) of the band around a surface inside which a return is "on" it. Range 0.005 .. 1.0.
surface_band: 0.05
# Gap along a fitted line (m) that splits it into two surfaces. Range 0.01 .. 10.0.
segment_gap: 0.25
# Half width (rad) of the strong single-echo region a mirror shows around normal incidence; a
# gap in the candidates there does not split a surface. Range 0 .. 1.5.
specular_lobe: 0.09
# Surfaces fitted per scan at most. Range 0 .. 100.
max_surfaces: 8
