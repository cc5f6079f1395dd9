date: 2026-12-25T10:00:07+00:00
duration_s: 1800
nominal_rate_hz: 39.90
scans:
  served: 71502
  echoes: 71371
  prefilter: 71373
  postfilter: 71365
  mapper: 71372
lost_between_stages:
  served_to_echoes: 131
  echoes_to_prefilter: -2
  prefilter_to_postfilter: 8
  prefilter_to_mapper: 1
diagnostics_at_end:
  reconnects: 9
  driver_dropped: 128
  history_scans: 10000
  history_mb: 65.5951
  runs: 346
  post_rejected: 0
  post_without_pose: 0
  post_queue_drops: 0
  mapper_queue_drops: 0
  mapper_late: 0
connection_drops: 9
recovery_s: [10.000701189041138, 10.000802040100098, 10.00075364112854, 10.000484943389893, 10.000505924224854, 10.000560283660889, 10.000584363937378, 10.000628232955933, 10.001372814178467]
manager_cpu_s_per_scan_ms: 28.99
manager_rss_mb:
  first_third_max: 153.7
  middle_third_max: 250.5
  last_third_max: 322.1
  end: 311.2
  peak: 347.0
