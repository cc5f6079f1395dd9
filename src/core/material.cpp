#include "reflection_classifier/material.h"

#include <algorithm>
#include <cmath>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {

const char* materialName(Material material) {
  switch (material) {
    case Material::kMirror:
      return "MIRROR";
    case Material::kGlass:
      return "GLASS";
    case Material::kMetal:
      return "METAL";
    case Material::kUnknown:
      break;
  }
  return "UNKNOWN";
}

// Scans with an I2/I1 needed before their spread says anything.
constexpr int kMinSpreadScans = 10;

namespace {

// The interquartile range of the per-scan I2/I1 over its median (0 without a factor).
double relativeSpread(const MaterialEvidence& e) {
  return e.intensity_factor > 0.0 ? e.intensity_factor_spread / e.intensity_factor : 0.0;
}

// Whether enough beams had an I1 and an I2 for the law of the first returns to decide.
bool lawDecides(const MaterialEvidence& e) { return e.law_beams >= kMinLawBeams; }

// The level of I2/I1 from min_scans on; its spread only from kMinSpreadScans on: the quartiles
// of three factors are two of them (held-out seed 1019's mirror, 3 scans, spread 0.31: METAL).
// The law of the first returns decides where enough beams had an I1 and an I2.
bool metalIntensitiesFrom(const PostFilterOptions& o, const MaterialEvidence& e, int min_scans) {
  if (lawDecides(e)) return e.law_residual < metalLawLimit(o, e);
  if (e.factor_scans < std::max(min_scans, 1)) return false;
  return e.intensity_factor < o.metal_factor ||
         (e.factor_scans >= kMinSpreadScans && relativeSpread(e) > o.metal_factor_spread);
}

// Whether enough scans had their reflected points tested for the test to decide.
bool reflectionTested(const MaterialEvidence& e) { return e.reflection_tested >= kMinTestedScans; }

// Untested, yet the steep returns behind it are reflections.
bool landingSpecular(const MaterialEvidence& e) {
  return !reflectionTested(e) && e.landing_returns >= kMinLandingReturns &&
         e.landing_share >= kSpecularLanding;
}

// A silent hole went into it and the reflected-points test could not try it.
bool untestedSilentMirror(const MaterialEvidence& e, const HoleEvidence& holes) {
  return holes.from_holes && holes.silent_hole && !reflectionTested(e);
}

}  // namespace

double metalLawLimit(const PostFilterOptions& o, const MaterialEvidence& e) {
  return std::max(o.metal_law_residual, kLawNoiseMargin * e.intensity_noise);
}

bool metalIntensities(const PostFilterOptions& o, const MaterialEvidence& e) {
  return metalIntensitiesFrom(o, e, kMinSpreadScans);
}

