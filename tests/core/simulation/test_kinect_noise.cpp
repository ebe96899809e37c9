// KinectNoise: moments of simulated depth against the disparity model (computed exactly over
// the disparity quanta), quantisation, ranges, grazing incidence, holes, `none`, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "raymcl/kinect_noise.hpp"
#include "raymcl/parallel.hpp"

using namespace raymcl;

namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

/// Exact mean and σ of the measured depth at true depth z under the model: the Gaussian
/// disparity falls into quantum k with probability Φ(((k+½)s − d)/σ) − Φ(((k−½)s − d)/σ) and
/// then reads z_k = f·b/(k·s). Values outside the range (no return) are excluded.
std::pair<double, double> model_moments(const KinectNoise& noise, double z) {
  const KinectNoiseParams& p = noise.params();
  const double fb = p.focal_px * p.baseline_m, s = p.disparity_step_px,
               sigma = p.disparity_sigma_px;
  const double d = fb / z;
  double mass = 0.0, m1 = 0.0, m2 = 0.0;
  const long k0 = std::lround(d / s);
  for (long k = k0 - 200; k <= k0 + 200; ++k) {
    if (k <= 0) continue;
    const double pk =
        normal_cdf(((k + 0.5) * s - d) / sigma) - normal_cdf(((k - 0.5) * s - d) / sigma);
    const double zk = fb / (k * s);
    if (zk < p.min_range_m || zk > p.max_range_m) continue;
    mass += pk;
    m1 += pk * zk;
    m2 += pk * zk * zk;
  }
  const double mean = m1 / mass;
  return {mean, std::sqrt(m2 / mass - mean * mean)};
}

KinectNoiseParams no_holes() {
  KinectNoiseParams p;
  p.hole_fraction = 0.0;
  p.seed = 7;
  return p;
}

}  // namespace

TEST(KinectNoise, MeanAndSigmaAt2And4MetresFollowTheModel) {
  const KinectNoise noise(no_holes());
  for (const double z : {2.0, 4.0}) {
    RandomStream rng(11, static_cast<std::uint64_t>(z), 0, StreamPurpose::kTest);
    const int n = 200000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double m = noise.sample_depth_m(z, 1.0, rng);
      ASSERT_GT(m, 0.0);
      sum += m;
      sum2 += m * m;
    }
    const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
    const auto [model_mean, model_sigma] = model_moments(noise, z);
    // Mean within 4 standard errors of the exact model; σ within 2 %.
    EXPECT_NEAR(mean, model_mean, 4.0 * model_sigma / std::sqrt(n)) << "z = " << z;
    EXPECT_NEAR(sigma, model_sigma, 0.02 * model_sigma) << "z = " << z;
    // The first-order σ the header documents, and the depth grows no bias beyond 0.1 %.
    EXPECT_NEAR(noise.depth_sigma_m(z), model_sigma, 0.05 * model_sigma) << "z = " << z;
    EXPECT_NEAR(mean, z, 1e-3 * z);
  }
  // K&E 2012: about 4 cm at 5 m; and σ grows with z² (4 m vs 2 m: 4×).
  EXPECT_NEAR(noise.depth_sigma_m(5.0), 0.040, 0.002);
  EXPECT_NEAR(noise.depth_sigma_m(4.0) / noise.depth_sigma_m(2.0), 4.0, 1e-9);
}

TEST(KinectNoise, DisparityIsQuantisedToEighthPixels) {
  const KinectNoise noise(no_holes());
  RandomStream rng(3, 0, 0, StreamPurpose::kTest);
  std::set<double> values;
  for (int i = 0; i < 5000; ++i) {
    const double m = noise.sample_depth_m(3.3, 1.0, rng);
    ASSERT_GT(m, 0.0);
    const double quanta = noise.disparity_px(m) / 0.125;
    ASSERT_NEAR(quanta, std::round(quanta), 1e-9);
    values.insert(m);
  }
  // A handful of levels, one depth step apart.
  ASSERT_GE(values.size(), 3u);
  EXPECT_LE(values.size(), 12u);
  const std::vector<double> sorted(values.begin(), values.end());
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    const double mid = 0.5 * (sorted[i] + sorted[i - 1]);
    EXPECT_NEAR(sorted[i] - sorted[i - 1], noise.depth_step_m(mid), 0.02 * noise.depth_step_m(mid));
  }
  // No quantisation when the step is 0: (almost) every value distinct.
  KinectNoiseParams p = no_holes();
  p.disparity_step_px = 0.0;
  const KinectNoise smooth(p);
  std::set<double> smooth_values;
  for (int i = 0; i < 1000; ++i) smooth_values.insert(smooth.sample_depth_m(3.3, 1.0, rng));
  EXPECT_GT(smooth_values.size(), 990u);
}

