date: 2026-12-24T11:09:54+00:00
duration_s: 1440
nominal_rate_hz: 39.90
scans:
  served: 57217
  echoes: 57033
  prefilter: 57095
  postfilter: 57089
  mapper: 57002
lost_between_stages:
  served_to_echoes: 184
  echoes_to_prefilter: -62
  prefilter_to_postfilter: 6
  prefilter_to_mapper: 93
diagnostics_at_end:
  reconnects: 7
  driver_dropped: 102
  history_scans: 10000
  history_mb: 71.0474
  runs: 242
  post_rejected: 0
  post_without_pose: 0
  post_queue_drops: 0
  mapper_queue_drops: 0
  mapper_late: 138
connection_drops: 7
recovery_s: [10.000571250915527, 10.000630617141724, 10.000617504119873, 10.004070520401001, 10.000635385513306, 10.000620126724243, 10.00545883178711]
manager_cpu_s_per_scan_ms: 21.12
manager_rss_mb:
  first_third_max: 158.1
  middle_third_max: 297.8
  last_third_max: 422.5
  end: 344.5
  peak: 457.5
