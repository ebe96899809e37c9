#pragma once
/// \file resampling.hpp
/// Effective sample size and low-variance (systematic) resampling.
#include <cstddef>
#include <vector>

namespace raymcl {

/// ESS = 1 / Σ w_i² for normalised weights (n for uniform, 1 for one-hot). Empty or all-zero
/// weights give 0.
double effective_sample_size(const std::vector<double>& weights);

/// Low-variance resampling (Thrun et al., Probabilistic Robotics, Table 4.4): n_out indices
/// drawn with the single offset u0 ∈ [0, 1) on a comb of spacing 1/n_out. Precondition: weights
/// normalised (sum 1 within 1e-6, finite, non-negative) and non-empty, u0 ∈ [0, 1); checked,
/// std::invalid_argument. The comb runs over the actual sum, so rounding in the cumulative sum
/// never walks past the last particle of positive weight. Index i is drawn floor(n_out·w_i) or
/// ceil(n_out·w_i) times (up to rounding), in ascending order.
std::vector<std::size_t> low_variance_resample(const std::vector<double>& weights,
                                               std::size_t n_out, double u0);

}  // namespace raymcl
