// The steps a field of view selects: the full field, clipping to the device, bounds between and
// on steps, a single step, and fields that select none.
#include "reflection_classifier/scip/step_selection.h"

#include <gtest/gtest.h>

#include <cmath>

namespace scip = reflection_classifier::scip;

namespace {

const double kStep = 2.0 * M_PI / 1440;  // the UTM-30LX's quarter degree

}  // namespace

TEST(StepSelection, TheDefaultFieldIsTheWholeDevice) {
  const scip::DeviceParameters utm;
  const auto steps = scip::selectSteps(utm, -3.0 * M_PI / 4.0, 3.0 * M_PI / 4.0);
  ASSERT_TRUE(steps);
  EXPECT_EQ(steps->start, 0);
  EXPECT_EQ(steps->end, 1080);
}

TEST(StepSelection, AFieldWiderThanTheDeviceIsClippedToItsSteps) {
  const scip::DeviceParameters utm;
  const auto steps = scip::selectSteps(utm, -M_PI, M_PI);
  ASSERT_TRUE(steps);
  EXPECT_EQ(steps->start, utm.min_step);
  EXPECT_EQ(steps->end, utm.max_step);
}

TEST(StepSelection, BoundsBetweenStepsTakeTheStepsInside) {
  const scip::DeviceParameters utm;
  const auto steps = scip::selectSteps(utm, 0.4 * kStep, 2.6 * kStep);
  ASSERT_TRUE(steps);
  EXPECT_EQ(steps->start, 541);
  EXPECT_EQ(steps->end, 542);
}

TEST(StepSelection, BoundsOnAStepTakeItDespiteRounding) {
  const scip::DeviceParameters utm;
  // Ten steps either side, computed as a user would write them in degrees.
  const double ten_steps = 2.5 * M_PI / 180.0;
  const auto steps = scip::selectSteps(utm, -ten_steps, ten_steps);
  ASSERT_TRUE(steps);
  EXPECT_EQ(steps->start, 530);
  EXPECT_EQ(steps->end, 550);
  const auto ahead = scip::selectSteps(utm, 0.0, 0.0);
  ASSERT_TRUE(ahead);
  EXPECT_EQ(ahead->start, utm.front_step);
  EXPECT_EQ(ahead->end, utm.front_step);
}

TEST(StepSelection, AnotherDevicesStepsAndEdges) {
  scip::DeviceParameters urg04lx;
  urg04lx.resolution = 1024;
  urg04lx.min_step = 44;
  urg04lx.max_step = 725;
  urg04lx.front_step = 384;
  const auto steps = scip::selectSteps(urg04lx, -2.0, 2.0);
  ASSERT_TRUE(steps);
  EXPECT_EQ(steps->start, 384 - 325);  // 2 rad is 325.9 steps of 360/1024 degrees
  EXPECT_EQ(steps->end, 384 + 325);
  const auto whole = scip::selectSteps(urg04lx, -M_PI, M_PI);
  ASSERT_TRUE(whole);
  EXPECT_EQ(whole->start, 44);
  EXPECT_EQ(whole->end, 725);
}

TEST(StepSelection, FieldsThatSelectNoStep) {
  const scip::DeviceParameters utm;
  EXPECT_FALSE(scip::selectSteps(utm, 0.3 * kStep, 0.7 * kStep));  // between two steps
  EXPECT_FALSE(scip::selectSteps(utm, 0.5, -0.5));                 // reversed
  EXPECT_FALSE(scip::selectSteps(utm, 2.5, 3.0));                  // behind the device
  EXPECT_FALSE(scip::selectSteps(utm, -3.0, -2.5));
}
