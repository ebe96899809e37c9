// SegmentClearance and the walk space of a platform: a move is clear only with its margin from
// every surface at every height tested — a beam at 1.2–1.5 m blocks a hand-held camera but not a
// robot whose camera is 0.4 m up.
#include <gtest/gtest.h>

#include "raymcl/mesh_builder.hpp"
#include "walk_space.hpp"

using namespace raymcl;
using namespace raymcl::sim;

namespace {

/// A 10 × 6 × 2.5 m room with a beam across it at x = 5, 1.2 to 1.5 m above the floor.
const Map& beam_room() {
  static const auto map = [] {
    TriangleMesh mesh = make_box_room({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(10, 6, 2.5)});
    add_box(mesh, {Eigen::Vector3f(4.9f, 0.f, 1.2f), Eigen::Vector3f(5.1f, 6.f, 1.5f)});
    return std::make_unique<Map>(mesh);
  }();
  return *map;
}

PlatformOptions robot(double camera_height) {
  PlatformOptions p;
  p.kind = PlatformKind::kRobot;
  p.T_body_cam = mount_from_xyz_rpy_deg({0, 0, camera_height, -90, 0, -90});
  return p;
}

}  // namespace

TEST(SegmentClearance, KeepsTheMarginFromWalls) {
  PathOptions path;
  path.margin_m = 0.4;
  const WalkSpace space(beam_room(), path, PlatformOptions{});
  EXPECT_TRUE(space.clearance().clear({1.0, 3.0}, {4.0, 3.0}));
  EXPECT_TRUE(space.clearance().clear({1.0, 0.5}, {4.0, 0.5}));
  EXPECT_FALSE(space.clearance().clear({1.0, 0.3}, {4.0, 0.3})) << "0.3 m from the wall";
  EXPECT_FALSE(space.clearance().clear({1.0, 3.0}, {9.0, 3.0})) << "through the beam";
  // 32 rays never quite perpendicular to the wall: 1 / cos(5.6°) = 1.005.
  EXPECT_NEAR(space.clearance().horizontal_clearance({1.0, 3.0, 1.4}, 32, 5.0), 1.0, 0.01);
}

TEST(SegmentClearance, TestsThePlatformsOwnHeights) {
  PathOptions path;
  // A robot with its camera 0.4 m up: clear from 0.2 to 0.5 m, under the beam.
  const WalkSpace low(beam_room(), path, robot(0.4));
  const ClearanceOptions options = walk_clearance_options(path, robot(0.4));
  ASSERT_EQ(options.heights_m.size(), 3u);
  EXPECT_DOUBLE_EQ(options.heights_m[0], 0.2);
  EXPECT_DOUBLE_EQ(options.heights_m[1], 0.4);  // the camera's own height
  EXPECT_NEAR(options.heights_m[2], 0.5, 1e-12);
  EXPECT_TRUE(low.clearance().clear({1.0, 3.0}, {9.0, 3.0}));
  EXPECT_EQ(low.reachable_cells().size(), low.free_space().cells().size());
  // A robot with its camera at 1.3 m, and the hand-held camera, are stopped by it: two rooms.
  for (const PlatformOptions& platform : {robot(1.3), PlatformOptions{}}) {
    const WalkSpace space(beam_room(), path, platform);
    EXPECT_FALSE(space.clearance().clear({1.0, 3.0}, {9.0, 3.0}));
    EXPECT_LT(space.reachable_cells().size(), 0.6 * space.free_space().cells().size());
  }
}

TEST(SegmentClearance, RobotMarginGrowsWithTheMountsReach) {
  PathOptions path;
  path.margin_m = 0.3;
  PlatformOptions p = robot(0.6);
  p.T_body_cam.translation().x() = 0.25;  // camera 25 cm ahead of the body origin
  EXPECT_DOUBLE_EQ(walk_free_space_options(path, p).wall_margin, 0.55);
  EXPECT_DOUBLE_EQ(walk_clearance_options(path, p).margin_m, 0.55);
  EXPECT_DOUBLE_EQ(walk_free_space_options(path, PlatformOptions{}).wall_margin, 0.3);
}

TEST(SegmentClearance, NoRoomIsAnErrorNamingTheFlags) {
  PathOptions path;
  path.wobble.height_min_m = 5.0;
  path.wobble.height_max_m = 6.0;
  try {
    const WalkSpace space(beam_room(), path, PlatformOptions{});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--camera-height"), std::string::npos) << e.what();
  }
}
