// The Reflection Classifier (Koch et al. 2016, section 4): global surfaces from the pooled
// pre-filter candidates of the scan history, every stored return relabelled in front / on /
// behind them, and the material of each surface from three checks combined by one rule.
// ROS-free; PCL (RANSAC, ICP) stays in the .cpp files.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "reflection_classifier/history.h"

namespace reflection_classifier {

enum class Material : uint8_t { kUnknown = 0, kMirror = 1, kGlass = 2, kMetal = 3 };
const char* materialName(Material material);

struct PostFilterOptions {
  double echo_difference = 0.05;   // m: a first echo this far before the last is a candidate
  double cell_size = 0.02;         // m: pooled candidates are thinned to one per cell
  double ransac_threshold = 0.04;  // m
  int ransac_iterations = 200;
  int min_surface_cells = 15;   // cells a global surface needs
  double segment_gap = 0.3;     // m: a gap this wide splits a line into two surfaces
  double corner_margin = 0.15;  // m at each end of a surface where returns are not relabelled
  double surface_band = 0.05;   // m: half width of "on the surface"
  double angle_threshold =
      0.349;  // rad (20 deg): beams closer than this to the surface plane are left alone
  double merge_angle = 0.087;   // rad: a new surface this close in direction ...
  double merge_distance = 0.1;  // m: ... and this close to a known one refines it
  int max_surfaces = 32;
  // Material checks.
  int min_factor_beams = 5;              // beams with a surface and a later echo for a scan's I2/I1
  int min_reflected_points = 20;         // behind-surface returns for a scan's ICP test
  int max_icp_scans = 40;                // scans tested per surface (evenly spread)
  double icp_max_translation = 0.1;      // m of a good reflected-points fit
  double icp_max_rotation = 0.1745;      // rad (10 deg)
  double icp_max_rms = 0.05;             // m of a good fit
  double reflection_fit_specular = 0.5;  // share of good fits that makes a surface specular
  double glass_factor = 1.2;             // I2/I1 above which a non-specular surface is glass
  double metal_factor = 0.88;            // I2/I1 below which a specular surface is metal
  double metal_phong_exponent = 500.0;   // n above which a surface without reflections is metal
};

bool validate(const PostFilterOptions& options, std::string& error);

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

struct GlobalSurface {
  uint32_t id = 0;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  Material material = Material::kUnknown;
  double confidence = 0.0;
  MaterialEvidence evidence;

  Eigen::Vector2d direction() const { return (end - start).normalized(); }
  Eigen::Vector2d normal() const { return {-direction().y(), direction().x()}; }
  double length() const { return (end - start).norm(); }
  // Mirror image of a point across the surface line.
  Eigen::Vector2d reflect(const Eigen::Vector2d& p) const;
};

// Fills material and confidence from the evidence (the rule of the README): with at least 3
// scans whose reflected points were tested, a share of good fits of reflection_fit_specular or
// more makes the surface specular (METAL when I2/I1 < metal_factor, else MIRROR), less makes it
// GLASS; untested, I2/I1 > glass_factor gives GLASS and a Phong exponent above
// metal_phong_exponent METAL (lower confidence); otherwise UNKNOWN.
void decideMaterial(const PostFilterOptions& options, GlobalSurface& surface);

// Labels of one scan against known surfaces (typed ones give their final labels).
void labelAgainstGlobalSurfaces(const StoredScan& scan, const std::vector<GlobalSurface>& surfaces,
                                const PostFilterOptions& options, std::vector<uint8_t>& labels);

struct ClassificationRun {
  std::vector<GlobalSurface> surfaces;
  std::vector<std::vector<uint8_t>> labels;  // per scan of the input, per return
  std::vector<Eigen::Vector2d> recovered;    // reflections mapped back to where the object is
  double seconds = 0.0;
};

// One classification run over `scans`, refining `previous` surfaces (ids are kept).
ClassificationRun classify(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                           const std::vector<GlobalSurface>& previous,
                           const PostFilterOptions& options);

// Points of the history whose label is one of `labels`, thinned to one per `cell`, for the
// layer clouds.
std::vector<Eigen::Vector2d> layerPoints(
    const std::vector<std::shared_ptr<const StoredScan>>& scans,
    const std::vector<std::vector<uint8_t>>& labels, const std::vector<uint8_t>& wanted,
    double cell);

// The pass-by trigger: fires when reflective returns were seen over a wide enough range of
// viewing directions and the robot has since moved on (none seen for a while, far enough).
struct PassByOptions {
  double min_view_span = 0.6;  // rad of viewing directions onto the candidates
  int quiet_scans = 40;        // scans without reflective returns after them
  double min_travel = 1.0;     // m travelled since the first candidate
  int min_candidates = 200;    // reflective returns pooled since the last run
};

class PassByTrigger {
 public:
  explicit PassByTrigger(const PassByOptions& options = PassByOptions()) : options_(options) {}
  // Feeds one scan (its pose and pre-filter labels); true when a run is due.
  bool update(const StoredScan& scan);
  void reset();

 private:
  PassByOptions options_;
  int candidates_ = 0;
  int quiet_ = 0;
  double view_min_ = 0.0, view_max_ = 0.0;
  Eigen::Vector2d first_position_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d last_position_ = Eigen::Vector2d::Zero();
  double travelled_ = 0.0;
};

}  // namespace reflection_classifier
