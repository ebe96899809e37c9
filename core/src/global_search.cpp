#include "raymcl/global_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

AnnealedSearch::AnnealedSearch(const GlobalSearchParams& params, std::uint64_t seed,
                               std::uint64_t first_frame)
    : params_(params), seed_(seed), first_frame_(first_frame) {
  if (params.rounds < 1) throw std::invalid_argument("global_search: rounds must be >= 1");
  if (!(params.ess_fraction > 0.0 && params.ess_fraction <= 1.0))
    throw std::invalid_argument("global_search: ess_fraction must be in (0, 1]");
}

bool AnnealedSearch::advance(ParticleCloud& cloud, const WeighRange& weigh,
                             std::size_t max_weighings) {
  if (cloud.empty()) throw std::invalid_argument("global_search: empty cloud");
  const std::size_t n = cloud.size();
  std::size_t left = std::max<std::size_t>(max_weighings, 1);
  while (!done_ && left > 0) {
    if (weighed_ == 0) cloud.log_likelihood.resize(n);
    const std::size_t end = weighed_ + std::min(left, n - weighed_);
    weigh(cloud, weighed_, end);
    left -= end - weighed_;
    weighings_ += end - weighed_;
    weighed_ = end;
    if (weighed_ == n) end_round(cloud);
  }
  return done_;
}

void AnnealedSearch::end_round(ParticleCloud& cloud) {
  const std::size_t n = cloud.size();
  const double target_ess = params_.ess_fraction * static_cast<double>(n);
  const double step = adaptive_temperature(cloud.log_likelihood, target_ess, weights_);
  weighed_ = 0;
  if (power_ + step >= 1.0 || round_ + 1 == params_.rounds) {
    // The cloud stays where it was weighed, and the weights carry the frame's remaining power
    // — or, when the rounds ran out first, this round's step, which keeps the ESS at its
    // target: the frame then counts tempered, less than once, never more.
    const double last = std::min(1.0 - power_, step);
    cloud.log_weights.resize(n);
    for (std::size_t i = 0; i < n; ++i) cloud.log_weights[i] = last * cloud.log_likelihood[i];
    normalize_log_weights(cloud.log_weights, cloud.weights);
    done_ = true;
    return;
  }
  power_ += step;
  const std::uint64_t frame = first_frame_ + static_cast<std::uint64_t>(round_);
  RandomStream comb_rng(seed_, frame, 0, StreamPurpose::kResample);
  const auto picked = low_variance_resample(weights_, n, comb_rng.uniform());
  std::vector<Particle> next(n);
  const double jitter = jitter_;
  parallel_for(n, 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      RandomStream rng(seed_, frame, i, StreamPurpose::kSearch);
      Particle p = cloud.particles[picked[i]];
      // Map-frame jitter (yaw about map Z). One draw per statement: C++ leaves the order of
      // function arguments unspecified, and one seed must give one cloud with any compiler.
      const double droll = rng.normal(0, jitter * params_.sigma_tilt);
      const double dpitch = rng.normal(0, jitter * params_.sigma_tilt);
      const double dyaw = rng.normal(0, jitter * params_.sigma_yaw);
      p.T_map_body.linear() = rpy_to_rotation(droll, dpitch, dyaw) * p.T_map_body.linear();
      const double dz = rng.normal(0, jitter * params_.sigma_z);
      const double dy = rng.normal(0, jitter * params_.sigma_xy);
      const double dx = rng.normal(0, jitter * params_.sigma_xy);
      p.T_map_body.translation() += Eigen::Vector3d(dx, dy, dz);
      next[i] = p;
    }
  });
  cloud.particles = std::move(next);
  ++round_;
  jitter_ *= params_.shrink;
}

int global_search(ParticleCloud& cloud, const std::function<void(ParticleCloud&)>& weigh,
                  const GlobalSearchParams& params, std::uint64_t seed, std::uint64_t first_frame) {
  if (cloud.empty()) throw std::invalid_argument("global_search: empty cloud");
  AnnealedSearch search(params, seed, first_frame);
  // One call with no limit weighs the whole cloud each round: weigh() sees it whole.
  search.advance(
      cloud, [&](ParticleCloud& c, std::size_t, std::size_t) { weigh(c); },
      std::numeric_limits<std::size_t>::max());
  return search.rounds();
}

}  // namespace raymcl
