// Worlds composed from a seed, for measuring on buildings nobody tuned for: a corridor or a
// hall, with elements from a catalogue (mirrors flush in walls, on far walls and free-standing
// at an angle with a diffuse back; glass partitions and doors with rooms behind; glass display
// cases with an exhibit; clear plastic screens; polished aluminium panels; pillars, clutter),
// a trajectory that passes each element at several ranges and angles, grazing incidence
// included, and the material and scanner physics drawn per seed: within the ranges the paper
// measured (training physics), or outside them, within what real surfaces do (held-out physics).
// Deterministic in the seed and the physics range; the building depends on the seed alone.
// ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "reflection_classifier/emulator/world.h"

namespace reflection_classifier {
namespace emulator {

// Which part of each physics span a scene draws from (scene_generator.cpp): thresholds are
// chosen under the training part; figures are also reported under the held-out part.
enum class PhysicsRange { kTraining, kHeldOut };

struct GeneratedScene {
  World world;
  PhysicsRange physics = PhysicsRange::kTraining;
  std::string layout;  // "corridor" or "hall"
  // Per segment of world.segments: the catalogue element it belongs to ("wall", "flush mirror",
  // "display case", ...), for reports.
  std::vector<std::string> elements;
  // The floor the walls enclose (corridor or hall and the rooms beside it), as polygons: a map
  // cell outside all of them lies behind the outer walls, where no beam can have cleared space.
  std::vector<std::vector<Eigen::Vector2d>> floor;
};

GeneratedScene generateScene(uint32_t seed, PhysicsRange physics = PhysicsRange::kTraining);

// True when `point` lies inside one of the scene's floor polygons.
bool onFloor(const GeneratedScene& scene, const Eigen::Vector2d& point);

// Training and held-out seeds: thresholds are chosen looking at the first only.
std::vector<uint32_t> trainingSeeds();
std::vector<uint32_t> heldOutSeeds();

}  // namespace emulator
}  // namespace reflection_classifier
