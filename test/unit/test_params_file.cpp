// The --params reader: what reaches which component, and every malformed file named by its line.
#include "reflection_classifier/io/params_file.h"

#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <fstream>

namespace rc = reflection_classifier;

namespace {

// All errors of one text, joined by newlines.
std::string errorsOf(const std::string& text, rc::ChainOptions& options,
                     const std::string& source = "p.yaml") {
  std::vector<std::string> errors;
  const bool ok = rc::parseChainParams(text, source, options, errors);
  std::string all;
  for (const std::string& e : errors) all += e + "\n";
  EXPECT_EQ(ok, errors.empty());
  return all;
}

std::string errorsOf(const std::string& text, const std::string& source = "p.yaml") {
  rc::ChainOptions options;
  return errorsOf(text, options, source);
}

}  // namespace

TEST(ParamsFile, SectionsReachTheirComponentOnly) {
  rc::ChainOptions o;
  EXPECT_EQ(errorsOf("prefilter:\n  surface_band: 0.04\n  echo_difference: 0.07\n"
                     "postfilter:\n  surface_band: 0.09\n  pass_by_trigger: false\n"
                     "tsd_mapper:\n  refine_from_history: false\n  integrate_distance: 0.2\n"
                     "  calibrate_odometry: false\n  odom_turn_noise: 0.05\nfixed_frame: odom\n",
                     o),
            "");
  EXPECT_DOUBLE_EQ(o.prefilter.echo_difference, 0.07);
  EXPECT_DOUBLE_EQ(o.classifier.postfilter.echo_difference,
                   rc::PostFilterOptions().echo_difference);
  EXPECT_DOUBLE_EQ(o.prefilter.surface_band, 0.04);
  EXPECT_DOUBLE_EQ(o.classifier.postfilter.surface_band, 0.09);
  EXPECT_FALSE(o.classifier.pass_by_trigger);
  EXPECT_FALSE(o.refine_map);
  EXPECT_DOUBLE_EQ(o.mapper.integrate_distance, 0.2);
  EXPECT_FALSE(o.mapper.calibrate_odometry);
  EXPECT_DOUBLE_EQ(o.mapper.odom_turn_noise, 0.05);
}

// A file named after a component sets that component with its top-level keys, and no other:
// max_surfaces is the pre-filter's 8 in prefilter.yaml, never the post-filter's.
TEST(ParamsFile, FileNamedAfterComponentSetsItAlone) {
  rc::ChainOptions o;
  std::vector<std::string> errors;
  EXPECT_TRUE(
      rc::parseChainParams("max_surfaces: 5\nsegment_gap: 0.5\n", "dir/prefilter.yaml", o, errors))
      << errors.at(0);
  EXPECT_EQ(o.prefilter.max_surfaces, 5);
  EXPECT_EQ(o.classifier.postfilter.max_surfaces, rc::PostFilterOptions().max_surfaces);
  EXPECT_DOUBLE_EQ(o.classifier.postfilter.segment_gap, rc::PostFilterOptions().segment_gap);
  EXPECT_TRUE(rc::parseChainParams("cell_size: 0.05\n", "tsd_mapper.yaml", o, errors));
  EXPECT_DOUBLE_EQ(o.mapper.grid.cell_size, 0.05);
  EXPECT_DOUBLE_EQ(o.classifier.postfilter.cell_size, rc::PostFilterOptions().cell_size);
  // A key of another component is unknown in a component's file.
  EXPECT_FALSE(rc::parseChainParams("min_view_span: 0.5\n", "prefilter.yaml", o, errors));
  EXPECT_NE(errors.back().find("unknown key 'min_view_span' in section prefilter"),
            std::string::npos)
      << errors.back();
  // A file named otherwise says where its top-level keys could go.
  EXPECT_NE(errorsOf("echo_difference: 0.07\n")
                .find("p.yaml:1: key 'echo_difference' outside a "
                      "section"),
            std::string::npos);
}

