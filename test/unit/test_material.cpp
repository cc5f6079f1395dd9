// The material rule: each branch with the evidence that should reach it, thresholds at their
// edges, and the labels of each material.
#include <gtest/gtest.h>

#include "reflection_classifier/labels.h"
#include "reflection_classifier/material.h"

namespace rc = reflection_classifier;

namespace {

rc::MaterialEvidence tested(double fit, double factor) {
  rc::MaterialEvidence e;
  e.reflection_tested = 10;
  e.reflection_fit = fit;
  e.factor_scans = factor > 0 ? 10 : 0;
  e.intensity_factor = factor;
  return e;
}

// Holes went into the surface, the most silent of them a silent mirror's.
rc::HoleEvidence silentHole(bool echo_backed) { return {true, true, echo_backed}; }

}  // namespace

TEST(Material, ReflectedPointsDecideSpecularOrGlass) {
  const rc::PostFilterOptions o;
  EXPECT_EQ(rc::decideMaterial(o, tested(0.9, 1.0)).material, rc::Material::kMirror);
  EXPECT_EQ(rc::decideMaterial(o, tested(0.9, 0.5)).material, rc::Material::kMetal);
  EXPECT_EQ(rc::decideMaterial(o, tested(0.1, 1.8)).material, rc::Material::kGlass);
  // At the threshold the surface is specular; just below it is glass.
  EXPECT_EQ(rc::decideMaterial(o, tested(o.reflection_fit_specular, 1.0)).material,
            rc::Material::kMirror);
  EXPECT_EQ(rc::decideMaterial(o, tested(o.reflection_fit_specular - 0.01, 1.3)).material,
            rc::Material::kGlass);
  // A clear verdict is more confident than one at the threshold.
  EXPECT_GT(rc::decideMaterial(o, tested(1.0, 1.0)).confidence,
            rc::decideMaterial(o, tested(0.55, 1.0)).confidence);
  EXPECT_LE(rc::decideMaterial(o, tested(1.0, 1.0)).confidence, 1.0);
}

// Metal's first returns are its diffuse floor and follow one law in cos and range; a mirror's
// front goes with what it reflects. Where enough beams show it, that decides over I2/I1, whose
// levels overlap: a metal with a mirror's factor and a mirror with a metal's.
TEST(Material, TheLawOfTheFirstReturnsTellsMetalFromMirror) {
  const rc::PostFilterOptions o;
  rc::MaterialEvidence metal = tested(0.9, 1.0);
  metal.law_beams = rc::kMinLawBeams;
  metal.law_residual = 0.03;
  EXPECT_EQ(rc::decideMaterial(o, metal).material, rc::Material::kMetal);
  rc::MaterialEvidence mirror = tested(0.9, 0.5);
  mirror.law_beams = 5000;
  mirror.law_residual = 0.4;
  EXPECT_EQ(rc::decideMaterial(o, mirror).material, rc::Material::kMirror);
  // At the threshold a surface is a mirror, just below metal.
  mirror.law_residual = o.metal_law_residual;
  EXPECT_EQ(rc::decideMaterial(o, mirror).material, rc::Material::kMirror);
  mirror.law_residual = 0.99 * o.metal_law_residual;
  EXPECT_EQ(rc::decideMaterial(o, mirror).material, rc::Material::kMetal);
  // Too few beams: I2/I1 decides as before.
  mirror.law_beams = rc::kMinLawBeams - 1;
  mirror.law_residual = 0.4;
  EXPECT_EQ(rc::decideMaterial(o, mirror).material, rc::Material::kMetal);
  // A noisier sensor leaves metal a larger residual: the threshold follows its measured noise.
  metal.law_residual = 0.13;
  metal.intensity_noise = 0.03;
  EXPECT_EQ(rc::decideMaterial(o, metal).material, rc::Material::kMirror);
  metal.intensity_noise = 0.1;
  EXPECT_EQ(rc::decideMaterial(o, metal).material, rc::Material::kMetal);
  EXPECT_DOUBLE_EQ(rc::metalLawLimit(o, metal), rc::kLawNoiseMargin * 0.1);
  metal.intensity_noise = 0.0;
  // A residual far from the threshold is more confident than one near it.
  metal.law_residual = 0.09;
  const double near = rc::decideMaterial(o, metal).confidence;
  metal.law_residual = 0.02;
  EXPECT_GT(rc::decideMaterial(o, metal).confidence, near);
}

