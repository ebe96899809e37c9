#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <vector>

#include "raymcl/likelihood.hpp"
#include "raymcl/random.hpp"

using namespace raymcl;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// docs/measurement_model.md written out directly in long double, independently of the library:
/// log(β c_r N + (1 − β)/z_max) with c_r = 1/(Φ((z_max − ẑ)/σ) − Φ(−ẑ/σ)).
long double reference_log_p(long double z, long double z_hat, const LikelihoodParams& p) {
  const long double sigma = std::sqrt(static_cast<long double>(p.sigma2));
  const long double z_max = 1.0L / p.d_min;
  auto Phi = [](long double x) { return 0.5L * std::erfc(-x / std::sqrt(2.0L)); };
  const long double c_r = 1.0L / (Phi((z_max - z_hat) / sigma) - Phi(-z_hat / sigma));
  const long double normal = std::exp(-(z - z_hat) * (z - z_hat) / (2.0L * p.sigma2)) /
                             (sigma * std::sqrt(2.0L * 3.14159265358979323846264338327950288L));
  return std::log(p.beta * c_r * normal + (1.0L - p.beta) / z_max);
}

/// Adaptive Simpson quadrature in long double.
template <class F>
long double simpson(F f, long double a, long double b, long double fa, long double fm,
                    long double fb, long double whole, long double tol, int depth) {
  const long double m = 0.5L * (a + b), lm = 0.5L * (a + m), rm = 0.5L * (m + b);
  const long double flm = f(lm), frm = f(rm);
  const long double left = (m - a) / 6.0L * (fa + 4.0L * flm + fm);
  const long double right = (b - m) / 6.0L * (fm + 4.0L * frm + fb);
  const long double delta = left + right - whole;
  if (depth <= 0 || std::fabs(delta) <= 15.0L * tol) return left + right + delta / 15.0L;
  return simpson(f, a, m, fa, flm, fm, left, 0.5L * tol, depth - 1) +
         simpson(f, m, b, fm, frm, fb, right, 0.5L * tol, depth - 1);
}

template <class F>
long double integrate(F f, long double a, long double b, long double tol) {
  const long double fa = f(a), fb = f(b), fm = f(0.5L * (a + b));
  return simpson(f, a, b, fa, fm, fb, (b - a) / 6.0L * (fa + 4.0L * fm + fb), tol, 40);
}

/// The defaults with tempering 1: the per-pixel references here are of the untempered sum (the
/// default tempering, for real depth, scales it; TemperingScalesTheSum checks that).
LikelihoodParams untempered() {
  LikelihoodParams p;
  p.tempering = 1.0;
  return p;
}

double one_pixel(const InverseDepthLikelihood& model, double measured_m, double simulated_m) {
  const float m = static_cast<float>(measured_m), s = static_cast<float>(simulated_m);
  return model.log_likelihood(&m, &s, 1);
}

}  // namespace

// Values computed offline with mpmath at 40 digits from the docs/measurement_model.md formula,
// defaults σ² = 0.1, β = 0.01, z_max = 2 (d_min = 0.5), for a few (z, ẑ) pairs.
/// Fallon et al.'s parameters (σ² = 0.1, β = 0.01), which the reference values below were computed
/// for.
LikelihoodParams seed_params() {
  LikelihoodParams p = untempered();
  p.sigma2 = 0.1;
  p.beta = 0.01;
  return p;
}

