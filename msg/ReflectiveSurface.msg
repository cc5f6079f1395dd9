# A reflective surface found by the post-filter, in the fixed frame.
uint8 UNKNOWN=0
uint8 MIRROR=1
uint8 GLASS=2
uint8 METAL=3

uint32 id
geometry_msgs/Point start
geometry_msgs/Point end
uint8 material
float32 confidence        # 0..1
float32 intensity_factor  # mean I_echo2 / mean I_echo1
float32 phong_exponent    # fitted n of I ~ cos^n(theta)
float32 reflection_fit    # share of scans whose reflected points matched by ICP
uint32 observations
