// The map tool's surface distance (tools/map/surface_distance.hpp), against distances known in
// closed form: what the fusion and simplification tests measure meshes with.
#include <gtest/gtest.h>

#include <cmath>

#include "raymcl/random.hpp"
#include "surface_distance.hpp"
#include "test_support.hpp"

namespace {

using namespace raymcl;
using namespace raymcl::map_tool;

TEST(SurfaceDistance, ClosestPointOnATriangleInEveryRegion) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  auto closest = [&](double x, double y, double z) {
    return closest_point_on_triangle(Eigen::Vector3d(x, y, z), a, b, c);
  };
  EXPECT_TRUE(closest(0.2, 0.3, 5).isApprox(Eigen::Vector3d(0.2, 0.3, 0)));  // face
  EXPECT_TRUE(closest(-1, -1, 0).isApprox(a));                               // vertex regions
  EXPECT_TRUE(closest(2, -0.5, 1).isApprox(b));
  EXPECT_TRUE(closest(-0.5, 3, 0).isApprox(c));
  EXPECT_TRUE(closest(0.5, -2, 0).isApprox(Eigen::Vector3d(0.5, 0, 0)));    // edge ab
  EXPECT_TRUE(closest(-2, 0.25, 0).isApprox(Eigen::Vector3d(0, 0.25, 0)));  // edge ac
  EXPECT_TRUE(closest(1, 1, 0).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));     // edge bc
}

TEST(SurfaceDistance, DistancesToABoxRoomMatchTheClosedForm) {
  // Inside a 4 × 3 × 2.5 m box the nearest surface is the nearest wall, floor or ceiling.
  const TriangleMesh room = test::box_room(4.0, 3.0, 2.5);
  const SurfaceDistance distance(room, 1.0);
  RandomStream rng(7);
  for (int n = 0; n < 2000; ++n) {
    const Eigen::Vector3d p(rng.uniform(0.1, 3.9), rng.uniform(0.1, 2.9), rng.uniform(0.1, 2.4));
    const double expected =
        std::min({p.x(), 4.0 - p.x(), p.y(), 3.0 - p.y(), p.z(), 2.5 - p.z(), 1.0});
    ASSERT_NEAR(distance.distance(p), expected, 1e-9) << p.transpose();
  }
  // Outside, beyond the cap: the cap.
  EXPECT_DOUBLE_EQ(distance.distance(Eigen::Vector3d(10, 10, 10)), 1.0);
  EXPECT_NEAR(distance.distance(Eigen::Vector3d(-0.5, 1.5, 1.0)), 0.5, 1e-9);
}

TEST(SurfaceDistance, SamplesLieOnTheSurfaceSpreadByArea) {
  const TriangleMesh room = test::box_room(4.0, 3.0, 2.5);
  const auto points = sample_surface(room, 40000, 3);
  ASSERT_EQ(points.size(), 40000u);
  const SurfaceDistance distance(room, 1.0);
  const DistanceStats on = distance_stats(distance.distances(points));
  EXPECT_LT(on.max, 1e-6);
  // The floor holds 12 of the 59 m² of surface.
  int floor = 0;
  for (const auto& p : points) floor += p.z() < 1e-9;
  EXPECT_NEAR(floor / 40000.0, 12.0 / 59.0, 0.01);
  // Same seed, same points.
  EXPECT_EQ(sample_surface(room, 10, 3)[9], points[9]);
}

TEST(SurfaceDistance, StatsAreQuantilesOfTheSortedValues) {
  std::vector<double> d;
  for (int i = 1; i <= 100; ++i) d.push_back(i);
  const DistanceStats s = distance_stats(d);
  EXPECT_EQ(s.count, 100u);
  EXPECT_DOUBLE_EQ(s.mean, 50.5);
  EXPECT_DOUBLE_EQ(s.median, 51);
  EXPECT_DOUBLE_EQ(s.p95, 96);
  EXPECT_DOUBLE_EQ(s.p99, 100);
  EXPECT_DOUBLE_EQ(s.max, 100);
}

}  // namespace