TEST(Likelihood, MatchesHighPrecisionValues) {
  const InverseDepthLikelihood model(seed_params());
  struct Case {
    double z, z_hat, log_p, c_r;
  };
  const Case cases[] = {
      {0.5, 0.5, -0.67653169359399563193, 1.0603601531334862808},
      {0.5, 0.6, -0.67853948904072279456, 1.0297542962920826032},
      {1.0, 0.125, -0.70234986043260268203, 1.5297920739042699346},
      {1.9, 2.0, -0.65584989490273504308, 2.000000000507925718},
      {0.2, 1.8, -0.70319742087260851152, 1.3578555430881738816},
      {1.5, 2.5, -0.70018527845698181334, 17.567545322229812056},
      // ẑ = 20 (a wall 5 cm away): c_r ≈ 5.1e705 overflows a double, log p must not.
      {1.99, 20.0, -0.23258675178314613843, kInf},
  };
  for (const Case& c : cases) {
    // For ẑ = 20 log c_r ≈ +1624 and the Gaussian exponent ≈ −1620 cancel: a few ulp of 1624.
    const double tolerance = c.z_hat > 10.0 ? 1e-12 : 1e-14;
    EXPECT_NEAR(model.pixel_log_likelihood(c.z, c.z_hat), c.log_p, tolerance)
        << c.z << " " << c.z_hat;
    if (std::isfinite(c.c_r)) {
      EXPECT_NEAR(truncation_normaliser(c.z_hat, std::sqrt(0.1), 2.0) / c.c_r, 1.0, 1e-14);
    }
  }
  EXPECT_NEAR(log_truncation_normaliser(20.0, std::sqrt(0.1), 2.0),
              std::log(5.1470342807425363112) + 705 * std::log(10.0), 1e-9);

  // A second parameter set: σ² = 0.0025, β = 0.5 (z = 1, ẑ = 1.02; c_r = 1 to 40 digits).
  LikelihoodParams sharp;
  sharp.sigma2 = 0.0025;
  sharp.beta = 0.5;
  EXPECT_NEAR(InverseDepthLikelihood(sharp).pixel_log_likelihood(1.0, 1.02), 1.3693265696504814236,
              1e-14);
}

TEST(Likelihood, PixelEqualsIndependentFormula) {
  for (double sigma2 : {0.1, 0.01, 0.5}) {
    for (double beta : {0.01, 0.3, 0.9}) {
      LikelihoodParams p;
      p.sigma2 = sigma2;
      p.beta = beta;
      const InverseDepthLikelihood model(p);
      for (double z : {0.125, 0.3, 1.0, 1.7, 2.0}) {
        for (double z_hat : {0.125, 0.2, 0.9, 1.5, 1.99, 2.0, 2.3}) {
          const double expected = static_cast<double>(reference_log_p(z, z_hat, p));
          EXPECT_NEAR(model.pixel_log_likelihood(z, z_hat), expected,
                      1e-13 * std::abs(expected) + 1e-15)
              << sigma2 << " " << beta << " " << z << " " << z_hat;
        }
      }
    }
  }
}

TEST(Likelihood, NormaliserEqualsNumericIntegration) {
  const long double pi = 3.14159265358979323846264338327950288L;
  for (double sigma : {1.0, std::sqrt(0.1), 0.1, 0.05}) {
    for (double z_max : {2.0, 3.3333333333333335}) {
      for (double z_hat : {1e-4, 0.01, 0.125, 1.0, z_max - 0.01, z_max, z_max + 0.2}) {
        auto density = [&](long double z) {
          const long double u = (z - z_hat) / sigma;
          return std::exp(-0.5L * u * u) / (sigma * std::sqrt(2.0L * pi));
        };
        const long double mass = integrate(density, 0.0L, static_cast<long double>(z_max), 1e-16L);
        const double c_r = truncation_normaliser(z_hat, sigma, z_max);
        EXPECT_NEAR(c_r * static_cast<double>(mass), 1.0, 1e-6) << sigma << " " << z_hat;
        // Far tighter in practice; keep a guard that the erfc formulation is exact.
        EXPECT_NEAR(c_r * static_cast<double>(mass), 1.0, 1e-11) << sigma << " " << z_hat;
      }
    }
  }
  EXPECT_THROW(truncation_normaliser(1.0, 0.0, 2.0), std::invalid_argument);
  EXPECT_THROW(truncation_normaliser(1.0, 0.3, -2.0), std::invalid_argument);
}

