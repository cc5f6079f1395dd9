# UrgDriver parameters (SCIP 2.0 over TCP or a serial line; UTM-30LX-EW, URG-04LX-UG01,
# UST-10LX). ip_address, ip_port, serial_port and frame_id come from the launch arguments of
# chain.launch.

# Bit rate of an RS-232 scanner; the driver finds the device's own rate and switches it to this
# one with SS. USB devices (CDC-ACM) ignore it.
serial_baud: 115200

# Field of view (rad), clipped to the device's steps (UTM-30LX-EW: -135 .. +135 degrees).
angle_min: -2.356194490192345
angle_max: 2.356194490192345
# Adjacent steps merged into one beam (1..99); 1 keeps the full 0.25 degree resolution.
cluster: 1
# Scans skipped between two sent (0..9); 0 gives the full 40 Hz.
skip: 0
# Request intensities (ME/NE); the filters need them.
publish_intensity: true
# Multi-echo (ME/ND) and the REP-138 topics; the filters need every echo.
publish_multiecho: true
# Seconds added to every stamp (a known latency of the network or the device).
time_offset: 0.0
# Estimate the sensor clock offset with TM (best of 10 round trips) and stamp from the sensor
# clock ...
calibrate_time: false
# Stamp from the sensor clock filtered onto ROS time (minimum-offset window of 200 scans). A scan
# the network delivers late keeps the time it was taken; stamped on receipt it would meet the
# odometry of a later pose, and the mapper would fit it there.
synchronize_time: true
# Seconds to wait for the TCP connection and for each reply.
connect_timeout: 1.0
read_timeout: 1.0
# Bad replies in a row before the driver resets the device and reconnects.
max_consecutive_errors: 10
# Relative deviation of the scan rate from the expected one before diagnostics warn.
diagnostics_tolerance: 0.05
