#include "reflection_classifier/postfilter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "reflection_classifier/hole_surfaces.h"
#include "reflection_classifier/intensity_noise.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/material.h"
#include "reflection_classifier/mirror_backs.h"
#include "reflection_classifier/point_cells.h"
#include "reflection_classifier/ransac_lines.h"
#include "reflection_classifier/reflected_points.h"
#include "reflection_classifier/scan_blocks.h"
#include "reflection_classifier/surface_geometry.h"

namespace reflection_classifier {

namespace {

// Global lines through the pooled candidates, as segments split at gaps.
std::vector<GlobalSurface> findSurfaces(const std::vector<Eigen::Vector2d>& cells,
                                        const PostFilterOptions& o) {
  std::vector<GlobalSurface> found;
  if (static_cast<int>(cells.size()) < o.min_surface_cells) return found;
  RansacLines lines(cells, {o.ransac_threshold, o.ransac_iterations, o.min_surface_cells});
  LineGroup group;
  for (int round = 0; round < 3 * o.max_surfaces &&
                      static_cast<int>(found.size()) < o.max_surfaces && lines.next(group);
       ++round) {
    const auto splits = [&](size_t i) {
      return group.along[i].first - group.along[i - 1].first > o.segment_gap;
    };
    for (const std::vector<int>& piece : splitRuns(group.along, o.min_surface_cells, splits)) {
      GlobalSurface surface;
      segmentEnds(fitLine(cells, piece), cells, piece, surface.start, surface.end);
      found.push_back(surface);
    }
  }
  return found;
}

// Each run finds the surfaces anew from the whole history: a found surface on the line of a
// known one replaces its geometry and keeps its id (a second piece of it joins it), others get
// new ids; known surfaces no piece was found for stay as they were (their scans may have left
// the history; classify decides). Then surfaces that have grown into each other are joined (the
// lower id stays). Taking the union instead kept a pane's ends where an early run, with fewer
// scans, had put them.
struct MergedSurfaces {
  std::vector<GlobalSurface> surfaces;
  std::vector<bool> refreshed;              // per surface: whether this run found it
  std::vector<std::vector<size_t>> pieces;  // per surface: the indices in `found` it holds
};

MergedSurfaces mergeSurfaces(const std::vector<GlobalSurface>& previous,
                             const std::vector<GlobalSurface>& found, const PostFilterOptions& o) {
  MergedSurfaces out;
  std::vector<GlobalSurface>& merged = out.surfaces;
  std::vector<bool>& refreshed = out.refreshed;
  merged = previous;
  refreshed.assign(merged.size(), false);
  out.pieces.resize(merged.size());
  uint32_t next_id = 1;
  for (const GlobalSurface& s : previous) next_id = std::max(next_id, s.id + 1);
  for (size_t f = 0; f < found.size(); ++f) {
    bool placed = false;
    for (size_t m = 0; m < merged.size() && !placed; ++m) {
      GlobalSurface candidate = merged[m];
      if (!absorbSurface(candidate, found[f], o)) continue;
      if (refreshed[m]) {
        merged[m] = candidate;  // a second piece of a surface this run found already
      } else {
        merged[m].start = found[f].start;
        merged[m].end = found[f].end;
        refreshed[m] = true;
      }
      out.pieces[m].push_back(f);
      placed = true;
    }
    if (!placed) {
      GlobalSurface added = found[f];
      added.id = next_id++;
      merged.push_back(added);
      refreshed.push_back(true);
      out.pieces.push_back({f});
    }
  }
  // Overlapping surfaces become one. Where this run re-found one of them and not the other, its
  // geometry stands: the union with an older surface's ends kept every over-extension a run
  // ever made, and with a run every few metres the ends only grew.
  for (size_t i = 0; i < merged.size(); ++i) {
    for (size_t j = i + 1; j < merged.size();) {
      GlobalSurface joined = merged[i];
      if (!absorbSurface(joined, merged[j], o)) {
        ++j;
        continue;
      }
      const uint32_t id = std::min(merged[i].id, merged[j].id);
      if (refreshed[i] == refreshed[j]) {
        merged[i] = joined;
      } else if (refreshed[j]) {
        merged[i] = merged[j];
        refreshed[i] = true;
      }
      merged[i].id = id;
      out.pieces[i].insert(out.pieces[i].end(), out.pieces[j].begin(), out.pieces[j].end());
      merged.erase(merged.begin() + static_cast<std::ptrdiff_t>(j));
      refreshed.erase(refreshed.begin() + static_cast<std::ptrdiff_t>(j));
      out.pieces.erase(out.pieces.begin() + static_cast<std::ptrdiff_t>(j));
    }
  }
  return out;
}

// A surface candidate and the scan that saw it: 24 bytes, where the sensor's position took 16;
// a run over 10 000 scans pools half a million of them.
struct Candidate {
  Eigen::Vector2d point;
  uint32_t scan;
};

// Pooled: every first echo with a later one more than echo_difference behind, the evidence
// the pre-filter starts from, also where one scan had too few for a surface. Not the returns
// the pre-filter put on a surface: those include a known surface's line running on along the
// wall, so each run's over-extension became the next run's evidence (glass partitions grew by
// 0.4 to 1.2 m).
std::vector<std::vector<Candidate>> poolCandidates(
    const std::vector<std::shared_ptr<const StoredScan>>& scans, const PostFilterOptions& o) {
  std::vector<std::vector<Candidate>> blocks(blockCount(scans.size(), o.run_threads));
  forEachBlock(scans.size(), o.run_threads, [&](size_t block, size_t begin, size_t end) {
    // Reserved for the returns past a beam's first, which bounds the beams with more than one
    // unless some beam has none: grown by doubling, a block's 6 MB of candidates touched 15 MB
    // of fresh pages and copied 7, where capacity never written costs no memory.
    size_t bound = 0;
    for (size_t s = begin; s < end; ++s)
      bound += scans[s]->returns() - std::min(scans[s]->returns(), scans[s]->beams());
    blocks[block].reserve(bound);
    for (size_t s = begin; s < end; ++s) {
      const StoredScan& scan = *scans[s];
      const ScanPoints points(scan);
      uint32_t next = 0;
      for (size_t i = 0; i < scan.beams(); ++i) {
        const uint32_t first_return = next;
        next += scan.echoes(i);
        if (next - first_return < 2) continue;
        int first = -1, last = -1;
        for (uint32_t k = first_return; k < next; ++k) {
          if (!scan.measured(k) || scan.prefilterLabel(k) == kNoise) continue;
          if (first < 0) first = static_cast<int>(k);
          last = static_cast<int>(k);
        }
        if (first >= 0 && scan.range(last) - scan.range(first) > o.echo_difference)
          blocks[block].push_back({points(i, first), static_cast<uint32_t>(s)});
      }
    }
  });
  return blocks;
}

// 1. of classify: global surfaces from the pooled candidates of every stored scan, found twice:
// the second time without the candidates that lie behind a surface of the first, as seen from
// their scan. Through a pane a beam may meet the reflection of the next pane in a third one at
// right angles, and that image lies on the next pane's line beyond its end (a glass case's
// panes grew by 0.4 m at each end); the panes themselves are seen directly from elsewhere. The
// candidates and their points are the run's largest allocation: they go before the rest.
std::vector<GlobalSurface> echoSurfaces(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                                        const PostFilterOptions& o) {
  // Per block of scans, not joined: half a million candidates are 12 MB to copy.
  const std::vector<std::vector<Candidate>> candidates = poolCandidates(scans, o);
  size_t pooled = 0;
  for (const std::vector<Candidate>& block : candidates) pooled += block.size();
  // The candidates not behind `surfaces` as seen from their scan, thinned.
  const auto thinnedInFrontOf = [&](const std::vector<GlobalSurface>& surfaces) {
    std::vector<std::vector<uint8_t>> behind(candidates.size());
    forEachBlock(candidates.size(), o.run_threads, [&](size_t, size_t begin, size_t end) {
      for (size_t b = begin; b < end; ++b) {
        behind[b].assign(candidates[b].size(), 0);
        for (size_t i = 0; i < candidates[b].size() && !surfaces.empty(); ++i)
          behind[b][i] = behindASurface(candidates[b][i].point,
                                        scans[candidates[b][i].scan]->sensor_pose.translation(),
                                        surfaces, o.surface_band);
      }
    });
    // Added in scan order: a cell's centroid is a sum.
    CellCentroids cells(o.cell_size, pooled);
    for (size_t b = 0; b < candidates.size(); ++b)
      for (size_t i = 0; i < candidates[b].size(); ++i)
        if (!behind[b][i]) cells.add(candidates[b][i].point);
    return cells.centroids();
  };
  const std::vector<GlobalSurface> first = findSurfaces(thinnedInFrontOf({}), o);
  return findSurfaces(thinnedInFrontOf(first), o);
}

// Surfaces from holes in walls (hole_surfaces.h), fitted through the near-normal crossings apart
// from the found surfaces and the known ones that are no specular (a known mirror may grow by
// its hole), silent or not (a mirror without a front return shows the room in it through every
// beam within reach), grown over the near-normal crossings of the rest of the hole, and laid on the
// line of the wall either side (its crossings' flanks). A hole on the line of a found surface is
// kept only when mostly silent: the echoes found part of a far mirror, its silence shows the rest.
// Other holes on found lines add only their own mistakes (a phantom wall behind a mirror has gaps
// too). Any other hole less than mostly silent needs the wall going on past both its ends
// (walledAtBothEnds). Then the backs of free-standing mirrors (mirror_backs.h) that no found
// surface or hole explains. Both are holes to classify: the reflected-points test must bear them
// out.
std::vector<HoleSurface> findHoleSurfaces(
    const std::vector<std::shared_ptr<const StoredScan>>& scans,
    const std::vector<GlobalSurface>& found, const std::vector<GlobalSurface>& previous,
    const PostFilterOptions& o) {
  const std::vector<PooledCrossing> pooled =
      poolHoleCrossings(scans, found, previous, o.angle_threshold, o.surface_band, o.run_threads);
  std::vector<Eigen::Vector2d> points;
  for (const PooledCrossing& c : pooled)
    if (nearNormal(c.crossing)) points.push_back(c.crossing.point);
  const auto sampled = sampleScans(scans, kMirrorBackScans);
  // Each fitted line is tested by itself, each over the whole history: on the run's threads,
  // kept in the order they were fitted.
  const std::vector<GlobalSurface> lines = findSurfaces(thin(points, o.cell_size), o);
  std::vector<std::optional<HoleSurface>> tested(lines.size());
  forEachIndex(lines.size(), o.run_threads, [&](size_t i) {
    GlobalSurface s = lines[i];
    growOverCrossings(s, pooled, o.surface_band, o.segment_gap);
    alignToFlanks(s, pooled, o.surface_band);
    if (sensorPassedThrough(s, scans) || !trimToOpen(s, scans, o.surface_band) ||
        passedHeadOn(s, scans, o.surface_band))
      return;
    HoleSurface hole = describeHole(s, pooled, o.surface_band);
    const bool mostly_silent = hole.silent_share >= kSilentMirrorShare;
    hole.extends_found = std::any_of(found.begin(), found.end(), [&](const GlobalSurface& f) {
      GlobalSurface joined = f;
      return absorbSurface(joined, s, o);
    });
    if (hole.extends_found && !mostly_silent) return;
    // Mostly silent, the hole shows a mirror by itself; one that brings a room back needs the
    // wall it is a hole in (the costlier check, last).
    if (!mostly_silent && !walledAtBothEnds(s, sampled, o.surface_band)) return;
    tested[i] = std::move(hole);
  });
  std::vector<HoleSurface> holes;
  for (std::optional<HoleSurface>& hole : tested)
    if (hole) holes.push_back(std::move(*hole));
  const auto explained = [&](const GlobalSurface& back) {
    const auto holds = [&](GlobalSurface surface) { return absorbSurface(surface, back, o); };
    return std::any_of(found.begin(), found.end(), holds) ||
           std::any_of(holes.begin(), holes.end(),
                       [&](const HoleSurface& h) { return holds(h.surface); });
  };
  // Passings on a found surface are its own (a pane's); what is left is fitted.
  std::vector<Eigen::Vector2d> passings;
  for (const Eigen::Vector2d& p : wallPassings(sampled, o.run_threads))
    if (!onASurface(p, found, o.surface_band)) passings.push_back(p);
  for (const GlobalSurface& back : findSurfaces(thin(passings, o.cell_size), o)) {
    if (!solidFromOneSide(sidedCrossings(back, sampled, o.surface_band)) || explained(back) ||
        sensorPassedThrough(back, scans))
      continue;
    HoleSurface hole;
    hole.surface = back;
    holes.push_back(std::move(hole));
  }
  return holes;
}

MaterialEvidence summarise(const SurfaceEvidence& e, double reflection_fit, int tested) {
  MaterialEvidence m;
  m.observations = e.observations;
  m.reflection_fit = reflection_fit;
  m.reflection_tested = tested;
  m.phong_samples = static_cast<int>(e.phong.samples());
  if (e.phong.samples() >= 5) {
    m.phong_exponent = e.phong.coefficients()[1];
    m.phong_residual = e.phong.residual();
  }
  m.law_beams = static_cast<int>(e.first_returns.samples());
  // The range exponent is fitted too: the real sensor's intensities do not fall as s^-2.
  if (m.law_beams >= kMinLawBeams) m.law_residual = e.first_returns.residual();
  if (!e.factors.empty()) {
    std::vector<double> f = e.factors;
    std::sort(f.begin(), f.end());
    m.intensity_factor = f[f.size() / 2];
    m.intensity_factor_spread = f[f.size() * 3 / 4] - f[f.size() / 4];
    m.factor_scans = static_cast<int>(f.size());
  }
  return m;
}

}  // namespace

bool absorbSurface(GlobalSurface& into, const GlobalSurface& other, const PostFilterOptions& o) {
  const Eigen::Vector2d d = into.direction();
  const Eigen::Vector2d od = other.direction();
  const double a = d.dot(other.start - into.start), b = d.dot(other.end - into.start);
  const double lo = std::min(a, b), hi = std::max(a, b);
  const double length = into.length();
  const auto offset = [&](const Eigen::Vector2d& p) {
    return std::abs(into.normal().dot(p - into.start));
  };
  // A short piece's direction is noisy (half a metre of the museum's mirror wall came out
  // 7 degrees off and stayed a surface of its own): one that lies on the surface with both ends,
  // within its extent, is a piece of it, whatever its direction.
  const bool piece = lo >= 0.0 && hi <= length && offset(other.start) <= o.merge_distance &&
                     offset(other.end) <= o.merge_distance;
  if (piece) return true;
  if (std::abs(d.x() * od.y() - d.y() * od.x()) > std::sin(o.merge_angle)) return false;
  if (offset(0.5 * (other.start + other.end)) > o.merge_distance) return false;
  if (hi < -o.segment_gap || lo > length + o.segment_gap) return false;
  const Eigen::Vector2d origin = into.start;
  into.start = origin + std::min(0.0, lo) * d;
  into.end = origin + std::max(length, hi) * d;
  return true;
}

ClassificationRun classify(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                           const std::vector<GlobalSurface>& previous, const PostFilterOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  ClassificationRun run;

  // 1. Global surfaces from the echoes (echoSurfaces).
  std::vector<GlobalSurface> found = echoSurfaces(scans, o);
  //    Then the holes in walls: a mirror seen only from afar leaves no echo difference.
  const size_t echo_found = found.size();
  const std::vector<HoleSurface> holes = findHoleSurfaces(scans, found, previous, o);
  for (const HoleSurface& h : holes) found.push_back(h.surface);
  MergedSurfaces merged = mergeSurfaces(previous, found, o);
  run.surfaces = std::move(merged.surfaces);
  const std::vector<bool>& refreshed = merged.refreshed;
  // Per merged surface: the most silent hole piece that went into it (-1: none), and whether
  // the echoes back it (a piece of theirs, or a hole extending one, went into it). Holes alone
  // are on probation (3.).
  std::vector<int> hole_piece(run.surfaces.size(), -1);
  std::vector<bool> echo_backed(run.surfaces.size(), false);
  for (size_t s = 0; s < run.surfaces.size(); ++s) {
    for (size_t f : merged.pieces[s]) {
      const int piece = static_cast<int>(f) - static_cast<int>(echo_found);
      echo_backed[s] = echo_backed[s] || piece < 0 || holes[piece].extends_found;
      if (piece >= 0 &&
          (hole_piece[s] < 0 || holes[piece].silent_share > holes[hole_piece[s]].silent_share))
        hole_piece[s] = piece;
    }
  }
  for (GlobalSurface& s : run.surfaces) s.material = Material::kUnknown;

  // 2. Every stored return against the untyped surfaces, collecting the evidence. The
  //    pre-filter's own verdicts stay here: what it took for a reflection does not join the
  //    real returns the reflected-points test aims at (with them, pose errors made a museum
  //    pane look specular). Those it took from known surfaces do not (see PrefilterVerdicts).
  //    The final labels (4.) drop those no surface bears out.
  //    Each block of scans collects its own evidence; the blocks' are joined in scan order.
  run.labels.resize(scans.size());
  std::vector<std::vector<SurfaceEvidence>> block_evidence(
      blockCount(scans.size(), o.run_threads), std::vector<SurfaceEvidence>(run.surfaces.size()));
  forEachBlock(scans.size(), o.run_threads, [&](size_t block, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i)
      labelScan(*scans[i], i, run.surfaces, o, nullptr, PrefilterVerdicts::kScanOwn, run.labels[i],
                &block_evidence[block]);
  });
  std::vector<SurfaceEvidence> evidence = std::move(block_evidence.front());
  for (size_t b = 1; b < block_evidence.size(); ++b)
    for (size_t s = 0; s < evidence.size(); ++s) evidence[s].join(std::move(block_evidence[b][s]));
  block_evidence.clear();

