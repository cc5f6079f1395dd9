// The navigation scan (navigation_scan.h) as the LaserScan of postfilter/scan and of
// classify_bag's --navigation-scan: REP-138's one range per beam, in the frame and with the
// stamp, angles, timing and limits of the multi-echo scan it comes from.
#pragma once

#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <std_msgs/Header.h>

#include "reflection_classifier/navigation_scan.h"
#include "reflection_classifier/ros/conversions.h"

namespace reflection_classifier {

inline void toNavigationScanMsg(const std_msgs::Header& header,
                                const sensor_msgs::MultiEchoLaserScan& in,
                                const NavigationScan& scan, sensor_msgs::LaserScan& out) {
  copyScanGeometry(in, out);
  out.header = header;
  out.ranges = scan.ranges;
  out.intensities = scan.intensities;
}

}  // namespace reflection_classifier
