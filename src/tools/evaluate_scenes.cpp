// Generated scenes through the offline chain, scored against their truth: for each
// seed the scene is generated and emulated, classified with the truth poses and again with the
// mapper's (classify_bag --map, no tf), and scored. Writes a table (YAML, CSV and a PNG of it)
// and per seed the world file, the classified layers and the map as PNGs; prints the aggregate
// and the worst seed of each figure.
//
//   evaluate_scenes [--seeds training|held-out|A-B|A,B,...] [--physics training|held-out]
//                   [--out DIR] [--params FILE.yaml] [--jobs N]
//                   [--odometry [--odometry-bias SCALE_ERROR,TURN_PER_METRE]] [--worlds-only]
//
// --physics held-out draws each scene's material and scanner physics from outside the ranges
// the thresholds were chosen under (emulator/scene_generator.h); the buildings stay the seeds'.
// --odometry gives the mapped run wheel odometry (the emulator's, 2 % white noise, as
// scripts/demo.sh's robot has); --odometry-bias adds a systematic error: a share of each step's
// translation and rad of yaw per metre driven.
// --worlds-only writes each scene's world file and prints "NAME SECONDS WORLD_FILE" (for
// scripts/evaluate_online.sh, which drives the online chain through them).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/evaluation/confidence_calibration.h"
#include "reflection_classifier/evaluation/scene_evaluation.h"
#include "reflection_classifier/io/map_files.h"
#include "reflection_classifier/io/params_file.h"

namespace rc = reflection_classifier;
namespace ev = reflection_classifier::evaluation;

namespace {

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(
      stderr,
      "evaluate_scenes: %s\nusage: evaluate_scenes [--seeds training|held-out|A-B|A,B,...] "
      "[--physics training|held-out]\n"
      "                       [--out DIR] [--params FILE.yaml] [--jobs N]\n"
      "                       [--odometry [--odometry-bias SCALE_ERROR,TURN_PER_METRE]] "
      "[--worlds-only]\n",
      problem.c_str());
  std::exit(2);
}

std::vector<uint32_t> parseSeeds(const std::string& text) {
  if (text == "training") return rc::emulator::trainingSeeds();
  if (text == "held-out") return rc::emulator::heldOutSeeds();
  std::vector<uint32_t> seeds;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    unsigned long a = 0, b = 0;
    char dash = 0;
    std::istringstream in(item);
    if (!(in >> a)) usage("bad seed '" + item + "'");
    if (in >> dash) {
      if (dash != '-' || !(in >> b) || b < a || b - a > 10000)
        usage("bad seed range '" + item + "'");
    } else {
      b = a;
    }
    for (unsigned long s = a; s <= b; ++s) seeds.push_back(static_cast<uint32_t>(s));
  }
  if (seeds.empty()) usage("no seeds");
  return seeds;
}

// One row of the table: the figures of a seed.
struct Row {
  std::string name;
  uint32_t seed = 0;
  std::vector<std::pair<std::string, double>> figures;
};

double share(size_t part, size_t whole) { return whole ? static_cast<double>(part) / whole : 0.0; }

// Which way is worse for each figure: +1 larger is worse, -1 smaller is worse, 0 not judged.
int worseDirection(const std::string& figure) {
  if (figure == "behind_glass_kept" || figure == "nav_stopped_at_surface" ||
      figure.find("coverage") != std::string::npos ||
      figure.find("precision") != std::string::npos || figure.find("recall") != std::string::npos)
    return -1;
  if (figure == "scans" || figure == "surfaces_real" || figure == "surfaces_found" ||
      figure == "mapped_surfaces_found" || figure == "seconds")
    return 0;
  return 1;
}

// The pooled figures over all seeds: shares from the summed counts, not a mean of shares.
struct Aggregate {
  rc::evaluation::TruthShare phantoms_removed, behind_glass_kept, valid_kept, precision, recall;
  rc::evaluation::TruthShare mapped_phantoms_removed, mapped_valid_kept;
  size_t real = 0, found = 0, spurious = 0, mapped_found = 0, mapped_spurious = 0;
  size_t occupied = 0, ghosts = 0, free_cells = 0, free_outside = 0;
  rc::evaluation::TruthShare coverage, coverage_through_glass;
  rc::evaluation::TruthShare nav_stopped, nav_behind_specular;
  size_t nav_behind_known_specular = 0, nav_shortened_off_surface = 0, nav_shortened_into_open = 0;
  double squared_rms = 0.0;
  size_t scans = 0;