TEST(Material, UntestedSurfacesFallBackOnIntensities) {
  const rc::PostFilterOptions o;
  rc::MaterialEvidence e;
  e.factor_scans = 5;
  e.intensity_factor = 1.6;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kGlass);
  EXPECT_LE(rc::decideMaterial(o, e).confidence, 0.5);
  e.intensity_factor = 1.0;
  e.phong_samples = 20;
  e.phong_exponent = 4000.0;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kMetal);
  e.phong_exponent = 5.0;
  const rc::MaterialVerdict unknown = rc::decideMaterial(o, e);
  EXPECT_EQ(unknown.material, rc::Material::kUnknown);
  EXPECT_EQ(unknown.confidence, 0.0);
}

TEST(Material, LabelsAndNames) {
  EXPECT_EQ(rc::labelsOf(rc::Material::kMetal).behind, rc::kMirrorAffected);
  EXPECT_EQ(rc::labelsOf(rc::Material::kGlass).on, rc::kTransparent);
  EXPECT_EQ(rc::labelsOf(rc::Material::kUnknown).behind, rc::kAffected);
  EXPECT_STREQ(rc::materialName(rc::Material::kMirror), "MIRROR");
}

TEST(Material, SpreadOfTheFactorTellsMetalFromMirror) {
  const rc::PostFilterOptions o;
  // Specular with a mirror's I2/I1: steady from scan to scan is a mirror, wandering is metal
  // (its diffuse floor follows its own law).
  rc::MaterialEvidence e = tested(0.8, 1.0);
  e.intensity_factor_spread = 0.1;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kMirror);
  e.intensity_factor_spread = 1.01 * o.metal_factor_spread;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kMetal);
  // Below metal_factor it is metal however steady.
  e = tested(0.8, 0.99 * o.metal_factor);
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kMetal);
}

// A far mirror's reflections may match nothing the history saw; its steady I2/I1 near 1 still
// makes it a mirror, where glass's erratic surface return makes the ratio wander.
TEST(Material, FailedTestWithAMirrorsSteadyFactorIsAMirror) {
  const rc::PostFilterOptions o;
  rc::MaterialEvidence e = tested(0.0, 0.85);
  e.factor_scans = 40;
  e.intensity_factor_spread = 0.06;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kMirror);
  e.intensity_factor_spread = 0.85 * 1.05 * o.mirror_factor_spread;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kGlass);
}

TEST(Material, UntestedSteadyFactorNearOneIsAMirror) {
  const rc::PostFilterOptions o;
  rc::MaterialEvidence e;
  e.factor_scans = 30;
  e.intensity_factor = 0.9;
  e.intensity_factor_spread = 0.9 * 0.5 * o.mirror_factor_spread;
  const rc::MaterialVerdict far_mirror = rc::decideMaterial(o, e);
  EXPECT_EQ(far_mirror.material, rc::Material::kMirror);
  EXPECT_LE(far_mirror.confidence, 0.5);
  // Wandering (glass's does), too few scans, or a metal's factor: not a mirror.
  e.intensity_factor_spread = 0.9 * 1.1 * o.mirror_factor_spread;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kUnknown);
  e.intensity_factor_spread = 0.0;
  e.factor_scans = 9;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kUnknown);
  e.factor_scans = 30;
  e.intensity_factor = 0.99 * o.metal_factor;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kUnknown);
}

