#pragma once
/// \file likelihood.hpp
/// The per-pixel inverse-depth measurement model of SPEC §2 (seed eq. 1.1, 1.2):
///   p(z | ẑ) = β · c_r(ẑ) · N(z; ẑ, σ²) + (1 − β) · U(z; 0, z_max),   z_max = 1 / d_min.
#include <vector>

namespace raymcl {

struct LikelihoodParams {
  double sigma2 = 0.1;      ///< Variance σ² of the inverse-depth normal, (1/m)². Seed value 0.1.
  double beta = 0.01;       ///< Weight β of the normal against the uniform floor. Seed value 0.01.
  double d_min = 0.5;       ///< Nearest valid depth (m); sets z_max = 1/d_min.
  double d_max = 8.0;       ///< Farthest valid depth (m); a simulated miss reads ẑ = 1/d_max.
  double tempering = 1.0;   ///< Exponent applied to the per-particle log-likelihood sum.
};

/// c_r(ẑ) = 1 / (Φ((z_max − ẑ)/σ) − Φ(−ẑ/σ)): normalises N(·; ẑ, σ²) truncated to [0, z_max].
double truncation_normaliser(double z_hat, double sigma, double z_max);

class InverseDepthLikelihood {
 public:
  explicit InverseDepthLikelihood(const LikelihoodParams& params = {});

  const LikelihoodParams& params() const { return params_; }
  double z_max() const { return z_max_; }

  /// Simulated inverse depth from a ray-cast optical depth: 1/d, or 1/d_max when d is +inf,
  /// NaN or beyond d_max (SPEC §2: a miss within range reads 1/d_max).
  double simulated_inverse_depth(double depth_m) const;

  /// log p(z | ẑ) for one pixel with measured inverse depth z and simulated inverse depth ẑ.
  double pixel_log_likelihood(double z, double z_hat) const;

  /// Σ_i log p_i × tempering over n pixels. measured_depth_m[i] is NaN (or outside
  /// [d_min, d_max]) for a pixel with no return: it is skipped. simulated_depth_m as returned by
  /// the ray caster (+inf for a miss). Summation is pairwise-safe in double.
  double log_likelihood(const float* measured_depth_m, const float* simulated_depth_m, int n) const;

 private:
  LikelihoodParams params_;
  double sigma_ = 0.0;
  double z_max_ = 0.0;
  double log_uniform_term_ = 0.0;  ///< log((1 − β) / z_max)
};

/// Normalises log weights in place with log-sum-exp into weights summing to 1; returns the
/// log of the sum of exp(log_weights) (the log mean likelihood + log n, for recovery).
double normalize_log_weights(const std::vector<double>& log_weights, std::vector<double>& weights);

}  // namespace raymcl
