// The only place where messages meet the ROS-free types (SCIP records, EchoScan, Pose2D).
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <string>

#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/geometry.h"
#include "reflection_classifier/global_surface.h"
#include "reflection_classifier/scan.h"
#include "reflection_classifier/scip/protocol.h"
#include "reflection_classifier/scip/urg_client.h"

namespace reflection_classifier {

// Fills angles, limits, timing and ranges (m) of `out` from a SCIP record. "No object"
// (code 1) becomes +inf, every other error code NaN. The header is left to the caller.
void toMultiEchoScan(const scip::EchoRecord& record, const scip::DeviceParameters& device,
                     const scip::DataRequest& request, sensor_msgs::MultiEchoLaserScan& out);

enum class EchoSelection { kFirst, kLast, kMostIntense };
// One return per beam of a multi-echo scan; beams without echoes become +inf.
// The header, angles, timing and limits of `in` into `out` (REP-138: a LaserScan of the same
// beams).
void copyScanGeometry(const sensor_msgs::MultiEchoLaserScan& in, sensor_msgs::LaserScan& out);
void toLaserScan(const sensor_msgs::MultiEchoLaserScan& in, EchoSelection selection,
                 sensor_msgs::LaserScan& out);

// Angles a scanner can send: finite, angle_min within one turn, a non-zero increment (for more
// than one beam) and all beams within one turn. False naming the problem otherwise.
bool checkScanAngles(double angle_min, double angle_increment, size_t beams, std::string& error);
// A pose the core can use: finite and inside the TSD grid's extent.
bool checkPose(const Pose2D& pose, std::string& error);

// Flattens a message for the core. Returns false, naming the cause, when ranges and
// intensities disagree in beam count or in echoes per beam, or the angles are unusable.
bool fromMultiEchoScan(const sensor_msgs::MultiEchoLaserScan& in, EchoScan& out,
                       std::string& error);

ReflectiveSurface toSurfaceMsg(const GlobalSurface& surface);
// A surface from a message (another node's, a file's); materials beyond METAL become UNKNOWN.
GlobalSurface fromSurfaceMsg(const ReflectiveSurface& msg);

geometry_msgs::Pose toPoseMsg(const Pose2D& pose);
// A tf transform as a pose (translation and rotation as they are).
geometry_msgs::Pose toPoseMsg(const geometry_msgs::Transform& transform);
geometry_msgs::TransformStamped toTransformMsg(const Pose2D& pose, const ros::Time& stamp,
                                               const std::string& parent, const std::string& child);
Pose2D fromPoseMsg(const geometry_msgs::Pose& pose);

}  // namespace reflection_classifier