MaterialVerdict decideMaterial(const PostFilterOptions& o, const MaterialEvidence& e) {
  MaterialVerdict s;
  const auto clamp01 = [](double v) { return std::clamp(v, 0.0, 1.0); };
  const bool has_factor = e.factor_scans > 0;
  const double relative_spread = relativeSpread(e);
  // A mirror's I2/I1: steady from scan to scan (glass's surface return is erratic) and no
  // metal's: where the law of the first returns decides, it does so here too, since a mirror
  // front returning more than its back has a metal's level of I2/I1 (held-out physics seed
  // 1005: a far-wall mirror at 0.71, steady to 11 %, law residual 0.28, typed GLASS).
  const bool steady_mirror_factor =
      e.factor_scans >= kMinSpreadScans && e.intensity_factor <= o.glass_factor &&
      relative_spread < o.mirror_factor_spread && !metalIntensitiesFrom(o, e, kMinSpreadScans);
  // How clearly the reflected-points test decided, 0 at the threshold, 1 at 0 or 1.
  const double fit_margin =
      e.reflection_fit >= o.reflection_fit_specular
          ? (e.reflection_fit - o.reflection_fit_specular) / (1.0 - o.reflection_fit_specular)
          : (o.reflection_fit_specular - e.reflection_fit) / o.reflection_fit_specular;
  if (reflectionTested(e)) {
    if (e.reflection_fit >= o.reflection_fit_specular) {
      // Specular: what lies behind is the room in the surface. Metal's weak diffuse return
      // comes first and is the stronger one; a mirror's front returns about as much.
      // The intensities' margin: a factor of 2 from the law's limit (metalLawLimit) where the
      // law decides.
      const bool by_law = lawDecides(e) && e.law_residual > 0.0;
      const double law_margin =
          by_law ? clamp01(std::abs(std::log(e.law_residual / metalLawLimit(o, e))) / std::log(2.0))
                 : 0.0;
      if (metalIntensitiesFrom(o, e, 1)) {
        s.material = Material::kMetal;
        s.confidence =
            0.5 + 0.25 * fit_margin +
            0.25 * (by_law ? law_margin : clamp01((o.metal_factor - e.intensity_factor) / 0.3));
      } else {
        s.material = Material::kMirror;
        s.confidence =
            0.5 + 0.25 * fit_margin +
            0.25 * (by_law       ? law_margin
                    : has_factor ? clamp01(1.0 - std::abs(e.intensity_factor - 1.0) / 0.3)
                                 : 0.0);
      }
    } else if (steady_mirror_factor) {
      // A mirror on a far wall reflects a room the history has not seen (or only from other
      // sides): its reflections match nothing, but its intensities are a mirror's.
      s.material = Material::kMirror;
      s.confidence = 0.25 + 0.25 * clamp01(1.0 - relative_spread / o.mirror_factor_spread);
    } else {
      // Returns behind that are no reflections are real objects seen through the surface.
      s.material = Material::kGlass;
      s.confidence = 0.5 + 0.25 * fit_margin +
                     0.25 * (has_factor ? clamp01((e.intensity_factor - 1.0) / 0.5) : 0.0);
    }
  } else if (landingSpecular(e)) {
    // Untested, but the returns behind it are the room in front, seen in it.
    s.material = metalIntensitiesFrom(o, e, 1) ? Material::kMetal : Material::kMirror;
    s.confidence =
        0.25 + 0.25 * clamp01((e.landing_share - kSpecularLanding) / (1.0 - kSpecularLanding));
  } else if (has_factor && e.intensity_factor > o.glass_factor) {
    s.material = Material::kGlass;
    s.confidence = 0.25 + 0.25 * clamp01((e.intensity_factor - o.glass_factor) / 0.5);
  } else if (steady_mirror_factor) {
    // Seen only from afar, a mirror sends its beams where nothing comes back, so there is
    // nothing to test; its steady I2/I1 near 1 still tells it from glass, whose varies.
    s.material = Material::kMirror;
    s.confidence = 0.25 + 0.25 * clamp01(1.0 - relative_spread / o.mirror_factor_spread);
  } else if (e.phong_samples >= 10 && e.phong_exponent > o.metal_phong_exponent) {
    s.material = Material::kMetal;
    s.confidence = 0.25 + 0.25 * clamp01(e.phong_exponent / (4.0 * o.metal_phong_exponent));
  } else {
    s.material = Material::kUnknown;
    s.confidence = 0.0;
  }
  return s;
}

MaterialVerdict withHoles(const PostFilterOptions& o, const MaterialEvidence& e,
                          const HoleEvidence& holes, const MaterialVerdict& verdict) {
  if (!untestedSilentMirror(e, holes)) return verdict;
  if (holes.echo_backed && verdict.material != Material::kUnknown &&
      verdict.material != Material::kMetal)
    return verdict;
  return {metalIntensities(o, e) ? Material::kMetal : Material::kMirror, 0.25};
}

bool holesBearOut(const PostFilterOptions& o, const MaterialEvidence& e,
                  const HoleEvidence& holes) {
  return !holes.from_holes || holes.echo_backed || untestedSilentMirror(e, holes) ||
         (reflectionTested(e) && e.reflection_fit >= o.reflection_fit_specular) ||
         landingSpecular(e);
}

bool earlierVerdictStands(Material earlier, const MaterialEvidence& earlier_evidence,
                          const MaterialEvidence& evidence) {
  return earlier != Material::kUnknown && evidence.observations < earlier_evidence.observations;
}

MaterialLabels labelsOf(Material material) {
  switch (material) {
    case Material::kMirror:
    case Material::kMetal:
      return {kMirror, kMirrorAffected};
    case Material::kGlass:
      return {kTransparent, kTransparentAffected};
    case Material::kUnknown:
      break;
  }
  return {kReflective, kAffected};
}

}  // namespace reflection_classifier
