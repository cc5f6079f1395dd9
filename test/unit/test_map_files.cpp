// Occupancy export and map_server files of the TSD grid, and the grid's own file.
#include <gtest/gtest.h>

#include <string>

#include "reflection_classifier/io/map_files.h"
#include "room_world.h"

namespace rc = reflection_classifier;
namespace emulator = reflection_classifier::emulator;
using rc::testing::kRoom;
using rc::testing::roomGrid;

TEST(MapFiles, MapFilesAndGridFileRoundTrip) {
  const emulator::ScannerModel model(emulator::parseWorld(kRoom, "room.yaml"), 1);
  rc::TsdGrid grid = roomGrid(model);
  const rc::OccupancyMap map = rc::toOccupancy(grid);
  ASSERT_GT(map.width, 200);
  size_t occupied = 0;
  for (int8_t v : map.cells) occupied += v == 100;
  EXPECT_GT(occupied, 500u);
  const std::string prefix = ::testing::TempDir() + "/room_map";
  std::string error;
  ASSERT_TRUE(rc::saveMapFiles(map, prefix, error)) << error;
  rc::OccupancyMap back;
  ASSERT_TRUE(rc::loadMapFiles(prefix + ".yaml", back, error)) << error;
  EXPECT_EQ(back.width, map.width);
  EXPECT_EQ(back.height, map.height);
  EXPECT_NEAR(back.origin_x, map.origin_x, 1e-6);
  EXPECT_EQ(back.cells, map.cells);

  ASSERT_TRUE(grid.save(prefix + ".tsd"));
  rc::TsdGrid loaded;
  ASSERT_TRUE(loaded.load(prefix + ".tsd", error)) << error;
  EXPECT_EQ(rc::toOccupancy(loaded).cells, map.cells);
  EXPECT_FALSE(loaded.load(prefix + ".yaml", error));
  EXPECT_NE(error.find("not a TSD grid file"), std::string::npos);
}

TEST(MapFiles, AnEmptyGridGivesAnEmptyMapAndAnUnwritablePathAnError) {
  const rc::OccupancyMap empty = rc::toOccupancy(rc::TsdGrid());
  EXPECT_EQ(empty.width, 0);
  EXPECT_TRUE(empty.cells.empty());
  const emulator::ScannerModel model(emulator::parseWorld(kRoom, "room.yaml"), 1);
  std::string error;
  EXPECT_FALSE(rc::saveMapFiles(rc::toOccupancy(roomGrid(model)), "/nonexistent/dir/map", error));
  EXPECT_NE(error.find("/nonexistent/dir/map"), std::string::npos) << error;
}

// A crossing is occupied once returns met it three times: a speck seen once or twice (a mixed
// pixel, a noise return) is not drawn as a wall.
TEST(MapFiles, ASpeckSeenOnceOrTwiceIsNoWall) {
  rc::TsdGrid grid;
  rc::RangeScan speck;
  speck.angles = {0.0f};
  speck.ranges = {2.0f};
  const auto occupied = [&]() {
    size_t n = 0;
    for (int8_t v : rc::toOccupancy(grid).cells) n += v == 100;
    return n;
  };
  for (int look = 1; look <= 3; ++look) {
    grid.integrate(speck, rc::Pose2D());
    if (look < 3) {
      EXPECT_EQ(occupied(), 0u) << "seen " << look << " times";
    } else {
      EXPECT_GT(occupied(), 0u);
    }
  }
}
