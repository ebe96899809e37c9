#include "raymcl/resampling.hpp"

#include <cmath>
#include <stdexcept>

namespace raymcl {

double effective_sample_size(const std::vector<double>& weights) {
  double sum_squares = 0.0;
  for (double w : weights) sum_squares += w * w;
  return sum_squares > 0.0 ? 1.0 / sum_squares : 0.0;
}

std::vector<std::size_t> low_variance_resample(const std::vector<double>& weights,
                                               std::size_t n_out, double u0) {
  if (weights.empty()) throw std::invalid_argument("low_variance_resample: no weights");
  if (!(u0 >= 0.0 && u0 < 1.0))
    throw std::invalid_argument("low_variance_resample: u0 not in [0, 1)");
  double total = 0.0;
  std::size_t last_positive = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const double w = weights[i];
    if (!(w >= 0.0) || !std::isfinite(w)) {
      throw std::invalid_argument("low_variance_resample: weights must be finite and >= 0");
    }
    total += w;
    if (w > 0.0) last_positive = i;
  }
  if (!(std::abs(total - 1.0) <= 1e-6)) {
    throw std::invalid_argument("low_variance_resample: weights must sum to 1");
  }

  // Probabilistic Robotics, Table 4.4: one random offset r = u0/M, comb points U_m = r + m/M,
  // index advanced while U_m exceeds the cumulative weight c. Scaling the comb by the actual
  // total keeps every U_m below the final c in exact arithmetic; the bound on i guards rounding.
  std::vector<std::size_t> indices(n_out);
  const double spacing = total / static_cast<double>(n_out);
  std::size_t i = 0;
  double cumulative = weights[0];
  for (std::size_t m = 0; m < n_out; ++m) {
    const double u = (u0 + static_cast<double>(m)) * spacing;
    while (u >= cumulative && i < last_positive) cumulative += weights[++i];
    indices[m] = i;
  }
  return indices;
}

}  // namespace raymcl
