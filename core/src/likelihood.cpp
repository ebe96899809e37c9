#include "raymcl/likelihood.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace raymcl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrtHalf = 0.70710678118654752440;      // 1/√2
constexpr double kLogSqrtPi = 0.57236494292470008707;     // log √π
constexpr double kLogSqrtTwoPi = 0.91893853320467274178;  // log √(2π)

/// log erfc(x), finite wherever the true value is: erfc itself underflows (and loses relative
/// precision in the subnormal range) beyond x ≈ 26, so there the asymptotic series
/// erfc(x) = e^{−x²}/(x√π) · Σ_k (−1)^k (2k−1)!!/(2x²)^k is summed in log space
/// (Abramowitz & Stegun 7.1.23). Seven terms reach double precision for x ≥ 25.
double log_erfc(double x) {
  if (x < 25.0) return std::log(std::erfc(x));
  const double r = 1.0 / (2.0 * x * x);
  double term = 1.0, series = 1.0;
  for (int k = 1; k <= 8; ++k) {
    term *= -(2.0 * k - 1.0) * r;
    series += term;
  }
  return -x * x - std::log(x) - kLogSqrtPi + std::log(series);
}

/// log Q(x) with Q(x) = 1 − Φ(x) = erfc(x/√2)/2, the upper standard-normal tail.
double log_upper_tail(double x) { return log_erfc(x * kSqrtHalf) - M_LN2; }

/// log(Φ(hi) − Φ(lo)) for lo < hi, accurate in all three placements of the interval: both
/// bounds in the upper tail (difference of two small tails, in log space), both in the lower
/// tail (mirror image), or straddling 0 (one minus two tails, each below 1/2).
double log_normal_mass(double lo, double hi) {
  if (lo >= 0.0) {
    const double log_q_lo = log_upper_tail(lo);
    const double log_q_hi = log_upper_tail(hi);
    return log_q_lo + std::log1p(-std::exp(log_q_hi - log_q_lo));
  }
  if (hi <= 0.0) return log_normal_mass(-hi, -lo);
  const double tails = 0.5 * std::erfc(-lo * kSqrtHalf) + 0.5 * std::erfc(hi * kSqrtHalf);
  return std::log1p(-tails);
}

/// 1 / (1 + e^−x) without overflow for large |x|.
double logistic(double x) {
  return x >= 0.0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x));
}

/// Standard-normal density.
double std_normal_pdf(double x) { return std::exp(-0.5 * x * x - kLogSqrtTwoPi); }

void check_params(const LikelihoodParams& p) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("LikelihoodParams: " + what);
  };
  if (!(std::isfinite(p.sigma2) && p.sigma2 > 0.0)) fail("sigma2 must be finite and > 0");
  if (!(p.beta >= 0.0 && p.beta <= 1.0)) fail("beta must be in [0, 1]");
  if (!(std::isfinite(p.d_min) && p.d_min > 0.0)) fail("d_min must be finite and > 0");
  if (!(std::isfinite(p.d_max) && p.d_max > p.d_min)) fail("d_max must be finite and > d_min");
  if (!(std::isfinite(p.tempering) && p.tempering >= 0.0)) fail("tempering must be finite, >= 0");
}

/// Lookup-table resolution: segment length σ/kSegmentsPerSigma. Cubic Hermite error is
/// ~h⁴·|g''''|/384 with |g''''| ~ 1/σ⁴, so σ/256 gives ~1e-12 (the test measures it).
constexpr double kSegmentsPerSigma = 256.0;
/// Beyond this the table would stop fitting in cache; c_r is then computed exactly.
constexpr double kMaxTableSegments = 65536.0;

}  // namespace

double log_truncation_normaliser(double z_hat, double sigma, double z_max) {
  if (!(sigma > 0.0) || !(z_max > 0.0)) {
    throw std::invalid_argument("truncation_normaliser: sigma and z_max must be > 0");
  }
  // docs/measurement_model.md: c_r = 1 / (Φ((z_max − ẑ)/σ) − Φ(−ẑ/σ)).
  return -log_normal_mass(-z_hat / sigma, (z_max - z_hat) / sigma);
}