  static void pool(rc::evaluation::TruthShare& into, const rc::evaluation::TruthShare& s) {
    into.hits += s.hits;
    into.total += s.total;
  }
  void add(const ev::SceneEvaluation& e) {
    pool(phantoms_removed, e.truth_poses.labels.phantoms_removed);
    pool(behind_glass_kept, e.truth_poses.labels.behind_glass_kept);
    pool(valid_kept, e.truth_poses.labels.valid_kept);
    pool(precision, e.prefilter_precision);
    pool(recall, e.prefilter_recall);
    pool(mapped_phantoms_removed, e.mapped.labels.phantoms_removed);
    pool(mapped_valid_kept, e.mapped.labels.valid_kept);
    real += e.truth_poses.surfaces.real.size();
    found += e.truth_poses.surfaces.found;
    spurious += e.truth_poses.surfaces.spurious;
    mapped_found += e.mapped.surfaces.found;
    mapped_spurious += e.mapped.surfaces.spurious;
    occupied += e.map_score.occupied;
    ghosts += e.map_score.off_world;
    free_cells += e.free_cells;
    free_outside += e.free_outside;
    pool(coverage, e.coverage);
    pool(coverage_through_glass, e.coverage_through_glass);
    pool(nav_stopped, e.navigation.stopped_at_surface);
    pool(nav_behind_specular, e.navigation.behind_specular);
    nav_behind_known_specular += e.navigation.behind_known_specular;
    nav_shortened_off_surface += e.navigation.shortened_off_surface;
    nav_shortened_into_open += e.navigation.shortened_into_open;
    squared_rms += e.mapped.trajectory_rms * e.mapped.trajectory_rms * e.scans;
    scans += e.scans;
  }
  std::vector<std::pair<std::string, double>> figures() const {
    return {
        {"scans", static_cast<double>(scans)},
        {"phantoms_kept", 1.0 - phantoms_removed.value()},
        {"behind_glass_kept", behind_glass_kept.value()},
        {"valid_removed", 1.0 - valid_kept.value()},
        {"surfaces_real", static_cast<double>(real)},
        {"surfaces_found", static_cast<double>(found)},
        {"surfaces_spurious", static_cast<double>(spurious)},
        {"prefilter_precision", precision.value()},
        {"prefilter_recall", recall.value()},
        {"mapped_phantoms_kept", 1.0 - mapped_phantoms_removed.value()},
        {"mapped_valid_removed", 1.0 - mapped_valid_kept.value()},
        {"mapped_surfaces_found", static_cast<double>(mapped_found)},
        {"mapped_surfaces_spurious", static_cast<double>(mapped_spurious)},
        {"trajectory_rms", scans ? std::sqrt(squared_rms / scans) : 0.0},
        {"map_ghost_cells", share(ghosts, occupied)},
        {"map_free_outside", share(free_outside, free_cells)},
        {"map_coverage", coverage.value()},
        {"map_coverage_through_glass", coverage_through_glass.value()},
        {"nav_stopped_at_surface", nav_stopped.value()},
        {"nav_behind_specular", share(nav_behind_specular.hits, nav_behind_specular.total)},
        {"nav_behind_known_specular", share(nav_behind_known_specular, nav_behind_specular.total)},
        {"nav_short_off_surface", static_cast<double>(nav_shortened_off_surface)},
        {"nav_short_into_open", static_cast<double>(nav_shortened_into_open)}};
  }
};

// A seed's row: the pooled figures of that seed alone, and its processor time.
Row rowOf(const ev::SceneEvaluation& e) {
  Aggregate one;
  one.add(e);
  Row row;
  row.name = e.name;
  row.seed = e.seed;
  row.figures = one.figures();
  row.figures.emplace_back("seconds", e.truth_poses.seconds + e.mapped.seconds);
  return row;
}

// The row with the worst value in column `c` (the first on ties).
size_t worstRow(const std::vector<Row>& rows, size_t c) {
  const int direction = worseDirection(rows.front().figures[c].first);
  size_t worst = 0;
  for (size_t r = 0; r < rows.size(); ++r)
    if (direction * (rows[r].figures[c].second - rows[worst].figures[c].second) > 0) worst = r;
  return worst;
}

