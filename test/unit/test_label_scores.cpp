// Label scores count measured returns only, each truth class against what is kept for mapping.
#include <gtest/gtest.h>

#include <limits>

#include "reflection_classifier/evaluation/label_scores.h"
#include "reflection_classifier/labels.h"

namespace rc = reflection_classifier;

TEST(LabelScores, MeasuredReturnsOnly) {
  const float inf = std::numeric_limits<float>::infinity();
  rc::evaluation::LabelScores scores;
  // A valid return kept, a valid one taken for noise, a phantom removed, a phantom kept, a
  // beam into a mirror without a return (MIRROR_AFFECTED by design, truth VALID: not counted).
  ASSERT_TRUE(scores.add({rc::kValid, rc::kValid, rc::kMirrorAffected, rc::kMirrorAffected,
                          rc::kValid, rc::kTransparentAffected},
                         {rc::kValid, rc::kNoise, rc::kMirrorAffected, rc::kValid,
                          rc::kMirrorAffected, rc::kTransparentAffected},
                         {1.0f, 1.0f, 3.0f, 3.0f, inf, 2.0f}));
  EXPECT_EQ(scores.valid_kept.total, 2u);
  EXPECT_EQ(scores.valid_kept.value(), 0.5);
  EXPECT_EQ(scores.phantoms_removed.value(), 0.5);
  EXPECT_EQ(scores.behind_glass_kept.value(), 1.0);
  EXPECT_FALSE(scores.add({rc::kValid}, {rc::kValid, rc::kValid}, {1.0f, 1.0f}));
  EXPECT_EQ(scores.valid_kept.total, 2u);
}

// A phantom left VALID is one nothing took for a reflection; one kept behind glass was typed.
TEST(LabelScores, PhantomsLabelledAnythingButValid) {
  rc::evaluation::LabelScores scores;
  scores.add(rc::kMirrorAffected, rc::kValid);
  scores.add(rc::kMirrorAffected, rc::kTransparentAffected);
  scores.add(rc::kMirrorAffected, rc::kMirrorAffected);
  scores.add(rc::kValid, rc::kValid);
  EXPECT_EQ(scores.phantoms_labelled.total, 3u);
  EXPECT_EQ(scores.phantoms_labelled.hits, 2u);
  EXPECT_EQ(scores.phantoms_removed.hits, 1u);
  EXPECT_EQ(scores.valid_kept.total, 1u);
}

// A stored scan's returns count where it measured something.
TEST(LabelScores, StoredScansCountTheirMeasuredReturns) {
  rc::EchoScan scan;
  scan.angle_min = 0.0f;
  scan.angle_increment = 0.01f;
  scan.range_min = 0.1f;
  scan.range_max = 30.0f;
  scan.offsets = {0, 1, 2};
  scan.ranges = {2.0f, std::numeric_limits<float>::infinity()};
  const std::vector<uint8_t> labels = {rc::kValid, rc::kValid};
  const auto stored = rc::StoredScan::fromScan(scan, labels, rc::Pose2D(), 0);
  ASSERT_TRUE(stored);
  rc::evaluation::LabelScores scores;
  ASSERT_TRUE(scores.addStored({rc::kValid, rc::kValid}, labels, *stored));
  EXPECT_EQ(scores.valid_kept.total, 1u);
  EXPECT_FALSE(scores.addStored({rc::kValid}, labels, *stored));
}