double truncation_normaliser(double z_hat, double sigma, double z_max) {
  return std::exp(log_truncation_normaliser(z_hat, sigma, z_max));
}

InverseDepthLikelihood::InverseDepthLikelihood(const LikelihoodParams& params) : params_(params) {
  check_params(params_);
  sigma_ = std::sqrt(params_.sigma2);
  z_max_ = 1.0 / params_.d_min;
  z_hat_miss_ = 1.0 / params_.d_max;
  inv_two_sigma2_ = 0.5 / params_.sigma2;
  // log(0) = −inf is intended for β = 1 (no uniform floor) and β = 0 (no normal term).
  log_uniform_term_ = std::log1p(-params_.beta) - std::log(z_max_);
  log_normal_peak_ = std::log(params_.beta) - std::log(sigma_) - kLogSqrtTwoPi;

  inv_sigma_ = 1.0 / sigma_;
  near_bound_w_ = std::min(z_max_ / sigma_, 1.0);
  near_bound_const_ =
      log_normal_peak_ - log_uniform_term_ + kLogSqrtTwoPi - std::log(near_bound_w_);

  // The table needs a finite g; β ∈ {0, 1} makes g ±inf, so those take the exact path.
  const bool finite_gain = params_.beta > 0.0 && params_.beta < 1.0;
  const double range = z_max_ - z_hat_miss_;
  const double segments = std::ceil(range / sigma_ * kSegmentsPerSigma);
  if (!finite_gain || segments > kMaxTableSegments) return;

  // Cubic Hermite segments from exact values and exact derivatives of g. With
  // D(ẑ) = Φ((z_max − ẑ)/σ) − Φ(−ẑ/σ): d log c_r / dẑ = (φ((z_max − ẑ)/σ) − φ(−ẑ/σ)) / (σ D).
  const int n = std::max(1, static_cast<int>(segments));
  table_lo_ = z_hat_miss_;
  table_hi_ = z_max_;
  const double step = range / n;
  table_inv_step_ = 1.0 / step;
  auto value_and_slope = [&](double z_hat, double& g, double& dg) {
    const double hi = (z_max_ - z_hat) / sigma_, lo = -z_hat / sigma_;
    const double log_mass = log_normal_mass(lo, hi);
    g = log_normal_peak_ - log_mass - log_uniform_term_;
    dg = (std_normal_pdf(hi) - std_normal_pdf(lo)) / (sigma_ * std::exp(log_mass));
  };
  log_gain_table_.resize(static_cast<std::size_t>(n));
  double g0 = 0.0, d0 = 0.0;
  value_and_slope(table_lo_, g0, d0);
  for (int i = 0; i < n; ++i) {
    const double z1 = (i + 1 == n) ? table_hi_ : table_lo_ + (i + 1) * step;
    double g1 = 0.0, d1 = 0.0;
    value_and_slope(z1, g1, d1);
    // Hermite basis in t ∈ [0, 1]; slopes scaled by the segment length.
    const double m0 = d0 * step, m1 = d1 * step;
    log_gain_table_[static_cast<std::size_t>(i)] = {g0, m0, 3.0 * (g1 - g0) - 2.0 * m0 - m1,
                                                    2.0 * (g0 - g1) + m0 + m1};
    g0 = g1;
    d0 = d1;
  }
}

double InverseDepthLikelihood::simulated_inverse_depth(double depth_m) const {
  // docs/measurement_model.md: a ray that hits nothing within d_max reads 1/d_max. NaN and +inf
  // fail the test; a non-positive depth is no valid hit either.
  return (depth_m > 0.0 && depth_m <= params_.d_max) ? 1.0 / depth_m : z_hat_miss_;
}

