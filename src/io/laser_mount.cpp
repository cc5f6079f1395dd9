#include "reflection_classifier/io/laser_mount.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <fstream>
#include <sstream>

namespace reflection_classifier {

namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  t.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return t;
}

// A two-dimensional scanner must scan level: beyond this tilt its plane is not the map's.
constexpr double kMaxTilt = 0.5 * M_PI / 180.0;

}  // namespace

bool laserMountFromUrdf(const std::string& urdf, const std::string& base_link,
                        const std::string& laser_link, LaserMount& mount, std::string& error) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf);
  if (!model) {
    error = "the URDF does not parse (urdfdom printed why)";
    return false;
  }
  for (const std::string& name : {base_link, laser_link}) {
    if (!model->getLink(name)) {
      error = "the URDF of robot '" + model->getName() + "' has no link '" + name + "'";
      return false;
    }
  }
  // Up from the laser to the base, each joint's origin placing the child in its parent.
  Eigen::Isometry3d laser_in_base = Eigen::Isometry3d::Identity();
  urdf::LinkConstSharedPtr link = model->getLink(laser_link);
  while (link->name != base_link) {
    const urdf::JointConstSharedPtr joint = link->parent_joint;
    if (!joint) {
      error = "link '" + laser_link + "' is not attached below '" + base_link + "' in the URDF";
      return false;
    }
    if (joint->type != urdf::Joint::FIXED) {
      error = "joint '" + joint->name + "' between '" + base_link + "' and '" + laser_link +
              "' is not fixed; the laser mount must be";
      return false;
    }
    laser_in_base = toIsometry(joint->parent_to_joint_origin_transform) * laser_in_base;
    link = model->getLink(joint->parent_link_name);
  }
  const Eigen::Vector3d up = laser_in_base.linear().col(2);
  const double tilt = std::acos(std::min(1.0, up.z()));
  if (tilt > kMaxTilt) {
    std::ostringstream text;
    text << "link '" << laser_link << "' is tilted by " << tilt * 180.0 / M_PI
         << " degrees against '" << base_link << "'; a 2D scanner must scan level";
    error = text.str();
    return false;
  }
  const Eigen::Vector3d forward = laser_in_base.linear().col(0);
  mount.pose = {laser_in_base.translation().x(), laser_in_base.translation().y(),
                std::atan2(forward.y(), forward.x())};
  mount.height = laser_in_base.translation().z();
  return true;
}

bool laserMountFromUrdfFile(const std::string& path, const std::string& base_link,
                            const std::string& laser_link, LaserMount& mount, std::string& error) {
  std::ifstream file(path);
  if (!file) {
    error = "cannot read the URDF " + path;
    return false;
  }
  std::stringstream text;
  text << file.rdbuf();
  if (laserMountFromUrdf(text.str(), base_link, laser_link, mount, error)) return true;
  error = path + ": " + error;
  return false;
}

}  // namespace reflection_classifier
