// PathProximity: bucketed distances equal brute-force point-to-segment distances within reach;
// separate pieces are not joined.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "path_proximity.hpp"
#include "raymcl/random.hpp"

using namespace raymcl;
using namespace raymcl::sim;

TEST(PathProximity, EqualsBruteForceWithinReach) {
  std::vector<std::vector<Eigen::Vector2d>> pieces(2);
  for (int i = 0; i <= 40; ++i) pieces[0].emplace_back(0.25 * i, std::sin(0.3 * i));
  for (int i = 0; i <= 10; ++i) pieces[1].emplace_back(20.0 + 0.1 * i, 5.0 - 0.4 * i);
  const double reach = 1.5;
  const PathProximity proximity(pieces, reach);
  RandomStream rng(3, 0, 0, StreamPurpose::kSimulator);
  int near = 0;
  for (int n = 0; n < 2000; ++n) {
    const Eigen::Vector2d p(rng.uniform(-2.0, 23.0), rng.uniform(-3.0, 6.0));
    double brute = std::numeric_limits<double>::infinity();
    for (const auto& piece : pieces)
      for (std::size_t i = 0; i + 1 < piece.size(); ++i)
        brute = std::min(brute, point_segment_distance(p, piece[i], piece[i + 1]));
    const double d = proximity.distance(p);
    if (brute <= reach) {
      EXPECT_NEAR(d, brute, 1e-12) << p.transpose();
      ++near;
    } else {
      EXPECT_TRUE(std::isinf(d)) << p.transpose();
    }
  }
  EXPECT_GT(near, 200);
  // The gap between the pieces (from (10, sin 12) to (20, 5)) is not a segment.
  EXPECT_TRUE(std::isinf(proximity.distance({15.0, 3.0})));
}

TEST(PathProximity, PointSegmentDistance) {
  EXPECT_DOUBLE_EQ(point_segment_distance({0, 1}, {-1, 0}, {1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(point_segment_distance({3, 4}, {0, 0}, {0, 0}), 5.0);
  EXPECT_DOUBLE_EQ(point_segment_distance({2, 1}, {-1, 0}, {1, 0}), std::sqrt(2.0));
}
