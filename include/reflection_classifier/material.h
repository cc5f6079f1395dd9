// The material of a reflective surface from its evidence: the reflected-points test (ICP), the
// intensity factor I2/I1 and the Phong exponent, combined by one rule, with what holes in walls
// add and which of two verdicts on a surface stands (docs/DESIGN.md section 9.6, "The material
// rule"). ROS-free.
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
  // On the beams with an I1 and an I2: the RMS of ln I1 about its least-squares fit
  // a + b ln cos(theta) + c ln s, over law_beams beams (0 below kMinLawBeams).
  double law_residual = 0.0;
  int law_beams = 0;
  // The sensor's relative intensity noise over the run's history (intensity_noise.h): metal's
  // first returns follow their law to within it, so the law's threshold is at least
  // kLawNoiseMargin times it.
  double intensity_noise = 0.0;
  double reflection_fit = 0.0;  // share of tested scans whose reflected points fit
  int reflection_tested = 0;
  // Where fewer than kMinTestedScans scans could be tested (a short mirror seen only from far
  // away gives a few returns behind it per scan): the returns behind it of every scan's beams
  // steeper than reflection_test_angle, and the share of them that are reflections
  // (ReflectionTest::landings). Glass reflects at grazing incidence only.
  int landing_returns = 0;
  double landing_share = 0.0;
  int observations = 0;  // scans with returns on the surface
};

// Scans whose reflected points were tested before the test decides.
constexpr int kMinTestedScans = 3;
// Steep returns behind an untested surface before their landing share says anything, and the
// share of reflections from which it is specular: behind glass a mirror image lands on a real
// return by chance (3 % of the objects seen through it on the training scenes).
constexpr int kMinLandingReturns = 30;
constexpr double kSpecularLanding = 0.5;
// Beams with an I1 and an I2 before the residual of I1's law says anything.
constexpr int kMinLawBeams = 50;
// A metal's law residual is its sensor's intensity noise; a mirror's front adds what it reflects.
constexpr double kLawNoiseMargin = 1.5;

// The law residual below which a specular surface is metal: metal_law_residual, or
// kLawNoiseMargin times the intensity noise of a noisier sensor.
double metalLawLimit(const PostFilterOptions& options, const MaterialEvidence& evidence);

struct MaterialVerdict {
  Material material = Material::kUnknown;
  double confidence = 0.0;  // 0..1
};

// With at least kMinTestedScans scans whose reflected points were tested, a share of good fits of
// reflection_fit_specular or more makes the surface specular (METAL when I2/I1 < metal_factor,
// else MIRROR), less makes it GLASS; untested, I2/I1 > glass_factor gives GLASS and a Phong
// exponent above metal_phong_exponent METAL (lower confidence); otherwise UNKNOWN.
MaterialVerdict decideMaterial(const PostFilterOptions& options, const MaterialEvidence& evidence);

// What the holes in walls (hole_surfaces.h) tell of a surface.
struct HoleEvidence {
  bool from_holes = false;   // a hole in a wall went into the surface
  bool silent_hole = false;  // the most silent of them is a silent mirror's (silentMirror)
  bool echo_backed = true;   // echo candidates back it: a piece of theirs, or a hole extending one
};

// The verdict amended by the holes. An untested surface from a silent hole is a silent mirror,
// one the reflected-points test could not try: it overrides UNKNOWN, METAL (untested, from the
// cos^n fit alone: a mirror's front is as specular) and any verdict on a surface no echoes back,
// with METAL when metalIntensities (polished metal leaves the same silent hole), else MIRROR, at
// confidence 0.25. Other verdicts stay.
MaterialVerdict withHoles(const PostFilterOptions& options, const MaterialEvidence& evidence,
                          const HoleEvidence& holes, const MaterialVerdict& verdict);

// Whether the holes bear the surface out: one from holes alone stays only as a silent mirror or
// where the reflected-points test or its landing share found it specular (a doorway leaves a
// hole too).
bool holesBearOut(const PostFilterOptions& options, const MaterialEvidence& evidence,
                  const HoleEvidence& holes);

// The verdict of more evidence stands: a surface's earlier verdict (a run before this one, or the
// surfaces file) is kept over this run's when it had a material and rests on more observations
// than this run's evidence (the surface is not seen again yet, or its scans were evicted).
bool earlierVerdictStands(Material earlier, const MaterialEvidence& earlier_evidence,
                          const MaterialEvidence& evidence);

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

// Mirror or metal: what lies behind the surface is a reflection, never an object.
inline bool isSpecular(Material material) {
  return material == Material::kMirror || material == Material::kMetal;
}

}  // namespace reflection_classifier
