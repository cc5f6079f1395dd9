// The sensor statistics of a recording (evaluation/sensor_statistics.h), optionally next to a
// second one, typically the real scanner against an emulated drive: return share of diffuse
// surfaces against incidence and range, range noise, intensities, mixed pixels, echoes per
// beam. Writes DIR/recording.csv (and DIR/compare.csv) with the columns
// statistic,bin,value,count, and DIR/sensor_statistics.png; prints a short table.
//
//   sensor_statistics REAL.bag [--topic T] [--compare EMULATED.bag [--compare-topic T]]
//                     --out DIR
//
// Without --topic the bag's only sensor_msgs/MultiEchoLaserScan topic is read.
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>

#include "reflection_classifier/evaluation/sensor_statistics.h"
#include "reflection_classifier/evaluation/statistics_plot.h"
#include "reflection_classifier/evaluation/statistics_report.h"
#include "reflection_classifier/ros/conversions.h"

namespace rc = reflection_classifier;
namespace ev = reflection_classifier::evaluation;

namespace {

constexpr size_t kProgressEvery = 500;  // scans between progress lines

int usage() {
  std::fprintf(
      stderr,
      "usage: sensor_statistics REAL.bag [--topic T] [--compare EMULATED.bag\n"
      "                         [--compare-topic T]] --out DIR\n"
      "  --topic T          MultiEchoLaserScan topic (default: the bag's only one)\n"
      "  --compare B        a second recording, drawn and tabled next to the first\n"
      "  --out DIR          DIR/recording.csv, DIR/compare.csv, DIR/sensor_statistics.png\n");
  return 2;
}

// The topic to read: `requested`, or the bag's only MultiEchoLaserScan topic.
bool echoTopic(rosbag::Bag& bag, const std::string& requested, std::string& topic,
               std::string& error) {
  if (!requested.empty()) {
    topic = requested;
    return true;
  }
  std::set<std::string> topics;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections())
    if (c->datatype == "sensor_msgs/MultiEchoLaserScan") topics.insert(c->topic);
  if (topics.size() == 1) {
    topic = *topics.begin();
    return true;
  }
  error = topics.empty() ? "no sensor_msgs/MultiEchoLaserScan topic"
                         : "several MultiEchoLaserScan topics, choose one with --topic:";
  for (const std::string& t : topics) error += " " + t;
  return false;
}

bool measure(const std::string& path, const std::string& requested_topic,
             ev::SensorStatistics& statistics) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    std::fprintf(stderr, "sensor_statistics: cannot read %s: %s\n", path.c_str(), e.what());
    return false;
  }
  std::string topic, error;
  if (!echoTopic(bag, requested_topic, topic, error)) {
    std::fprintf(stderr, "sensor_statistics: %s: %s\n", path.c_str(), error.c_str());
    return false;
  }
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  const size_t total = view.size();
  size_t rejected = 0, seen = 0;
  rc::EchoScan scan;
  for (const rosbag::MessageInstance& m : view) {
    const auto msg = m.instantiate<sensor_msgs::MultiEchoLaserScan>();
    ++seen;
    if (!msg || !rc::fromMultiEchoScan(*msg, scan, error)) {
      if (++rejected == 1)
        std::fprintf(stderr, "sensor_statistics: %s: scan skipped: %s\n", path.c_str(),
                     msg ? error.c_str() : "not a MultiEchoLaserScan");
      continue;
    }
    statistics.add(scan);
    if (seen % kProgressEvery == 0)
      std::fprintf(stderr, "sensor_statistics: %s: %zu/%zu scans\n", path.c_str(), seen, total);
  }
  std::fprintf(stderr, "sensor_statistics: %s: %zu scans on %s, %zu skipped\n", path.c_str(),
               statistics.scans(), topic.c_str(), rejected);
  if (statistics.scans() == 0) {
    std::fprintf(stderr, "sensor_statistics: %s: no usable scan\n", path.c_str());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return usage();
  const std::string first = argv[1];
  std::string topic, second, second_topic, out;
  for (int i = 2; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--topic") && has_value) {
      topic = argv[++i];
    } else if (!std::strcmp(argv[i], "--compare") && has_value) {
      second = argv[++i];
    } else if (!std::strcmp(argv[i], "--compare-topic") && has_value) {
      second_topic = argv[++i];
    } else if (!std::strcmp(argv[i], "--out") && has_value) {
      out = argv[++i];
    } else {
      return usage();
    }
  }
  if (out.empty() || (!second_topic.empty() && second.empty())) return usage();
  std::error_code error;
  std::filesystem::create_directories(out, error);
  if (error) {
    std::fprintf(stderr, "sensor_statistics: cannot create %s: %s\n", out.c_str(),
                 error.message().c_str());
    return 1;
  }

  ev::SensorStatistics a, b;
  if (!measure(first, topic, a)) return 1;
  if (!second.empty() && !measure(second, second_topic, b)) return 1;
  const ev::SensorStatistics* compare = second.empty() ? nullptr : &b;
  bool written = ev::writeStatisticsCsv(a, out + "/recording.csv");
  if (compare) written = ev::writeStatisticsCsv(b, out + "/compare.csv") && written;
  const std::string name_a = std::filesystem::path(first).filename().string();
  const std::string name_b = std::filesystem::path(second).filename().string();
  written = ev::writeStatisticsPlot(a, name_a, compare, name_b, out + "/sensor_statistics.png") &&
            written;
  if (!written) {
    std::fprintf(stderr, "sensor_statistics: cannot write into %s\n", out.c_str());
    return 1;
  }
  std::printf("recording: %s (%zu scans)\n", name_a.c_str(), a.scans());
  if (compare) std::printf("compare:   %s (%zu scans)\n", name_b.c_str(), b.scans());
  std::fputs(ev::statisticsTable(a, compare).c_str(), stdout);
  std::string files = out + "/recording.csv, ";
  if (compare) files += out + "/compare.csv, ";
  std::printf("written: %s%s/sensor_statistics.png\n", files.c_str(), out.c_str());
  return 0;
}
