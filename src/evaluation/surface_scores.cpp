#include "reflection_classifier/evaluation/surface_scores.h"

#include <algorithm>
#include <cmath>

#include "reflection_classifier/evaluation/world_truth.h"

namespace reflection_classifier {
namespace evaluation {

double endError(const GlobalSurface& report, const emulator::Segment& segment) {
  const double straight =
      std::max((report.start - segment.from).norm(), (report.end - segment.to).norm());
  const double swapped =
      std::max((report.start - segment.to).norm(), (report.end - segment.from).norm());
  return std::min(straight, swapped);
}

SurfaceScore scoreSurfaces(const emulator::World& world, const std::vector<bool>& counted,
                           const std::vector<GlobalSurface>& reports, double end_tolerance) {
  SurfaceScore score;
  std::vector<int> outcome_of(world.segments.size(), -1);
  for (size_t i = 0; i < world.segments.size(); ++i) {
    const reflection_classifier::Material truth = truthMaterial(world.segments[i]);
    if (truth == reflection_classifier::Material::kUnknown || i >= counted.size() || !counted[i])
      continue;
    outcome_of[i] = static_cast<int>(score.real.size());
    SurfaceOutcome outcome;
    outcome.segment = static_cast<int>(i);
    outcome.truth = truth;
    score.real.push_back(outcome);
  }
  std::vector<bool> taken(world.segments.size(), false);
  for (size_t r = 0; r < reports.size(); ++r) {
    const GlobalSurface& report = reports[r];
    ++score.reported;
    const emulator::Segment* under = segmentUnder(world, report.start, report.end, 0.1, 0.1);
    const int index = under ? static_cast<int>(under - world.segments.data()) : -1;
    // On a wall, on a segment that does not count, or a second report of one: spurious.
    if (index < 0 || truthMaterial(*under) == reflection_classifier::Material::kUnknown) {
      ++score.spurious;
      continue;
    }
    const bool second = taken[index];
    taken[index] = true;
    if (outcome_of[index] < 0) {
      score.spurious += second;
      continue;
    }
    SurfaceOutcome& outcome = score.real[outcome_of[index]];
    const double error = endError(report, *under);
    const bool found = report.material == outcome.truth && error <= end_tolerance;
    if (second) {
      ++score.spurious;
      if (!found || outcome.found) continue;  // a better second report replaces the first
    }
    outcome.reported = true;
    outcome.material = report.material;
    outcome.end_error = error;
    outcome.found = found;
    outcome.report = static_cast<int>(r);
  }
  for (const SurfaceOutcome& outcome : score.real) score.found += outcome.found;
  return score;
}

}  // namespace evaluation
}  // namespace reflection_classifier
