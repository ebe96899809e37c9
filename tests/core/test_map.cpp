#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "raymcl/map.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/random.hpp"
#include "test_support.hpp"

using namespace raymcl;

TEST(Map, RejectsEmptyOrBrokenMesh) {
  EXPECT_THROW(Map(TriangleMesh{}), std::invalid_argument);
  TriangleMesh bad = test::box_room(1, 1, 1);
  bad.triangles.push_back({0, 1, 99});
  EXPECT_THROW(Map(std::move(bad)), std::invalid_argument);
}

TEST(Map, KeepsMeshAndBounds) {
  const Map map(test::box_room(4, 3, 2.5));
  EXPECT_EQ(map.triangle_count(), 12u);
  EXPECT_NEAR((map.bounds().max() - Eigen::Vector3f(4, 3, 2.5)).norm(), 0.f, 1e-6f);
  EXPECT_NE(map.scene(), nullptr);
  EXPECT_NE(map.device(), nullptr);
  EXPECT_TRUE(map.last_embree_error().empty());
}

TEST(Map, CastRayDistancesAndInwardNormals) {
  const Map map(test::box_room(4, 3, 2.5));
  const Eigen::Vector3f o(1.f, 1.f, 1.f);
  struct Case {
    Eigen::Vector3f dir;
    float distance;
    Eigen::Vector3f normal;
  };
  const Case cases[] = {{{1, 0, 0}, 3.f, {-1, 0, 0}},  {{-1, 0, 0}, 1.f, {1, 0, 0}},
                        {{0, 1, 0}, 2.f, {0, -1, 0}},  {{0, -1, 0}, 1.f, {0, 1, 0}},
                        {{0, 0, 1}, 1.5f, {0, 0, -1}}, {{0, 0, -1}, 1.f, {0, 0, 1}}};
  for (const auto& c : cases) {
    Eigen::Vector3f n;
    EXPECT_NEAR(map.cast_ray(o, c.dir, 100.f, &n), c.distance, 1e-5f) << c.dir.transpose();
    EXPECT_NEAR((n - c.normal).norm(), 0.f, 1e-6f) << c.dir.transpose();
  }
  // Distance is in units of the direction vector.
  EXPECT_NEAR(map.cast_ray(o, {2, 0, 0}, 100.f), 1.5f, 1e-5f);
  // A diagonal ray.
  const Eigen::Vector3f d = Eigen::Vector3f(1, 1, 0).normalized();
  EXPECT_NEAR(map.cast_ray(o, d, 100.f), 2.f * std::sqrt(2.f), 1e-5f);
}

TEST(Map, MissesAreInfinite) {
  const Map map(test::box_room(4, 3, 2.5));
  Eigen::Vector3f n(1, 2, 3);
  // Out of reach, and pointing away from the room from outside.
  EXPECT_TRUE(std::isinf(map.cast_ray({1, 1, 1}, {1, 0, 0}, 2.5f, &n)));
  EXPECT_TRUE(n.isZero());
  EXPECT_TRUE(std::isinf(map.cast_ray({10, 1, 1}, {1, 0, 0}, 100.f)));
  EXPECT_FALSE(map.occluded({1, 1, 1}, {1, 0, 0}, 2.5f));
  EXPECT_TRUE(map.occluded({1, 1, 1}, {1, 0, 0}, 3.5f));
}

TEST(Map, AxisAlignedRaysHitWallsEvenOnTriangleEdges) {
  // docs/references.md "Embree": in non-robust mode rays with exactly zero direction components can
  // slip through. A cube room: every wall's diagonal edge lies where x, y or z coordinates are
  // equal.
  const Map map(test::box_room(3, 3, 3));
  int checked = 0;
  for (float a = 0.25f; a < 3.f; a += 0.25f) {
    for (float b = 0.25f; b < 3.f; b += 0.25f) {
      // Origins on the walls' diagonals (a == b) and elsewhere; rays along all six axes.
      const Eigen::Vector3f o(a, b, a);
      const Eigen::Vector3f dirs[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                       {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
      const float want[6] = {3 - a, a, 3 - b, b, 3 - a, a};
      for (int k = 0; k < 6; ++k) {
        ASSERT_NEAR(map.cast_ray(o, dirs[k], 10.f), want[k], 1e-5f)
            << o.transpose() << " dir " << k;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 11 * 11 * 6);
}

TEST(Map, ThreadSafeTracing) {
  const Map map(test::box_room(4, 3, 2.5));
  constexpr std::size_t n = 20000;
  std::vector<Eigen::Vector3f> dirs(n);
  RandomStream rng(7);
  for (auto& d : dirs) d = Eigen::Vector3f(rng.normal(), rng.normal(), rng.normal()).normalized();
  std::vector<float> serial(n), parallel(n);
  const Eigen::Vector3f o(2.f, 1.5f, 1.2f);
  for (std::size_t i = 0; i < n; ++i) serial[i] = map.cast_ray(o, dirs[i], 100.f);
  parallel_for(n, 256, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) parallel[i] = map.cast_ray(o, dirs[i], 100.f);
  });
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(serial[i], parallel[i]);
    ASSERT_TRUE(std::isfinite(serial[i]));  // A closed room: every ray hits.
  }
}

TEST(Map, RecordsEmbreeErrors) {
  const Map map(test::box_room(1, 1, 1));
  EXPECT_TRUE(map.last_embree_error().empty());
  // Provoke an error on the map's device through the raw API: the callback records it.
  RTCGeometry bad = rtcNewGeometry(map.device(), static_cast<RTCGeometryType>(12345));
  EXPECT_EQ(bad, nullptr);
  const std::string error = map.last_embree_error();
  EXPECT_NE(error.find("Embree"), std::string::npos) << error;
  EXPECT_NE(error.find("invalid"), std::string::npos) << error;
  // Tracing still works.
  EXPECT_NEAR(map.cast_ray({0.5f, 0.5f, 0.5f}, {0, 0, 1}, 10.f), 0.5f, 1e-6f);
}
