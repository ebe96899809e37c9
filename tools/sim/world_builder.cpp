#include "world_builder.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "furniture_boxes.hpp"
#include "path_proximity.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/random.hpp"
#include "sim_streams.hpp"

namespace raymcl::sim {

namespace {

using Rgb = Eigen::Matrix<std::uint8_t, 3, 1>;

// The placement grid: 20 cm cells whose centres keep 15 cm from every surface at heights from
// 10 cm up to the tallest object, so any point of a free cell is at least 1 cm clear of them
// (finer cells cost seconds on a large floor).
constexpr double kPlacementCell = 0.2;
constexpr double kPlacementMargin = 0.15;
constexpr double kPlacementBottom = 0.1;
// Footprints are checked at points this far apart (boundary and inside): every one in a free
// cell on the same floor, the boundary ones clear of the walk by the clearance plus half a step.
constexpr double kSampleStep = 0.05;
constexpr double kFloorTolerance = 0.03;
// Least gap between the footprint circles of two placed objects (m).
constexpr double kObjectGap = 0.05;
// Boxes of the list taller than this are structure (pillars), not furniture.
constexpr double kMaxFurnitureHeight = 2.2;
// Stream frame of the choice of boxes; objects use frames 1, 2, ...
constexpr std::uint64_t kSelectionFrame = 0;

const Rgb kClothes[] = {{40, 50, 90},  {30, 30, 30},    {120, 120, 125}, {150, 40, 40},
                        {60, 100, 60}, {190, 170, 140}, {220, 220, 220}, {100, 70, 50}};
const Rgb kFinishes[] = {
    {150, 110, 70}, {190, 160, 110}, {130, 130, 135}, {215, 215, 210}, {50, 50, 55}};

double uniform_in(RandomStream& rng, double lo, double hi) { return rng.uniform(lo, hi); }

Eigen::Vector3d random_size(RandomStream& rng, const SizeRange& range) {
  Eigen::Vector3d size;
  for (int a = 0; a < 3; ++a) size[a] = uniform_in(rng, range.min[a], range.max[a]);
  return size;
}

template <std::size_t N>
Rgb random_colour(RandomStream& rng, const Rgb (&palette)[N]) {
  return palette[std::min(N - 1, static_cast<std::size_t>(rng.uniform() * N))];
}

/// Where objects may stand: the placement grid over the (furniture-less) base mesh, away from
/// the walk and from each other.
class Placer {
 public:
  Placer(const Map& base, const PathProximity& proximity, const WorldOptions& options, double top)
      : free_space_(base, grid_options(top)), proximity_(proximity), options_(options) {
    for (std::size_t i = 0; i < free_space_.cells().size(); ++i) {
      const FreeCell& c = free_space_.cells()[i];
      const double d = proximity_.distance({c.x, c.y});
      if (d >= options_.min_path_distance_m &&
          (options_.max_path_distance_m <= 0.0 || d <= options_.max_path_distance_m))
        candidates_.push_back(static_cast<int>(i));
    }
  }

  bool empty() const { return candidates_.empty(); }

  /// A random candidate position: a cell, jittered within it, with its floor.
  void draw_position(RandomStream& rng, WorldObject& object) const {
    const std::size_t n = candidates_.size();
    const FreeCell& c = free_space_.cells()[static_cast<std::size_t>(
        candidates_[std::min(n - 1, static_cast<std::size_t>(rng.uniform() * n))])];
    object.centre = Eigen::Vector2d(c.x + uniform_in(rng, -0.5, 0.5) * kPlacementCell,
                                    c.y + uniform_in(rng, -0.5, 0.5) * kPlacementCell);
    object.floor_z = c.floor_z;
  }

