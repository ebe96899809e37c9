#pragma once
/// \file likelihood.hpp
/// The per-pixel inverse-depth measurement model of docs/measurement_model.md (Fallon et al.
/// eq. 1.1, 1.2):
///   p(z | ẑ) = β · c_r(ẑ) · N(z; ẑ, σ²) + (1 − β) · U(z; 0, z_max),   z_max = 1 / d_min.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace raymcl {

/// Preconditions, checked by InverseDepthLikelihood (std::invalid_argument): sigma2 > 0,
/// 0 ≤ beta ≤ 1, 0 < d_min < d_max, tempering ≥ 0; all finite.
struct LikelihoodParams {
  double sigma2 = 0.01;  ///< Variance σ² of the inverse-depth normal, (1/m)². Fallon et al.: 0.1;
                         ///< 0.01 chosen by measured accuracy on simulated data (README "Tuning").
  double beta = 0.2;   ///< Weight β of the normal against the uniform floor. Fallon et al.: 0.01;
                       ///< 0.2 chosen with sigma2 (README "Tuning").
  double d_min = 0.5;  ///< Nearest valid depth (m); sets z_max = 1/d_min.
  double d_max = 8.0;  ///< Farthest valid depth (m); a simulated miss reads ẑ = 1/d_max.
  double tempering = 1.0;  ///< Exponent applied to the per-particle log-likelihood sum.
};

/// c_r(ẑ) = 1 / (Φ((z_max − ẑ)/σ) − Φ(−ẑ/σ)): normalises N(·; ẑ, σ²) truncated to [0, z_max].
/// Preconditions: σ > 0, z_max > 0. Far outside [0, z_max] the result overflows to +inf; use
/// log_truncation_normaliser there.
double truncation_normaliser(double z_hat, double sigma, double z_max);

/// log c_r(ẑ), finite for every finite ẑ (tails handled in log space, no underflow).
double log_truncation_normaliser(double z_hat, double sigma, double z_max);

class InverseDepthLikelihood {
 public:
  explicit InverseDepthLikelihood(const LikelihoodParams& params = {});

  const LikelihoodParams& params() const { return params_; }
  double z_max() const { return z_max_; }

  /// Simulated inverse depth from a ray-cast optical depth: 1/d, or 1/d_max when d is +inf,
  /// NaN, ≤ 0 or beyond d_max (docs/measurement_model.md: a miss within range reads 1/d_max). A hit
  /// nearer than d_min is kept (ẑ > z_max): the truncated normal then piles up at z_max, as the
  /// formula says.
  double simulated_inverse_depth(double depth_m) const;

  /// log p(z | ẑ) for one pixel with measured inverse depth z and simulated inverse depth ẑ:
  /// the exact reference (erfc-based c_r, log-sum-exp of the two terms); no skipping here.
  double pixel_log_likelihood(double z, double z_hat) const;

  /// True when a measured depth (m) is scored: finite and within [d_min, d_max].
  bool valid_measured_depth(double depth_m) const {
    return depth_m >= params_.d_min && depth_m <= params_.d_max;
  }

  /// True when log_likelihood uses the cubic lookup table for log c_r (false when σ is so small
  /// against the range that the table would be too large; then c_r is computed exactly).
  bool uses_lookup_table() const { return !log_gain_table_.empty(); }

  /// Σ_i log p_i × tempering over n pixels. measured_depth_m[i] is NaN (or outside
  /// [d_min, d_max]) for a pixel with no return: it is skipped. simulated_depth_m as returned by
  /// the ray caster (+inf for a miss; a non-positive depth is also read as a miss). Summation is
  /// compensated (Neumaier) in double. This is the hot path: log c_r(ẑ) comes from a cubic
  /// Hermite table over ẑ ∈ [1/d_max, z_max] (exact outside it), equal to the exact formula to
  /// ~1e-13 absolute in log p (tested: < 1e-9 relative required). Precondition: n ≥ 0, pointers
  /// non-null when n > 0 (std::invalid_argument). Thread-safe (const, no shared state).
  double log_likelihood(const float* measured_depth_m, const float* simulated_depth_m, int n) const;

