date: 2026-12-24T23:59:14+00:00
duration_s: 1620
nominal_rate_hz: 39.90
scans:
  served: 64352
  echoes: 64235
  prefilter: 64237
  postfilter: 64227
  mapper: 64237
lost_between_stages:
  served_to_echoes: 117
  echoes_to_prefilter: -2
  prefilter_to_postfilter: 10
  prefilter_to_mapper: 0
diagnostics_at_end:
  reconnects: 8
  driver_dropped: 115
  history_scans: 10000
  history_mb: 70.9441
  runs: 304
  post_rejected: 0
  post_without_pose: 0
  post_queue_drops: 0
  mapper_queue_drops: 0
  mapper_late: 0
connection_drops: 8
recovery_s: [10.00051999092102, 10.000634670257568, 10.000478029251099, 10.000524044036865, 10.000560998916626, 10.000537872314453, 10.00049614906311, 10.000414848327637]
manager_cpu_s_per_scan_ms: 25.87
manager_rss_mb:
  first_third_max: 162.5
  middle_third_max: 254.8
  last_third_max: 302.7
  end: 256.0
  peak: 340.6
