// The --params reader: what reaches which component, and every malformed file named by its line.
#include "reflection_classifier/params_file.h"

#include <gtest/gtest.h>

#include <fstream>

namespace rc = reflection_classifier;

namespace {

// All errors of one text, joined by newlines.
std::string errorsOf(const std::string& text, rc::ChainOptions& options) {
  std::vector<std::string> errors;
  const bool ok = rc::parseChainParams(text, "p.yaml", options, errors);
  std::string all;
  for (const std::string& e : errors) all += e + "\n";
  EXPECT_EQ(ok, errors.empty());
  return all;
}

std::string errorsOf(const std::string& text) {
  rc::ChainOptions options;
  return errorsOf(text, options);
}

}  // namespace

TEST(ParamsFile, TopLevelKeysReachEveryComponentSectionsOne) {
  rc::ChainOptions o;
  EXPECT_EQ(errorsOf("echo_difference: 0.07\nprefilter:\n  surface_band: 0.04\n"
                     "postfilter:\n  surface_band: 0.09\n  pass_by_trigger: false\n"
                     "tsd_mapper:\n  refine_from_history: false\n  integrate_distance: 0.2\n"
                     "  calibrate_odometry: false\n  odom_turn_noise: 0.05\nfixed_frame: odom\n",
                     o),
            "");
  EXPECT_DOUBLE_EQ(o.prefilter.echo_difference, 0.07);
  EXPECT_DOUBLE_EQ(o.classifier.postfilter.echo_difference, 0.07);
  EXPECT_DOUBLE_EQ(o.prefilter.surface_band, 0.04);
  EXPECT_DOUBLE_EQ(o.classifier.postfilter.surface_band, 0.09);
  EXPECT_FALSE(o.classifier.pass_by_trigger);
  EXPECT_FALSE(o.refine_map);
  EXPECT_DOUBLE_EQ(o.mapper.integrate_distance, 0.2);
  EXPECT_FALSE(o.mapper.calibrate_odometry);
  EXPECT_DOUBLE_EQ(o.mapper.odom_turn_noise, 0.05);
}

TEST(ParamsFile, UnknownKeysAndBadValuesNamedByLine) {
  const std::string e =
      errorsOf("echo_difference: 0.05\nechodiff: 3\nprefilter:\n  ransac_iterations: x\n");
  EXPECT_NE(e.find("p.yaml:2: unknown key 'echodiff'"), std::string::npos) << e;
  EXPECT_NE(e.find("'x' at p.yaml:4"), std::string::npos) << e;
  // A post-filter key in the pre-filter's section is unknown there.
  EXPECT_NE(errorsOf("prefilter:\n  min_reflected_points: 3\n").find("in section prefilter"),
            std::string::npos);
}

// The files that used to abort the tool or pass silently.
TEST(ParamsFile, MalformedFilesAreErrors) {
  EXPECT_NE(errorsOf("- echo_difference\n- 0.05\n").find("must hold a map"), std::string::npos);
  EXPECT_NE(errorsOf("0.05\n").find("must hold a map"), std::string::npos);
  EXPECT_NE(errorsOf("").find("must hold a map"), std::string::npos);
  EXPECT_NE(errorsOf("[a, b]: 1\n").find("p.yaml:1: a key must be a name"), std::string::npos);
  EXPECT_NE(errorsOf("echo_difference: [0.05\n").find("p.yaml:"), std::string::npos);
  EXPECT_NE(errorsOf("prefilter: 3\n").find("section prefilter must be a map"), std::string::npos);
  for (const char* bad :
       {"keyframe_distance: -1\n", "keyframe_angle: .nan\n", "integrate_distance: .nan\n",
        "echo_difference: .inf\n", "echo_difference: {a: 1}\n"}) {
    const std::string e = errorsOf(bad);
    EXPECT_NE(e.find(std::string(bad).substr(0, std::string(bad).find(':'))), std::string::npos)
        << bad << " gave: " << e;
  }
}

TEST(ParamsFile, FilesThatCannotBeRead) {
  rc::ChainOptions o;
  std::vector<std::string> errors;
  EXPECT_FALSE(rc::loadChainParams(::testing::TempDir(), o, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("a directory"), std::string::npos) << errors[0];
  errors.clear();
  EXPECT_FALSE(rc::loadChainParams("/nonexistent/p.yaml", o, errors));
  EXPECT_NE(errors.at(0).find("cannot read parameters /nonexistent/p.yaml"), std::string::npos);
  // The shipped files load cleanly.
  for (const char* file :
       {"config/prefilter.yaml", "config/postfilter.yaml", "config/tsd_mapper.yaml"}) {
    errors.clear();
    EXPECT_TRUE(rc::loadChainParams(file, o, errors)) << file << ": " << errors.at(0);
  }
}
