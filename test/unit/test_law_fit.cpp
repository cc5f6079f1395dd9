#include "reflection_classifier/law_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

namespace rc = reflection_classifier;

TEST(LawFit, RecoversALawAndItsNoise) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> cosine(0.2, 1.0), range(0.5, 12.0);
  std::normal_distribution<double> noise(0.0, 0.07);
  rc::LawFit fit;
  for (int i = 0; i < 20000; ++i) {
    const double x1 = std::log(cosine(rng)), x2 = std::log(range(rng));
    fit.add(x1, x2, 7.5 + 1.0 * x1 - 0.45 * x2 + noise(rng));
  }
  const Eigen::Vector3d law = fit.coefficients();
  EXPECT_NEAR(law[0], 7.5, 0.01);
  EXPECT_NEAR(law[1], 1.0, 0.01);
  EXPECT_NEAR(law[2], -0.45, 0.01);
  EXPECT_NEAR(fit.residual(), 0.07, 0.002);
  EXPECT_EQ(fit.samples(), 20000u);
}

// With x2 always 0 it is the straight line of the closed-form least squares.
TEST(LawFit, WithoutTheSecondVariableItIsAStraightLine) {
  rc::LawFit fit;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::vector<std::pair<double, double>> samples;
  for (int i = 1; i <= 10; ++i) {
    const double x = -0.1 * i, y = 2.0 + 3.0 * x + (i % 3 == 0 ? 0.1 : -0.05);
    fit.add(x, 0.0, y);
    samples.emplace_back(x, y);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double slope = (10 * sxy - sx * sy) / (10 * sxx - sx * sx);
  const double intercept = (sy - slope * sx) / 10;
  double squares = 0;
  for (const auto& [x, y] : samples) squares += std::pow(y - intercept - slope * x, 2);
  EXPECT_NEAR(fit.coefficients()[0], intercept, 1e-9);
  EXPECT_NEAR(fit.coefficients()[1], slope, 1e-9);
  EXPECT_NEAR(fit.coefficients()[2], 0.0, 1e-9);
  EXPECT_NEAR(fit.residual(), std::sqrt(squares / 10), 1e-6);
}

TEST(LawFit, EmptyAndConstant) {
  rc::LawFit fit;
  EXPECT_EQ(fit.residual(), 0.0);
  for (int i = 0; i < 5; ++i) fit.add(0.0, 0.0, 4.0);
  EXPECT_NEAR(fit.coefficients()[0], 4.0, 1e-9);
  EXPECT_NEAR(fit.residual(), 0.0, 1e-6);
}

// Two fits merged are the fit of all their samples: the blocks of a run's scans fit apart.
TEST(LawFit, MergedFitsAreTheFitOfAllTheirSamples) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> x(-2.0, 0.0), noise(-0.1, 0.1);
  rc::LawFit all, first, second;
  for (int i = 0; i < 5000; ++i) {
    const double x1 = x(rng), x2 = x(rng), y = 3.0 + 2.0 * x1 - 0.5 * x2 + noise(rng);
    all.add(x1, x2, y);
    (i < 1700 ? first : second).add(x1, x2, y);
  }
  first.merge(second);
  EXPECT_EQ(first.samples(), all.samples());
  EXPECT_NEAR((first.coefficients() - all.coefficients()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(first.residual(), all.residual(), 1e-9);
  EXPECT_NEAR(first.coefficients()[1], 2.0, 0.01);
  rc::LawFit empty;
  empty.merge(rc::LawFit());
  EXPECT_EQ(empty.samples(), 0u);
}