// A mirror whose front returns more than its back has a metal's level of I2/I1. Where enough
// beams show the law of the first returns, the law tells it from metal, so its steady factor
// still makes it a mirror; without the law the level decides.
TEST(Material, SteadyFactorBelowMetalsLevelIsAMirrorWhereTheLawSaysSo) {
  const rc::PostFilterOptions o;
  rc::MaterialEvidence e = tested(0.05, 0.7);
  e.factor_scans = 80;
  e.intensity_factor_spread = 0.7 * 0.5 * o.mirror_factor_spread;
  ASSERT_LT(e.intensity_factor, o.metal_factor);
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kGlass);
  e.law_beams = 900;
  e.law_residual = 0.28;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kMirror);
  // A metal's law (its residual is the sensor's noise) keeps it no mirror.
  e.law_residual = 0.5 * o.metal_law_residual;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kGlass);
  // Untested alike.
  e.reflection_tested = 0;
  e.reflection_fit = 0.0;
  e.law_residual = 0.28;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kMirror);
  e.law_residual = 0.5 * o.metal_law_residual;
  EXPECT_NE(rc::decideMaterial(o, e).material, rc::Material::kMirror);
}

// For a specular surface the reflected-points test could not try (a silent hole): metal's
// intensities, from enough scans, against a mirror's.
TEST(Material, MetalIntensitiesNeedEnoughScans) {
  const rc::PostFilterOptions o;
  rc::MaterialEvidence e;
  e.factor_scans = 40;
  e.intensity_factor = 0.95 * o.metal_factor;
  EXPECT_TRUE(rc::metalIntensities(o, e));
  e.intensity_factor = 0.9;
  e.intensity_factor_spread = 0.9 * 0.5 * o.metal_factor_spread;
  EXPECT_FALSE(rc::metalIntensities(o, e));
  e.intensity_factor_spread = 0.9 * 1.1 * o.metal_factor_spread;
  EXPECT_TRUE(rc::metalIntensities(o, e));
  e.factor_scans = 9;
  EXPECT_FALSE(rc::metalIntensities(o, e));
  e.factor_scans = 0;
  e.intensity_factor = 0.0;
  EXPECT_FALSE(rc::metalIntensities(o, e));
}

// A silent hole shows a mirror the reflected-points test could not try: it overrides UNKNOWN and
// an untested METAL, and any verdict on a surface no echoes back; metal's intensities still tell
// polished metal from it.
TEST(Material, SilentHoleMakesAnUntestedSurfaceSpecular) {
  const rc::PostFilterOptions o;
  rc::MaterialEvidence e;
  const rc::MaterialVerdict unknown = rc::decideMaterial(o, e);
  const rc::MaterialVerdict mirror = rc::withHoles(o, e, silentHole(true), unknown);
  EXPECT_EQ(mirror.material, rc::Material::kMirror);
  EXPECT_EQ(mirror.confidence, 0.25);
  EXPECT_EQ(rc::withHoles(o, e, silentHole(true), {rc::Material::kMetal, 0.4}).material,
            rc::Material::kMirror);
  // Echo-backed glass or mirror verdicts stand; without echoes the silence decides.
  const rc::MaterialVerdict glass{rc::Material::kGlass, 0.4};
  EXPECT_EQ(rc::withHoles(o, e, silentHole(true), glass).material, rc::Material::kGlass);
  EXPECT_EQ(rc::withHoles(o, e, silentHole(true), glass).confidence, 0.4);
  EXPECT_EQ(rc::withHoles(o, e, silentHole(false), glass).material, rc::Material::kMirror);
  e.factor_scans = 40;
  e.intensity_factor = 0.95 * o.metal_factor;
  EXPECT_EQ(rc::withHoles(o, e, silentHole(true), unknown).material, rc::Material::kMetal);
}

TEST(Material, SilentHoleDoesNotOverrideTheReflectedPointsTest) {
  const rc::PostFilterOptions o;
  const rc::MaterialEvidence e = tested(0.1, 0.0);
  const rc::MaterialVerdict glass = rc::decideMaterial(o, e);
  ASSERT_EQ(glass.material, rc::Material::kGlass);
  EXPECT_EQ(rc::withHoles(o, e, silentHole(false), glass).material, rc::Material::kGlass);
  // Holes that are not silent change no verdict.
  rc::HoleEvidence loud = silentHole(false);
  loud.silent_hole = false;
  EXPECT_EQ(rc::withHoles(o, rc::MaterialEvidence(), loud, {}).material, rc::Material::kUnknown);
  EXPECT_EQ(rc::withHoles(o, rc::MaterialEvidence(), rc::HoleEvidence(), {}).material,
            rc::Material::kUnknown);
}

