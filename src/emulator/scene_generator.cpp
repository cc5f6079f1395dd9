#include "reflection_classifier/emulator/scene_generator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace reflection_classifier {
namespace emulator {

namespace {

using Vec = Eigen::Vector2d;
using Polygon = std::vector<Vec>;

double distancePointSegment(const Vec& p, const Vec& a, const Vec& b) {
  const Vec v = b - a;
  const double t = std::clamp(v.dot(p - a) / std::max(v.squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + t * v - p).norm();
}

bool segmentsCross(const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
  const auto cross = [](const Vec& u, const Vec& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

double distanceSegmentSegment(const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
  if (segmentsCross(a, b, c, d)) return 0.0;
  return std::min({distancePointSegment(a, c, d), distancePointSegment(b, c, d),
                   distancePointSegment(c, a, b), distancePointSegment(d, a, b)});
}

Vec rotate(const Vec& v, double yaw) { return Eigen::Rotation2Dd(yaw) * v; }

// One physics value's span. The thresholds were chosen under [lo, hi], the range the paper's
// measurements give (docs/DESIGN.md section 7); [outer_lo, outer_hi] is what real surfaces and
// scanners also do. Training physics draws from the inner part, held-out physics from the outer
// parts on either side, which no threshold saw.
struct PhysicsSpan {
  double outer_lo, lo, hi, outer_hi;
};

double draw(std::mt19937& rng, const PhysicsSpan& span, PhysicsRange range) {
  const auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  if (range == PhysicsRange::kTraining) return u(span.lo, span.hi);
  const double below = span.lo - span.outer_lo, above = span.outer_hi - span.hi;
  const double t = u(0.0, below + above);
  return t < below ? span.outer_lo + t : span.hi + (t - below);
}

// The physics of one seed: glass drop-outs and strength, the mirror's mix of front and back, the
// metal's lobe width and diffuse floor, diffuse reflectances, noise and mixed pixels. The outer
// parts hold glass without a surface echo, mirrors without a diffuse front return, lobes of a few
// hundred, and I2/I1 of mirror, glass and metal overlapping.
std::map<std::string, MaterialPhysics> drawMaterials(std::mt19937& rng, ScannerPhysics& scanner,
                                                     PhysicsRange range) {
  const auto d = [&](double outer_lo, double lo, double hi, double outer_hi) {
    return draw(rng, {outer_lo, lo, hi, outer_hi}, range);
  };
  std::map<std::string, MaterialPhysics> m = builtinMaterials();
  m["wall"].reflectance = d(0.3, 0.6, 1.4, 2.0);
  m["wall"].phong_exponent = d(0.5, 1.5, 3.0, 6.0);
  m["paper"].reflectance = d(0.4, 0.8, 1.3, 2.0);
  m["paper"].phong_exponent = d(2.0, 4.0, 6.0, 10.0);
  MaterialPhysics& mirror = m["mirror"];
  mirror.reflectance = d(1.2, 2.0, 3.0, 4.0);
  mirror.phong_exponent = d(300.0, 2000.0, 5000.0, 10000.0);
  mirror.pass_on = d(0.7, 0.85, 0.95, 0.99);
  mirror.surface_return_probability = d(0.0, 0.7, 0.95, 1.0);
  mirror.surface_return_factor = d(0.3, 0.8, 1.2, 2.0);
  MaterialPhysics& metal = m["aluminium"];
  metal.reflectance = d(1.2, 2.0, 3.0, 4.0);
  metal.phong_exponent = d(300.0, 2500.0, 6000.0, 10000.0);
  metal.pass_on = d(0.5, 0.65, 0.85, 0.95);
  metal.surface_return_probability = d(0.3, 0.6, 0.9, 1.0);
  metal.surface_return_factor = d(0.02, 0.05, 0.2, 0.6);
  MaterialPhysics& glass = m["glass"];
  glass.reflectance = d(0.02, 0.05, 0.12, 0.25);
  glass.pass_on = d(0.7, 0.85, 0.95, 0.99);
  glass.surface_return_probability = d(0.0, 0.3, 0.7, 1.0);
  glass.surface_return_factor = d(0.02, 0.05, 0.12, 0.4);
  glass.grazing_angle_deg = d(55.0, 65.0, 78.0, 85.0);
  MaterialPhysics& plastic = m["plastic"];
  plastic.reflectance = d(0.03, 0.07, 0.14, 0.3);
  plastic.pass_on = d(0.65, 0.8, 0.92, 0.98);
  plastic.surface_return_probability = d(0.0, 0.4, 0.8, 1.0);
  plastic.surface_return_factor = d(0.02, 0.07, 0.14, 0.4);
  plastic.grazing_angle_deg = d(55.0, 62.0, 75.0, 85.0);
  scanner.range_noise = d(0.004, 0.008, 0.015, 0.03);
  scanner.range_noise_far = d(0.01, 0.02, 0.035, 0.06);
  scanner.mixed_pixel_probability = d(0.05, 0.2, 0.5, 0.8);
  scanner.intensity_noise = d(0.01, 0.02, 0.05, 0.12);
  // The real sensor's detection at grazing incidence (sensor_statistics) is physics the material
  // rule was not chosen under: held-out physics has it on every other seed.
  if (range == PhysicsRange::kHeldOut)
    scanner.grazing_returns = std::uniform_int_distribution<int>(0, 1)(rng) == 1;
  return m;
}

class SceneBuilder {
 public:
  SceneBuilder(uint32_t seed, PhysicsRange physics, GeneratedScene& scene)
      : rng_(seed * 2654435761u + 17u), scene_(scene) {
    materials_ = drawMaterials(rng_, scene_.world.scanner, PhysicsRange::kTraining);
    // Held-out physics from a generator of its own: the building stays the seed's.
    if (physics == PhysicsRange::kHeldOut) {
      std::mt19937 physics_rng(seed * 2246822519u + 3266489917u);
      materials_ = drawMaterials(physics_rng, scene_.world.scanner, physics);
    }
  }

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  std::mt19937& rng() { return rng_; }

  void segment(const Vec& a, const Vec& b, const std::string& material,
               const std::string& element) {
    Segment s;
    s.from = a;
    s.to = b;
    s.material_name = material;
    s.material = materials_.at(material);
    scene_.world.segments.push_back(s);
    scene_.elements.push_back(element);
  }

  // A closed polygon of segments.
  void outline(const Polygon& corners, const std::string& material, const std::string& element) {
    for (size_t i = 0; i < corners.size(); ++i)
      segment(corners[i], corners[(i + 1) % corners.size()], material, element);
  }

  static Polygon box(const Vec& centre, double width, double depth, double yaw) {
    Polygon corners;
    for (const Vec& c : {Vec(-0.5, -0.5), Vec(0.5, -0.5), Vec(0.5, 0.5), Vec(-0.5, 0.5)})
      corners.push_back(centre + rotate(Vec(c.x() * width, c.y() * depth), yaw));
    return corners;
  }

  // An opening in a straight wall, `from` and `to` metres along it, filled with `material`.
  struct Inset {
    double from, to;
    std::string material, element;
  };
  // The wall from a to b, its insets in order along it, ordinary wall between them.
  void wall(const Vec& a, const Vec& b, std::vector<Inset> insets) {
    std::sort(insets.begin(), insets.end(),
              [](const Inset& x, const Inset& y) { return x.from < y.from; });
    const double length = (b - a).norm();
    const Vec d = (b - a) / length;
    double at = 0.0;
    for (const Inset& inset : insets) {
      if (inset.from > at + 1e-6) segment(a + at * d, a + inset.from * d, "wall", "wall");
      segment(a + inset.from * d, a + inset.to * d, inset.material, inset.element);
      at = inset.to;
    }
    if (at < length - 1e-6) segment(a + at * d, b, "wall", "wall");
  }

  // A room on the outer side of a wall opening from `a` to `b` (`outward` its normal): side and
  // back walls, an object inside, and its floor.
  void roomBehind(const Vec& a, const Vec& b, const Vec& outward, double depth) {
    const Vec d = (b - a).normalized();
    const Vec a0 = a - 0.4 * d, b0 = b + 0.4 * d;
    const Vec a1 = a0 + depth * outward, b1 = b0 + depth * outward;
    segment(a0, a1, "wall", "room behind");
    segment(a1, b1, "wall", "room behind");
    segment(b1, b0, "wall", "room behind");
    const double along = uniform(0.2, 0.8) * (b0 - a0).norm();
    const double size = uniform(0.3, 0.6);
    const Vec centre =
        a0 + along * d + uniform(0.5 + size, std::max(depth - 0.2, 0.6 + size)) * outward;
    outline(box(centre, size, size * uniform(0.6, 1.2), uniform(0.0, M_PI)), "paper",
            "object behind glass");
    scene_.floor.push_back({a0, b0, b1, a1});
  }

  // A free-standing element at a random place: each of the `shape`'s segments (in the element's
  // frame) inside lo..hi, clear of the trajectory by `clearance` and of everything placed since
  // startPlacing() by 0.4 m. False when 400 draws found no such place.
  bool place(const std::vector<std::pair<Vec, Vec>>& shape, double clearance, const Vec& lo,
             const Vec& hi, Vec& centre, double& yaw, double yaw_lo, double yaw_hi) {
    for (int attempt = 0; attempt < 400; ++attempt) {
      centre = {uniform(lo.x(), hi.x()), uniform(lo.y(), hi.y())};
      yaw = uniform(yaw_lo, yaw_hi);
      bool clear = true;
      for (const auto& [p, q] : shape) {
        const Vec a = centre + rotate(p, yaw), b = centre + rotate(q, yaw);
        if (std::min({a.x(), b.x()}) < lo.x() || std::max({a.x(), b.x()}) > hi.x() ||
            std::min({a.y(), b.y()}) < lo.y() || std::max({a.y(), b.y()}) > hi.y() ||
            distanceToPath(a, b) < clearance || distanceToPlaced(a, b) < 0.4) {
          clear = false;
          break;
        }
      }
      if (clear) return true;
    }
    return false;
  }

  void setPath(const std::vector<Vec>& path, bool loop) {
    path_ = path;
    if (loop) path_.push_back(path.front());
    for (const Vec& p : path) {
      Waypoint w;
      w.position = p;
      scene_.world.trajectory.waypoints.push_back(w);
    }
    scene_.world.trajectory.loop = loop;
  }

  double distanceToPath(const Vec& a, const Vec& b) const {
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i + 1 < path_.size(); ++i)
      best = std::min(best, distanceSegmentSegment(a, b, path_[i], path_[i + 1]));
    return best;
  }

  double distanceToPlaced(const Vec& a, const Vec& b) const {
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = placed_from_; i < scene_.world.segments.size(); ++i) {
      const Segment& s = scene_.world.segments[i];
      best = std::min(best, distanceSegmentSegment(a, b, s.from, s.to));
    }
    return best;
  }
  // Free-standing elements keep their distance from what was placed from now on (the outer
  // walls are kept clear through the placement area).
  void startPlacing() { placed_from_ = scene_.world.segments.size(); }

 private:
  std::mt19937 rng_;
  GeneratedScene& scene_;
  std::map<std::string, MaterialPhysics> materials_;
  std::vector<Vec> path_;
  size_t placed_from_ = 0;
};

// Wall elements of the catalogue and their widths (m).
struct WallElement {
  const char* element;
  const char* material;
  double min_width, max_width;
  bool room_behind;
};
constexpr WallElement kFlushMirror{"flush mirror", "mirror", 0.8, 1.6, false};
constexpr WallElement kGlassPartition{"glass partition", "glass", 1.5, 3.0, true};
constexpr WallElement kGlassDoor{"glass door", "glass", 0.9, 1.1, true};
constexpr WallElement kPlasticScreen{"plastic screen", "plastic", 1.0, 1.8, true};
constexpr WallElement kAluminiumPanel{"aluminium panel", "aluminium", 0.6, 1.4, false};
constexpr WallElement kAluminiumDoor{"aluminium door", "aluminium", 0.9, 1.0, false};

// A corridor 16 to 24 m long: wall elements on both sides, a mirror on the far end wall that
// the robot sees only from 5 m and more, clutter along the walls; driven down the middle with
// a weave and back.
void buildCorridor(SceneBuilder& b, GeneratedScene& scene) {
  const double length = b.uniform(16.0, 24.0), width = b.uniform(2.4, 3.4);
  std::vector<WallElement> elements = {kFlushMirror, kGlassPartition, kAluminiumPanel};
  const WallElement extras[] = {kFlushMirror, kGlassDoor, kPlasticScreen, kAluminiumDoor,
                                kGlassPartition};
  for (int i = b.integer(1, 3); i > 0; --i) elements.push_back(extras[b.integer(0, 4)]);
  std::shuffle(elements.begin(), elements.end(), b.rng());

  std::vector<SceneBuilder::Inset> south, north;
  double at[2] = {b.uniform(1.5, 2.5), b.uniform(1.5, 2.5)};
  struct Room {
    double from, to;
    int side;
  };
  std::vector<Room> rooms;
  for (size_t i = 0; i < elements.size(); ++i) {
    const int side = static_cast<int>(i % 2);
    const WallElement& e = elements[i];
    const double w = b.uniform(e.min_width, e.max_width);
    if (at[side] + w > length - 6.0) continue;
    (side == 0 ? south : north).push_back({at[side], at[side] + w, e.material, e.element});
    if (e.room_behind) rooms.push_back({at[side], at[side] + w, side});
    at[side] += w + b.uniform(1.5, 3.0);
  }
  // The south wall runs along +x at y = 0, the north one along +x at y = width.
  b.wall({0, 0}, {length, 0}, south);
  b.wall({0, width}, {length, width}, north);
  b.segment({0, width}, {0, 0}, "wall", "wall");
  const double mirror_width = b.uniform(0.8, 1.4);
  const double mirror_at = b.uniform(0.2, width - 0.2 - mirror_width);
  b.wall({length, 0}, {length, width},
         {{mirror_at, mirror_at + mirror_width, "mirror", "far-wall mirror"}});
  scene.floor.push_back({{0, 0}, {length, 0}, {length, width}, {0, width}});
  for (const Room& r : rooms) {
    const double y = r.side == 0 ? 0.0 : width;
    b.roomBehind({r.from, y}, {r.to, y}, {0.0, r.side == 0 ? -1.0 : 1.0}, b.uniform(1.8, 3.2));
  }

  std::vector<Vec> path;
  const double centre = 0.5 * width;
  for (double x = 1.0; x < length - 5.0; x += b.uniform(2.5, 3.5))
    path.push_back({x, centre + b.uniform(-0.3, 0.3)});
  path.push_back({length - 5.0, centre});
  for (double x = length - 7.5; x > 1.0; x -= b.uniform(2.5, 3.5))
    path.push_back({x, centre + b.uniform(-0.3, 0.3)});
  path.push_back({1.0, centre});
  b.setPath(path, false);

  // Clutter against the walls, clear of the wall elements' openings by being placed only where
  // the wall is plain: boxes up to 0.4 m deep leave the weaving robot 0.5 m.
  b.startPlacing();
  for (int i = b.integer(2, 4); i > 0; --i) {
    const double w = b.uniform(0.3, 0.7), d = b.uniform(0.2, 0.4);
    const bool south_side = b.integer(0, 1) == 0;
    const auto& insets = south_side ? south : north;
    for (int attempt = 0; attempt < 50; ++attempt) {
      const double x = b.uniform(0.5 + w, length - 0.5 - w);
      const bool free = std::none_of(insets.begin(), insets.end(), [&](const auto& inset) {
        return x + w > inset.from - 0.5 && x - w < inset.to + 0.5;
      });
      const Vec c(x, south_side ? 0.02 + 0.5 * d : width - 0.02 - 0.5 * d);
      if (!free || b.distanceToPlaced(c - Vec(w, 0), c + Vec(w, 0)) < 0.4) continue;
      b.outline(SceneBuilder::box(c, w, d, 0.0), b.integer(0, 1) ? "wall" : "paper", "clutter");
      break;
    }
  }
}

// A hall 11 to 16 m by 11 to 15 m: wall elements on the near walls, a mirror on the far wall
// that the loop keeps 4.5 m and more from, a glass display case with an exhibit in the middle,
// a free-standing mirror at an angle with a diffuse back, a plastic screen with a bench behind,
// pillars; driven in a loop around the case.
void buildHall(SceneBuilder& b, GeneratedScene& scene) {
  const double w = b.uniform(11.0, 16.0), h = b.uniform(11.0, 15.0);
  const double left = b.uniform(1.4, 2.0), right = w - b.uniform(1.4, 2.0);
  const double bottom = b.uniform(1.4, 2.0), top = h - b.uniform(4.5, 5.5);
  const auto jitter = [&] { return Vec(b.uniform(-0.3, 0.3), b.uniform(-0.3, 0.3)); };
  b.setPath({Vec(left, bottom) + jitter(), Vec(0.5 * (left + right), bottom) + jitter(),
             Vec(right, bottom) + jitter(), Vec(right, top) + jitter(),
             Vec(0.5 * (left + right), top) + jitter(), Vec(left, top) + jitter()},
            true);

  const auto inset = [&](const WallElement& e, double wall_length) {
    const double width = b.uniform(e.min_width, e.max_width);
    const double from = b.uniform(1.0, wall_length - 1.0 - width);
    return SceneBuilder::Inset{from, from + width, e.material, e.element};
  };
  // South wall: a flush mirror and an aluminium panel, apart.
  SceneBuilder::Inset mirror = inset(kFlushMirror, 0.5 * w);
  SceneBuilder::Inset metal = inset(b.integer(0, 1) ? kAluminiumPanel : kAluminiumDoor, 0.5 * w);
  metal.from += 0.5 * w, metal.to += 0.5 * w;
  b.wall({0, 0}, {w, 0}, {mirror, metal});
  // East wall: a glass partition with a room behind.
  const SceneBuilder::Inset partition = inset(kGlassPartition, h - 4.0);
  b.wall({w, 0}, {w, h}, {partition});
  b.roomBehind({w, partition.from}, {w, partition.to}, {1.0, 0.0}, b.uniform(2.0, 3.5));
  // North (far) wall: the far-wall mirror.
  const SceneBuilder::Inset far = inset({"far-wall mirror", "mirror", 0.8, 1.5, false}, w);
  b.wall({0, h}, {w, h}, {far});
  // West wall: a glass door or a second flush mirror.
  const SceneBuilder::Inset west = inset(b.integer(0, 1) ? kGlassDoor : kFlushMirror, h - 3.0);
  b.wall({0, 0}, {0, h}, {west});
  if (west.material == std::string("glass"))
    b.roomBehind({0, west.from}, {0, west.to}, {-1.0, 0.0}, b.uniform(1.8, 3.0));
  scene.floor.push_back({{0, 0}, {w, 0}, {w, h}, {0, h}});

  b.startPlacing();
  const Vec lo(0.6, 0.6), hi(w - 0.6, h - 0.6);
  Vec centre;
  double yaw;
  // The display case inside the loop, 1.2 m and more from the path.
  const double cw = b.uniform(0.8, 1.4), cd = b.uniform(0.6, 1.0);
  const std::vector<std::pair<Vec, Vec>> case_shape = {
      {Vec(-0.5 * cw, -0.5 * cd), Vec(0.5 * cw, -0.5 * cd)},
      {Vec(0.5 * cw, -0.5 * cd), Vec(0.5 * cw, 0.5 * cd)},
      {Vec(0.5 * cw, 0.5 * cd), Vec(-0.5 * cw, 0.5 * cd)},
      {Vec(-0.5 * cw, 0.5 * cd), Vec(-0.5 * cw, -0.5 * cd)}};
  if (b.place(case_shape, 1.2, Vec(left, bottom), Vec(right, top), centre, yaw, 0.0, 0.8)) {
    b.outline(SceneBuilder::box(centre, cw, cd, yaw), "glass", "display case");
    b.outline(SceneBuilder::box(centre, cw - 0.4, cd - 0.3, yaw), "paper", "exhibit");
  }
  // A free-standing mirror at an angle, its back diffuse.
  const double ml = b.uniform(0.8, 1.4);
  if (b.place({{Vec(-0.5 * ml, 0), Vec(0.5 * ml, 0)}}, 0.9, lo, hi, centre, yaw, 0.3, 1.3)) {
    // The glass faces the middle of the loop, so that the robot passes in front of it.
    const Vec middle(0.5 * (left + right), 0.5 * (bottom + top));
    if (rotate(Vec(0, 1), yaw).dot(middle - centre) < 0) yaw += M_PI;
    const Vec d = rotate(Vec(0.5 * ml, 0), yaw), n = rotate(Vec(0, 0.02), yaw);
    b.segment(centre - d, centre + d, "mirror", "free-standing mirror");
    b.segment(centre + d - n, centre - d - n, "wall", "mirror back");
  }
  // A clear plastic screen with a bench 0.6 to 1 m behind it.
  const double sl = b.uniform(1.2, 2.0), behind = b.uniform(0.6, 1.0);
  if (b.place(
          {{Vec(-0.5 * sl, 0), Vec(0.5 * sl, 0)}, {Vec(-0.4 * sl, behind), Vec(0.4 * sl, behind)}},
          0.9, lo, hi, centre, yaw, -0.5, 0.5)) {
    b.segment(centre + rotate(Vec(-0.5 * sl, 0), yaw), centre + rotate(Vec(0.5 * sl, 0), yaw),
              "plastic", "plastic screen");
    b.outline(SceneBuilder::box(centre + rotate(Vec(0, behind + 0.15), yaw), 0.8 * sl, 0.3, yaw),
              "paper", "bench");
  }
  for (int i = b.integer(2, 4); i > 0; --i) {
    const double s = b.uniform(0.3, 0.5);
    // The square's diagonals stand for it in the clearance test.
    const std::vector<std::pair<Vec, Vec>> diagonals = {
        {Vec(-0.5 * s, -0.5 * s), Vec(0.5 * s, 0.5 * s)},
        {Vec(0.5 * s, -0.5 * s), Vec(-0.5 * s, 0.5 * s)}};
    if (b.place(diagonals, 0.7, lo, hi, centre, yaw, 0.0, 0.0))
      b.outline(SceneBuilder::box(centre, s, s, 0.0), "wall", "pillar");
  }
}

}  // namespace

GeneratedScene generateScene(uint32_t seed, PhysicsRange physics) {
  GeneratedScene scene;
  SceneBuilder builder(seed, physics, scene);
  scene.layout = seed % 2 == 0 ? "corridor" : "hall";
  scene.physics = physics;
  scene.world.name = "scene_" + std::to_string(seed) + "_" + scene.layout +
                     (physics == PhysicsRange::kHeldOut ? "_outer_physics" : "");
  scene.world.source = scene.world.name;
  scene.world.seed = seed;
  scene.world.sensor = {0.1, 0.0, 0.0};
  scene.world.trajectory.speed = builder.uniform(0.35, 0.6);
  if (scene.layout == "corridor") {
    buildCorridor(builder, scene);
  } else {
    buildHall(builder, scene);
  }
  return scene;
}

bool onFloor(const GeneratedScene& scene, const Eigen::Vector2d& point) {
  for (const Polygon& polygon : scene.floor) {
    bool inside = false;
    for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const Vec& a = polygon[i];
      const Vec& b = polygon[j];
      if ((a.y() > point.y()) != (b.y() > point.y()) &&
          point.x() < (b.x() - a.x()) * (point.y() - a.y()) / (b.y() - a.y()) + a.x())
        inside = !inside;
    }
    if (inside) return true;
  }
  return false;
}

std::vector<uint32_t> trainingSeeds() {
  std::vector<uint32_t> seeds;
  for (uint32_t s = 1; s <= 20; ++s) seeds.push_back(s);
  return seeds;
}

std::vector<uint32_t> heldOutSeeds() {
  std::vector<uint32_t> seeds;
  for (uint32_t s = 1001; s <= 1020; ++s) seeds.push_back(s);
  return seeds;
}

}  // namespace emulator
}  // namespace reflection_classifier