// The hot path's cubic table for log c_r must agree with the exact reference within 1e-9
// relative in log p (docs/measurement_model.md hot-path requirement); measured across ẑ densely.
TEST(Likelihood, FastPathEqualsExactReference) {
  struct Setting {
    double sigma2, beta, d_min, d_max;
  };
  const Setting settings[] = {{0.1, 0.01, 0.5, 8.0},  {0.01, 0.01, 0.5, 8.0},
                              {0.001, 0.2, 0.5, 8.0}, {0.05, 0.5, 0.3, 10.0},
                              {1.0, 0.99, 0.5, 4.0},  {1e-6, 0.01, 0.5, 8.0}};
  RandomStream rng(11);
  for (const Setting& s : settings) {
    LikelihoodParams p = untempered();
    p.sigma2 = s.sigma2;
    p.beta = s.beta;
    p.d_min = s.d_min;
    p.d_max = s.d_max;
    const InverseDepthLikelihood model(p);
    EXPECT_EQ(model.uses_lookup_table(), s.sigma2 > 1e-5) << s.sigma2;
    const int n = 20000;
    std::vector<float> measured(n), simulated(n);
    for (int i = 0; i < n; ++i) {
      measured[i] = static_cast<float>(rng.uniform(s.d_min, s.d_max));
      // Simulated depths on both sides of the range: below d_min exercises the exact fallback.
      simulated[i] = static_cast<float>(rng.uniform(0.5 * s.d_min, s.d_max));
    }
    double worst = 0.0, worst_absolute = 0.0;
    for (int i = 0; i < n; ++i) {
      const double fast = model.log_likelihood(&measured[i], &simulated[i], 1);
      const double exact =
          model.pixel_log_likelihood(1.0 / double(measured[i]), 1.0 / double(simulated[i]));
      // Relative where |log p| is not tiny (log p crosses 0 when β·N·c_r peaks above 1).
      worst = std::max(worst, std::abs(fast - exact) / std::max(std::abs(exact), 1e-3));
      worst_absolute = std::max(worst_absolute, std::abs(fast - exact));
    }
    EXPECT_LT(worst, 1e-9) << "sigma2 " << s.sigma2;
    EXPECT_LT(worst_absolute, 1e-11) << "sigma2 " << s.sigma2;
    std::printf("sigma2 %g beta %g: fast path vs exact, worst relative %.3g, absolute %.3g\n",
                s.sigma2, s.beta, worst, worst_absolute);
    // Summed over all pixels too (compensated sum vs a long-double sum of the references).
    long double reference = 0.0L;
    for (int i = 0; i < n; ++i) {
      reference +=
          model.pixel_log_likelihood(1.0 / double(measured[i]), 1.0 / double(simulated[i]));
    }
    const double total = model.log_likelihood(measured.data(), simulated.data(), n);
    EXPECT_NEAR(total, static_cast<double>(reference),
                1e-9 * std::abs(static_cast<double>(reference)));
  }
}

// Hits nearer than d_min (ẑ > z_max) leave the table: the exact c_r, or nothing when a bound
// shows the pixel is at the uniform floor. Either way the fast path must equal the reference.
TEST(Likelihood, NearHitsEqualExactReference) {
  for (const double sigma2 : {0.01, 0.1, 1.0}) {
    LikelihoodParams p = untempered();
    p.sigma2 = sigma2;
    const InverseDepthLikelihood model(p);
    RandomStream rng(3);
    double worst_absolute = 0.0;
    for (int i = 0; i < 20000; ++i) {
      // Measured near d_min too, where a near hit still matters.
      const float measured =
          static_cast<float>(i % 2 ? rng.uniform(p.d_min, 0.8) : rng.uniform(p.d_min, p.d_max));
      const float simulated =
          static_cast<float>(p.d_min * std::exp(rng.uniform(std::log(1e-3), 0.0)));
      const double fast = model.log_likelihood(&measured, &simulated, 1);
      const double exact =
          model.pixel_log_likelihood(1.0 / double(measured), 1.0 / double(simulated));
      ASSERT_TRUE(std::isfinite(fast)) << measured << " " << simulated;
      worst_absolute = std::max(worst_absolute, std::abs(fast - exact));
      ASSERT_LE(std::abs(fast - exact), 1e-9 * std::max(std::abs(exact), 1e-3))
          << measured << " " << simulated;
    }
    std::printf("sigma2 %g: near hits, worst absolute %.3g\n", sigma2, worst_absolute);
  }
}

