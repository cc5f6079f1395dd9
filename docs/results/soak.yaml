date: 2026-12-24T17:19:38+00:00
duration_s: 1560
nominal_rate_hz: 39.90
scans:
  served: 61940
  echoes: 61805
  prefilter: 61830
  postfilter: 61825
  mapper: 61814
lost_between_stages:
  served_to_echoes: 135
  echoes_to_prefilter: -25
  prefilter_to_postfilter: 5
  prefilter_to_mapper: 16
diagnostics_at_end:
  reconnects: 8
  driver_dropped: 110
  history_scans: 10000
  history_mb: 71.0107
  runs: 302
  post_rejected: 0
  post_without_pose: 0
  post_queue_drops: 0
  mapper_queue_drops: 0
  mapper_late: 46
connection_drops: 8
recovery_s: [10.000565528869629, 10.00054407119751, 10.000535488128662, 10.00067925453186, 10.00064992904663, 10.000608682632446, 10.001118421554565, 10.000648736953735]
manager_cpu_s_per_scan_ms: 24.97
manager_rss_mb:
  first_third_max: 167.4
  middle_third_max: 327.6
  last_third_max: 482.5
  end: 482.5
  peak: 492.8
