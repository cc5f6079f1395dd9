# PostFilter (Reflection Classifier) parameters. Defaults: Koch et al. 2016 where the paper
# gives them (15 cm corners, 5 cm band, 20 degree angle threshold).

# Frame the history, the surfaces and the layer clouds live in. A scan's pose is the one it
# carries in this frame, else tf's at its stamp (the mapper's).
fixed_frame: map
# Scans that wait for their pose in tf; when tf lags by more scans than this, the oldest
# waiting scan is dropped and counted (50 scans: 1.25 s at 40 Hz).
tf_queue_size: 50
# Keyframes: a scan enters the history when the sensor moved this far (m) ...
keyframe_distance: 0.05
# ... or turned this much (rad) since the last stored scan.
keyframe_angle: 0.05
# Bounds of the history: scans at most, and memory (MiB); the oldest scans go first.
max_scans: 10000
memory_budget_mb: 256
# Start a run by itself when candidates were seen from a wide range of directions and the
# robot has moved on (the pass-by trigger). Runs also start on service/topic postfilter/trigger.
pass_by_trigger: true
# The pass-by: at least min_candidates reflective returns (>= 1) seen over min_view_span rad of
# viewing directions [0, 2 pi], min_travel m driven since the first [0, 1000], then quiet_scans
# scans (>= 1) without one.
min_candidates: 200
min_view_span: 0.6
min_travel: 1.0
quiet_scans: 40
# While reflective returns keep coming (a glass corridor) the same evidence also starts a run
# this long (s) after the last one; 0 waits for the pass-by alone. [0, 3600].
refresh_interval: 5.0
# A survey run starts after this many m driven since the last run, reflective returns or not:
# mirrors without a diffuse return and glass without a surface echo give no candidates and are
# found only by a run over the history. 0 off. [0, 1000].
survey_travel: 5.0
# A first echo this far (m) before the last one of its beam is a surface candidate. > 0.
echo_difference: 0.05
# RANSAC inlier distance (m) of the global line fit over the pooled candidates. (0, 1].
ransac_threshold: 0.04
# 2 cm cells of pooled candidates a global surface needs. >= 2.
min_surface_cells: 15
# Returns within this distance (m) of a surface's ends are not put "on" it (adjoining walls).
corner_margin: 0.15
# Half width (m) of the band around a surface inside which a return is "on" it. (0, 1].
surface_band: 0.05
# Beams closer than this (rad) to the surface plane see it as a mirror, also glass. [0, pi/2).
angle_threshold: 0.349
# Behind glass, returns of beams closer than this (rad) to the surface plane are reflections
# when their mirror image across the pane lies on a return of the same scan or on the real
# returns of the history (glass reflects well before angle_threshold). [0, 1.5].
glass_reflection_angle: 0.524
# The reflected-points test takes only beams steeper than this (rad) to the plane: glass
# reflects like a mirror near grazing incidence only, mirrors and metal at every incidence.
# [0, 1.5].
reflection_test_angle: 0.785
# Material decision. Share of tested scans whose reflected points fit that makes a surface
# specular (mirror or metal). [0.05, 1].
reflection_fit_specular: 0.2
# I2/I1 below which a specular surface is metal (its weak diffuse return comes first), else a
# mirror. [0, 5].
metal_factor: 0.75
# Interquartile range of the per-scan I2/I1 over their median above which a specular surface is
# metal: its diffuse floor follows its own cos^n/s^2 law, so the ratio wanders with the view,
# where a mirror's front returns a fixed share of what its back reflects. [0, 10].
metal_factor_spread: 0.24
# That relative spread below which a surface whose reflected points could not be tested (a
# mirror seen only from far away) and whose I2/I1 lies between metal_factor and glass_factor is
# a mirror. [0, 10].
mirror_factor_spread: 0.22
# RMS (ln units) of a specular surface's first returns about their fitted law
# a + b ln cos + c ln s below which it is metal: metal's weak first return is its own diffuse
# floor; a mirror's front goes with what it reflects. Decides before metal_factor and
# metal_factor_spread when 50 beams or more have an I1 and an I2. [0, 10].
metal_law_residual: 0.1
# I2/I1 above which a surface whose reflected points could not be tested is glass. [0, 10].
glass_factor: 1.2
# Phong exponent above which a surface without reflections is metal. [1, 100000].
metal_phong_exponent: 500.0
# Threads a classification run spreads its passes over the stored scans on: the worker's and
# run_threads - 1 more, for the length of the run. [1, 64].
run_threads: 2