// A measured image prepared once scores simulated images bit for bit as the raw call.
TEST(Likelihood, PreparedEqualsRawBitForBit) {
  for (const double beta : {0.2, 0.0}) {  // table path and exact path
    LikelihoodParams p;
    p.beta = beta;
    const InverseDepthLikelihood model(p);
    RandomStream rng(8);
    const int n = 1200;  // several blocks of the kernel and of the product
    std::vector<float> measured(n), simulated(n);
    for (int i = 0; i < n; ++i) {
      const double u = rng.uniform();
      measured[i] = u < 0.1 ? NAN : u < 0.15 ? 0.0f : static_cast<float>(rng.uniform(0.3, 9.0));
    }
    InverseDepthLikelihood::Prepared prepared;
    model.prepare(measured.data(), n, prepared);
    ASSERT_EQ(prepared.image_pixels, n);
    for (std::size_t j = 0; j < prepared.size(); ++j) {
      ASSERT_TRUE(model.valid_measured_depth(measured[prepared.pixels[j]]));
      ASSERT_EQ(prepared.z[j], 1.0 / double(measured[prepared.pixels[j]]));
      if (j > 0) {
        ASSERT_LT(prepared.pixels[j - 1], prepared.pixels[j]);
      }
    }
    for (int trial = 0; trial < 20; ++trial) {
      for (int i = 0; i < n; ++i) {
        const double u = rng.uniform();
        simulated[i] = u < 0.05 ? INFINITY : static_cast<float>(rng.uniform(0.05, 9.0));
      }
      const double raw = model.log_likelihood(measured.data(), simulated.data(), n);
      EXPECT_EQ(model.log_likelihood(prepared, simulated.data()), raw) << beta;
    }
  }
}

TEST(Likelihood, SkipsPixelsWithoutReturn) {
  const InverseDepthLikelihood model(untempered());
  const std::vector<float> measured = {
      std::numeric_limits<float>::quiet_NaN(), 0.0f, -1.0f, 0.49f, 8.01f,
      std::numeric_limits<float>::infinity()};
  const std::vector<float> simulated(measured.size(), 2.0f);
  EXPECT_EQ(model.log_likelihood(measured.data(), simulated.data(), int(measured.size())), 0.0);
  EXPECT_EQ(model.log_likelihood(nullptr, nullptr, 0), 0.0);

  // Mixed with valid pixels only the valid ones count; bounds d_min and d_max are valid.
  const std::vector<float> mixed = {2.0f, std::numeric_limits<float>::quiet_NaN(), 0.5f, 0.0f,
                                    8.0f};
  const std::vector<float> sim = {2.5f, 1.0f, 0.7f, 3.0f, 4.0f};
  const double expected = model.pixel_log_likelihood(1.0 / 2.0, 1.0 / 2.5) +
                          model.pixel_log_likelihood(1.0 / 0.5, 1.0 / double(0.7f)) +
                          model.pixel_log_likelihood(1.0 / 8.0, 1.0 / 4.0);
  EXPECT_NEAR(model.log_likelihood(mixed.data(), sim.data(), 5), expected, 1e-13);
  EXPECT_TRUE(model.valid_measured_depth(0.5));
  EXPECT_FALSE(model.valid_measured_depth(kNaN));
  EXPECT_THROW(model.log_likelihood(nullptr, nullptr, 3), std::invalid_argument);
  EXPECT_THROW(model.log_likelihood(mixed.data(), sim.data(), -1), std::invalid_argument);
}

