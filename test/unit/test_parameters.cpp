// One table per options struct: the .cfg defaults and ranges, the Options{} defaults and the
// values of config/*.yaml agree; bad values are named, one message each.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <boost/any.hpp>
#include <cmath>
#include <string>

#include "reflection_classifier/PostFilterConfig.h"
#include "reflection_classifier/PreFilterConfig.h"
#include "reflection_classifier/parameters.h"

namespace rc = reflection_classifier;

namespace {

double numberOf(const boost::any& any) {
  if (const double* d = boost::any_cast<double>(&any)) return *d;
  if (const int* i = boost::any_cast<int>(&any)) return *i;
  ADD_FAILURE() << "not a number";
  return 0.0;
}

// Every parameter of the .cfg: its default equals the options struct's and its range the
// table's.
template <typename Config, typename Options>
void expectCfgAgrees(const Options& defaults, const char* cfg) {
  const std::vector<rc::ParameterSpec> specs = rc::parameterSpecs(defaults);
  const Config def = Config::__getDefault__(), min = Config::__getMin__(),
               max = Config::__getMax__();
  int checked = 0;
  for (const auto& d : Config::__getParamDescriptions__()) {
    double value = 0.0;
    ASSERT_TRUE(rc::parameterValue(defaults, d->name, value))
        << cfg << ": " << d->name << " is not in the core's table";
    boost::any a;
    d->getValue(def, a);
    EXPECT_DOUBLE_EQ(numberOf(a), value) << cfg << ": default of " << d->name;
    for (const rc::ParameterSpec& spec : specs) {
      if (d->name != spec.key) continue;
      d->getValue(min, a);
      EXPECT_DOUBLE_EQ(numberOf(a), spec.min) << cfg << ": minimum of " << d->name;
      d->getValue(max, a);
      EXPECT_DOUBLE_EQ(numberOf(a), spec.max) << cfg << ": maximum of " << d->name;
    }
    ++checked;
  }
  EXPECT_GT(checked, 5) << cfg;
}

// Every key of a config/*.yaml that a table has holds the struct's default.
template <typename Options>
int expectYamlAgrees(const YAML::Node& yaml, const Options& defaults, const std::string& file) {
  int checked = 0;
  for (const auto& entry : yaml) {
    double value = 0.0;
    const std::string key = entry.first.as<std::string>();
    if (!rc::parameterValue(defaults, key, value)) continue;
    EXPECT_DOUBLE_EQ(entry.second.as<double>(), value) << file << ": " << key;
    ++checked;
  }
  return checked;
}

YAML::Node config(const char* name) {
  return YAML::LoadFile(std::string(SOURCE_DIR) + "/config/" + name);
}

rc::ParameterLookup lookupIn(const YAML::Node& yaml) {
  return [yaml](const std::string& key) {
    rc::ParameterValue v;
    if (!yaml[key]) return v;
    try {
      v.number = yaml[key].as<double>();
      v.state = rc::ParameterValue::State::kNumber;
    } catch (const YAML::Exception&) {
      v.state = rc::ParameterValue::State::kNotANumber;
      v.error = "'" + yaml[key].as<std::string>() + "'";
    }
    return v;
  };
}

}  // namespace

TEST(Parameters, CfgDefaultsAndRangesAreTheCoresOwn) {
  expectCfgAgrees<reflection_classifier::PreFilterConfig>(rc::PreFilterOptions(), "PreFilter.cfg");
  expectCfgAgrees<reflection_classifier::PostFilterConfig>(rc::PostFilterOptions(),
                                                           "PostFilter.cfg");
}

TEST(Parameters, ConfigFilesHoldTheDefaults) {
  EXPECT_EQ(expectYamlAgrees(config("prefilter.yaml"), rc::PreFilterOptions(), "prefilter.yaml"),
            12);
  const YAML::Node post = config("postfilter.yaml");
  EXPECT_GE(expectYamlAgrees(post, rc::PostFilterOptions(), "postfilter.yaml"), 10);
  EXPECT_EQ(expectYamlAgrees(post, rc::HistoryOptions(), "postfilter.yaml"), 4);
  EXPECT_EQ(expectYamlAgrees(post, rc::PassByOptions(), "postfilter.yaml"), 6);
  EXPECT_EQ(expectYamlAgrees(config("tsd_mapper.yaml"), rc::TsdMapperOptions(), "tsd_mapper.yaml"),
            12);
  EXPECT_EQ(expectYamlAgrees(config("urg_driver.yaml"), rc::UrgDriverOptions(), "urg_driver.yaml"),
            10);
}

TEST(Parameters, EveryBadValueIsNamed) {
  const YAML::Node bad = YAML::Load(
      "{keyframe_distance: -1, keyframe_angle: .nan, max_scans: 2.5, memory_budget_mb: lots}");
  rc::HistoryOptions history;
  std::vector<std::string> errors;
  EXPECT_FALSE(rc::loadParameters(lookupIn(bad), history, errors));
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_NE(errors[0].find("keyframe_distance is -1, outside [0, 10]"), std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("keyframe_angle"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("whole number"), std::string::npos) << errors[2];
  EXPECT_NE(errors[3].find("'lots'"), std::string::npos) << errors[3];
  // Bad values leave the defaults.
  EXPECT_EQ(history.keyframe_distance, rc::HistoryOptions().keyframe_distance);
  EXPECT_EQ(history.max_scans, rc::HistoryOptions().max_scans);

  rc::TsdMapperOptions mapper;
  errors.clear();
  EXPECT_FALSE(rc::loadParameters(
      lookupIn(YAML::Load("{integrate_distance: .nan, cell_size: 0.05}")), mapper, errors));
  EXPECT_EQ(errors.size(), 1u);
  EXPECT_EQ(mapper.grid.cell_size, 0.05);
  std::string error;
  mapper.registration.max_rms = -1;
  mapper.grid.truncation_cells = 0;
  EXPECT_FALSE(rc::validate(mapper, error));
  EXPECT_NE(error.find("max_rms"), std::string::npos) << error;
  EXPECT_NE(error.find("truncation_cells"), std::string::npos) << error;

  rc::UrgDriverOptions driver;
  driver.angle_min = 1.0;
  driver.angle_max = 0.5;
  driver.cluster = 0;
  EXPECT_FALSE(rc::validate(driver, error));
  EXPECT_NE(error.find("cluster is 0"), std::string::npos) << error;
  EXPECT_NE(error.find("angle_min must be smaller"), std::string::npos) << error;
}

TEST(Parameters, ValidateNamesTheBadValueOfEachStruct) {
  rc::PreFilterOptions prefilter;
  prefilter.echo_difference = -1.0;
  rc::TsdMapperOptions mapper;
  mapper.integrate_distance = std::nan("");
  rc::HistoryOptions history;
  history.keyframe_distance = -1.0;
  std::string error;
  EXPECT_FALSE(rc::validate(prefilter, error));
  EXPECT_NE(error.find("echo_difference"), std::string::npos) << error;
  EXPECT_FALSE(rc::validate(mapper, error));
  EXPECT_NE(error.find("integrate_distance"), std::string::npos) << error;
  EXPECT_FALSE(rc::validate(history, error));
  EXPECT_NE(error.find("keyframe_distance"), std::string::npos) << error;
  EXPECT_TRUE(rc::validate(rc::PreFilterOptions(), error)) << error;
  EXPECT_TRUE(rc::validate(rc::PostFilterOptions(), error)) << error;
  EXPECT_TRUE(rc::validate(rc::HistoryOptions(), error)) << error;
  EXPECT_TRUE(rc::validate(rc::TsdMapperOptions(), error)) << error;
}
