// The laser mount from a URDF: the repository's robot, a chain of fixed joints with a turn, and
// every URDF the chain cannot use, each named.
#include "reflection_classifier/io/laser_mount.h"

#include <gtest/gtest.h>

namespace rc = reflection_classifier;

namespace {

std::string robot(const std::string& joints, const std::string& extra_links = "") {
  return "<robot name=\"r\"><link name=\"base_link\"/><link name=\"laser\"/>" + extra_links +
         joints + "</robot>";
}

std::string joint(const std::string& name, const std::string& parent, const std::string& child,
                  const std::string& xyz, const std::string& rpy,
                  const std::string& type = "fixed") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/>" +
         (type == "fixed" ? ""
                          : "<axis xyz=\"0 0 1\"/><limit effort=\"1\" velocity=\"1\" lower=\"-1\" "
                            "upper=\"1\"/>") +
         "</joint>";
}

std::string errorOf(const std::string& urdf) {
  rc::LaserMount mount;
  std::string error;
  EXPECT_FALSE(rc::laserMountFromUrdf(urdf, "base_link", "laser", mount, error));
  return error;
}

}  // namespace

TEST(LaserMount, TheRepositorysRobot) {
  rc::LaserMount mount;
  std::string error;
  ASSERT_TRUE(rc::laserMountFromUrdfFile(std::string(SOURCE_DIR) + "/urdf/utm30lx_mount.urdf",
                                         "base_link", "laser", mount, error))
      << error;
  EXPECT_NEAR(mount.pose.x, 0.20, 1e-9);
  EXPECT_NEAR(mount.pose.y, 0.0, 1e-9);
  EXPECT_NEAR(mount.pose.yaw, 0.0, 1e-9);
  EXPECT_NEAR(mount.height, 0.30, 1e-9);
}

// A mast turned by 90 degrees with the laser 0.1 m out along it and turned back by 30 degrees.
TEST(LaserMount, FixedJointsCompose) {
  rc::LaserMount mount;
  std::string error;
  ASSERT_TRUE(rc::laserMountFromUrdf(
      robot(joint("mast_joint", "base_link", "mast", "0.3 0.05 0.5", "0 0 1.5707963267948966") +
                joint("laser_joint", "mast", "laser", "0.1 0 0.02", "0 0 -0.5235987755982988"),
            "<link name=\"mast\"/>"),
      "base_link", "laser", mount, error))
      << error;
  EXPECT_NEAR(mount.pose.x, 0.3, 1e-9);
  EXPECT_NEAR(mount.pose.y, 0.15, 1e-9);
  EXPECT_NEAR(mount.pose.yaw, M_PI / 2 - M_PI / 6, 1e-9);
  EXPECT_NEAR(mount.height, 0.52, 1e-9);
}

TEST(LaserMount, EveryUnusableUrdfIsNamed) {
  EXPECT_EQ(errorOf("<robot name=\"r\"><link name=\"base_link\"/></robot>"),
            "the URDF of robot 'r' has no link 'laser'");
  EXPECT_EQ(errorOf("<robot name=\"r\"><link name=\"laser\"/></robot>"),
            "the URDF of robot 'r' has no link 'base_link'");
  EXPECT_EQ(errorOf(robot(joint("j", "laser", "base_link", "0 0 0", "0 0 0"))),
            "link 'laser' is not attached below 'base_link' in the URDF");
  EXPECT_EQ(errorOf(robot(joint("pan", "base_link", "laser", "0 0 0", "0 0 0", "revolute"))),
            "joint 'pan' between 'base_link' and 'laser' is not fixed; the laser mount must be");
  EXPECT_EQ(
      errorOf(robot(joint("j", "base_link", "laser", "0 0 0", "0.1 0 0"))).find("tilted by 5.7"),
      std::string("link 'laser' is ").size());
  EXPECT_EQ(errorOf("<robot"), "the URDF does not parse (urdfdom printed why)");
  rc::LaserMount mount;
  std::string error;
  EXPECT_FALSE(rc::laserMountFromUrdfFile("/nonexistent.urdf", "base_link", "laser", mount, error));
  EXPECT_EQ(error, "cannot read the URDF /nonexistent.urdf");
}