TEST(Likelihood, MissReadsOneOverDmax) {
  const InverseDepthLikelihood model(untempered());
  EXPECT_EQ(model.simulated_inverse_depth(kInf), 1.0 / 8.0);
  EXPECT_EQ(model.simulated_inverse_depth(kNaN), 1.0 / 8.0);
  EXPECT_EQ(model.simulated_inverse_depth(8.5), 1.0 / 8.0);
  EXPECT_EQ(model.simulated_inverse_depth(0.0), 1.0 / 8.0);
  EXPECT_EQ(model.simulated_inverse_depth(4.0), 0.25);
  EXPECT_EQ(model.simulated_inverse_depth(0.25), 4.0);  // nearer than d_min is still a hit
  const double expected = model.pixel_log_likelihood(1.0 / 3.0, 1.0 / 8.0);
  for (double miss : {kInf, kNaN, 9.0, 100.0, 0.0, -1.0}) {
    EXPECT_NEAR(one_pixel(model, 3.0, miss), expected, 1e-14) << miss;
  }
}

TEST(Likelihood, TemperingScalesTheSum) {
  LikelihoodParams p = untempered();
  const InverseDepthLikelihood plain(p);
  p.tempering = 0.25;
  const InverseDepthLikelihood tempered(p);
  const std::vector<float> measured = {1.0f, 2.0f, 3.0f, 5.0f};
  const std::vector<float> simulated = {1.1f, 2.5f, INFINITY, 0.6f};
  const double sum = plain.log_likelihood(measured.data(), simulated.data(), 4);
  EXPECT_LT(sum, 0.0);
  EXPECT_NEAR(tempered.log_likelihood(measured.data(), simulated.data(), 4), 0.25 * sum, 1e-15);
}

// c_r(ẑ) (eq. 2.1) grows as ẑ → 0: the model believes that a normal as wide as σ loses a far
// surface's returns beyond d_max, so a valid far return counts for more. With σ far wider than a
// depth camera's noise (which is what a robust σ is), that reward makes a camera moved back, whose
// surfaces all look farther, score better than the true pose. A view of a wall 2.5 m away
// (90 pixels) and one 7 m away (210), measured exactly; the camera is moved back by δ along its
// axis: with the default σ² = 0.01 the best δ is 3 cm behind the true pose (replays of a
// perfect world, the office map rendered with perfect VO, measured the same: the estimate 2.8 cm
// behind the camera on average), with σ² = 0.003 (the real-depth calibration) at most 2 mm
// (docs/measurement_model.md, "A wide normal's truncation").
TEST(Likelihood, AWideNormalPullsTheCameraBackThroughItsTruncation) {
  auto best_shift_mm = [](const LikelihoodParams& p) {
    const InverseDepthLikelihood model(p);
    std::vector<float> measured(300), simulated(300);
    int best = 0;
    double best_log_likelihood = -kInf;
    for (int shift_mm = -100; shift_mm <= 100; ++shift_mm) {
      for (int i = 0; i < 300; ++i) {
        const double depth_m = i < 90 ? 2.5 : 7.0;
        measured[static_cast<std::size_t>(i)] = static_cast<float>(depth_m);
        simulated[static_cast<std::size_t>(i)] = static_cast<float>(depth_m + 1e-3 * shift_mm);
      }
      const double ll = model.log_likelihood(measured.data(), simulated.data(), 300);
      if (ll > best_log_likelihood) {
        best_log_likelihood = ll;
        best = shift_mm;
      }
    }
    return best;
  };
  LikelihoodParams sharp = untempered();
  sharp.sigma2 = 0.003;
  EXPECT_GE(best_shift_mm(untempered()), 20);
  EXPECT_LE(std::abs(best_shift_mm(sharp)), 2);
}

