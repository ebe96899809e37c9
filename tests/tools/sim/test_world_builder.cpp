// The world that is not the map: people and furniture stand on the floor in the map's free space
// (no surface of the map inside them), at least the clearance from the walk (and within the
// maximum distance of it), apart from each other; furniture boxes of the list are found in the
// mesh, the ones chosen are taken out and the displaced ones put back elsewhere within the
// stated distance; the same seed builds the same world.
#include <gtest/gtest.h>

#include <cmath>

#include "furniture_boxes.hpp"
#include "path_generator.hpp"
#include "path_proximity.hpp"
#include "sim_test_maps.hpp"
#include "walk_space.hpp"
#include "world_builder.hpp"

using namespace raymcl;
using namespace raymcl::sim;

namespace {

std::vector<std::vector<Eigen::Vector2d>> office_walk(std::uint64_t seed) {
  PathOptions path;
  path.seed = seed;
  path.length_m = 40.0;
  const WalkSpace space(test::office_map(), path, PlatformOptions{});
  const GeneratedPath walk = generate_path(space, path, PlatformOptions{}, FrameTiming{});
  std::vector<Eigen::Vector2d> points;
  for (const Pose3d& T : walk.T_map_cam) points.push_back(T.translation().head<2>());
  return {points};
}

double brute_distance(const std::vector<std::vector<Eigen::Vector2d>>& walk,
                      const Eigen::Vector2d& p) {
  double d = INFINITY;
  for (const auto& piece : walk)
    for (std::size_t i = 0; i + 1 < piece.size(); ++i)
      d = std::min(d, point_segment_distance(p, piece[i], piece[i + 1]));
  return d;
}

/// Nothing of `map` inside the object: vertical rays from just under its top down to its floor
/// over a grid of its footprint, and horizontal rays along its edges at three heights.
bool clear_of_map(const Map& map, const WorldObject& o) {
  const Eigen::Rotation2Dd R(o.yaw);
  const float top = static_cast<float>(o.floor_z + o.size.z());
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) {
      const Eigen::Vector2d p = o.centre + R * Eigen::Vector2d((i / 10.0 - 0.5) * o.size.x(),
                                                               (j / 10.0 - 0.5) * o.size.y());
      const float down = map.cast_ray({float(p.x()), float(p.y()), top}, {0, 0, -1}, 10.f);
      if (down < static_cast<float>(o.size.z()) - 0.01f) return false;
    }
  const auto corners = o.footprint();
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector2d a = corners[c], b = corners[(c + 1) % 4];
    for (const double h : {0.15, 0.5 * o.size.z(), o.size.z() - 0.05}) {
      const Eigen::Vector3f origin(float(a.x()), float(a.y()), float(o.floor_z + h));
      const Eigen::Vector3f direction(float(b.x() - a.x()), float(b.y() - a.y()), 0.f);
      if (map.occluded(origin, direction, 1.f)) return false;
    }
  }
  return true;
}

}  // namespace

