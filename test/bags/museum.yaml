# Golden metrics of regression_museum.test: [value, tolerance]. Measured with the chain of
# this commit (two runs: the pre-filter recall varies by up to 0.04 between runs, as
# the post-filter's surfaces reach it at timing-dependent moments). The surface counts may
# differ by one. Both aluminium panels are metal, the one at x = 0 with a mirror's I2/I1 of
# 1.0 by the law of its first returns. Shares count measured returns only
# (evaluation/label_scores.h).
scans: 463
golden:
  prefilter_precision: [0.9949, 0.01]
  prefilter_recall: [0.8194, 0.05]
  phantoms_removed: [0.9960, 0.01]
  # Returns seen through the cases' glass that are kept. The glass-reflection test fits to the
  # history's real returns too (src/core/reflected_points.cpp), which costs some of these on
  # this bag: 0.9772 without the real returns.
  behind_glass_kept: [0.9706, 0.01]
  valid_kept: [0.9995, 0.01]
  surfaces_kept: [0.9951, 0.01]
  # Mapper poses against the truth (m). The mapper holds the odometry's yaw as firmly as its
  # noise states (a standing floor of 1e-5 rad, src/core/tsd_mapper.cpp): this bag's 10 cm
  # steps do worse by it (0.0171 and 0.0330 with a floor of 1e-4 rad), the corridors of the
  # generated scenes and the corridor world better.
  trajectory_rms: [0.0229, 0.005]
  trajectory_largest_error: [0.0394, 0.01]
  mirror_surfaces: [1.0000, 1.5]
  glass_surfaces: [8.0000, 1.5]
  metal_surfaces: [2.0000, 1.5]
  unknown_surfaces: [0.0000, 1.5]
