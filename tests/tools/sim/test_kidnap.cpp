// choose_kidnap_target: a free cell at least the distance away, uniformly over those, with a
// uniform heading; an error when nothing is that far.
#include <gtest/gtest.h>

#include <cmath>

#include "kidnap.hpp"
#include "sim_test_maps.hpp"
#include "walk_space.hpp"

using namespace raymcl;
using namespace raymcl::sim;

TEST(Kidnap, LandsFarAwayFacingAnyWay) {
  const WalkSpace space(test::office_map(), PathOptions{}, PlatformOptions{});
  const FreeSpacePlanner& planner = space.planner();
  const Eigen::Vector2d from = planner.centre(space.reachable_cells().front());
  RandomStream rng(11, 0, 0, StreamPurpose::kSimulator);
  int quadrant[4] = {0, 0, 0, 0};
  double mean_distance = 0.0;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const KidnapTarget t = choose_kidnap_target(planner, space.reachable_cells(), from, 15.0, rng);
    const double d = (planner.centre(t.cell) - from).norm();
    EXPECT_GE(d, 15.0);
    mean_distance += d / n;
    EXPECT_GE(t.heading, -M_PI);
    EXPECT_LT(t.heading, M_PI);
    quadrant[static_cast<int>(std::floor((t.heading + M_PI) / (M_PI / 2))) % 4]++;
  }
  for (const int q : quadrant) EXPECT_NEAR(q, n / 4, 4 * std::sqrt(n * 0.25 * 0.75));
  EXPECT_GT(mean_distance, 20.0) << "spread over the far cells, not piled at the threshold";
  EXPECT_THROW(choose_kidnap_target(planner, space.reachable_cells(), from, 100.0, rng),
               std::runtime_error);
}