  bool fits(const WorldObject& object) const {
    for (const WorldObject& other : placed_)
      if ((other.centre - object.centre).norm() <
          other.footprint_radius() + object.footprint_radius() + kObjectGap)
        return false;
    if (options_.max_path_distance_m > 0.0 &&
        !(proximity_.distance(object.centre) <= options_.max_path_distance_m))
      return false;
    const Eigen::Rotation2Dd R(object.yaw);
    const int nx = std::max(2, static_cast<int>(std::ceil(object.size.x() / kSampleStep)) + 1);
    const int ny = std::max(2, static_cast<int>(std::ceil(object.size.y() / kSampleStep)) + 1);
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const Eigen::Vector2d local((i / (nx - 1.0) - 0.5) * object.size.x(),
                                    (j / (ny - 1.0) - 0.5) * object.size.y());
        const Eigen::Vector2d p = object.centre + R * local;
        const double floor = free_space_.floor_at(p.x(), p.y());
        if (std::isnan(floor) || std::abs(floor - object.floor_z) > kFloorTolerance) return false;
        const bool boundary = i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
        if (boundary && proximity_.distance(p) < options_.min_path_distance_m + 0.5 * kSampleStep)
          return false;
      }
    }
    return true;
  }

  void accept(const WorldObject& object) { placed_.push_back(object); }

 private:
  static FreeSpaceOptions grid_options(double top) {
    FreeSpaceOptions o;
    o.cell_size = kPlacementCell;
    o.wall_margin = kPlacementMargin;
    o.min_height = kPlacementBottom;
    o.max_height = top;
    return o;
  }

  FreeSpace free_space_;
  const PathProximity& proximity_;
  const WorldOptions& options_;
  std::vector<int> candidates_;
  std::vector<WorldObject> placed_;
};

/// Tries `attempts` random variants of an object (from `make`) until one fits.
template <class Make>
bool place(Placer& placer, RandomStream& rng, int attempts, Make make, WorldObject& object) {
  if (placer.empty()) return false;
  for (int a = 0; a < attempts; ++a) {
    make(rng, object);
    if (placer.fits(object)) {
      placer.accept(object);
      return true;
    }
  }
  return false;
}

}  // namespace

bool changes_world(const WorldOptions& options) {
  return options.clutter > 0 || options.furniture > 0 || !options.move_furniture_path.empty();
}

