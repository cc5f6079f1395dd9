// World files whose values have the wrong shape, each with the error that must follow the
// file's name: the parser's test and the tool test (emulate_bag) feed the same ones.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace reflection_classifier {
namespace testing {

// (file text, error after the file name)
inline std::vector<std::pair<std::string, std::string>> malformedWorlds() {
  const std::string segment = "  - {from: [0, 0], to: [4, 0], material: wall}\n";
  const std::string trajectory = "trajectory: {waypoints: [[1, 1]]}\n";
  return {
      {"segments:\n" + segment + "trajectory: {waypoints: [[1, 1]], loop: maybe}\n",
       ":3: loop must be true or false"},
      {"name: [a, b]\nsegments:\n" + segment + trajectory, ":1: name must be a name"},
      {"segments:\n  - {from: [0, 0], to: [4, 0], material: [wall]}\n" + trajectory,
       ":2: material must be a name"},
      {"materials: {shiny: {base: {a: 1}}}\nsegments:\n" + segment + trajectory,
       ":1: base must be a name"},
      {"materials: {[a]: {kind: metal}}\nsegments:\n" + segment + trajectory,
       ":1: a material's name must be a name"},
      {"segments:\n" + segment + trajectory + "scanner: {range_noise: -0.01}\n",
       ":4: range_noise = -0.01 is outside [0, 1]"},
      {"segments:\n" + segment + trajectory + "scanner: {noise: 0.01}\n",
       ":4: unknown key 'noise' in scanner"},
  };
}

}  // namespace testing
}  // namespace reflection_classifier
