#include "raymcl/kld_resampler.hpp"

#include <algorithm>

#include "raymcl/resampling.hpp"

namespace raymcl {

std::size_t kld_count(const ParticleCloud& cloud, const KldParams& kld, int ceiling, double u0) {
  KldParams bounded = kld;
  bounded.n_max = std::max(kld.n_min, std::min(kld.n_max, ceiling));
  const auto teeth = static_cast<std::size_t>(bounded.n_max);
  const auto picked = low_variance_resample(cloud.weights, teeth, u0);
  KldHistogram histogram(bounded);
  std::size_t last = static_cast<std::size_t>(-1);
  for (const std::size_t index : picked) {
    if (index == last) continue;  // The comb is sorted: each distinct particle once.
    last = index;
    histogram.add(cloud.particles[index].T_map_body);
  }
  return static_cast<std::size_t>(kld_sample_size(histogram.occupied(), bounded));
}

ResampleResult kld_resample(ParticleCloud& cloud, const ResamplingParams& params, int ceiling,
                            RandomStream& rng) {
  const std::size_t n = cloud.size();
  const double comb_u0 = rng.uniform();
  const double resample_u0 = rng.uniform();
  const std::size_t target = params.adaptive ? kld_count(cloud, params.kld, ceiling, comb_u0) : n;
  const bool ess_low =
      effective_sample_size(cloud.weights) < params.ess_ratio * static_cast<double>(n);
  const bool count_off = params.adaptive && (target * 2 < n || target > 2 * n);
  if (!ess_low && !count_off) return {false, n};
  const auto indices = low_variance_resample(cloud.weights, target, resample_u0);
  std::vector<Particle> next(target);
  for (std::size_t i = 0; i < target; ++i) next[i] = cloud.particles[indices[i]];
  cloud.particles = std::move(next);
  cloud.reset_weights();
  return {true, target};
}

}  // namespace raymcl