// Every options field the nodes read from their namespaces (chain.launch loads each shipped
// file into its own node's, as rosparam does: every key of the file) equals what classify_bag
// builds from --params with the three files.
TEST(ParamsFile, ShippedConfigGivesTheNodesAndClassifyBagTheSameOptions) {
  rc::ChainOptions offline;
  std::vector<std::string> errors;
  for (const char* file :
       {"config/prefilter.yaml", "config/postfilter.yaml", "config/tsd_mapper.yaml"})
    ASSERT_TRUE(rc::loadChainParams(file, offline, errors)) << file << ": " << errors.at(0);

  const auto nodeReads = [](const std::string& file, rc::ChainComponent component) {
    const YAML::Node map = YAML::LoadFile(file);
    const rc::ParameterLookup lookup = [map](const std::string& key) {
      rc::ParameterValue value;
      if (!map[key]) return value;
      value.state = rc::ParameterValue::State::kNumber;
      const std::string text = map[key].Scalar();
      value.number = text == "true" ? 1.0 : text == "false" ? 0.0 : map[key].as<double>();
      return value;
    };
    rc::ChainOptions node;
    std::vector<std::string> node_errors;
    rc::loadComponentParameters(component, lookup, node, node_errors);
    EXPECT_TRUE(node_errors.empty()) << file << ": " << node_errors.at(0);
    return node;
  };
  const rc::ChainOptions pre = nodeReads("config/prefilter.yaml", rc::ChainComponent::kPreFilter);
  const rc::ChainOptions post =
      nodeReads("config/postfilter.yaml", rc::ChainComponent::kPostFilter);
  const rc::ChainOptions mapper =
      nodeReads("config/tsd_mapper.yaml", rc::ChainComponent::kTsdMapper);

  const auto expectSame = [](const auto& node, const auto& tool, const char* component) {
    for (const rc::ParameterSpec& spec : rc::parameterSpecs(node)) {
      double a = 0.0, b = 0.0;
      ASSERT_TRUE(rc::parameterValue(node, spec.key, a));
      ASSERT_TRUE(rc::parameterValue(tool, spec.key, b));
      EXPECT_DOUBLE_EQ(a, b) << component << " " << spec.key;
    }
  };
  expectSame(pre.prefilter, offline.prefilter, "prefilter");
  expectSame(post.classifier.postfilter, offline.classifier.postfilter, "postfilter");
  expectSame(post.classifier.history, offline.classifier.history, "history");
  expectSame(post.classifier.pass_by, offline.classifier.pass_by, "pass_by");
  expectSame(mapper.mapper, offline.mapper, "tsd_mapper");
  EXPECT_EQ(post.classifier.pass_by_trigger, offline.classifier.pass_by_trigger);
  EXPECT_EQ(mapper.refine_map, offline.refine_map);
  // Keys several components share, each keeping its own file's value.
  EXPECT_EQ(offline.prefilter.max_surfaces, 8);
  EXPECT_EQ(offline.classifier.postfilter.max_surfaces, 32);
  EXPECT_EQ(offline.classifier.postfilter.ransac_iterations, 200);
  EXPECT_DOUBLE_EQ(offline.classifier.postfilter.segment_gap, 0.3);
  EXPECT_DOUBLE_EQ(offline.classifier.postfilter.cell_size, 0.02);
  EXPECT_DOUBLE_EQ(offline.mapper.grid.cell_size, 0.025);
}

TEST(ParamsFile, UnknownKeysAndBadValuesNamedByLine) {
  const std::string e =
      errorsOf("prefilter:\n  echo_difference: 0.05\n  echodiff: 3\n  ransac_iterations: x\n");
  EXPECT_NE(e.find("p.yaml:3: unknown key 'echodiff' in section prefilter"), std::string::npos)
      << e;
  EXPECT_NE(e.find("'x' at p.yaml:4"), std::string::npos) << e;
  const std::string f = errorsOf("echo_difference: 0.05\nechodiff: 3\n", "prefilter.yaml");
  EXPECT_NE(f.find("prefilter.yaml:2: unknown key 'echodiff'"), std::string::npos) << f;
  // A post-filter key in the pre-filter's section is unknown there.
  EXPECT_NE(errorsOf("prefilter:\n  min_reflected_points: 3\n").find("in section prefilter"),
            std::string::npos);
}

// Malformed files must neither abort the tool nor pass silently.
TEST(ParamsFile, MalformedFilesAreErrors) {
  EXPECT_NE(errorsOf("- echo_difference\n- 0.05\n").find("must hold a map"), std::string::npos);
  EXPECT_NE(errorsOf("0.05\n").find("must hold a map"), std::string::npos);
  EXPECT_NE(errorsOf("").find("must hold a map"), std::string::npos);
  EXPECT_NE(errorsOf("[a, b]: 1\n").find("p.yaml:1: a key must be a name"), std::string::npos);
  EXPECT_NE(errorsOf("echo_difference: [0.05\n").find("p.yaml:"), std::string::npos);
  EXPECT_NE(errorsOf("prefilter: 3\n").find("section prefilter must be a map"), std::string::npos);
  const std::pair<const char*, const char*> bad_values[] = {
      {"keyframe_distance: -1\n", "postfilter.yaml"},
      {"keyframe_angle: .nan\n", "postfilter.yaml"},
      {"integrate_distance: .nan\n", "tsd_mapper.yaml"},
      {"echo_difference: .inf\n", "prefilter.yaml"},
      {"echo_difference: {a: 1}\n", "prefilter.yaml"},
      {"pass_by_trigger: maybe\n", "postfilter.yaml"}};
  for (const auto& [bad, source] : bad_values) {
    const std::string e = errorsOf(bad, source);
    const std::string key = std::string(bad).substr(0, std::string(bad).find(':'));
    EXPECT_NE(e.find(key), std::string::npos) << bad << " gave: " << e;
    EXPECT_EQ(e.find("unknown key"), std::string::npos) << bad << " gave: " << e;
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
