date: 2026-12-25T03:40:44+00:00
duration_s: 1620
nominal_rate_hz: 39.90
scans:
  served: 64341
  echoes: 64226
  prefilter: 64226
  postfilter: 64220
  mapper: 64223
lost_between_stages:
  served_to_echoes: 115
  echoes_to_prefilter: 0
  prefilter_to_postfilter: 6
  prefilter_to_mapper: 3
diagnostics_at_end:
  reconnects: 8
  driver_dropped: 115
  history_scans: 10000
  history_mb: 65.6218
  runs: 304
  post_rejected: 0
  post_without_pose: 0
  post_queue_drops: 0
  mapper_queue_drops: 0
  mapper_late: 0
connection_drops: 8
recovery_s: [10.0006263256073, 10.000505447387695, 10.00053095817566, 10.000602006912231, 10.000571489334106, 10.000619649887085, 10.00056004524231, 10.0006582736969]
manager_cpu_s_per_scan_ms: 29.49
manager_rss_mb:
  first_third_max: 177.9
  middle_third_max: 248.2
  last_third_max: 310.6
  end: 242.5
  peak: 326.5
