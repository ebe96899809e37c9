#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "raymcl/random.hpp"
#include "raymcl/resampling.hpp"

using namespace raymcl;

namespace {

std::vector<double> random_weights(int n, std::uint64_t seed) {
  RandomStream rng(seed);
  std::vector<double> w(static_cast<std::size_t>(n));
  for (double& x : w) x = rng.uniform() * rng.uniform();  // skewed, like real weights
  const double sum = std::accumulate(w.begin(), w.end(), 0.0);
  for (double& x : w) x /= sum;
  return w;
}

std::vector<int> counts_of(const std::vector<std::size_t>& indices, std::size_t n) {
  std::vector<int> counts(n, 0);
  for (std::size_t i : indices) {
    EXPECT_LT(i, n);
    if (i < n) ++counts[i];
  }
  return counts;
}

}  // namespace

TEST(Resampling, EffectiveSampleSize) {
  EXPECT_NEAR(effective_sample_size(std::vector<double>(250, 1.0 / 250)), 250.0, 1e-9);
  EXPECT_EQ(effective_sample_size({0.0, 1.0, 0.0, 0.0}), 1.0);
  EXPECT_NEAR(effective_sample_size({0.5, 0.5, 0.0, 0.0}), 2.0, 1e-15);
  EXPECT_NEAR(effective_sample_size({0.2, 0.8}), 1.0 / 0.68, 1e-12);
  EXPECT_EQ(effective_sample_size({}), 0.0);
}

// Systematic resampling draws index i either floor(n·w_i) or ceil(n·w_i) times.
TEST(Resampling, CountsWithinFloorAndCeil) {
  RandomStream rng(3);
  for (int n_in : {1, 7, 37, 500}) {
    const std::vector<double> w = random_weights(n_in, 100 + n_in);
    for (std::size_t n_out : {1u, 10u, 37u, 1000u, 4321u}) {
      const double u0 = rng.uniform();
      const std::vector<std::size_t> indices = low_variance_resample(w, n_out, u0);
      ASSERT_EQ(indices.size(), n_out);
      EXPECT_TRUE(std::is_sorted(indices.begin(), indices.end()));
      const std::vector<int> counts = counts_of(indices, w.size());
      for (std::size_t i = 0; i < w.size(); ++i) {
        const double expected = static_cast<double>(n_out) * w[i];
        EXPECT_GE(counts[i], std::floor(expected - 1e-9)) << n_in << " " << n_out << " " << i;
        EXPECT_LE(counts[i], std::ceil(expected + 1e-9)) << n_in << " " << n_out << " " << i;
      }
    }
  }
}

// Unbiased: E[count_i] = n·w_i over the random offset u0.
TEST(Resampling, UnbiasedOverRandomOffsets) {
  const std::vector<double> w = random_weights(23, 9);
  const std::size_t n_out = 50;
  const int trials = 20000;
  std::vector<double> total(w.size(), 0.0);
  for (int t = 0; t < trials; ++t) {
    RandomStream rng(42, static_cast<std::uint64_t>(t), 0, StreamPurpose::kResample);
    const std::vector<int> counts =
        counts_of(low_variance_resample(w, n_out, rng.uniform()), w.size());
    for (std::size_t i = 0; i < w.size(); ++i) total[i] += counts[i];
  }
  for (std::size_t i = 0; i < w.size(); ++i) {
    // A count takes two adjacent values, so its standard deviation is ≤ 1/2: 5σ of the mean.
    EXPECT_NEAR(total[i] / trials, n_out * w[i], 5.0 * 0.5 / std::sqrt(double(trials))) << i;
  }
}

TEST(Resampling, ZeroWeightsNeverDrawnAndRoundingAtTheEnd) {
  // Zeros first and last; the comb's end sits at the very end of the cumulative sum.
  std::vector<double> w = {0.0, 0.1, 0.0, 0.3, 0.6 * (1.0 - 1e-12), 0.0, 0.0};
  for (double u0 : {0.0, 0.5, std::nextafter(1.0, 0.0)}) {
    for (std::size_t n_out : {1u, 3u, 10u, 1000u}) {
      const std::vector<int> counts = counts_of(low_variance_resample(w, n_out, u0), w.size());
      EXPECT_EQ(counts[0] + counts[2] + counts[5] + counts[6], 0) << u0 << " " << n_out;
    }
  }
  // Many tiny weights whose floating-point cumulative sum falls short of 1.
  std::vector<double> tiny(100000, 0.1 / 100000.0);
  tiny.push_back(0.9);
  tiny.push_back(0.0);
  const std::vector<std::size_t> idx = low_variance_resample(tiny, 1000, std::nextafter(1.0, 0.0));
  EXPECT_EQ(idx.back(), 100000u);
}

TEST(Resampling, RejectsBadInput) {
  EXPECT_THROW(low_variance_resample({}, 5, 0.5), std::invalid_argument);
  EXPECT_THROW(low_variance_resample({0.5, 0.5}, 5, 1.0), std::invalid_argument);
  EXPECT_THROW(low_variance_resample({0.5, 0.5}, 5, -0.1), std::invalid_argument);
  EXPECT_THROW(low_variance_resample({1.5, -0.5}, 5, 0.5), std::invalid_argument);
  EXPECT_THROW(low_variance_resample({0.2, 0.2}, 5, 0.5), std::invalid_argument);
  EXPECT_THROW(low_variance_resample({NAN, 1.0}, 5, 0.5), std::invalid_argument);
  EXPECT_TRUE(low_variance_resample({1.0}, 0, 0.5).empty());
}
