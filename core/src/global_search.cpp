#include "raymcl/global_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "raymcl/likelihood.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/random.hpp"
#include "raymcl/resampling.hpp"

namespace raymcl {

double adaptive_temperature(const std::vector<double>& log_likelihood, double target_ess,
                            std::vector<double>& weights) {
  const std::size_t n = log_likelihood.size();
  if (n == 0) throw std::invalid_argument("adaptive_temperature: no particles");
  weights.resize(n);
  const double peak = *std::max_element(log_likelihood.begin(), log_likelihood.end());
  const auto ess_at = [&](double tau) {
    double sum = 0.0, sum_sq = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      sum += weights[i] = std::exp(tau * log_likelihood[i] - tau * peak);
    for (double& w : weights) {
      w /= sum;
      sum_sq += w * w;
    }
    return 1.0 / sum_sq;
  };
  if (ess_at(1.0) >= target_ess) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ess_at(mid) >= target_ess ? lo : hi) = mid;
  }
  ess_at(lo);
  return lo;
}

int global_search(ParticleCloud& cloud, const std::function<void(ParticleCloud&)>& weigh,
                  const GlobalSearchParams& params, std::uint64_t seed, std::uint64_t first_frame) {
  if (cloud.empty()) throw std::invalid_argument("global_search: empty cloud");
  if (params.rounds < 1) throw std::invalid_argument("global_search: rounds must be >= 1");
  if (!(params.ess_fraction > 0.0 && params.ess_fraction <= 1.0))
    throw std::invalid_argument("global_search: ess_fraction must be in (0, 1]");
  const std::size_t n = cloud.size();
  const double target_ess = params.ess_fraction * static_cast<double>(n);
  std::vector<double> weights(n);
  double power = 0.0, jitter = 1.0;
  for (int round = 0;; ++round, jitter *= params.shrink) {
    weigh(cloud);
    const double step = adaptive_temperature(cloud.log_likelihood, target_ess, weights);
    if (power + step >= 1.0 || round + 1 == params.rounds) {
      // The cloud stays where it was weighed, and the weights carry the frame's remaining power
      // — or, when the rounds ran out first, this round's step, which keeps the ESS at its
      // target: the frame then counts tempered, less than once, never more.
      const double last = std::min(1.0 - power, step);
      for (std::size_t i = 0; i < n; ++i) cloud.log_weights[i] = last * cloud.log_likelihood[i];
      normalize_log_weights(cloud.log_weights, cloud.weights);
      return round + 1;
    }
    power += step;
    const std::uint64_t frame = first_frame + static_cast<std::uint64_t>(round);
    RandomStream comb_rng(seed, frame, 0, StreamPurpose::kResample);
    const auto picked = low_variance_resample(weights, n, comb_rng.uniform());
    std::vector<Particle> next(n);
    parallel_for(n, 256, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        RandomStream rng(seed, frame, i, StreamPurpose::kSearch);
        Particle p = cloud.particles[picked[i]];
        // Map-frame jitter (yaw about map Z). One draw per statement: C++ leaves the order of
        // function arguments unspecified, and one seed must give one cloud with any compiler.
        const double droll = rng.normal(0, jitter * params.sigma_tilt);
        const double dpitch = rng.normal(0, jitter * params.sigma_tilt);
        const double dyaw = rng.normal(0, jitter * params.sigma_yaw);
        p.T_map_body.linear() = rpy_to_rotation(droll, dpitch, dyaw) * p.T_map_body.linear();
        const double dz = rng.normal(0, jitter * params.sigma_z);
        const double dy = rng.normal(0, jitter * params.sigma_xy);
        const double dx = rng.normal(0, jitter * params.sigma_xy);
        p.T_map_body.translation() += Eigen::Vector3d(dx, dy, dz);
        next[i] = p;
      }
    });
    cloud.particles = std::move(next);
  }
}

}  // namespace raymcl
