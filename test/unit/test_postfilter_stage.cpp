// The post-filter's core: scans in with poses, the pass-by trigger, sequential runs that refine
// the surfaces (ids kept), and the same surfaces as one classify() over the same history.
#include <gtest/gtest.h>

#include "emulated_history.h"
#include "reflection_classifier/postfilter_stage.h"

namespace rc = reflection_classifier;
using rc::testing::EmulatedHistory;
using rc::testing::recordHistory;

TEST(PostFilter, PassByRunsThenAFinalRunFindTheMirror) {
  const EmulatedHistory h = recordHistory("drive_by_mirror.yaml", 1400);
  // The pass-by alone: a survey run at 5 m would fire on the 10 m track without it.
  rc::PostFilterStageOptions pass_by_alone;
  pass_by_alone.pass_by.survey_travel = 0.0;
  rc::PostFilter classifier(pass_by_alone);
  int due = 0;
  for (const auto& stored : h.scans) {
    rc::PostFilter::Added added;
    ASSERT_TRUE(classifier.addScan(stored->toEchoScan(), stored->prefilterLabels(),
                                   stored->sensor_pose, stored->stamp_ns, added));
    EXPECT_EQ(added.labels.size(), stored->returns());
    if (added.run_due) {
      ++due;
      classifier.run(classifier.snapshot());
    }
  }
  EXPECT_GE(due, 1) << "the pass-by trigger never fired";
  const std::vector<rc::GlobalSurface> before = classifier.surfaces();
  const rc::ClassificationRun last = classifier.run(classifier.snapshot());
  ASSERT_FALSE(last.surfaces.empty());
  const rc::GlobalSurface& mirror = last.surfaces.front();
  EXPECT_EQ(mirror.material, rc::Material::kMirror);
  EXPECT_NEAR(mirror.start.y(), 0.0, 0.05);
  // The pass-by run's surface keeps its id in the last run.
  ASSERT_FALSE(before.empty());
  EXPECT_EQ(mirror.id, before.front().id);
  const rc::PostFilter::Statistics stats = classifier.statistics();
  EXPECT_EQ(stats.stored_scans, h.scans.size());
  EXPECT_EQ(stats.runs, static_cast<uint64_t>(due) + 1);
  // The history took the last run's labels.
  EXPECT_EQ(classifier.snapshot().scans.back()->labels(), last.labels.back());
}

TEST(PostFilter, OneRunEqualsClassifyOnTheSameHistory) {
  const EmulatedHistory h = recordHistory("drive_by.yaml", 1400);
  rc::PostFilterStageOptions options;
  options.pass_by_trigger = false;
  rc::PostFilter classifier(options);
  for (const auto& stored : h.scans) {
    rc::PostFilter::Added added;
    classifier.addScan(stored->toEchoScan(), stored->prefilterLabels(), stored->sensor_pose,
                       stored->stamp_ns, added);
    EXPECT_FALSE(added.run_due);
  }
  const rc::ClassificationRun a = classifier.run(classifier.snapshot());
  const rc::ClassificationRun b = rc::classify(h.scans, {}, rc::PostFilterOptions());
  ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
  for (size_t i = 0; i < a.surfaces.size(); ++i) {
    EXPECT_EQ(a.surfaces[i].material, b.surfaces[i].material);
    EXPECT_NEAR((a.surfaces[i].start - b.surfaces[i].start).norm(), 0.0, 1e-9);
  }
}

TEST(PostFilter, RejectsLabelsThatDoNotMatchTheScan) {
  rc::PostFilter classifier;
  rc::EchoScan scan;
  scan.offsets = {0, 1, 2};
  scan.ranges = {1.0f, 1.0f};
  rc::PostFilter::Added added;
  EXPECT_FALSE(classifier.addScan(scan, {rc::kValid}, rc::Pose2D(), 0, added));
  EXPECT_TRUE(classifier.addScan(scan, {rc::kValid, rc::kValid}, rc::Pose2D(), 0, added));
  EXPECT_EQ(classifier.statistics().rejected, 1u);
}
