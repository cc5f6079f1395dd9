// The reflected-points test (Koch et al. 2016, section 4.3): returns behind a surface, mirrored
// across it, registered with ICP against the real returns of the history. Where they fit, the
// surface reflects (mirror, metal); where they do not, what lies behind is real (glass).
// ROS-free; PCL stays in the .cpp.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "reflection_classifier/global_surface.h"
#include "reflection_classifier/history.h"
#include "reflection_classifier/point_cells.h"
#include "reflection_classifier/postfilter_options.h"

namespace reflection_classifier {

// One scan's returns behind a surface for the reflected-points test: the first returns behind
// it of beams that met it first and not at grazing incidence, those of beams steeper than
// reflection_test_angle first (`steep` of them). Kept as the returns' places in the stored scan,
// 4 bytes each, not as points: a run over 10 000 scans gathers millions, and the test reads
// at most max_icp_scans scans of a surface's.
struct BehindPoints {
  struct Return {
    uint16_t beam, k;  // StoredScan: at most 65535 beams and returns
  };
  size_t scan = 0;  // index in the run's scans
  std::vector<Return> returns;
  size_t steep = 0;

  // The first `count` of them as points in the fixed frame (ScanPoints of `stored`, their scan).
  std::vector<Eigen::Vector2d> points(const StoredScan& stored, size_t count) const;
};

struct ReflectionFit {
  int tested = 0;  // scans with enough behind points
  int good = 0;    // of them, scans whose mirrored points fit the real returns
};

class ReflectionTest {
 public:
  // The target, from at most 1000 evenly spread scans: real returns (VALID under `labels`,
  // beams with one return) and returns seen behind a surface (AFFECTED); mirrored points fit
  // only to those on their side of the tested surface. Built on up to `threads` threads. The
  // test reads behind points from `scans`, which must outlive it.
  ReflectionTest(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                 const std::vector<std::vector<uint8_t>>& labels, int threads = 1);
  ReflectionTest(const std::vector<std::shared_ptr<const StoredScan>>&&,
                 const std::vector<std::vector<uint8_t>>&, int = 1) = delete;  // it would dangle
  ~ReflectionTest();
  bool empty() const;
  // The target's real returns counted in 5 cm cells, and as the second set the returns seen
  // behind a surface.
  std::shared_ptr<const PointDensity> realReturns() const;

  // Tests up to max_icp_scans of the per-scan behind points; with steep_only, their steep ones
  // (scans with fewer than min_reflected_points of those are left out). They are mirrored
  // across the fitted line and across the one the surface reflects along best
  // (reflectingLine); the better of the two fits counts.
  ReflectionFit test(const GlobalSurface& surface, const std::vector<BehindPoints>& behind,
                     const PostFilterOptions& options, bool steep_only) const;

  // A short surface's line is a few degrees off under centimetres of range noise (a 0.8 m
  // mirror's by 2 deg under 2.8 cm), and its mirror image turns by twice that: 0.3 m at 4 m,
  // so no scan fitted, and ICP's correction (sliding along the walls it matched) was no turn
  // about the surface. Of 80 lines about the fitted one (its middle shifted along the normal and
  // its ends turned, each by up to `reach` in 9 steps, so an end moves by up to twice `reach`),
  // the one across which most of `behind`, mirrored, land within 0.1 m of a real return; the
  // fitted line unless it shows a reflection already (a fifth of them land) and another lands
  // more than a tenth of them more.
  GlobalSurface reflectingLine(const GlobalSurface& fitted,
                               const std::vector<Eigen::Vector2d>& behind, double reach) const;

  // Returns behind a piece of a surface line, of every scan, and of them the reflections: those
  // whose mirror image across the line lies within 0.1 m of a real return.
  struct Landing {
    size_t behind = 0;
    size_t reflections = 0;
  };
  // Per `bin` m along [a, b]: the returns that beams crossing it at least asin(min_facing) off
  // its plane give more than kBehindMargin (0.3 m) behind it (range noise puts wall returns just
  // behind the line, and those mirror onto the wall itself).
  std::vector<Landing> landings(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                                const Eigen::Vector2d& a, const Eigen::Vector2d& b, double band,
                                double min_facing, double bin) const;

  // A specular surface goes on where no candidate showed it (metal far from what it reflects
  // gives no weak first echo): grows it along its line while the returns behind the next piece,
  // mirrored across the line, land on real returns, i.e. are reflections too (70 % of 10 or
  // more in each 5 cm), along its line refitted first (refitLine). Beams closer than
  // asin(min_facing) to the plane do not count.
  void extendSpecular(const std::vector<std::shared_ptr<const StoredScan>>& scans, double band,
                      double min_facing, GlobalSurface& surface) const;

 private:
  class ThinnedBehind;
  // The tested scans' behind points mirrored across `surface`, each registered on its own.
  ReflectionFit fitAcross(const GlobalSurface& surface, ThinnedBehind& thinned,
                          const PostFilterOptions& options) const;
  // Whether one scan's thinned behind points, mirrored across `surface`, fit the real returns;
  // nullopt when too few to test.
  std::optional<bool> scanFits(const GlobalSurface& surface,
                               const std::vector<Eigen::Vector2d>& behind,
                               const PostFilterOptions& options) const;

  struct Target;
  std::unique_ptr<Target> target_;
  const std::vector<std::shared_ptr<const StoredScan>>& scans_;
};

}  // namespace reflection_classifier
