# One multi-echo scan with a label for every return.
uint8 VALID=0                 # ordinary return of a real, opaque object
uint8 NOISE=1                 # isolated return, jump-edge or mixed-pixel artefact
uint8 REFLECTIVE=2            # on a reflective surface whose type is not known yet
uint8 AFFECTED=3              # behind a reflective surface whose type is not known yet
uint8 MIRROR=4                # on a specular surface (mirror, polished metal)
uint8 MIRROR_AFFECTED=5       # behind a specular surface: a reflection, not a real object
uint8 TRANSPARENT=6           # on a transparent surface (glass, clear plastic)
uint8 TRANSPARENT_AFFECTED=7  # behind a transparent surface: a real object seen through it

Header header                         # stamp and frame of the input scan
sensor_msgs/MultiEchoLaserScan scan   # the input scan, unchanged
uint8[] labels                        # one per return, beam-major: beam i, echo j
string fixed_frame                    # "" where no pose is known
geometry_msgs/Pose sensor_pose        # sensor pose in fixed_frame at header.stamp