TEST(Likelihood, BetaExtremesUseExactPath) {
  LikelihoodParams p = seed_params();
  p.beta = 1.0;  // normal only
  const InverseDepthLikelihood normal_only(p);
  EXPECT_FALSE(normal_only.uses_lookup_table());
  const double z = 0.5, z_hat = 0.6;
  const double sigma = std::sqrt(0.1);
  const double expected = std::log(truncation_normaliser(z_hat, sigma, 2.0)) -
                          (z - z_hat) * (z - z_hat) / 0.2 - std::log(sigma * std::sqrt(2 * M_PI));
  EXPECT_NEAR(normal_only.pixel_log_likelihood(z, z_hat), expected, 1e-14);
  EXPECT_NEAR(one_pixel(normal_only, 2.0, 1.0 / 0.6), expected, 1e-7);  // float depth rounding
  p.beta = 0.0;                                                         // uniform only
  const InverseDepthLikelihood uniform_only(p);
  EXPECT_NEAR(one_pixel(uniform_only, 2.0, 7.0), std::log(0.5), 1e-15);
}

TEST(Likelihood, RejectsBadParameters) {
  auto make = [](auto tweak) {
    LikelihoodParams p;
    tweak(p);
    return InverseDepthLikelihood(p);
  };
  EXPECT_THROW(make([](LikelihoodParams& p) { p.sigma2 = 0.0; }), std::invalid_argument);
  EXPECT_THROW(make([](LikelihoodParams& p) { p.beta = 1.5; }), std::invalid_argument);
  EXPECT_THROW(make([](LikelihoodParams& p) { p.d_min = 0.0; }), std::invalid_argument);
  EXPECT_THROW(make([](LikelihoodParams& p) { p.d_max = 0.4; }), std::invalid_argument);
  EXPECT_THROW(make([](LikelihoodParams& p) { p.tempering = -1.0; }), std::invalid_argument);
  EXPECT_THROW(make([](LikelihoodParams& p) { p.sigma2 = kNaN; }), std::invalid_argument);
}

TEST(NormalizeLogWeights, HugeNegativeValues) {
  std::vector<double> weights;
  // −1e6 and −1e6 − 2 are exact doubles: weights 1/(1 + e⁻²) and e⁻²/(1 + e⁻²).
  const double log_sum = normalize_log_weights({-1e6, -1e6 - 2.0, -1e300}, weights);
  ASSERT_EQ(weights.size(), 3u);
  const double e2 = std::exp(-2.0);
  EXPECT_NEAR(weights[0], 1.0 / (1.0 + e2), 1e-15);
  EXPECT_NEAR(weights[1], e2 / (1.0 + e2), 1e-15);
  EXPECT_EQ(weights[2], 0.0);
  EXPECT_NEAR(log_sum, -1e6 + std::log1p(e2), 1e-9);
  EXPECT_NEAR(weights[0] + weights[1] + weights[2], 1.0, 1e-15);

  // Equal values: uniform, log-sum = v + log n.
  EXPECT_NEAR(normalize_log_weights({-5e5, -5e5, -5e5, -5e5}, weights), -5e5 + std::log(4.0), 1e-9);
  for (double w : weights) EXPECT_NEAR(w, 0.25, 1e-15);
}

TEST(NormalizeLogWeights, DegenerateInputs) {
  std::vector<double> weights = {1.0, 2.0};
  EXPECT_EQ(normalize_log_weights({}, weights), -kInf);
  EXPECT_TRUE(weights.empty());

  EXPECT_EQ(normalize_log_weights({-kInf, -kInf, -kInf}, weights), -kInf);
  for (double w : weights) EXPECT_NEAR(w, 1.0 / 3.0, 1e-15);

  normalize_log_weights({kNaN, -2.0, -kInf}, weights);
  EXPECT_EQ(weights[0], 0.0);
  EXPECT_EQ(weights[1], 1.0);
  EXPECT_EQ(weights[2], 0.0);

  EXPECT_EQ(normalize_log_weights({kInf, 0.0, kInf}, weights), kInf);
  EXPECT_EQ(weights[0], 0.5);
  EXPECT_EQ(weights[1], 0.0);
  EXPECT_EQ(weights[2], 0.5);
}

// Hot-path timing: one 20×15 image (300 pixels, ~5% without return) per particle.