std::string format(const std::string& figure, double value) {
  char text[32];
  if (figure == "trajectory_rms") {
    std::snprintf(text, sizeof(text), "%.1f cm", 100.0 * value);
  } else if (figure.find("surfaces") != std::string::npos || figure == "scans" ||
             figure.rfind("nav_short", 0) == 0) {
    std::snprintf(text, sizeof(text), "%.0f", value);
  } else if (figure == "seconds") {
    std::snprintf(text, sizeof(text), "%.1f s", value);
  } else if (figure.find("precision") != std::string::npos ||
             figure.find("recall") != std::string::npos) {
    std::snprintf(text, sizeof(text), "%.3f", value);
  } else if (figure == "nav_behind_known_specular") {
    // A few ranges in ten million: the next figure's three places would show none.
    std::snprintf(text, sizeof(text), "%.4f %%", 100.0 * value);
  } else if (figure == "nav_behind_specular") {
    std::snprintf(text, sizeof(text), "%.3f %%", 100.0 * value);
  } else {
    std::snprintf(text, sizeof(text), "%.2f %%", 100.0 * value);
  }
  return text;
}

// The table as a picture: a row per seed, the aggregate last, the worst value of each column
// in red.
bool writeTableImage(const std::vector<Row>& rows, const Row& aggregate, const std::string& path) {
  const int column = 150, first = 190, line = 22;
  const size_t columns = aggregate.figures.size();
  cv::Mat image(line * static_cast<int>(rows.size() + 3),
                first + column * static_cast<int>(columns), CV_8UC3, cv::Scalar(255, 255, 255));
  const auto put = [&](const std::string& text, int x, int y, const cv::Scalar& colour) {
    cv::putText(image, text, {x, y}, cv::FONT_HERSHEY_SIMPLEX, 0.38, colour, 1, cv::LINE_AA);
  };
  for (size_t c = 0; c < columns; ++c) {
    std::string name = aggregate.figures[c].first;
    if (name.size() > 22) name = name.substr(0, 22);
    put(name, first + column * static_cast<int>(c), line, {0, 0, 0});
  }
  std::vector<size_t> worst(columns, 0);
  for (size_t c = 0; c < columns; ++c) worst[c] = worstRow(rows, c);
  for (size_t r = 0; r <= rows.size(); ++r) {
    const Row& row = r < rows.size() ? rows[r] : aggregate;
    const int y = line * static_cast<int>(r + 2) + (r == rows.size() ? line / 2 : 0);
    put(row.name, 6, y, {0, 0, 0});
    for (size_t c = 0; c < row.figures.size() && c < columns; ++c) {
      const bool is_worst =
          r < rows.size() && worst[c] == r && worseDirection(row.figures[c].first) != 0;
      put(format(row.figures[c].first, row.figures[c].second), first + column * static_cast<int>(c),
          y, is_worst ? cv::Scalar(0, 0, 220) : cv::Scalar(40, 40, 40));
    }
  }
  return cv::imwrite(path, image);
}

