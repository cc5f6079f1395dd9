// The laser's mount on the robot from its URDF (urdfdom): the fixed joints from the base link
// down to the laser link, composed. The one source of the mount for the emulator, robot.launch
// (robot_state_publisher) and the tools. ROS-free.
#pragma once

#include <string>

#include "reflection_classifier/geometry.h"

namespace reflection_classifier {

struct LaserMount {
  Pose2D pose;          // the laser in the base frame, in the plane
  double height = 0.0;  // m of the scan plane above the base frame's origin
};

// The mount of `laser_link` below `base_link` in the URDF text `urdf`. False with `error`
// naming what is wrong: an unparsable URDF, a missing link (by name), a laser link not below the
// base link, a joint between them that moves, or a mount tilted by more than half a degree (a
// 2D scan must be level).
bool laserMountFromUrdf(const std::string& urdf, const std::string& base_link,
                        const std::string& laser_link, LaserMount& mount, std::string& error);
// The same for a URDF file.
bool laserMountFromUrdfFile(const std::string& path, const std::string& base_link,
                            const std::string& laser_link, LaserMount& mount, std::string& error);

}  // namespace reflection_classifier
