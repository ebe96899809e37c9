#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "raymcl/kld.hpp"

using namespace raymcl;

namespace {

/// A level body at (x, y, z) heading along map yaw `yaw_deg`.
Pose3d body_at(double x, double y, double z, double yaw_deg) {
  Pose3d T = Pose3d::Identity();
  T.linear() = rpy_to_rotation(0.0, 0.0, yaw_deg * M_PI / 180.0);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

/// Fox 2003, written out here in long double, without clamping.
double fox_sample_size(int k, double epsilon, double z) {
  const long double km1 = k - 1;
  const long double a = 2.0L / (9.0L * km1);
  const long double base = 1.0L - a + std::sqrt(a) * z;
  return static_cast<double>(km1 / (2.0L * epsilon) * base * base * base);
}

std::uint64_t yaw_field(std::uint64_t key) { return key & 1023u; }

}  // namespace

TEST(Kld, SampleSizeEqualsFormula) {
  KldParams p;  // ε = 0.05, z = 2.33
  p.n_min = 1;
  p.n_max = 1000000;
  for (int k : {2, 10, 100, 1000}) {
    const double expected = fox_sample_size(k, 0.05, 2.33);
    EXPECT_EQ(kld_sample_size(k, p), static_cast<int>(std::ceil(expected))) << k;
  }
  // Spot values: k = 2 → 66.04, 10 → 217.2, 100 → 1347.2, 1000 → 11061.0 (before ceil).
  EXPECT_NEAR(fox_sample_size(2, 0.05, 2.33), 66.04, 0.01);
  EXPECT_NEAR(fox_sample_size(10, 0.05, 2.33), 217.24, 0.01);
  EXPECT_NEAR(fox_sample_size(100, 0.05, 2.33), 1347.18, 0.01);
  EXPECT_NEAR(fox_sample_size(1000, 0.05, 2.33), 11060.96, 0.01);
  EXPECT_EQ(kld_sample_size(100, p), 1348);
}

TEST(Kld, SampleSizeIsClamped) {
  const KldParams p;  // n_min 100, n_max 10000
  EXPECT_EQ(kld_sample_size(0, p), 100);
  EXPECT_EQ(kld_sample_size(1, p), 100);
  EXPECT_EQ(kld_sample_size(-5, p), 100);
  EXPECT_EQ(kld_sample_size(2, p), 100);             // 67 < n_min
  EXPECT_EQ(kld_sample_size(10, p), 218);            // inside the bounds
  EXPECT_EQ(kld_sample_size(1000, p), 10000);        // 11061 > n_max
  EXPECT_EQ(kld_sample_size(2000000000, p), 10000);  // no overflow
  int previous = 0;
  for (int k = 1; k < 5000; k += 7) {  // monotone in k, always within the bounds
    const int n = kld_sample_size(k, p);
    EXPECT_GE(n, previous);
    EXPECT_GE(n, p.n_min);
    EXPECT_LE(n, p.n_max);
    previous = n;
  }
  KldParams bad = p;
  bad.epsilon = 0.0;
  EXPECT_THROW(kld_sample_size(10, bad), std::invalid_argument);
  bad = p;
  bad.n_max = 50;
  EXPECT_THROW(kld_sample_size(10, bad), std::invalid_argument);
}

TEST(Kld, YawBinsWrap) {
  const KldHistogram h{KldParams{}};  // 10° yaw bins
  const std::uint64_t k_359 = h.key(body_at(1.0, 1.0, 1.0, 359.9));
  const std::uint64_t k_0 = h.key(body_at(1.0, 1.0, 1.0, 0.1));
  EXPECT_NE(k_359, k_0);
  EXPECT_EQ(yaw_field(k_359), 35u);   // last bin …
  EXPECT_EQ(yaw_field(k_0), 0u);      // … next to the first
  EXPECT_EQ(k_359 >> 10, k_0 >> 10);  // same x, y, z
  // Headings 360° + x and −360° + x are x.
  for (double yaw : {0.1, 5.0, 93.0, 181.0, 275.0}) {
    EXPECT_EQ(h.key(body_at(1.0, 1.0, 1.0, 360.0 + yaw)), h.key(body_at(1.0, 1.0, 1.0, yaw)));
    EXPECT_EQ(h.key(body_at(1.0, 1.0, 1.0, yaw - 360.0)), h.key(body_at(1.0, 1.0, 1.0, yaw)));
  }
  // Negative headings land in [0, 360): −5° is bin 35, −15° bin 34.
  EXPECT_EQ(yaw_field(h.key(body_at(0, 0, 0, -5.0))), 35u);
  EXPECT_EQ(yaw_field(h.key(body_at(0, 0, 0, -15.0))), 34u);
  EXPECT_EQ(yaw_field(h.key(body_at(0, 0, 0, 185.0))), 18u);
}

TEST(Kld, NegativeCoordinatesAndNoCollisions) {
  const KldHistogram h{KldParams{}};  // 0.25 m bins
  EXPECT_NE(h.key(body_at(-0.1, 0, 0, 0)), h.key(body_at(0.1, 0, 0, 0)));
  EXPECT_EQ(h.key(body_at(-0.1, 0, 0, 0)), h.key(body_at(-0.2, 0, 0, 0)));
  EXPECT_NE(h.key(body_at(0, -0.1, 0, 0)), h.key(body_at(0, 0.1, 0, 0)));
  EXPECT_NE(h.key(body_at(0, 0, -0.1, 0)), h.key(body_at(0, 0, 0.1, 0)));
  // Every bin of a building-sized grid (±60 m, ±3 m, all headings) gets its own key.
  std::set<std::uint64_t> keys;
  int bins = 0;
  for (double x = -60.0; x < 60.0; x += 2.5) {
    for (double y = -60.0; y < 60.0; y += 2.5) {
      for (double z = -3.0; z < 3.0; z += 0.75) {
        for (double yaw = 5.0; yaw < 360.0; yaw += 10.0) {
          keys.insert(h.key(body_at(x + 0.1, y + 0.1, z + 0.1, yaw)));
          ++bins;
        }
      }
    }
  }
  EXPECT_EQ(static_cast<int>(keys.size()), bins);
  // Far apart but within the documented ±2¹⁷ bins: still distinct.
  EXPECT_NE(h.key(body_at(-30000.0, 0, 0, 0)), h.key(body_at(30000.0, 0, 0, 0)));
}

TEST(Kld, HistogramCountsOccupiedBins) {
  KldHistogram h{KldParams{}};
  EXPECT_TRUE(h.add(body_at(0.1, 0.1, 1.1, 3.0)));
  EXPECT_FALSE(h.add(body_at(0.2, 0.2, 1.2, 7.0)));  // same bin
  EXPECT_TRUE(h.add(body_at(0.3, 0.2, 1.2, 7.0)));   // next x bin
  EXPECT_TRUE(h.add(body_at(0.2, 0.2, 1.2, 12.0)));  // next yaw bin
  EXPECT_EQ(h.occupied(), 3);
  h.clear();
  EXPECT_EQ(h.occupied(), 0);
  Pose3d bad = body_at(0, 0, 0, 0);
  bad.translation().x() = NAN;
  EXPECT_THROW(h.add(bad), std::invalid_argument);
  KldParams p;
  p.bin_xyz = 0.0;
  EXPECT_THROW(KldHistogram{p}, std::invalid_argument);
  p = KldParams{};
  p.bin_yaw_deg = 0.1;  // 3600 bins do not fit the 10-bit field
  EXPECT_THROW(KldHistogram{p}, std::invalid_argument);
}
