// Options of the post-filter. Defaults: Koch et al. (2016) where
// the paper gives them; ranges and checks in parameters.h. ROS-free.
#pragma once

namespace reflection_classifier {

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
      0.349;  // rad (20 deg): beams closer than this to the surface plane see glass reflect
  // rad (30 deg): behind glass, returns of beams closer than this to the plane are reflections
  // when their mirror image lies on a return of the same scan or on the history's real returns
  // (chosen on the training scenes: 26 deg kept 0.35 % of the phantoms, 30 deg 0.32 %).
  double glass_reflection_angle = 0.524;
  // rad (45 deg): the reflected-points test takes only beams steeper than this to the plane.
  // Glass reflects like a mirror near grazing incidence only (from 55 deg of incidence, 35 deg
  // to the plane, in the widest physics drawn), mirrors and metal at every incidence: a fit at
  // steep incidence is a specular surface's, whatever the trajectory's share of grazing views.
  double reflection_test_angle = 0.785;
  double merge_angle = 0.087;   // rad: a new surface this close in direction ...
  double merge_distance = 0.1;  // m: ... and this close to a known one refines it
  int max_surfaces = 32;
  // Material checks.
  int min_factor_beams = 5;          // beams with a surface and a later echo for a scan's I2/I1
  int min_reflected_points = 20;     // behind-surface returns for a scan's ICP test
  int max_icp_scans = 40;            // scans tested per surface (evenly spread)
  double icp_max_translation = 0.1;  // m of a good reflected-points fit
  double icp_max_rotation = 0.1745;  // rad (10 deg)
  double icp_max_rms = 0.05;         // m of a good fit
  // The material thresholds were chosen on the training scenes (evaluate_scenes --seeds
  // training): docs/DESIGN.md section 9.6, "The material rule".
  double reflection_fit_specular = 0.2;  // share of good fits that makes a surface specular
  double glass_factor = 1.2;             // I2/I1 above which a non-specular surface is glass
  double metal_factor = 0.75;            // I2/I1 below which a specular surface is metal
  // Interquartile range of the per-scan I2/I1 over their median: above this a specular surface
  // is metal (its diffuse floor follows its own cos^n / s^2 law, so the ratio wanders with the
  // view), below mirror_factor_spread an untested surface with a mirror's I2/I1 is a mirror.
  double metal_factor_spread = 0.24;
  double mirror_factor_spread = 0.22;
  // RMS (ln units) of the first returns about their fitted law a + b ln cos + c ln s below which
  // a specular surface is metal: metal's weak first return is its own diffuse floor and follows
  // that law to within the intensity noise; a mirror's front goes with what it reflects. Decides
  // before the I2/I1 thresholds, whose levels overlap for mirror and metal, from kMinLawBeams
  // beams on. Training seeds: metals 0.03..0.05, mirrors from 0.11.
  double metal_law_residual = 0.1;
  double metal_phong_exponent = 500.0;  // n above which a surface without reflections is metal
  // Threads a classification run spreads its passes over the stored scans on: the worker's and
  // run_threads - 1 more, for the run only (scan_blocks.h).
  int run_threads = 2;
};

}  // namespace reflection_classifier