double InverseDepthLikelihood::log_gain_exact(double z_hat) const {
  return log_normal_peak_ + log_truncation_normaliser(z_hat, sigma_, z_max_) - log_uniform_term_;
}

double InverseDepthLikelihood::pixel_log_likelihood(double z, double z_hat) const {
  // docs/measurement_model.md: log(β c_r N + (1 − β) U) as a log-sum-exp of the two terms' logs.
  const double d = z - z_hat;
  const double log_normal_term =
      log_normal_peak_ + log_truncation_normaliser(z_hat, sigma_, z_max_) - d * d * inv_two_sigma2_;
  const double hi = std::max(log_normal_term, log_uniform_term_);
  const double lo = std::min(log_normal_term, log_uniform_term_);
  if (hi == -kInf) return -kInf;
  return hi + std::log1p(std::exp(lo - hi));
}

namespace {

/// Neumaier's compensated summation (Neumaier 1974): error O(ε) independent of the count.
struct CompensatedSum {
  double sum = 0.0, compensation = 0.0;
  void add(double x) {
    const double t = sum + x;
    compensation += (std::abs(sum) >= std::abs(x)) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + compensation; }
};

/// Pixels per partial product in the fast path: each factor is ≤ 2, so 2⁵¹² stays finite.
constexpr int kProductBlock = 512;
/// Pixels scored per pass of score_block (stack buffers).
constexpr int kBlock = 256;
/// Beyond |δ| = 37, e^{−|δ|} < 2⁻⁵³ and 1 + e^{−|δ|} rounds to exactly 1: the exp is skipped
/// without changing a bit of the product.
constexpr double kNegligibleDelta = 37.0;
/// A near hit whose bound on δ is below this is certainly negligible (δ < −37 with room for the
/// rounding of the bound itself): its exact log c_r (two erfc, several logs) is not needed.
constexpr double kNegligibleBound = -45.0;

}  // namespace

struct InverseDepthLikelihood::Accumulator {
  CompensatedSum total, positive_parts;
  double product = 1.0;
  int scored = 0, in_block = 0;
};

void InverseDepthLikelihood::score_block(const double* z, const float* s, int m,
                                         Accumulator& acc) const {
  // log p_i = log_uniform_term_ + softplus(δ_i), δ_i = g(ẑ_i) − (z_i − ẑ_i)²/(2σ²), and
  // softplus(δ) = max(δ, 0) + log(1 + e^{−|δ|}). The logs of the factors (1 + e^{−|δ|}) ∈ (1, 2]
  // are taken once per block of their product: one exp per pixel and one log per block,
  // with the product's rounding (~n ulp relative) far below the 1e-9 budget.
  // Three passes: δ per pixel (independent), the exps (independent), then the order-dependent
  // sums in pixel order, so the result does not depend on how the passes are scheduled.
  const double d_max = params_.d_max;
  const CubicSegment* table = log_gain_table_.data();
  const int last = static_cast<int>(log_gain_table_.size()) - 1;
  double delta[kBlock], factor[kBlock];
  for (int j = 0; j < m; ++j) {
    const double simulated = s[j];
    const double z_hat = (simulated > 0.0 && simulated <= d_max) ? 1.0 / simulated : z_hat_miss_;
    const double d = z[j] - z_hat;
    const double misfit = d * d * inv_two_sigma2_;
    if (z_hat >= table_lo_ && z_hat <= table_hi_) {
      // g(ẑ) from the cubic table (written out here: this loop is the hot path).
      const double x = (z_hat - table_lo_) * table_inv_step_;
      const int i = std::min(static_cast<int>(x), last);
      const double t = x - i;
      const CubicSegment& c = table[i];
      delta[j] = c.c0 + t * (c.c1 + t * (c.c2 + t * c.c3)) - misfit;
    } else {
      // A hit nearer than d_min (ẑ > z_max; ẑ ≥ 1/d_max always). With a = (ẑ − z_max)/σ,
      // b = ẑ/σ and w = min(b − a, 1): Φ((z_max−ẑ)/σ) − Φ(−ẑ/σ) = Q(a) − Q(b) ≥ w·φ(a + w), so
      // log c_r ≤ (a + w)²/2 + log √(2π) − log w, which bounds δ. Far from the measurement the
      // bound is hugely negative and the pixel contributes exactly log_uniform_term_.
      const double a = (z_hat - z_max_) * inv_sigma_ + near_bound_w_;
      const double bound = near_bound_const_ + 0.5 * a * a - misfit;
      delta[j] = bound < kNegligibleBound ? -std::numeric_limits<double>::infinity()
                                          : log_gain_exact(z_hat) - misfit;
    }
  }
  for (int j = 0; j < m; ++j) {
    const double magnitude = std::abs(delta[j]);
    factor[j] = magnitude < kNegligibleDelta ? std::exp(-magnitude) : 0.0;
  }
  // Locals, not acc's members: the compiler cannot keep those in registers across the stores.
  CompensatedSum positive_parts = acc.positive_parts;
  double product = acc.product;
  int in_block = acc.in_block;
  for (int j = 0; j < m; ++j) {
    positive_parts.add(std::max(delta[j], 0.0));
    product *= 1.0 + factor[j];
    if (++in_block == kProductBlock) {
      acc.total.add(std::log(product));
      product = 1.0;
      in_block = 0;
    }
  }
  acc.positive_parts = positive_parts;
  acc.product = product;
  acc.in_block = in_block;
  acc.scored += m;
}

