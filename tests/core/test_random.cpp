#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "raymcl/random.hpp"

using namespace raymcl;

TEST(Random, DeterministicByKey) {
  RandomStream a(123, 4, 56, StreamPurpose::kMotion), b(123, 4, 56, StreamPurpose::kMotion);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
  RandomStream c(123, 4, 56, StreamPurpose::kMotion), d(123, 4, 56, StreamPurpose::kMotion);
  for (int i = 0; i < 101; ++i) ASSERT_EQ(c.normal(), d.normal());  // odd count: the spare too
  EXPECT_EQ(RandomStream(7).next_u64(), RandomStream(7, 0, 0, StreamPurpose::kTest).next_u64());
}

TEST(Random, DifferentKeysDiffer) {
  const std::uint64_t base = RandomStream(1, 2, 3, StreamPurpose::kMotion).next_u64();
  std::set<std::uint64_t> firsts = {base};
  firsts.insert(RandomStream(2, 2, 3, StreamPurpose::kMotion).next_u64());    // seed
  firsts.insert(RandomStream(1, 3, 3, StreamPurpose::kMotion).next_u64());    // frame
  firsts.insert(RandomStream(1, 2, 4, StreamPurpose::kMotion).next_u64());    // index
  firsts.insert(RandomStream(1, 2, 3, StreamPurpose::kResample).next_u64());  // purpose
  firsts.insert(RandomStream(1, 3, 2, StreamPurpose::kMotion).next_u64());    // swapped
  EXPECT_EQ(firsts.size(), 6u);
  // Neighbouring particle streams are uncorrelated: mean of products of their uniforms ≈ 1/4.
  double product = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    RandomStream x(9, 0, static_cast<std::uint64_t>(i), StreamPurpose::kInit);
    RandomStream y(9, 0, static_cast<std::uint64_t>(i + 1), StreamPurpose::kInit);
    product += x.uniform() * y.uniform();
  }
  EXPECT_NEAR(product / n, 0.25, 5 * std::sqrt(7.0 / 144.0 / n));
}

TEST(Random, UniformMeanAndVariance) {
  RandomStream rng(2024);
  const int n = 1000000;
  double sum = 0.0, sum2 = 0.0, lo = 1.0, hi = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    sum += u;
    sum2 += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(var, 1.0 / 12.0, 5 * std::sqrt(1.0 / 180.0 / n));  // Var(u²-ish) bound
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double v = rng.uniform(-2.0, 3.0);
    EXPECT_GE(v, -2.0);
    EXPECT_LT(v, 3.0);
  }
}

TEST(Random, NormalMeanAndVariance) {
  RandomStream rng(77);
  const int n = 1000000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5 / std::sqrt(double(n)));
  EXPECT_NEAR(var, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5 * std::sqrt(96.0 / n));  // kurtosis of a normal
  RandomStream s(78);
  double shifted = 0.0;
  for (int i = 0; i < 10000; ++i) shifted += s.normal(10.0, 2.0);
  EXPECT_NEAR(shifted / 10000, 10.0, 5 * 2.0 / 100.0);
}