TEST(KinectNoise, NoReturnOutsideRangeOrAtGrazingIncidence) {
  const KinectNoise noise(no_holes());
  RandomStream rng(5, 0, 0, StreamPurpose::kTest);
  const double cos85 = std::cos(85.0 * M_PI / 180.0), cos75 = std::cos(75.0 * M_PI / 180.0);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(noise.sample_depth_m(0.4, 1.0, rng), 0.0);
    EXPECT_EQ(noise.sample_depth_m(9.0, 1.0, rng), 0.0);
    EXPECT_EQ(noise.sample_depth_m(std::numeric_limits<double>::infinity(), 1.0, rng), 0.0);
    EXPECT_EQ(noise.sample_depth_m(std::nan(""), 1.0, rng), 0.0);
    EXPECT_EQ(noise.sample_depth_m(2.0, cos85, rng), 0.0);
    EXPECT_GT(noise.sample_depth_m(2.0, cos75, rng), 0.0);
    EXPECT_GT(noise.sample_depth_m(0.6, 1.0, rng), 0.0);
  }
  // Every measured value stays within the range, even where noise could push it out.
  for (int i = 0; i < 20000; ++i) {
    const double m = noise.sample_depth_m(7.95, 1.0, rng);
    EXPECT_TRUE(m == 0.0 || (m >= 0.5 && m <= 8.0)) << m;
  }
}

TEST(KinectNoise, HoleFraction) {
  KinectNoiseParams p = no_holes();
  p.hole_fraction = 0.1;
  const KinectNoise noise(p);
  RandomStream rng(9, 0, 0, StreamPurpose::kTest);
  const int n = 100000;
  int holes = 0;
  for (int i = 0; i < n; ++i) holes += noise.sample_depth_m(2.0, 1.0, rng) == 0.0 ? 1 : 0;
  const double fraction = static_cast<double>(holes) / n;
  EXPECT_NEAR(fraction, 0.1, 4.0 * std::sqrt(0.1 * 0.9 / n));
}

TEST(KinectNoise, NoneIsExact) {
  KinectNoiseParams p;
  p.mode = DepthNoiseMode::kNone;
  const KinectNoise noise(p);
  RandomStream rng(1, 0, 0, StreamPurpose::kTest);
  for (const double z : {0.2, 1.234567, 4.0, 12.0})
    EXPECT_EQ(noise.sample_depth_m(z, 0.01, rng), z);
  EXPECT_EQ(noise.sample_depth_m(std::numeric_limits<double>::infinity(), 1.0, rng), 0.0);
  const std::vector<float> depth = {1.2344f, 1.2346f, std::numeric_limits<float>::infinity(),
                                    70.0f};
  const std::vector<float> cosines = {1.f, 0.f, 0.f, 1.f};
  std::vector<std::uint16_t> mm(4);
  noise.apply(depth.data(), cosines.data(), 2, 2, 0, mm.data());
  EXPECT_EQ(mm, (std::vector<std::uint16_t>{1234, 1235, 0, 0}));  // 70 m does not fit uint16 mm
  EXPECT_EQ(parse_depth_noise_mode("none"), DepthNoiseMode::kNone);
  EXPECT_EQ(parse_depth_noise_mode("Kinect"), DepthNoiseMode::kKinect);
  EXPECT_THROW(parse_depth_noise_mode("gaussian"), std::invalid_argument);
}

TEST(KinectNoise, ApplyIsDeterministicPerSeedFrameAndPixel) {
  const int w = 320, h = 240;
  std::vector<float> depth(static_cast<std::size_t>(w) * h), cosines(depth.size(), 1.f);
  for (std::size_t i = 0; i < depth.size(); ++i)
    depth[i] = 1.0f + 5.0f * static_cast<float>(i) / depth.size();
  const KinectNoise noise{KinectNoiseParams{}};
  std::vector<std::uint16_t> one(depth.size()), two(depth.size()), other_frame(depth.size());
  {
    ThreadLimit limit(1);
    noise.apply(depth.data(), cosines.data(), w, h, 42, one.data());
  }
  {
    ThreadLimit limit(2);
    noise.apply(depth.data(), cosines.data(), w, h, 42, two.data());
  }
  noise.apply(depth.data(), cosines.data(), w, h, 43, other_frame.data());
  EXPECT_EQ(one, two);
  EXPECT_NE(one, other_frame);
  // Pixel (u, v) is sample_depth_m with the row's stream.
  RandomStream row(noise.params().seed, 42, 7, StreamPurpose::kSimulator);
  for (int u = 0; u < w; ++u) {
    const std::size_t i = 7 * static_cast<std::size_t>(w) + u;
    const double m = noise.sample_depth_m(depth[i], 1.0, row);
    EXPECT_EQ(one[i], static_cast<std::uint16_t>(std::round(m * 1000.0)));
  }
}

TEST(KinectNoise, RejectsBadParameters) {
  const auto bad = [](auto edit) {
    KinectNoiseParams p;
    edit(p);
    EXPECT_THROW(KinectNoise{p}, std::invalid_argument);
  };
  bad([](KinectNoiseParams& p) { p.focal_px = 0; });
  bad([](KinectNoiseParams& p) { p.baseline_m = -1; });
  bad([](KinectNoiseParams& p) { p.disparity_sigma_px = -0.1; });
  bad([](KinectNoiseParams& p) { p.min_range_m = 9; });
  bad([](KinectNoiseParams& p) { p.max_incidence_deg = 95; });
  bad([](KinectNoiseParams& p) { p.hole_fraction = 1.5; });
}
