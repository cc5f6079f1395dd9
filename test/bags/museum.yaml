# Golden metrics of regression_museum.test: [value, tolerance]. Measured with the chain of
# this commit (two runs: the pre-filter recall varies by up to 0.04 between runs, as
# the post-filter's surfaces reach it at timing-dependent moments). The surface counts may
# differ by one. The aluminium panel at x = 0 (I2/I1 1.0) counts as a mirror here. Shares
# count measured returns only (evaluation/label_scores.h).
scans: 463
golden:
  prefilter_precision: [0.9974, 0.01]
  prefilter_recall: [0.5912, 0.05]
  phantoms_removed: [0.9945, 0.01]
  # 0.9772 until the history's real returns joined the glass-reflection test (session 9)
  behind_glass_kept: [0.9660, 0.01]
  valid_kept: [0.9993, 0.01]
  surfaces_kept: [0.9852, 0.01]
  trajectory_rms: [0.0163, 0.005]
  trajectory_largest_error: [0.0331, 0.01]
  mirror_surfaces: [2.0000, 1.5]
  glass_surfaces: [8.0000, 1.5]
  metal_surfaces: [1.0000, 1.5]
  unknown_surfaces: [0.0000, 1.5]
