#pragma once
/// \file particle_budget.hpp
/// The daemon's time budget: a particle ceiling so that a filter step fits the input frame
/// period with a margin, on whatever CPU it runs, so that the daemon never falls behind its
/// camera (docs/lcm_interface.md, RAYMCL_STATUS particle_ceiling). The filter's cost is close to
/// linear in the particle count, step ≈ overhead + cost · n; from the recent median of the
/// cost per particle measured as step / n, the ceiling is margin · period / (step / n). That
/// measured cost is the true cost plus overhead / n, so the ceiling's fixed point is exactly
/// the count whose step takes margin · period. A lower target is taken at once (falling behind
/// costs frames), a higher one approached gradually (a load spike must not make the next steps
/// overshoot). Before a new cloud's first step a probe of its cost stands in for a step
/// (add_probe). Replay and eval never use it: they are not real time, and their results must
/// depend only on the seed and the inputs.
#include <cstddef>

#include "raymcl/service/step_statistics.hpp"

namespace raymcl::service {

struct ParticleBudgetParams {
  bool enabled = true;      ///< Daemon only: set the ceiling from the measured step time.
  double margin = 0.7;      ///< Share of the frame period a filter step may take; the rest is for
                            ///< decoding, waiting for VO, publishing and jitter.
  int window = 16;          ///< Recent steps whose median cost per particle is used.
  double rise = 0.25;       ///< Share of the way to a higher ceiling taken per step.
  int probe_particles = 0;  ///< Particles of a new Gaussian cloud weighed before its first
                            ///< step to measure the cost of one, so that the step is cut to fit
                            ///< the period (e.g. 32). 0: no probe; the first step after an init
                            ///< weighs the whole init cloud, late on a slow CPU but from the
                            ///< whole cloud (docs/lcm_interface.md, the particle ceiling).
  double assumed_rate_hz = 30.0;  ///< Frame rate taken for the probe's ceiling while the input's
                                  ///< period is not measured yet (a Kinect's; a slower camera's
                                  ///< ceiling then rises by `rise` a step).
};

class ParticleBudget {
 public:
  /// The ceiling stays in [n_min, n_max] (the KLD bounds); it starts at n_max.
  ParticleBudget(const ParticleBudgetParams& params, int n_min, int n_max);

  /// One filter step of `step_ms` over `particles` particles, with the input frames
  /// `frame_period_ms` apart (≤ 0: not known yet, the ceiling stays). Returns the new ceiling.
  int add_step(double step_ms, int particles, double frame_period_ms);

  /// A probe before a new cloud's first step (ParticleFilter::probe_weighing_ms):
  /// `ms_per_particle` counted as a step, at the input's `frame_period_ms`, or, while that is not
  /// known (≤ 0), at params.assumed_rate_hz. Returns the new ceiling (unchanged for a cost ≤ 0).
  int add_probe(double ms_per_particle, double frame_period_ms);

  /// The most particles a step may use now.
  int ceiling() const { return ceiling_; }
  /// Median milliseconds per particle of the recent steps (0 before the first).
  double ms_per_particle() const { return cost_ms_.median(); }

 private:
  ParticleBudgetParams params_;
  int n_min_, n_max_;
  RecentSamples cost_ms_;
  double ceiling_f_;
  int ceiling_;
};

}  // namespace raymcl::service
