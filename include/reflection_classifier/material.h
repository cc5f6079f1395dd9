// The material of a reflective surface from its evidence: the reflected-points test (ICP), the
// intensity factor I2/I1 and the Phong exponent, combined by one rule (docs/DESIGN.md section
// 9.6, "The material rule"). ROS-free.
#pragma once

#include <cstdint>

#include "reflection_classifier/postfilter_options.h"

namespace reflection_classifier {

enum class Material : uint8_t { kUnknown = 0, kMirror = 1, kGlass = 2, kMetal = 3 };
const char* materialName(Material material);

struct MaterialEvidence {
  double phong_exponent = 0.0;  // fitted n of ln(I s^2) = ln k + n ln cos(theta)
  double phong_residual = 0.0;  // RMS of that fit (ln units)
  int phong_samples = 0;
  double intensity_factor = 0.0;         // median over scans of mean I2 / mean I1
  double intensity_factor_spread = 0.0;  // interquartile range of the per-scan factors
  int factor_scans = 0;
  double reflection_fit = 0.0;  // share of tested scans whose reflected points fit
  int reflection_tested = 0;
  int observations = 0;  // scans with returns on the surface
};

struct MaterialVerdict {
  Material material = Material::kUnknown;
  double confidence = 0.0;  // 0..1
};

// With at least 3 scans whose reflected points were tested, a share of good fits of
// reflection_fit_specular or more makes the surface specular (METAL when I2/I1 < metal_factor,
// else MIRROR), less makes it GLASS; untested, I2/I1 > glass_factor gives GLASS and a Phong
// exponent above metal_phong_exponent METAL (lower confidence); otherwise UNKNOWN.
MaterialVerdict decideMaterial(const PostFilterOptions& options, const MaterialEvidence& evidence);

// Whether the intensities of a specular surface are metal's rather than a mirror's: metal's
// weak diffuse return comes first and is the stronger one (I2/I1 < metal_factor), or its
// factor swings from scan to scan (relative spread > metal_factor_spread). False with fewer
// than 10 scans with an I2/I1. For specular surfaces the reflected-points test could not try.
bool metalIntensities(const PostFilterOptions& options, const MaterialEvidence& evidence);

// Labels for returns on and behind a surface of this material (REFLECTIVE / AFFECTED while
// unknown).
struct MaterialLabels {
  uint8_t on, behind;
};
MaterialLabels labelsOf(Material material);

}  // namespace reflection_classifier