  // 3. Reflected points: behind-surface returns mirrored across the surface and registered
  //    with ICP against the real returns of the history, across each surface's line refitted
  //    through the returns on it (a specular surface takes it as it grows, extendSpecular).
  std::vector<GlobalSurface> refitted(run.surfaces);
  forEachIndex(refitted.size(), o.run_threads, [&](size_t s) {
    refitLine(scans, o.surface_band, std::sin(o.angle_threshold), refitted[s]);
  });
  const ReflectionTest reflections(scans, run.labels, o.run_threads);
  run.real_returns = reflections.realReturns();
  // The sensor's intensity noise, against which the law of a surface's first returns is read.
  const double intensity_noise = intensityNoise(scans, run.labels);
  // At steep incidence only a specular surface reflects; a surface seen from too few steep
  // views (a door along a corridor) is tested on every view that does not graze it. Each
  // surface is tested on its own: the loop below changes a surface only after its test.
  std::vector<ReflectionFit> fits(run.surfaces.size());
  forEachIndex(run.surfaces.size(), o.run_threads, [&](size_t s) {
    fits[s] = reflections.test(refitted[s], evidence[s].behind, o, true);
    if (fits[s].tested < kMinTestedScans)
      fits[s] = reflections.test(refitted[s], evidence[s].behind, o, false);
  });
  std::vector<bool> unsupported(run.surfaces.size(), false);
  std::vector<size_t> specular_surfaces;
  for (size_t s = 0; s < run.surfaces.size(); ++s) {
    GlobalSurface& surface = run.surfaces[s];
    const ReflectionFit& fit = fits[s];
    surface.evidence = summarise(
        evidence[s], fit.tested > 0 ? static_cast<double>(fit.good) / fit.tested : 0.0, fit.tested);
    surface.evidence.intensity_noise = intensity_noise;
    if (fit.tested < kMinTestedScans) {
      const std::vector<ReflectionTest::Landing> landing =
          reflections.landings(scans, refitted[s].start, refitted[s].end, o.surface_band,
                               std::sin(o.reflection_test_angle), refitted[s].length());
      if (!landing.empty()) {
        surface.evidence.landing_returns = static_cast<int>(landing.front().behind);
        surface.evidence.landing_share =
            landing.front().behind > 0
                ? static_cast<double>(landing.front().reflections) / landing.front().behind
                : 0.0;
      }
    }
    // A surface this history has seen less often than the runs before it (or the surfaces file)
    // did keeps its verdict and its ends, grown by what this run found.
    const auto before = std::find_if(previous.begin(), previous.end(),
                                     [&](const GlobalSurface& p) { return p.id == surface.id; });
    if (before != previous.end() &&
        earlierVerdictStands(before->material, before->evidence, surface.evidence)) {
      GlobalSurface kept = *before;
      absorbSurface(kept, surface, o);
      surface = kept;
    } else if (!refreshed[s] && before != previous.end()) {
      // Not found again although this history has seen it as often as the runs before did, or
      // found before without a material: a fragment an early run made of partial evidence (a
      // glass case's corners seen from a few poses), which more scans do not bear out.
      unsupported[s] = true;
      continue;
    } else {
      const MaterialVerdict verdict = decideMaterial(o, surface.evidence);
      surface.material = verdict.material;
      surface.confidence = verdict.confidence;
    }
    HoleEvidence hole_evidence;
    hole_evidence.from_holes = hole_piece[s] >= 0;
    hole_evidence.silent_hole =
        hole_evidence.from_holes && silentMirror(holes[hole_piece[s]], *run.real_returns);
    hole_evidence.echo_backed = echo_backed[s];
    if (!holesBearOut(o, surface.evidence, hole_evidence)) {
      unsupported[s] = true;
      continue;
    }
    const MaterialVerdict verdict =
        withHoles(o, surface.evidence, hole_evidence, {surface.material, surface.confidence});
    surface.material = verdict.material;
    surface.confidence = verdict.confidence;
    if (isSpecular(surface.material)) specular_surfaces.push_back(s);
  }
  // Specular surfaces grow along their lines, each by itself.
  forEachIndex(specular_surfaces.size(), o.run_threads, [&](size_t i) {
    reflections.extendSpecular(scans, o.surface_band, std::sin(o.angle_threshold),
                               run.surfaces[specular_surfaces[i]]);
  });

