#include "reflection_classifier/parameters.h"

#include <cmath>
#include <cstdio>

namespace reflection_classifier {

namespace {

// One table row bound to a field of an options struct.
template <typename Options>
struct Field {
  ParameterSpec spec;
  double Options::*real = nullptr;
  int Options::*whole = nullptr;
};

template <typename Options>
Field<Options> real(const char* key, double min, double max, double Options::*member) {
  return {{key, min, max, false}, member, nullptr};
}
template <typename Options>
Field<Options> whole(const char* key, int min, int max, int Options::*member) {
  return {{key, static_cast<double>(min), static_cast<double>(max), true}, nullptr, member};
}

const std::vector<Field<PreFilterOptions>>& fields(const PreFilterOptions&) {
  using O = PreFilterOptions;
  static const std::vector<Field<O>> table = {
      real<O>("echo_difference", 0.005, 5.0, &O::echo_difference),
      real<O>("sparse_threshold", 0.005, 1.0, &O::sparse_threshold),
      whole<O>("sparse_window", 1, 10, &O::sparse_window),
      real<O>("continuity_angle", 0.0, 1.5, &O::continuity_angle),
      real<O>("ransac_threshold", 0.005, 1.0, &O::ransac_threshold),
      whole<O>("ransac_iterations", 1, 100000, &O::ransac_iterations),
      whole<O>("ransac_min_points", 2, 10000, &O::ransac_min_points),
      whole<O>("min_surface_points", 2, 10000, &O::min_surface_points),
      real<O>("surface_band", 0.005, 1.0, &O::surface_band),
      real<O>("segment_gap", 0.01, 10.0, &O::segment_gap),
      real<O>("specular_lobe", 0.0, 1.5, &O::specular_lobe),
      whole<O>("max_surfaces", 0, 100, &O::max_surfaces),
  };
  return table;
}

const std::vector<Field<PostFilterOptions>>& fields(const PostFilterOptions&) {
  using O = PostFilterOptions;
  static const std::vector<Field<O>> table = {
      real<O>("echo_difference", 0.005, 5.0, &O::echo_difference),
      real<O>("cell_size", 0.005, 1.0, &O::cell_size),
      real<O>("ransac_threshold", 0.005, 1.0, &O::ransac_threshold),
      whole<O>("ransac_iterations", 1, 100000, &O::ransac_iterations),
      whole<O>("min_surface_cells", 2, 10000, &O::min_surface_cells),
      real<O>("segment_gap", 0.01, 10.0, &O::segment_gap),
      real<O>("corner_margin", 0.0, 2.0, &O::corner_margin),
      real<O>("surface_band", 0.005, 1.0, &O::surface_band),
      real<O>("angle_threshold", 0.0, 1.5, &O::angle_threshold),
      real<O>("glass_reflection_angle", 0.0, 1.5, &O::glass_reflection_angle),
      real<O>("reflection_test_angle", 0.0, 1.5, &O::reflection_test_angle),
      real<O>("merge_angle", 0.0, 0.5, &O::merge_angle),
      real<O>("merge_distance", 0.0, 1.0, &O::merge_distance),
      whole<O>("max_surfaces", 0, 1000, &O::max_surfaces),
      whole<O>("min_factor_beams", 1, 10000, &O::min_factor_beams),
      whole<O>("min_reflected_points", 2, 100000, &O::min_reflected_points),
      whole<O>("max_icp_scans", 0, 10000, &O::max_icp_scans),
      real<O>("icp_max_translation", 0.001, 1.0, &O::icp_max_translation),
      real<O>("icp_max_rotation", 0.001, 1.5, &O::icp_max_rotation),
      real<O>("icp_max_rms", 0.001, 1.0, &O::icp_max_rms),
      real<O>("reflection_fit_specular", 0.05, 1.0, &O::reflection_fit_specular),
      real<O>("glass_factor", 0.0, 10.0, &O::glass_factor),
      real<O>("metal_factor", 0.0, 5.0, &O::metal_factor),
      real<O>("metal_factor_spread", 0.0, 10.0, &O::metal_factor_spread),
      real<O>("mirror_factor_spread", 0.0, 10.0, &O::mirror_factor_spread),
      real<O>("metal_law_residual", 0.0, 10.0, &O::metal_law_residual),
      real<O>("metal_phong_exponent", 1.0, 100000.0, &O::metal_phong_exponent),
      whole<O>("run_threads", 1, 64, &O::run_threads),
  };
  return table;
}

const std::vector<Field<HistoryOptions>>& fields(const HistoryOptions&) {
  using O = HistoryOptions;
  static const std::vector<Field<O>> table = {
      real<O>("keyframe_distance", 0.0, 10.0, &O::keyframe_distance),
      real<O>("keyframe_angle", 0.0, M_PI, &O::keyframe_angle),
      whole<O>("max_scans", 1, 1000000, &O::max_scans),
      real<O>("memory_budget_mb", 1.0, 65536.0, &O::memory_budget_mb),
  };
  return table;
}

const std::vector<Field<PassByOptions>>& fields(const PassByOptions&) {
  using O = PassByOptions;
  static const std::vector<Field<O>> table = {
      real<O>("min_view_span", 0.0, 2.0 * M_PI, &O::min_view_span),
      whole<O>("quiet_scans", 1, 100000, &O::quiet_scans),
      real<O>("min_travel", 0.0, 1000.0, &O::min_travel),
      whole<O>("min_candidates", 1, 10000000, &O::min_candidates),
      real<O>("refresh_interval", 0.0, 3600.0, &O::refresh_interval),
      real<O>("survey_travel", 0.0, 1000.0, &O::survey_travel),
  };
  return table;
}

const std::vector<Field<UrgDriverOptions>>& fields(const UrgDriverOptions&) {
  using O = UrgDriverOptions;
  static const std::vector<Field<O>> table = {
      whole<O>("ip_port", 1, 65535, &O::ip_port),
      whole<O>("serial_baud", 19200, 750000, &O::serial_baud),
      real<O>("angle_min", -M_PI, M_PI, &O::angle_min),
      real<O>("angle_max", -M_PI, M_PI, &O::angle_max),
      whole<O>("cluster", 1, 99, &O::cluster),
      whole<O>("skip", 0, 9, &O::skip),
      real<O>("time_offset", -10.0, 10.0, &O::time_offset),
      real<O>("connect_timeout", 0.01, 60.0, &O::connect_timeout),
      real<O>("read_timeout", 0.01, 60.0, &O::read_timeout),
      whole<O>("max_consecutive_errors", 1, 1000, &O::max_consecutive_errors),
      real<O>("diagnostics_tolerance", 0.0, 1.0, &O::diagnostics_tolerance),
  };
  return table;
}

// The mapper's options are nested (grid, registration): fields of the outer struct reached
// through accessors, so the table holds getters instead of member pointers.
struct MapperField {
  ParameterSpec spec;
  double* (*real)(TsdMapperOptions&);
  int* (*whole)(TsdMapperOptions&);
};

const std::vector<MapperField>& mapperFields() {
  using O = TsdMapperOptions;
  static const std::vector<MapperField> table = {
      {{"cell_size", 0.005, 1.0, false}, [](O& o) { return &o.grid.cell_size; }, nullptr},
      {{"truncation_cells", 1, 100, true}, nullptr, [](O& o) { return &o.grid.truncation_cells; }},
      {{"max_range", 0.1, 100.0, false}, [](O& o) { return &o.grid.max_range; }, nullptr},
      {{"free_range", 0.0, 100.0, false}, [](O& o) { return &o.grid.free_range; }, nullptr},
      {{"integrate_distance", 0.0, 10.0, false},
       [](O& o) { return &o.integrate_distance; },
       nullptr},
      {{"integrate_angle", 0.0, M_PI, false}, [](O& o) { return &o.integrate_angle; }, nullptr},
      {{"max_jump", 0.001, 10.0, false}, [](O& o) { return &o.registration.max_jump; }, nullptr},
      {{"max_rms", 0.001, 1.0, false}, [](O& o) { return &o.registration.max_rms; }, nullptr},
      {{"lost_inlier_share", 0.0, 1.0, false}, [](O& o) { return &o.lost_inlier_share; }, nullptr},
      {{"odom_translation_noise", 0.0, 1.0, false},
       [](O& o) { return &o.odom_translation_noise; },
       nullptr},
      {{"odom_turn_noise", 0.0, 1.0, false}, [](O& o) { return &o.odom_turn_noise; }, nullptr},
      {{"odom_turn_per_metre_noise", 0.0, 1.0, false},
       [](O& o) { return &o.odom_turn_per_metre_noise; },
       nullptr},
  };
  return table;
}

// What is wrong with `value` for `spec`; empty when nothing.
std::string problemWith(const ParameterSpec& spec, double value) {
  char text[160];
  if (!std::isfinite(value)) {
    std::snprintf(text, sizeof(text), "%s is %g, must be a finite number in [%g, %g]", spec.key,
                  value, spec.min, spec.max);
  } else if (spec.integer && value != std::floor(value)) {
    std::snprintf(text, sizeof(text), "%s is %g, must be a whole number in [%g, %g]", spec.key,
                  value, spec.min, spec.max);
  } else if (value < spec.min || value > spec.max) {
    std::snprintf(text, sizeof(text), "%s is %g, outside [%g, %g]", spec.key, value, spec.min,
                  spec.max);
  } else {
    return std::string();
  }
  return text;
}

// Reads one field: the spec, and where its value lives (exactly one of real and whole).
bool readField(const ParameterLookup& lookup, const ParameterSpec& spec, double* real, int* whole,
               std::vector<std::string>& errors) {
  const ParameterValue value = lookup(spec.key);
  if (value.state == ParameterValue::State::kAbsent) return true;
  if (value.state == ParameterValue::State::kNotANumber) {
    errors.push_back(std::string(spec.key) + " must be a number: " + value.error);
    return false;
  }
  const std::string problem = problemWith(spec, value.number);
  if (!problem.empty()) {
    errors.push_back(problem);
    return false;
  }
  if (real) *real = value.number;
  if (whole) *whole = static_cast<int>(value.number);
  return true;
}

template <typename Options>
bool loadTable(const ParameterLookup& lookup, Options& options, std::vector<std::string>& errors) {
  bool ok = true;
  for (const auto& f : fields(options))
    ok &= readField(lookup, f.spec, f.real ? &(options.*f.real) : nullptr,
                    f.whole ? &(options.*f.whole) : nullptr, errors);
  return ok;
}

template <typename Options>
bool valueOf(const Options& options, const std::string& key, double& value) {
  for (const auto& f : fields(options)) {
    if (key != f.spec.key) continue;
    value = f.real ? options.*f.real : static_cast<double>(options.*f.whole);
    return true;
  }
  return false;
}

template <typename Options>
std::vector<ParameterSpec> specsOf(const Options& options) {
  std::vector<ParameterSpec> specs;
  for (const auto& f : fields(options)) specs.push_back(f.spec);
  return specs;
}

// Checks a filled struct by loading its own values back through the table.
template <typename Options>
bool validateBy(const Options& options, std::string& error) {
  std::vector<std::string> errors;
  Options copy = options;
  const ParameterLookup own = [&](const std::string& key) {
    ParameterValue v;
    v.state = ParameterValue::State::kNumber;
    parameterValue(options, key, v.number);
    return v;
  };
  loadParameters(own, copy, errors);
  error.clear();
  for (const std::string& e : errors) error += (error.empty() ? "" : "; ") + e;
  return errors.empty();
}

}  // namespace

std::vector<ParameterSpec> parameterSpecs(const PreFilterOptions& o) { return specsOf(o); }
std::vector<ParameterSpec> parameterSpecs(const PostFilterOptions& o) { return specsOf(o); }
std::vector<ParameterSpec> parameterSpecs(const HistoryOptions& o) { return specsOf(o); }
std::vector<ParameterSpec> parameterSpecs(const PassByOptions& o) { return specsOf(o); }
std::vector<ParameterSpec> parameterSpecs(const UrgDriverOptions& o) { return specsOf(o); }
std::vector<ParameterSpec> parameterSpecs(const TsdMapperOptions&) {
  std::vector<ParameterSpec> specs;
  for (const MapperField& f : mapperFields()) specs.push_back(f.spec);
  return specs;
}

bool loadParameters(const ParameterLookup& lookup, PreFilterOptions& options,
                    std::vector<std::string>& errors) {
  return loadTable(lookup, options, errors);
}
bool loadParameters(const ParameterLookup& lookup, PostFilterOptions& options,
                    std::vector<std::string>& errors) {
  return loadTable(lookup, options, errors);
}
bool loadParameters(const ParameterLookup& lookup, HistoryOptions& options,
                    std::vector<std::string>& errors) {
  return loadTable(lookup, options, errors);
}
bool loadParameters(const ParameterLookup& lookup, PassByOptions& options,
                    std::vector<std::string>& errors) {
  return loadTable(lookup, options, errors);
}
bool loadParameters(const ParameterLookup& lookup, UrgDriverOptions& options,
                    std::vector<std::string>& errors) {
  return loadTable(lookup, options, errors);
}
bool loadParameters(const ParameterLookup& lookup, TsdMapperOptions& options,
                    std::vector<std::string>& errors) {
  bool ok = true;
  for (const MapperField& f : mapperFields())
    ok &= readField(lookup, f.spec, f.real ? f.real(options) : nullptr,
                    f.whole ? f.whole(options) : nullptr, errors);
  return ok;
}

bool parameterValue(const PreFilterOptions& o, const std::string& key, double& value) {
  return valueOf(o, key, value);
}
bool parameterValue(const PostFilterOptions& o, const std::string& key, double& value) {
  return valueOf(o, key, value);
}
bool parameterValue(const HistoryOptions& o, const std::string& key, double& value) {
  return valueOf(o, key, value);
}
bool parameterValue(const PassByOptions& o, const std::string& key, double& value) {
  return valueOf(o, key, value);
}
bool parameterValue(const UrgDriverOptions& o, const std::string& key, double& value) {
  return valueOf(o, key, value);
}
bool parameterValue(const TsdMapperOptions& o, const std::string& key, double& value) {
  TsdMapperOptions copy = o;
  for (const MapperField& f : mapperFields()) {
    if (key != f.spec.key) continue;
    value = f.real ? *f.real(copy) : static_cast<double>(*f.whole(copy));
    return true;
  }
  return false;
}

bool validate(const PreFilterOptions& o, std::string& error) { return validateBy(o, error); }
bool validate(const PostFilterOptions& o, std::string& error) { return validateBy(o, error); }
bool validate(const HistoryOptions& o, std::string& error) { return validateBy(o, error); }
bool validate(const PassByOptions& o, std::string& error) { return validateBy(o, error); }
bool validate(const TsdMapperOptions& o, std::string& error) { return validateBy(o, error); }
bool validate(const UrgDriverOptions& o, std::string& error) {
  validateBy(o, error);
  if (!(o.angle_min < o.angle_max))
    error += std::string(error.empty() ? "" : "; ") + "angle_min must be smaller than angle_max";
  return error.empty();
}

}  // namespace reflection_classifier