void writeSeedFiles(const rc::emulator::GeneratedScene& scene, const ev::SceneEvaluation& e,
                    const std::string& dir) {
  ::mkdir(dir.c_str(), 0755);
  std::ofstream(dir + "/world.yaml") << rc::emulator::formatWorld(scene.world);
  ev::LayerImageOverlay overlay;
  overlay.world = &scene.world;
  overlay.found = &e.truth_poses.reported;
  ev::writeLayerImage(e.layer_points, 0.02, dir + "/layers.png", overlay);
  std::string error;
  if (!rc::saveMapFiles(e.map, dir + "/map", error))
    std::fprintf(stderr, "evaluate_scenes: %s\n", error.c_str());
  std::ofstream surfaces(dir + "/surfaces.csv");
  surfaces
      << "run,segment,element,truth,reported,material,end_error_m,found,intensity_factor,"
         "factor_spread,factor_scans,reflection_fit,reflection_tested,phong_exponent,"
         "phong_samples,observations,law_residual,law_beams,intensity_noise,start_x,start_y,end_x,"
         "end_y\n";
  for (const auto* run : {&e.truth_poses, &e.mapped})
    for (const ev::SurfaceOutcome& o : run->surfaces.real) {
      surfaces << (run == &e.mapped ? "mapped" : "truth_poses") << "," << o.segment << ","
               << scene.elements[o.segment] << "," << rc::materialName(o.truth) << "," << o.reported
               << "," << rc::materialName(o.material) << "," << o.end_error << "," << o.found;
      if (o.report >= 0) {
        const rc::MaterialEvidence& m = run->reported[o.report].evidence;
        surfaces << "," << m.intensity_factor << "," << m.intensity_factor_spread << ","
                 << m.factor_scans << "," << m.reflection_fit << "," << m.reflection_tested << ","
                 << m.phong_exponent << "," << m.phong_samples << "," << m.observations << ","
                 << m.law_residual << "," << m.law_beams << "," << m.intensity_noise;
        const rc::GlobalSurface& r = run->reported[o.report];
        surfaces << "," << r.start.x() << "," << r.start.y() << "," << r.end.x() << ","
                 << r.end.y();
      }
      surfaces << "\n";
    }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<uint32_t> seeds = rc::emulator::heldOutSeeds();
  std::string out = "evaluation_output", params;
  int jobs = 2;
  bool worlds_only = false;
  rc::emulator::PhysicsRange physics = rc::emulator::PhysicsRange::kTraining;
  ev::SceneEvaluationOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--seeds") {
      seeds = parseSeeds(value());
    } else if (arg == "--physics") {
      const std::string range = value();
      if (range != "training" && range != "held-out")
        usage("--physics must be training or held-out");
      physics = range == "training" ? rc::emulator::PhysicsRange::kTraining
                                    : rc::emulator::PhysicsRange::kHeldOut;
    } else if (arg == "--out") {
      out = value();
    } else if (arg == "--params") {
      params = value();
    } else if (arg == "--odometry") {
      options.odometry = true;
    } else if (arg == "--odometry-bias") {
      const std::string bias = value();
      char* end = nullptr;
      options.odometry_scale_error = std::strtod(bias.c_str(), &end);
      if (*end != ',') usage("--odometry-bias needs SCALE_ERROR,TURN_PER_METRE");
      const char* turn = end + 1;
      options.odometry_turn_per_metre = std::strtod(turn, &end);
      if (end == turn || *end != '\0' || std::abs(options.odometry_scale_error) > 0.5 ||
          std::abs(options.odometry_turn_per_metre) > 0.5)
        usage("--odometry-bias needs SCALE_ERROR,TURN_PER_METRE, each within +-0.5");
    } else if (arg == "--worlds-only") {
      worlds_only = true;
    } else if (arg == "--jobs") {
      jobs = std::atoi(value().c_str());
      if (jobs < 1 || jobs > 64) usage("--jobs must be 1 to 64");
    } else {
      usage("unknown argument '" + arg + "'");
    }
  }
  if (!options.odometry &&
      (options.odometry_scale_error != 0.0 || options.odometry_turn_per_metre != 0.0))
    usage("--odometry-bias needs --odometry");
  if (!params.empty()) {
    std::vector<std::string> errors;
    if (!rc::loadChainParams(params, options.chain, errors)) {
      for (const std::string& e : errors) std::fprintf(stderr, "evaluate_scenes: %s\n", e.c_str());
      return 1;
    }
  }
  if (::mkdir(out.c_str(), 0755) != 0 && errno != EEXIST) {
    std::fprintf(stderr, "evaluate_scenes: cannot create %s\n", out.c_str());
    return 1;
  }

  if (worlds_only) {
    for (uint32_t seed : seeds) {
      const rc::emulator::GeneratedScene scene = rc::emulator::generateScene(seed, physics);
      const std::string dir = out + "/" + scene.world.name;
      ::mkdir(dir.c_str(), 0755);
      std::ofstream(dir + "/world.yaml") << rc::emulator::formatWorld(scene.world);
      const rc::emulator::ScannerModel model(scene.world, seed);
      std::printf("%s %.0f %s/world.yaml\n", scene.world.name.c_str(), std::ceil(model.duration()),
                  dir.c_str());
    }
    return 0;
  }

  std::vector<ev::SceneEvaluation> results(seeds.size());
  std::vector<Row> rows(seeds.size());
  std::atomic<size_t> next{0}, done{0};
  std::mutex print;
  const auto worker = [&] {
    for (size_t i; (i = next++) < seeds.size();) {
      const rc::emulator::GeneratedScene scene = rc::emulator::generateScene(seeds[i], physics);
      const auto progress = [&](const char* stage, size_t at, size_t total) {
        if (!isatty(STDERR_FILENO) && at % 1000 != 0) return;
        std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, "  %s: %s %zu/%zu\n", scene.world.name.c_str(), stage, at, total);
      };
      ev::SceneEvaluation e = ev::evaluateScene(scene, options, progress);
      e.layer_points.shrink_to_fit();
      writeSeedFiles(scene, e, out + "/" + scene.world.name);
      rows[i] = rowOf(e);
      e.layer_points.clear();
      e.map.cells.clear();
      results[i] = std::move(e);
      std::lock_guard<std::mutex> lock(print);
      std::fprintf(
          stderr,
          "[%zu/%zu] %s: phantoms kept %.2f %%, behind glass kept %.2f %%, valid "
          "removed %.2f %%, surfaces %zu of %zu (+%zu spurious), trajectory %.1f cm, navigation "
          "scan: %.2f %% stop at known surfaces, %.3f %% behind specular, %zu short off them\n",
          ++done, seeds.size(), rows[i].name.c_str(), 100 * rows[i].figures[1].second,
          100 * rows[i].figures[2].second, 100 * rows[i].figures[3].second,
          results[i].truth_poses.surfaces.found, results[i].truth_poses.surfaces.real.size(),
          results[i].truth_poses.surfaces.spurious, 100 * results[i].mapped.trajectory_rms,
          100 * results[i].navigation.stopped_at_surface.value(),
          100 * share(results[i].navigation.behind_specular.hits,
                      results[i].navigation.behind_specular.total),
          results[i].navigation.shortened_off_surface);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(jobs, seeds.size()); ++j) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();

  Aggregate aggregate;
  ev::ConfidenceCalibration calibration;
  for (const ev::SceneEvaluation& e : results) {
    aggregate.add(e);
    calibration.add(e.truth_poses.surfaces, e.truth_poses.reported);
  }
  Row total;
  total.name = "aggregate";
  total.figures = aggregate.figures();

  std::ofstream csv(out + "/evaluation.csv");
  csv << "name,seed";
  for (const auto& [name, value] : rows.front().figures) csv << "," << name;
  csv << "\n";
  for (const Row& row : rows) {
    csv << row.name << "," << row.seed;
    for (const auto& [name, value] : row.figures) csv << "," << value;
    csv << "\n";
  }
  std::ofstream yaml(out + "/evaluation.yaml");
  yaml << "physics: "
       << (physics == rc::emulator::PhysicsRange::kTraining ? "training" : "held-out") << "\n";
  yaml << "aggregate:\n";
  for (const auto& [name, value] : total.figures) yaml << "  " << name << ": " << value << "\n";
  yaml << "worst:\n";
  std::printf("\n== %zu scenes, aggregate (worst seed in brackets)\n", rows.size());
  for (size_t c = 0; c < total.figures.size(); ++c) {
    const std::string& name = total.figures[c].first;
    const int direction = worseDirection(name);
    const size_t worst = worstRow(rows, c);
    if (direction != 0) {
      yaml << "  " << name << ": {seed: " << rows[worst].seed
           << ", value: " << rows[worst].figures[c].second << "}\n";
      std::printf("  %-26s %12s  (%s: %s)\n", name.c_str(),
                  format(name, total.figures[c].second).c_str(), rows[worst].name.c_str(),
                  format(name, rows[worst].figures[c].second).c_str());
    } else {
      std::printf("  %-26s %12s\n", name.c_str(), format(name, total.figures[c].second).c_str());
    }
  }
  // The truth-pose runs' surfaces: how often each confidence band types the material right.
  yaml << "confidence:\n";
  std::printf("  material confidence: share typed right\n");
  for (const ev::ConfidenceBand& band : calibration.bands()) {
    yaml << "  - {from: " << band.from << ", to: " << band.to
         << ", surfaces: " << band.typed_right.total << ", typed_right: " << band.typed_right.hits
         << "}\n";
    std::printf("    %.2f to %.2f: %zu of %zu\n", band.from, band.to, band.typed_right.hits,
                band.typed_right.total);
  }
  calibration.writeImage(out + "/confidence.png");
  yaml << "scenes:\n";
  for (const Row& row : rows) {
    yaml << "  - name: " << row.name << "\n    seed: " << row.seed << "\n";
    for (const auto& [name, value] : row.figures) yaml << "    " << name << ": " << value << "\n";
  }
  writeTableImage(rows, total, out + "/evaluation.png");
  std::printf("wrote %s/evaluation.{yaml,csv,png}, confidence.png and a folder per scene\n",
              out.c_str());
  return csv && yaml ? 0 : 1;
}
