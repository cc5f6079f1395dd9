# The post-filter's history after a classification run, in flat arrays: scan i's beams are
# [scan_beam_offset[i], scan_beam_offset[i + 1]) of `echoes`, its returns the same range of
# `range_mm` and `labels`, and a beam's returns follow each other (beam-major, beam b's echo j).
# No array per scan or per beam, and ranges in millimetres as the history stores them: a message
# of 10 000 scans costs about 4 bytes a return.
Header header                      # stamp: the run's publishing time; frame_id: the fixed frame
string sensor_frame                # frame of every scan's ranges
time[] stamps                      # per scan: the input scan's stamp
geometry_msgs/Pose2D[] sensor_poses  # per scan: the sensor pose in header.frame_id
float32[] angle_min                # per scan, rad
float32[] angle_increment          # per scan, rad
uint32[] scan_beam_offset          # scans + 1 entries, from 0 to the beam count
uint32[] scan_return_offset        # scans + 1 entries, from 0 to the return count
uint8[] echoes                     # per beam: its returns
uint16[] range_mm                  # per return, mm; 0: no object (+inf), 1: an error code (NaN)
uint8[] labels                     # per return: the final label (ClassifiedScan's constants)
