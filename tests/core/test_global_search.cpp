// The annealed global search (global_search.hpp): spread over calls with a weighing limit it is
// the one-call search bit for bit, it honours the limit, and it checks its preconditions.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "raymcl/global_search.hpp"
#include "raymcl/random.hpp"

using namespace raymcl;

namespace {

/// 1,000 bodies spread over a 10 × 10 m floor at random headings.
ParticleCloud spread_cloud() {
  ParticleCloud cloud;
  cloud.particles.resize(1000);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    RandomStream rng(5, 0, i, StreamPurpose::kTest);
    const double yaw = rng.uniform() * 2 * M_PI;
    const double y = rng.uniform() * 10.0;
    const double x = rng.uniform() * 10.0;
    cloud.particles[i].T_map_body = Pose3d::Identity();
    cloud.particles[i].T_map_body.linear() = rpy_to_rotation(0, 0, yaw);
    cloud.particles[i].T_map_body.translation() = Eigen::Vector3d(x, y, 1.4);
  }
  cloud.reset_weights();
  return cloud;
}

/// A peaked likelihood around (3, 7) heading 1 rad, the same whichever particles are weighed
/// together (the property a ray-cast weighing has too).
double log_likelihood_of(const Particle& p) {
  const Eigen::Vector3d t = p.T_map_body.translation();
  const double yaw = std::atan2(p.T_map_body.linear()(1, 0), p.T_map_body.linear()(0, 0));
  const double dyaw = std::remainder(yaw - 1.0, 2 * M_PI);
  return -200.0 * ((t.x() - 3.0) * (t.x() - 3.0) + (t.y() - 7.0) * (t.y() - 7.0)) -
         50.0 * dyaw * dyaw;
}

void weigh_range(ParticleCloud& cloud, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i)
    cloud.log_likelihood[i] = log_likelihood_of(cloud.particles[i]);
}

}  // namespace

TEST(AnnealedSearch, SpreadOverCallsIsTheOneCallSearchBitForBit) {
  ParticleCloud whole = spread_cloud();
  const GlobalSearchParams params;
  const int rounds = global_search(
      whole,
      [](ParticleCloud& c) {
        c.log_likelihood.resize(c.size());
        weigh_range(c, 0, c.size());
      },
      params, 11, 100);
  ASSERT_GE(rounds, 2) << "the test needs a search of several rounds";

  for (std::size_t limit : {std::size_t{1}, std::size_t{37}, std::size_t{999}, std::size_t{2500}}) {
    ParticleCloud spread = spread_cloud();
    AnnealedSearch search(params, 11, 100);
    int calls = 0;
    std::size_t most = 0;
    while (!search.done()) {
      const std::size_t before = search.weighings();
      search.advance(spread, weigh_range, limit);
      most = std::max(most, search.weighings() - before);
      ++calls;
      ASSERT_LT(calls, 100000);
    }
    EXPECT_LE(most, limit) << limit;
    EXPECT_EQ(search.rounds(), rounds) << limit;
    EXPECT_EQ(search.weighings(), static_cast<std::size_t>(rounds) * spread.size()) << limit;
    ASSERT_EQ(spread.size(), whole.size());
    for (std::size_t i = 0; i < whole.size(); ++i) {
      ASSERT_TRUE(spread.particles[i].T_map_body.matrix() == whole.particles[i].T_map_body.matrix())
          << "limit " << limit << ", particle " << i;
      ASSERT_EQ(spread.weights[i], whole.weights[i]) << "limit " << limit << ", particle " << i;
    }
  }
}

TEST(AnnealedSearch, FindsThePeakAndCountsTheFrameOnce) {
  ParticleCloud cloud = spread_cloud();
  AnnealedSearch search(GlobalSearchParams{}, 3, 0);
  while (!search.advance(cloud, weigh_range, 300)) {
  }
  double best_weight = 0.0;
  std::size_t best = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.weights[i] > best_weight) best_weight = cloud.weights[i], best = i;
  const Eigen::Vector3d t = cloud.particles[best].T_map_body.translation();
  EXPECT_NEAR(t.x(), 3.0, 0.3);
  EXPECT_NEAR(t.y(), 7.0, 0.3);
  // The last weights are a power ≤ 1 of the last weighing: they never exceed the likelihood's
  // own contrast between two particles.
  for (std::size_t i = 0; i < cloud.size(); ++i)
    EXPECT_GE(std::log(cloud.weights[i]) - std::log(best_weight),
              cloud.log_likelihood[i] - cloud.log_likelihood[best] - 1e-9);
}

TEST(AnnealedSearch, PreconditionsAreChecked) {
  GlobalSearchParams no_rounds;
  no_rounds.rounds = 0;
  EXPECT_THROW(AnnealedSearch(no_rounds, 1, 0), std::invalid_argument);
  GlobalSearchParams bad_ess;
  bad_ess.ess_fraction = 0.0;
  EXPECT_THROW(AnnealedSearch(bad_ess, 1, 0), std::invalid_argument);
  ParticleCloud empty;
  AnnealedSearch search(GlobalSearchParams{}, 1, 0);
  EXPECT_THROW(search.advance(empty, weigh_range, 10), std::invalid_argument);
}