double InverseDepthLikelihood::finish(Accumulator& acc) const {
  acc.total.add(std::log(acc.product));
  acc.total.add(acc.positive_parts.value());
  acc.total.add(log_uniform_term_ * acc.scored);
  const double sum = acc.total.value();
  return params_.tempering == 1.0 ? sum : params_.tempering * sum;
}

double InverseDepthLikelihood::log_likelihood(const float* measured_depth_m,
                                              const float* simulated_depth_m, int n) const {
  if (n < 0) throw std::invalid_argument("log_likelihood: n must be >= 0");
  if (n > 0 && (measured_depth_m == nullptr || simulated_depth_m == nullptr)) {
    throw std::invalid_argument("log_likelihood: null image");
  }
  const double d_min = params_.d_min, d_max = params_.d_max;

  if (!uses_lookup_table()) {
    // β ∈ {0, 1} (one term absent) or a σ too small for the table: the exact reference.
    CompensatedSum total;
    for (int i = 0; i < n; ++i) {
      const double measured = measured_depth_m[i];
      if (!(measured >= d_min && measured <= d_max))
        continue;  // docs/measurement_model.md: no return
      total.add(
          pixel_log_likelihood(1.0 / measured, simulated_inverse_depth(simulated_depth_m[i])));
    }
    const double sum = total.value();
    return params_.tempering == 1.0 ? sum : params_.tempering * sum;
  }
  // Gathers the scored pixels into blocks: the same kernel, so the same bits, as the prepared path.
  Accumulator acc;
  double z[kBlock];
  float s[kBlock];
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const double measured = measured_depth_m[i];
    // docs/measurement_model.md: no return (0, NaN, outside [d_min, d_max]) contributes nothing.
    if (!(measured >= d_min && measured <= d_max)) continue;
    z[m] = 1.0 / measured;
    s[m] = simulated_depth_m[i];
    if (++m == kBlock) {
      score_block(z, s, m, acc);
      m = 0;
    }
  }
  score_block(z, s, m, acc);
  return finish(acc);
}

