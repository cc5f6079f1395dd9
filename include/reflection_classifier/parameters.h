// Every tunable option of the core in one table per options struct: key, range, kind. One
// function fills a struct from any source of named values (ROS parameters, dynamic_reconfigure,
// a YAML file) and names every bad value; validate() checks a filled struct by the same table.
// The defaults are the structs' own initialisers: the one place they live (a test holds the
// .cfg files and config/*.yaml to them). ROS-free.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "reflection_classifier/history.h"
#include "reflection_classifier/pass_by_trigger.h"
#include "reflection_classifier/postfilter_options.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/tsd_mapper.h"
#include "reflection_classifier/urg_driver_options.h"

namespace reflection_classifier {

struct ParameterSpec {
  const char* key;
  double min, max;  // inclusive range of finite values
  bool integer;
};

// A value read from a source: absent, a number, or present but not a number (`error` says
// what it is instead).
struct ParameterValue {
  enum class State { kAbsent, kNumber, kNotANumber } state = State::kAbsent;
  double number = 0.0;
  std::string error;
};
using ParameterLookup = std::function<ParameterValue(const std::string& key)>;

// The table of an options struct, in the order of its fields.
std::vector<ParameterSpec> parameterSpecs(const PreFilterOptions&);
std::vector<ParameterSpec> parameterSpecs(const PostFilterOptions&);
std::vector<ParameterSpec> parameterSpecs(const HistoryOptions&);
std::vector<ParameterSpec> parameterSpecs(const PassByOptions&);
std::vector<ParameterSpec> parameterSpecs(const TsdMapperOptions&);
std::vector<ParameterSpec> parameterSpecs(const UrgDriverOptions&);

// Sets every field whose key the lookup has; appends one message per bad value (not a number,
// not finite, not an integer where one is needed, out of range) and leaves that field as it
// was. True when nothing was wrong.
bool loadParameters(const ParameterLookup& lookup, PreFilterOptions& options,
                    std::vector<std::string>& errors);
bool loadParameters(const ParameterLookup& lookup, PostFilterOptions& options,
                    std::vector<std::string>& errors);
bool loadParameters(const ParameterLookup& lookup, HistoryOptions& options,
                    std::vector<std::string>& errors);
bool loadParameters(const ParameterLookup& lookup, PassByOptions& options,
                    std::vector<std::string>& errors);
bool loadParameters(const ParameterLookup& lookup, TsdMapperOptions& options,
                    std::vector<std::string>& errors);
bool loadParameters(const ParameterLookup& lookup, UrgDriverOptions& options,
                    std::vector<std::string>& errors);

// Every field of a filled struct against its table; `error` names each bad value ("; "
// between them).
bool validate(const PreFilterOptions& options, std::string& error);
bool validate(const PostFilterOptions& options, std::string& error);
bool validate(const HistoryOptions& options, std::string& error);
bool validate(const PassByOptions& options, std::string& error);
bool validate(const TsdMapperOptions& options, std::string& error);
// Also angle_min < angle_max.
bool validate(const UrgDriverOptions& options, std::string& error);

// Reads the value of one field by its key (for the tests that compare defaults); false for a
// key the struct does not have.
bool parameterValue(const PreFilterOptions& options, const std::string& key, double& value);
bool parameterValue(const PostFilterOptions& options, const std::string& key, double& value);
bool parameterValue(const HistoryOptions& options, const std::string& key, double& value);
bool parameterValue(const PassByOptions& options, const std::string& key, double& value);
bool parameterValue(const TsdMapperOptions& options, const std::string& key, double& value);
bool parameterValue(const UrgDriverOptions& options, const std::string& key, double& value);

}  // namespace reflection_classifier
