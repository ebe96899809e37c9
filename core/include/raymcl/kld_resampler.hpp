#pragma once
/// \file kld_resampler.hpp
/// Resampling with a KLD-adaptive count (docs/filter.md §5; Fox 2003): low-variance resampling
/// when the effective sample size is low, to as many particles as the occupied bins of the
/// resampled set ask for.
#include <cstddef>

#include "raymcl/kld.hpp"
#include "raymcl/particle_cloud.hpp"
#include "raymcl/random.hpp"

namespace raymcl {

struct ResamplingParams {
  bool adaptive = true;    ///< KLD-adaptive count; false keeps the count fixed.
  double ess_ratio = 0.5;  ///< Resample when ESS < ratio × N.
  KldParams kld;           ///< Bins, ε, z and the count bounds [n_min, n_max].
};

/// The KLD count for the cloud as it would be resampled: the bins occupied by the distinct
/// particles a systematic comb of `ceiling` teeth picks (comb offset u0 ∈ [0, 1)), through
/// kld_sample_size with n_max lowered to `ceiling`. Precondition: weights normalised.
std::size_t kld_count(const ParticleCloud& cloud, const KldParams& kld, int ceiling, double u0);

struct ResampleResult {
  bool resampled = false;  ///< The cloud was replaced by a resampled one (weights reset).
  std::size_t count = 0;   ///< Particles after the step.
};

/// Resamples `cloud` (low variance) when its ESS is below ess_ratio × N, or, adaptive, when the
/// KLD count differs from N by more than 2× (adapting the count needs a resampling), to the KLD
/// count (adaptive) or N. `ceiling` caps the count below kld.n_max (e.g. the daemon's time
/// budget); a ceiling below n_min means n_min. Draws two uniforms from `rng`.
ResampleResult kld_resample(ParticleCloud& cloud, const ResamplingParams& params, int ceiling,
                            RandomStream& rng);

}  // namespace raymcl
