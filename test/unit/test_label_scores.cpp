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