  /// A measured image prepared once per frame for scoring many simulated images against it:
  /// the pixels that are scored (a valid return), ascending, with their inverse depths, so that
  /// no particle repeats the validity test and the division on the measured side.
  struct Prepared {
    std::vector<int> pixels;  ///< Indices of the scored pixels into the n-pixel image, ascending.
    std::vector<double> z;    ///< Measured inverse depth 1/d of each (1/m).
    int image_pixels = 0;     ///< n of the image it was prepared from.
    std::size_t size() const { return pixels.size(); }
  };
  /// Prepares measured_depth_m[0 .. n) (same preconditions as log_likelihood), reusing `out`'s
  /// storage.
  void prepare(const float* measured_depth_m, int n, Prepared& out) const;
  /// log_likelihood(measured_depth_m, simulated_depth_m, n) bit for bit, for the image
  /// `measured` was prepared from: simulated_depth_m has measured.image_pixels values, of which
  /// the scored ones are read. Thread-safe; no allocation.
  double log_likelihood(const Prepared& measured, const float* simulated_depth_m) const;

  /// How much of the image the normal term explains: the mean over the scored pixels of its
  /// posterior responsibility r = β·c_r·N / (β·c_r·N + (1 − β)·U), each divided by the r of a
  /// perfect match (z = ẑ), so that a perfect image gives 1 whatever β and σ are
  /// (docs/measurement_model.md eq. 2.3); in [0, 1], 0 when no pixel is scored. How well one
  /// simulated image fits, independent of how many pixels had a return: what the recovery
  /// monitor watches. Only the scored pixels whose image index i has excluded[i] == 0 count
  /// (excluded: one entry per image pixel, or null for all); `judged` receives how many those
  /// are, and the fraction is 0 when none is left.
  double explained_fraction(const Prepared& measured, const float* simulated_depth_m,
                            const std::uint8_t* excluded, int& judged) const;

 private:
  struct Accumulator;
  /// Scores m ≤ 256 pixels (inverse depth z[j] measured, depth s[j] simulated) into `acc`.
  void score_block(const double* z, const float* s, int m, Accumulator& acc) const;
  double finish(Accumulator& acc) const;

  /// g(ẑ) = log(β·c_r(ẑ)/(σ√(2π))) − log((1 − β)/z_max): the log gain of the normal term's
  /// peak over the uniform floor, so that log p = log_uniform_term_ + softplus(g − (z−ẑ)²/2σ²).
  /// Computed exactly here; the hot path reads it from log_gain_table_.
  double log_gain_exact(double z_hat) const;

  struct CubicSegment {
    double c0, c1, c2, c3;  ///< g on a segment = c0 + t(c1 + t(c2 + t·c3)), t ∈ [0, 1].
  };

  LikelihoodParams params_;
  double sigma_ = 0.0;
  double z_max_ = 0.0;
  double log_uniform_term_ = 0.0;             ///< log((1 − β) / z_max)
  double log_normal_peak_ = 0.0;              ///< log(β / (σ√(2π)))
  double inv_two_sigma2_ = 0.0;               ///< 1 / (2σ²)
  double z_hat_miss_ = 0.0;                   ///< 1 / d_max
  std::vector<CubicSegment> log_gain_table_;  ///< Empty when β ∈ {0, 1} or σ too small.
  double table_lo_ = 0.0, table_hi_ = 0.0, table_inv_step_ = 0.0;
  // Upper bound on δ for a hit nearer than d_min (ẑ > z_max, beyond the table), see score_block:
  // δ ≤ near_bound_const_ + (a + near_bound_w_)²/2 − (z − ẑ)²/2σ², a = (ẑ − z_max)/σ.
  double inv_sigma_ = 0.0, near_bound_w_ = 0.0, near_bound_const_ = 0.0;
};

/// Normalises log weights in place with log-sum-exp into weights summing to 1; returns the
/// log of the sum of exp(log_weights) (the log mean likelihood + log n, for recovery).
/// Edge cases: empty input → empty weights, returns −inf. NaN entries count as −inf (weight 0).
/// All entries −inf (no particle explains the data at all) → uniform weights 1/n, returns −inf.
/// Entries +inf share the whole weight equally, returns +inf.
double normalize_log_weights(const std::vector<double>& log_weights, std::vector<double>& weights);

}  // namespace raymcl
