// ParticleBudget: the daemon's particle ceiling from the measured step time, so that a step fits
// the frame period with a margin (docs/filter.md §5, the particle ceiling).
#include <gtest/gtest.h>

#include "raymcl/service/particle_budget.hpp"

using namespace raymcl::service;

namespace {

/// A CPU whose step costs overhead_ms + per_particle_ms · n.
double step_ms(int n, double overhead_ms, double per_particle_ms) {
  return overhead_ms + per_particle_ms * n;
}

TEST(ParticleBudget, StartsAtTheKldMaximumAndKeepsItWhileThePeriodIsUnknown) {
  ParticleBudget budget({}, 100, 10000);
  EXPECT_EQ(budget.ceiling(), 10000);
  EXPECT_EQ(budget.add_step(50.0, 1000, 0.0), 10000);
  EXPECT_DOUBLE_EQ(budget.ms_per_particle(), 0.05);
  // Nonsense samples change nothing.
  EXPECT_EQ(budget.add_step(-1.0, 1000, 33.3), 10000);
  EXPECT_EQ(budget.add_step(10.0, 0, 33.3), 10000);
}

TEST(ParticleBudget, TheStartupProbeSetsTheCeilingBeforeAnyFrame) {
  // 0.1 ms per particle measured at start-up, 30 Hz assumed: 0.7 · 33.3 / 0.1 = 233 particles
  // for the first step. A camera found to run at 10 Hz then raises the ceiling gradually.
  ParticleBudget budget({}, 100, 10000);
  EXPECT_NEAR(budget.add_probe(0.1, 0.0), 233, 1);
  EXPECT_DOUBLE_EQ(budget.ms_per_particle(), 0.1);
  const int after_one = budget.add_step(100.0 * 0.1, 100, 100.0);
  EXPECT_GT(after_one, 233);
  EXPECT_LT(after_one, 700);
  // A probe that measured nothing changes nothing; a known period is used as it is.
  ParticleBudget fresh({}, 100, 10000);
  EXPECT_EQ(fresh.add_probe(0.0, 0.0), 10000);
  EXPECT_EQ(fresh.ms_per_particle(), 0.0);
  EXPECT_NEAR(fresh.add_probe(0.1, 100.0), 700, 1);
}

TEST(ParticleBudget, ASlowCpuLowersTheCeilingAtOnce) {
  ParticleBudgetParams params;
  params.margin = 0.7;
  ParticleBudget budget(params, 100, 10000);
  // 0.01 ms per particle, 30 Hz: 0.7 · 33.3 / 0.01 = 2333 particles.
  const int ceiling = budget.add_step(10.0, 1000, 1000.0 / 30.0);
  EXPECT_NEAR(ceiling, 2333, 1);
}

TEST(ParticleBudget, TheCeilingSettlesWhereAStepTakesTheMarginOfThePeriod) {
  // Fixed overhead 5 ms, 0.05 ms per particle, 30 Hz, margin 0.7: the step fits 23.3 ms at
  // n = (23.33 − 5) / 0.05 = 367 particles.
  ParticleBudgetParams params;
  params.margin = 0.7;
  ParticleBudget budget(params, 100, 10000);
  const double period = 1000.0 / 30.0;
  int n = 10000;
  for (int i = 0; i < 200; ++i) n = budget.add_step(step_ms(n, 5.0, 0.05), n, period);
  EXPECT_NEAR(n, (0.7 * period - 5.0) / 0.05, 3.0);
  EXPECT_LE(step_ms(n, 5.0, 0.05), 0.7 * period + 0.2);
}

TEST(ParticleBudget, AHigherCeilingIsApproachedGraduallyAndClampedToTheKldBounds) {
  ParticleBudgetParams params;
  params.window = 1;
  params.rise = 0.25;
  ParticleBudget budget(params, 100, 10000);
  // A load spike: 1 ms per particle at 10 Hz wants 70 particles, clamped to n_min.
  EXPECT_EQ(budget.add_step(100.0, 100, 100.0), 100);
  // The spike is over (0.01 ms per particle: 7000 wanted): a quarter of the way per step.
  const int first = budget.add_step(1.0, 100, 100.0);
  EXPECT_NEAR(first, 100 + 0.25 * (7000 - 100), 1);
  int n = first;
  for (int i = 0; i < 100; ++i) n = budget.add_step(0.01 * n, n, 100.0);
  EXPECT_NEAR(n, 7000, 2);
  // A very fast CPU: never above n_max.
  for (int i = 0; i < 100; ++i) n = budget.add_step(1e-4 * n, n, 100.0);
  EXPECT_EQ(n, 10000);
}

TEST(ParticleBudget, TheMedianCostIgnoresOneSlowStep) {
  ParticleBudget budget({}, 100, 10000);  // window 16
  const double period = 100.0;
  int n = 0;
  for (int i = 0; i < 15; ++i) n = budget.add_step(10.0, 1000, period);  // 0.01 ms/particle
  const int steady = n;
  n = budget.add_step(1000.0, 1000, period);  // one step 100 times slower
  EXPECT_EQ(n, steady);
}

}  // namespace