TEST(WorldBuilder, ObstaclesStandInFreeSpaceOffTheWalkAndApart) {
  const auto walk = office_walk(2);
  WorldOptions options;
  options.clutter = 25;
  options.furniture = 12;
  options.min_path_distance_m = 0.6;
  options.max_path_distance_m = 4.0;
  options.seed = 2;
  const World world = build_world(test::office_map(), walk, options);
  ASSERT_EQ(world.added.size(), 37u) << "all placed";
  int people = 0;
  std::size_t triangles = test::office_map().triangle_count();
  for (std::size_t i = 0; i < world.added.size(); ++i) {
    const WorldObject& o = world.added[i];
    people += o.kind == ObjectKind::kPerson;
    triangles += o.kind == ObjectKind::kPerson ? 28 : (o.kind == ObjectKind::kTable ? 60 : 12);
    EXPECT_NEAR(o.floor_z, 0.0, 1e-6) << "stands on the office floor";
    EXPECT_TRUE(clear_of_map(test::office_map(), o))
        << o.name << " " << i << " at " << o.centre.transpose();
    for (const Eigen::Vector2d& corner : o.footprint())
      EXPECT_GE(brute_distance(walk, corner), 0.6) << i;
    EXPECT_GE(brute_distance(walk, o.centre), 0.6 + 0.5 * o.size.head<2>().minCoeff() - 1e-9) << i;
    EXPECT_LE(brute_distance(walk, o.centre), 4.0) << i;
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GT((o.centre - world.added[j].centre).norm(),
                o.footprint_radius() + world.added[j].footprint_radius())
          << i << " " << j;
    const SizeRange& range = o.kind == ObjectKind::kPerson    ? options.person
                             : o.kind == ObjectKind::kTable   ? options.table
                             : o.kind == ObjectKind::kCabinet ? options.cabinet
                                                              : options.shelf;
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(o.size[a], range.min[a]);
      EXPECT_LE(o.size[a], range.max[a]);
    }
  }
  EXPECT_EQ(people, 25);
  EXPECT_EQ(world.mesh.triangles.size(), triangles);
  EXPECT_EQ(world.mesh.colors.size(), world.mesh.vertices.size()) << "coloured like the map";
  // The same seed, the same world; another seed, another.
  const World again = build_world(test::office_map(), walk, options);
  ASSERT_EQ(again.added.size(), world.added.size());
  EXPECT_EQ(again.added[7].centre, world.added[7].centre);
  options.seed = 3;
  EXPECT_NE(build_world(test::office_map(), walk, options).added[7].centre, world.added[7].centre);
}

TEST(WorldBuilder, FurnitureOfTheBoxListIsFoundMovedAndRemoved) {
  const std::string list = test::bundled("office/office_boxes.yaml");
  const auto boxes = find_furniture_boxes(test::office_map(), list, 2.2);
  ASSERT_EQ(boxes.size(), 75u);
  int movable = 0;
  for (const FurnitureBox& b : boxes) {
    EXPECT_EQ(b.triangles.size(), 12u) << b.name;
    if (b.name == "lintel") {
      EXPECT_FALSE(b.movable) << "door lintels hang from the wall";
    }
    if (b.name == "desk") {
      EXPECT_TRUE(b.movable);
    }
    movable += b.movable;
  }
  EXPECT_GT(movable, 40);

  const auto walk = office_walk(4);
  WorldOptions options;
  options.move_furniture_path = list;
  options.move_count = 4;
  options.remove_count = 3;
  options.seed = 4;
  const World world = build_world(test::office_map(), walk, options);
  EXPECT_EQ(world.removed.size(), 3u);
  EXPECT_EQ(world.added.size() + world.kept.size(), 4u);
  EXPECT_GE(world.added.size(), 3u);
  // 7 boxes out (84 triangles), the displaced and kept ones back in (12 each).
  EXPECT_EQ(world.mesh.triangles.size(), test::office_map().triangle_count() - 84 + 12 * 4);
  for (const WorldObject& o : world.added) {
    ASSERT_EQ(o.kind, ObjectKind::kMovedBox);
    // It came from a box of that name and size, 0.3 to 1.5 m away.
    double nearest = INFINITY;
    for (const FurnitureBox& b : boxes)
      if (b.name == o.name && (b.box.sizes().cast<double>() - o.size).norm() < 1e-6)
        nearest = std::min(nearest, (b.box.center().head<2>().cast<double>() - o.centre).norm());
    EXPECT_GE(nearest, 0.3 - 1e-6) << o.name;
    EXPECT_LE(nearest, 1.5 + 1e-6) << o.name;
    EXPECT_LE(std::abs(o.yaw), 15 * M_PI / 180 + 1e-12);
    for (const Eigen::Vector2d& corner : o.footprint())
      EXPECT_GE(brute_distance(walk, corner), 0.6);
  }
}

TEST(WorldBuilder, ABoxListOfAnotherMapIsAnError) {
  try {
    find_furniture_boxes(test::office_map(), test::bundled("room/room_boxes.yaml"), 2.2);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("room_boxes.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not in the map mesh"), std::string::npos) << e.what();
  }
}
