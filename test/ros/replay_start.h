// For rostests on replay.launch with paused:=true: waits until the chain's nodelets are up,
// then starts the playback, so that no scan of the bag is played before they subscribe.
#pragma once

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>

inline ::testing::AssertionResult startPausedPlayback() {
  for (const char* service : {"prefilter/set_parameters", "postfilter/trigger", "static_map"}) {
    if (!ros::service::waitForService(service, ros::Duration(60.0)))
      return ::testing::AssertionFailure() << service << " did not come up";
  }
  if (!ros::service::waitForService("player/pause_playback", ros::Duration(30.0)))
    return ::testing::AssertionFailure() << "rosbag play has no player/pause_playback";
  std_srvs::SetBool resume;
  resume.request.data = false;
  if (!ros::service::call("player/pause_playback", resume) || !resume.response.success)
    return ::testing::AssertionFailure()
           << "player/pause_playback failed: " << resume.response.message;
  return ::testing::AssertionSuccess();
}
