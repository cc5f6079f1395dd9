// The surfaces file: what is written reads back to the same surfaces, and each bad entry is
// named with its key.
#include "reflection_classifier/io/surface_file.h"

#include <gtest/gtest.h>

#include <fstream>

namespace rc = reflection_classifier;

namespace {

rc::GlobalSurface surface(uint32_t id, rc::Material material, Eigen::Vector2d start,
                          Eigen::Vector2d end) {
  rc::GlobalSurface s;
  s.id = id;
  s.material = material;
  s.start = start;
  s.end = end;
  s.confidence = 0.875;
  s.evidence.intensity_factor = 0.42;
  s.evidence.phong_exponent = 37.5;
  s.evidence.reflection_fit = 0.9;
  s.evidence.reflection_tested = 12;
  s.evidence.observations = 803;
  return s;
}

std::vector<std::string> errorsOf(const std::string& text) {
  rc::SurfacesFile file;
  std::vector<std::string> errors;
  EXPECT_FALSE(rc::parseSurfacesFile(text, "known.yaml", file, errors)) << text;
  return errors;
}

}  // namespace

TEST(SurfaceFile, WrittenSurfacesReadBackTheSame) {
  rc::SurfacesFile written;
  written.frame_id = "map";
  written.surfaces = {surface(3, rc::Material::kMirror, {8.0, 12.0}, {13.0, 12.0}),
                      surface(7, rc::Material::kGlass, {4.0, 4.0}, {7.0, 4.0}),
                      surface(9, rc::Material::kMetal, {20.0, 4.0}, {20.0, 7.0})};
  const std::string path = ::testing::TempDir() + "/surfaces.yaml";
  std::string error;
  ASSERT_TRUE(rc::writeSurfacesFile(path, written, error)) << error;
  rc::SurfacesFile read;
  std::vector<std::string> errors;
  ASSERT_TRUE(rc::readSurfacesFile(path, read, errors)) << errors.front();
  EXPECT_EQ(read.frame_id, "map");
  ASSERT_EQ(read.surfaces.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const rc::GlobalSurface &a = written.surfaces[i], &b = read.surfaces[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.material, a.material);
    EXPECT_DOUBLE_EQ(b.confidence, a.confidence);
    EXPECT_EQ(b.start, a.start);
    EXPECT_EQ(b.end, a.end);
    EXPECT_DOUBLE_EQ(b.evidence.intensity_factor, 0.42);
    EXPECT_DOUBLE_EQ(b.evidence.phong_exponent, 37.5);
    EXPECT_EQ(b.evidence.reflection_tested, 12);
    EXPECT_EQ(b.evidence.observations, 803);
  }
  std::ifstream part(path + ".part");
  EXPECT_FALSE(part.good()) << "the temporary file stays behind";
}

// classify_bag's report carries more keys; its surfaces list loads as it is, and a hand-written
// entry needs only id, material and ends.
TEST(SurfaceFile, AReportAndAHandWrittenFileLoad) {
  rc::SurfacesFile file;
  std::vector<std::string> errors;
  ASSERT_TRUE(
      rc::parseSurfacesFile("input: a.bag\nscans: 10\nsurfaces:\n"
                            "  - {id: 2, material: mirror, start: [8, 12], end: [13, 12]}\n",
                            "report.yaml", file, errors));
  ASSERT_EQ(file.surfaces.size(), 1u);
  EXPECT_EQ(file.surfaces[0].material, rc::Material::kMirror);
  EXPECT_EQ(file.surfaces[0].evidence.observations, 0);
  EXPECT_TRUE(file.frame_id.empty());
}

TEST(SurfaceFile, EveryBadEntryIsNamedWithItsKey) {
  const std::vector<std::string> errors = errorsOf(
      "surfaces:\n"
      "  - {id: 1, material: wood, start: [0, 0], end: [1, 0]}\n"
      "  - {id: 1, material: GLASS, start: [0, 0], end: [0, .nan]}\n"
      "  - {id: 3, material: GLASS, start: [0, 0], end: [0.001, 0], colour: red}\n"
      "  - {id: 4, material: METAL, confidence: 1.5, start: [0, 0]}\n"
      "  - {id: 5, material: MIRROR, start: [0, 0], end: [1, 0], evidence: {observations: -2}}\n"
      "  - just a string\n");
  const std::vector<std::string> expected = {
      "known.yaml: surfaces[0].material: must be MIRROR, GLASS, METAL or UNKNOWN, not 'wood'",
      "known.yaml: surfaces[1].id: 1 is taken by an earlier surface",
      "known.yaml: surfaces[1].end[1]: must be in [-100000, 100000], not .nan",
      "known.yaml: surfaces[2].colour: unknown key",
      "known.yaml: surfaces[2].end: lies within 1 cm of start: no surface",
      "known.yaml: surfaces[3].confidence: must be in [0, 1], not 1.5",
      "known.yaml: surfaces[3].end: missing",
      "known.yaml: surfaces[4].evidence.observations: must be in [0, 1e+09], not -2",
      "known.yaml: surfaces[5]: must be a map (id, material, start, end, ...)"};
  EXPECT_EQ(errors, expected);
}

TEST(SurfaceFile, FilesThatAreNoSurfacesFileAreRefused) {
  EXPECT_EQ(errorsOf("[1, 2]").size(), 1u);
  EXPECT_EQ(errorsOf("surfaces: 3").size(), 1u);
  EXPECT_EQ(errorsOf("surfaces: [{id: 1").size(), 1u);
  EXPECT_EQ(
      errorsOf("surfaces:\n  - {id: 0, material: GLASS, start: [0, 0], end: [1, 0]}\n"),
      std::vector<std::string>{"known.yaml: surfaces[0].id: must be in [1, 4.29497e+09], not 0"});
  rc::SurfacesFile file;
  std::vector<std::string> errors;
  EXPECT_FALSE(rc::readSurfacesFile(::testing::TempDir(), file, errors));
  EXPECT_FALSE(rc::readSurfacesFile("/nonexistent/surfaces.yaml", file, errors));
  EXPECT_EQ(errors.size(), 2u);
  std::string error;
  EXPECT_FALSE(rc::writeSurfacesFile("/nonexistent/surfaces.yaml", file, error));
  EXPECT_NE(error.find("/nonexistent/surfaces.yaml"), std::string::npos);
}