  for (size_t s = run.surfaces.size(); s-- > 0;) {
    if (!unsupported[s]) continue;
    run.surfaces.erase(run.surfaces.begin() + static_cast<std::ptrdiff_t>(s));
    evidence.erase(evidence.begin() + static_cast<std::ptrdiff_t>(s));
  }

  // Each pane reflects up to the angle its own returns behind tell.
  forEachIndex(run.surfaces.size(), o.run_threads, [&](size_t s) {
    GlobalSurface& surface = run.surfaces[s];
    surface.reflection_angle =
        surface.material == Material::kGlass && run.real_returns
            ? reflectionAngleOf(surface, evidence[s].behind, scans, *run.real_returns, o)
            : 0.0;
  });

  // 4. Final labels with the typed surfaces; reflections mapped back to the real object.
  std::vector<Eigen::Vector2d> recovered;
  forEachBlock(scans.size(), o.run_threads, [&](size_t, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i)
      labelScan(*scans[i], i, run.surfaces, o, run.real_returns.get(), PrefilterVerdicts::kDropped,
                run.labels[i], nullptr);
  });
  const auto reflects = [&](size_t s) { return isSpecular(run.surfaces[s].material); };
  // Reserved: grown by doubling, the 3 MB of reflections touched twice that in fresh pages.
  size_t behind_points = 0;
  for (size_t s = 0; s < run.surfaces.size(); ++s)
    if (reflects(s))
      for (const BehindPoints& scan_points : evidence[s].behind)
        behind_points += scan_points.returns.size();
  recovered.reserve(behind_points);
  for (size_t s = 0; s < run.surfaces.size(); ++s) {
    if (!reflects(s)) continue;
    for (const BehindPoints& scan_points : evidence[s].behind) {
      const ScanPoints points(*scans[scan_points.scan]);
      for (const BehindPoints::Return& r : scan_points.returns)
        recovered.push_back(run.surfaces[s].reflect(points(r.beam, r.k)));
    }
  }
  run.recovered = thin(recovered, 0.03);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return run;
}

std::vector<Eigen::Vector2d> layerPoints(
    const std::vector<std::shared_ptr<const StoredScan>>& scans, const std::vector<uint8_t>& wanted,
    double cell) {
  CellCentroids centroids(cell);
  for (size_t i = 0; i < scans.size(); ++i) {
    const ScanPoints points(*scans[i]);
    uint32_t next = 0;
    for (size_t b = 0; b < scans[i]->beams(); ++b) {
      const uint32_t begin = next;
      next += scans[i]->echoes(b);
      for (uint32_t k = begin; k < next; ++k) {
        if (!scans[i]->measured(k)) continue;
        if (std::find(wanted.begin(), wanted.end(), scans[i]->label(k)) != wanted.end())
          centroids.add(points(b, k));
      }
    }
  }
  return centroids.centroids();
}

}  // namespace reflection_classifier