// A doorway leaves a hole too: a surface from holes alone stays as a silent mirror or where the
// reflected-points test found it specular.
TEST(Material, HolesAloneStayOnlyAsMirrors) {
  const rc::PostFilterOptions o;
  rc::HoleEvidence loud = silentHole(false);
  loud.silent_hole = false;
  EXPECT_FALSE(rc::holesBearOut(o, rc::MaterialEvidence(), loud));
  EXPECT_TRUE(rc::holesBearOut(o, rc::MaterialEvidence(), silentHole(false)));
  EXPECT_TRUE(rc::holesBearOut(o, tested(o.reflection_fit_specular, 0.0), loud));
  EXPECT_FALSE(rc::holesBearOut(o, tested(o.reflection_fit_specular - 0.01, 0.0), loud));
  // Silent, but tested and not specular: the test decides.
  EXPECT_FALSE(rc::holesBearOut(o, tested(0.1, 0.0), silentHole(false)));
  // Echoes back it, or no hole went into it: it stays.
  loud.echo_backed = true;
  EXPECT_TRUE(rc::holesBearOut(o, rc::MaterialEvidence(), loud));
  EXPECT_TRUE(rc::holesBearOut(o, rc::MaterialEvidence(), rc::HoleEvidence()));
}

TEST(Material, VerdictOfMoreEvidenceStands) {
  rc::MaterialEvidence earlier, now;
  earlier.observations = 50;
  now.observations = 49;
  EXPECT_TRUE(rc::earlierVerdictStands(rc::Material::kGlass, earlier, now));
  // An earlier UNKNOWN is no verdict; as many observations or more decide anew.
  EXPECT_FALSE(rc::earlierVerdictStands(rc::Material::kUnknown, earlier, now));
  now.observations = 50;
  EXPECT_FALSE(rc::earlierVerdictStands(rc::Material::kGlass, earlier, now));
}

// Untested (too few returns behind it per scan), a surface whose steep returns behind it mirror
// onto real returns is specular: a mirror, or metal where its intensities say so. A few such
// returns, or a share below kSpecularLanding, leave the other rules to decide; a tested surface
// is the test's. A surface from holes alone stays when its returns land so.
TEST(Material, ReturnsBehindThatLandOnTheRoomMakeAnUntestedSurfaceSpecular) {
  const rc::PostFilterOptions o;
  rc::MaterialEvidence e;
  e.landing_returns = rc::kMinLandingReturns;
  e.landing_share = rc::kSpecularLanding;
  EXPECT_EQ(rc::decideMaterial(o, e).material, rc::Material::kMirror);
  EXPECT_TRUE(rc::holesBearOut(o, e, {true, false, false}));
  rc::MaterialEvidence metal = e;
  metal.factor_scans = 3;
  metal.intensity_factor = 0.3;
  EXPECT_EQ(rc::decideMaterial(o, metal).material, rc::Material::kMetal);
  rc::MaterialEvidence few = e;
  few.landing_returns = rc::kMinLandingReturns - 1;
  EXPECT_EQ(rc::decideMaterial(o, few).material, rc::Material::kUnknown);
  EXPECT_FALSE(rc::holesBearOut(o, few, {true, false, false}));
  rc::MaterialEvidence chance = e;
  chance.landing_share = 0.1;
  chance.factor_scans = 3;
  chance.intensity_factor = 2.0;
  EXPECT_EQ(rc::decideMaterial(o, chance).material, rc::Material::kGlass);
  rc::MaterialEvidence test_says_glass = tested(0.0, 1.8);
  test_says_glass.landing_returns = 100;
  test_says_glass.landing_share = 1.0;
  EXPECT_EQ(rc::decideMaterial(o, test_says_glass).material, rc::Material::kGlass);
  EXPECT_GT(rc::decideMaterial(o, e).confidence, 0.0);
  EXPECT_LE(rc::decideMaterial(o, e).confidence, 0.5);
}
