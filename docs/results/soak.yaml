date: 2026-12-25T12:44:54+00:00
duration_s: 1800
nominal_rate_hz: 39.90
scans:
  served: 71492
  echoes: 71364
  prefilter: 71363
  postfilter: 71361
  mapper: 71364
lost_between_stages:
  served_to_echoes: 128
  echoes_to_prefilter: 1
  prefilter_to_postfilter: 2
  prefilter_to_mapper: -1
diagnostics_at_end:
  reconnects: 9
  driver_dropped: 127
  history_scans: 10000
  history_mb: 65.6614
  runs: 357
  post_rejected: 0
  post_without_pose: 0
  post_queue_drops: 0
  mapper_queue_drops: 0
  mapper_late: 499
  mapper_times_lost: 1
  mapper_rejected: 66
  surfaces: 18
connection_drops: 9
recovery_s: [10.000717163085938, 10.000665664672852, 10.000725984573364, 10.000741958618164, 10.001773595809937, 10.00066089630127, 10.000603914260864, 10.0005362033844, 10.000706195831299]
manager_cpu_s_per_scan_ms: 28.22
manager_rss_mb:
  first_third_max: 146.7
  middle_third_max: 226.7
  last_third_max: 243.0
  end: 195.6
  peak: 253.0