void InverseDepthLikelihood::prepare(const float* measured_depth_m, int n, Prepared& out) const {
  if (n < 0) throw std::invalid_argument("prepare: n must be >= 0");
  if (n > 0 && measured_depth_m == nullptr) throw std::invalid_argument("prepare: null image");
  out.pixels.clear();
  out.z.clear();
  out.image_pixels = n;
  for (int i = 0; i < n; ++i) {
    const double measured = measured_depth_m[i];
    if (!(measured >= params_.d_min && measured <= params_.d_max)) continue;
    out.pixels.push_back(i);
    out.z.push_back(1.0 / measured);
  }
}

double InverseDepthLikelihood::log_likelihood(const Prepared& measured,
                                              const float* simulated_depth_m) const {
  const int m = static_cast<int>(measured.size());
  if (m > 0 && simulated_depth_m == nullptr)
    throw std::invalid_argument("log_likelihood: null image");
  const int* pixels = measured.pixels.data();
  if (!uses_lookup_table()) {
    CompensatedSum total;
    for (int j = 0; j < m; ++j)
      total.add(pixel_log_likelihood(measured.z[j],
                                     simulated_inverse_depth(simulated_depth_m[pixels[j]])));
    const double sum = total.value();
    return params_.tempering == 1.0 ? sum : params_.tempering * sum;
  }
  Accumulator acc;
  float s[kBlock];
  for (int j = 0; j < m; j += kBlock) {
    const int count = std::min(kBlock, m - j);
    for (int k = 0; k < count; ++k) s[k] = simulated_depth_m[pixels[j + k]];
    score_block(measured.z.data() + j, s, count, acc);
  }
  return finish(acc);
}

double InverseDepthLikelihood::explained_fraction(const Prepared& measured,
                                                  const float* simulated_depth_m,
                                                  const std::uint8_t* excluded, int& judged) const {
  const int m = static_cast<int>(measured.size());
  judged = 0;
  if (m == 0) return 0.0;
  if (simulated_depth_m == nullptr) throw std::invalid_argument("explained_fraction: null image");
  double sum = 0.0;
  for (int j = 0; j < m; ++j) {
    if (excluded != nullptr && excluded[measured.pixels[j]] != 0) continue;
    ++judged;
    const double z_hat = simulated_inverse_depth(simulated_depth_m[measured.pixels[j]]);
    const double d = measured.z[j] - z_hat;
    // Responsibility of the normal term = logistic(log gain − misfit), eq. 2.3, relative to
    // that of a perfect match.
    const double gain = log_gain_exact(z_hat);
    sum += logistic(gain - d * d * inv_two_sigma2_) / logistic(gain);
  }
  return judged > 0 ? sum / judged : 0.0;
}

double normalize_log_weights(const std::vector<double>& log_weights, std::vector<double>& weights) {
  const std::size_t n = log_weights.size();
  weights.assign(n, 0.0);
  if (n == 0) return -kInf;
  double max_log = -kInf;
  for (double lw : log_weights) {
    if (lw > max_log) max_log = lw;  // NaN never compares greater: it counts as −inf.
  }
  if (max_log == -kInf) {
    // No particle explains the data at all: keep the cloud, uniformly weighted.
    std::fill(weights.begin(), weights.end(), 1.0 / static_cast<double>(n));
    return -kInf;
  }
  if (max_log == kInf) {
    std::size_t count = 0;
    for (double lw : log_weights) count += (lw == kInf);
    for (std::size_t i = 0; i < n; ++i) {
      weights[i] = (log_weights[i] == kInf) ? 1.0 / static_cast<double>(count) : 0.0;
    }
    return kInf;
  }
  // Log-sum-exp: shift by the maximum so the largest term is exactly 1 and nothing overflows.
  CompensatedSum total;
  for (std::size_t i = 0; i < n; ++i) {
    const double lw = log_weights[i];
    const double w = (lw >= -kInf) ? std::exp(lw - max_log) : 0.0;  // NaN → 0
    weights[i] = w;
    total.add(w);
  }
  const double sum = total.value();
  const double inv_sum = 1.0 / sum;
  for (double& w : weights) w *= inv_sum;
  return max_log + std::log(sum);
}

}  // namespace raymcl
