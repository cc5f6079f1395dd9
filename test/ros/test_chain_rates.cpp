// The rate of every periodic output of the demo chain, measured over 10 s with everything
// subscribed, within 10 % of the expected one; and every per-run output present after a
// classification run.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <topic_tools/shape_shifter.h>

#include <atomic>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "rostest_main.h"

namespace {

struct Counter {
  std::atomic<int> messages{0};
  ros::Subscriber subscriber;
};

std::map<std::string, std::unique_ptr<Counter>> subscribeAll(
    ros::NodeHandle& nh, const std::vector<std::string>& topics) {
  std::map<std::string, std::unique_ptr<Counter>> counters;
  for (const std::string& topic : topics) {
    auto counter = std::make_unique<Counter>();
    Counter* raw = counter.get();
    counter->subscriber = nh.subscribe<topic_tools::ShapeShifter>(
        topic, 100, [raw](const topic_tools::ShapeShifter::ConstPtr&) { ++raw->messages; });
    counters[topic] = std::move(counter);
  }
  return counters;
}

TEST(ChainRates, EveryOutputAtItsRate) {
  ros::NodeHandle nh, pnh("~");
  std::vector<std::string> rate_list, per_run;
  ASSERT_TRUE(pnh.getParam("rates", rate_list));
  ASSERT_TRUE(pnh.getParam("per_run", per_run));
  std::map<std::string, double> rates;
  for (const std::string& entry : rate_list) {
    std::istringstream fields(entry);
    std::string topic;
    double hz = 0.0;
    ASSERT_TRUE(fields >> topic >> hz) << "not 'topic Hz': " << entry;
    rates[topic] = hz;
  }
  std::vector<std::string> periodic;
  for (const auto& entry : rates) periodic.push_back(entry.first);
  auto counters = subscribeAll(nh, periodic);
  auto run_counters = subscribeAll(nh, per_run);

  // Until the chain runs: the mapper's first pose.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::WallTime::now() < deadline && counters.at("pose")->messages == 0)
    ros::WallDuration(0.1).sleep();
  ASSERT_GT(counters.at("pose")->messages, 0) << "the chain did not start";
  ros::WallDuration(3.0).sleep();  // connections settle, the lazy publishers start
  std::map<std::string, int> before;
  for (const auto& entry : counters) before[entry.first] = entry.second->messages;
  const ros::WallTime start = ros::WallTime::now();
  ros::WallDuration(10.0).sleep();
  const double seconds = (ros::WallTime::now() - start).toSec();
  for (const auto& entry : counters) {
    const double hz = (entry.second->messages - before[entry.first]) / seconds;
    const double expected = rates.at(entry.first);
    std::printf("rate: %-24s %6.2f Hz (expected %5.1f)\n", entry.first.c_str(), hz, expected);
    EXPECT_NEAR(hz, expected, 0.1 * expected) << entry.first;
  }

  std_srvs::Trigger trigger;
  ASSERT_TRUE(ros::service::call("postfilter/trigger", trigger));
  const ros::WallTime run_deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  bool all = false;
  while (!all && ros::WallTime::now() < run_deadline) {
    ros::WallDuration(0.2).sleep();
    all = true;
    for (const auto& entry : run_counters) all &= entry.second->messages > 0;
  }
  for (const auto& entry : run_counters) {
    std::printf("per run: %-32s %d messages\n", entry.first.c_str(), entry.second->messages.load());
    EXPECT_GT(entry.second->messages, 0) << entry.first;
  }
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_chain_rates"); }
