# Golden metrics of regression_drive_by_mirror.test: [value, tolerance]. Measured with the chain of
# this commit (two runs: the pre-filter recall varies by up to 0.04 between runs, as
# the post-filter's surfaces reach it at timing-dependent moments); the counts are exact.
scans: 125
golden:
  prefilter_precision: [0.9950, 0.01]
  prefilter_recall: [0.8900, 0.05]
  phantoms_removed: [1.0000, 0.01]
  behind_glass_kept: [1.0000, 0.01]
  valid_kept: [0.9997, 0.01]
  surfaces_kept: [0.9964, 0.01]
  trajectory_rms: [0.0058, 0.005]
  trajectory_largest_error: [0.0087, 0.01]
  mirror_surfaces: [1.0000, 0.5]
  glass_surfaces: [0.0000, 0.5]
  metal_surfaces: [0.0000, 0.5]
  unknown_surfaces: [0.0000, 0.5]
