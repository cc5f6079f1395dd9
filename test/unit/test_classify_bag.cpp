// classify_bag end to end on bags written by emulate_bag, and its error exits.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/labels.h"

namespace rc = reflection_classifier;

namespace {

struct Result {
  int status;
  std::string output;
};

Result run(const std::string& command) {
  Result r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  char buffer[512];
  while (pipe && fgets(buffer, sizeof(buffer), pipe)) r.output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kTools = TOOLS_DIR;
const std::string kTmp = ::testing::TempDir();

std::string emulate(const std::string& world, int scans, const std::string& extra = "") {
  const std::string bag = kTmp + "/" + world + extra.substr(extra.empty() ? 0 : 2) + ".bag";
  const Result r = run(kTools + "/emulate_bag " + WORLDS_DIR + "/" + world + ".yaml " + bag +
                       " --scans " + std::to_string(scans) + " " + extra);
  EXPECT_EQ(r.status, 0) << r.output;
  return bag;
}

}  // namespace

TEST(ClassifyBag, MirrorWorldEndToEnd) {
  const std::string in = emulate("drive_by_mirror", 1100);
  const std::string out = kTmp + "/drive_by_mirror_out.bag",
                    report = kTmp + "/drive_by_mirror.yaml";
  const Result r = run(kTools + "/classify_bag " + in + " " + out + " --report " + report);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("100%"), std::string::npos) << "no progress shown: " << r.output;

  rosbag::Bag truth_bag(in), out_bag(out);
  std::map<uint64_t, rc::ClassifiedScan::ConstPtr> truth;
  for (const auto& m : rosbag::View(truth_bag, rosbag::TopicQuery("/ground_truth/classified"))) {
    const auto msg = m.instantiate<rc::ClassifiedScan>();
    truth[msg->header.stamp.toNSec()] = msg;
  }
  size_t pre = 0, post = 0, phantoms = 0, phantoms_valid = 0;
  for (const auto& m : rosbag::View(out_bag, rosbag::TopicQuery("/prefilter/classified"))) {
    ASSERT_TRUE(truth.count(m.instantiate<rc::ClassifiedScan>()->header.stamp.toNSec()));
    ++pre;
  }
  for (const auto& m : rosbag::View(out_bag, rosbag::TopicQuery("/postfilter/classified"))) {
    const auto msg = m.instantiate<rc::ClassifiedScan>();
    const auto it = truth.find(msg->header.stamp.toNSec());
    ASSERT_NE(it, truth.end());
    ASSERT_EQ(it->second->labels.size(), msg->labels.size());
    for (size_t k = 0; k < msg->labels.size(); ++k) {
      if (it->second->labels[k] != rc::kMirrorAffected) continue;
      ++phantoms;
      phantoms_valid += msg->labels[k] == rc::kValid;
    }
    ++post;
  }
  EXPECT_EQ(pre, truth.size());
  EXPECT_EQ(post, truth.size());
  ASSERT_GT(phantoms, 1000u);
  std::printf("classify_bag: %zu scans, phantoms left VALID %.4f\n", post,
              double(phantoms_valid) / phantoms);
  EXPECT_LE(double(phantoms_valid) / phantoms, 0.005);

  size_t mirrors = 0;
  for (const auto& m : rosbag::View(out_bag, rosbag::TopicQuery("/postfilter/surfaces"))) {
    for (const auto& s : m.instantiate<rc::ReflectiveSurfaceArray>()->surfaces)
      mirrors += s.material == rc::ReflectiveSurface::MIRROR;
  }
  EXPECT_EQ(mirrors, 1u);
  std::ifstream file(report);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_NE(text.str().find("material: MIRROR"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("reflection_fit"), std::string::npos);
}

TEST(ClassifyBag, ClearErrors) {
  Result r = run(kTools + "/classify_bag /nonexistent.bag " + kTmp + "/x.bag");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("cannot read /nonexistent.bag"), std::string::npos) << r.output;

  const std::string in = emulate("drive_by", 20);
  r = run(kTools + "/classify_bag " + in + " " + kTmp + "/y.bag --echoes-topic /scan");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("no messages on /scan"), std::string::npos) << r.output;

  const std::string no_tf = emulate("drive_by", 20, "--no-tf");
  r = run(kTools + "/classify_bag " + no_tf + " " + kTmp + "/z.bag");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("needs --map"), std::string::npos) << r.output;

  std::ofstream(kTmp + "/bad.yaml") << "echo_difference: 0.05\nechodiff: 3\n";
  r = run(kTools + "/classify_bag " + in + " " + kTmp + "/w.bag --params " + kTmp + "/bad.yaml");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("bad.yaml:2: unknown key 'echodiff'"), std::string::npos) << r.output;
}
