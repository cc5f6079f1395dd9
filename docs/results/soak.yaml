date: 2026-12-24T08:52:00+00:00
duration_s: 1440
nominal_rate_hz: 39.90
scans:
  served: 57216
  echoes: 57001
  prefilter: 57100
  postfilter: 57110
  mapper: 57016
lost_between_stages:
  served_to_echoes: 215
  echoes_to_prefilter: -99
  prefilter_to_postfilter: -10
  prefilter_to_mapper: 84
diagnostics_at_end:
  reconnects: 7
  driver_dropped: 102
  history_scans: 10000
  history_mb: 70.9693
  runs: 219
  post_rejected: 0
  post_without_pose: 0
  post_queue_drops: 0
  mapper_queue_drops: 0
  mapper_late: 195
connection_drops: 7
recovery_s: [10.000619888305664, 10.000629901885986, 10.004270792007446, 10.00152325630188, 10.004099130630493, 10.000670433044434, 10.000648260116577]
manager_cpu_s_per_scan_ms: 25.01
manager_rss_mb:
  first_third_max: 196.8
  middle_third_max: 390.3
  last_third_max: 583.9
  end: 583.9
  peak: 689.9
