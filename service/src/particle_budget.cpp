#include "raymcl/service/particle_budget.hpp"

#include <algorithm>
#include <cmath>

namespace raymcl::service {

ParticleBudget::ParticleBudget(const ParticleBudgetParams& params, int n_min, int n_max)
    : params_(params),
      n_min_(std::max(1, n_min)),
      n_max_(std::max(n_min_, n_max)),
      cost_ms_(static_cast<std::size_t>(std::max(1, params.window))),
      ceiling_f_(n_max_),
      ceiling_(n_max_) {}

int ParticleBudget::add_step(double step_ms, int particles, double frame_period_ms) {
  if (particles <= 0 || !(step_ms > 0.0) || !std::isfinite(step_ms)) return ceiling_;
  cost_ms_.add(step_ms / particles);
  if (!(frame_period_ms > 0.0) || !std::isfinite(frame_period_ms)) return ceiling_;
  const double target = std::clamp(params_.margin * frame_period_ms / cost_ms_.median(),
                                   static_cast<double>(n_min_), static_cast<double>(n_max_));
  // Upwards at least one particle a step, so that the target itself is reached.
  ceiling_f_ =
      target < ceiling_f_
          ? target
          : std::min(target, ceiling_f_ + std::max(1.0, params_.rise * (target - ceiling_f_)));
  ceiling_ = std::clamp(static_cast<int>(std::floor(ceiling_f_)), n_min_, n_max_);
  return ceiling_;
}

int ParticleBudget::add_probe(double ms_per_particle, double frame_period_ms) {
  if (!(ms_per_particle > 0.0)) return ceiling_;
  const bool period_known = frame_period_ms > 0.0 && std::isfinite(frame_period_ms);
  if (!period_known && !(params_.assumed_rate_hz > 0.0)) return ceiling_;
  return add_step(ms_per_particle, 1,
                  period_known ? frame_period_ms : 1000.0 / params_.assumed_rate_hz);
}

}  // namespace raymcl::service