World build_world(const Map& map, const std::vector<std::vector<Eigen::Vector2d>>& path_pieces,
                  const WorldOptions& options) {
  World world;
  world.clutter_requested = options.clutter;
  world.furniture_requested = options.furniture;
  if (!changes_world(options)) {
    world.mesh = map.mesh();
    return world;
  }

  // The furniture to move and remove comes out of the mesh first.
  std::vector<FurnitureBox> to_move;
  std::vector<char> drop(map.mesh().triangles.size(), 0);
  if (!options.move_furniture_path.empty()) {
    std::vector<FurnitureBox> boxes =
        find_furniture_boxes(map, options.move_furniture_path, kMaxFurnitureHeight);
    std::vector<std::size_t> movable;
    for (std::size_t i = 0; i < boxes.size(); ++i)
      if (boxes[i].movable) movable.push_back(i);
    RandomStream rng(options.seed, kSelectionFrame, kWorldStream, StreamPurpose::kSimulator);
    for (std::size_t i = movable.size(); i > 1; --i)  // Fisher–Yates
      std::swap(movable[i - 1],
                movable[std::min(i - 1, static_cast<std::size_t>(rng.uniform() * i))]);
    const std::size_t moves = std::min<std::size_t>(movable.size(), options.move_count);
    const std::size_t removals =
        std::min<std::size_t>(movable.size() - moves, options.remove_count);
    for (std::size_t n = 0; n < moves + removals; ++n) {
      FurnitureBox& b = boxes[movable[n]];
      for (const std::size_t t : b.triangles) drop[t] = 1;
      if (n < moves)
        to_move.push_back(b);
      else
        world.removed.push_back(b.name);
    }
  }
  const bool removed_any = std::any_of(drop.begin(), drop.end(), [](char d) { return d != 0; });
  world.mesh = removed_any ? without_triangles(map.mesh(), drop) : map.mesh();
  std::unique_ptr<Map> base_map;
  if (removed_any) base_map = std::make_unique<Map>(world.mesh);
  const Map& base = removed_any ? *base_map : map;

  double top = std::max({options.person.max.z(), options.table.max.z(), options.cabinet.max.z(),
                         options.shelf.max.z()});
  for (const FurnitureBox& b : to_move) top = std::max(top, static_cast<double>(b.box.sizes().z()));
  const double reach =
      std::max(options.min_path_distance_m, options.max_path_distance_m) + kSampleStep + 0.1;
  const PathProximity proximity(path_pieces, reach);
  Placer placer(base, proximity, options, top + 0.05);

  std::uint64_t frame = kSelectionFrame + 1;
  for (const FurnitureBox& b : to_move) {
    RandomStream rng(options.seed, frame++, kWorldStream, StreamPurpose::kSimulator);
    WorldObject object;
    object.kind = ObjectKind::kMovedBox;
    object.name = b.name;
    object.size = b.box.sizes().cast<double>();
    object.colour = b.colour;
    const Eigen::Vector2d origin = b.box.center().head<2>().cast<double>();
    const double floor_z = b.box.min().z();
    const bool moved = place(
        placer, rng, options.attempts,
        [&](RandomStream& r, WorldObject& o) {
          const double distance = uniform_in(r, options.move_min_m, options.move_max_m);
          const double direction = uniform_in(r, -M_PI, M_PI);
          o.centre = origin + distance * Eigen::Vector2d(std::cos(direction), std::sin(direction));
          o.yaw = uniform_in(r, -options.move_turn_max_rad, options.move_turn_max_rad);
          o.floor_z = floor_z;
        },
        object);
    if (moved) {
      world.added.push_back(object);
    } else {
      // Back where it was (it fitted there in the map).
      object.centre = origin;
      object.yaw = 0.0;
      object.floor_z = floor_z;
      append_object(world.mesh, object);
      world.kept.push_back(b.name);
    }
  }
  for (int i = 0; i < options.furniture; ++i) {
    RandomStream rng(options.seed, frame++, kWorldStream, StreamPurpose::kSimulator);
    WorldObject object;
    const bool placed = place(
        placer, rng, options.attempts,
        [&](RandomStream& r, WorldObject& o) {
          const double kind = r.uniform();
          o.kind = kind < 1.0 / 3.0
                       ? ObjectKind::kTable
                       : (kind < 2.0 / 3.0 ? ObjectKind::kCabinet : ObjectKind::kShelf);
          o.name = object_kind_name(o.kind);
          o.size = random_size(
              r, o.kind == ObjectKind::kTable
                     ? options.table
                     : (o.kind == ObjectKind::kCabinet ? options.cabinet : options.shelf));
          // Furniture lines up with the building, more or less.
          o.yaw = std::floor(r.uniform() * 4.0) * M_PI / 2.0 +
                  uniform_in(r, -1.0, 1.0) * 10.0 * M_PI / 180.0;
          o.colour = random_colour(r, kFinishes);
          placer.draw_position(r, o);
        },
        object);
    if (placed) world.added.push_back(object);
  }
  for (int i = 0; i < options.clutter; ++i) {
    RandomStream rng(options.seed, frame++, kWorldStream, StreamPurpose::kSimulator);
    WorldObject object;
    const bool placed = place(
        placer, rng, options.attempts,
        [&](RandomStream& r, WorldObject& o) {
          o.kind = ObjectKind::kPerson;
          o.name = object_kind_name(o.kind);
          o.size = random_size(r, options.person);
          o.yaw = uniform_in(r, -M_PI, M_PI);
          o.colour = random_colour(r, kClothes);
          placer.draw_position(r, o);
        },
        object);
    if (placed) world.added.push_back(object);
  }
  for (const WorldObject& object : world.added) append_object(world.mesh, object);
  return world;
}

}  // namespace raymcl::sim
