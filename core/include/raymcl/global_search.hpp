#pragma once
/// \file global_search.hpp
/// The search a global (re)initialisation runs on a frame (docs/filter.md §6): annealed
/// importance sampling (Neal 2001; as a search, Deutscher et al. 2000 "annealed particle
/// filtering") with adaptive temperatures (Jasra et al. 2011). Why: particles drawn from the
/// global prior almost never land within the likelihood's narrow peak (~0.1 m, a few degrees),
/// so a plain update collapses the cloud onto whichever look-alike place happened to be sampled
/// best. Each round weighs the cloud by the next power of the likelihood — the largest step
/// keeping the ESS at ess_fraction × N — then resamples and jitters it, the jitter shrinking
/// round by round, until the frame has counted exactly once.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "raymcl/particle_cloud.hpp"

namespace raymcl {

struct GlobalSearchParams {
  int rounds = 6;             ///< Annealing rounds at most (0: no search, a plain update).
  double ess_fraction = 0.1;  ///< ESS share each round's weights keep (sets the power step).
  double sigma_xy = 0.3;      ///< First-round jitter σ in map x and y (m).
  double sigma_z = 0.05;      ///< First-round jitter σ in z (m).
  double sigma_yaw = 0.15;    ///< First-round jitter σ in yaw about map Z (rad).
  double sigma_tilt = 0.02;   ///< First-round jitter σ in roll and pitch (rad).
  double shrink = 0.6;        ///< Each round's jitter σ is this times the last round's.
};

/// The largest power τ in (0, 1] at which weights ∝ exp(τ · log_likelihood) keep an effective
/// sample size of at least target_ess; ESS falls as τ grows, so bisection finds it. `weights`
/// receives those weights, normalised. Precondition: log_likelihood non-empty.
double adaptive_temperature(const std::vector<double>& log_likelihood, double target_ess,
                            std::vector<double>& weights);

/// Fills cloud.log_likelihood[begin, end) for the search's frame (the vector has cloud.size()
/// entries when it is called).
using WeighRange = std::function<void(ParticleCloud& cloud, std::size_t begin, std::size_t end)>;

/// The search as a resumable computation, so that a caller with a time budget (the daemon) can
/// spread it over the frames that arrive while it runs: advance() weighs at most a given number
/// of particles, always against the search's own frame, and picks up where it stopped (a round's
/// weighing may span calls; the temperature, resampling and jitter follow once the whole cloud
/// is weighed). Run in one call, it is global_search() bit for bit.
class AnnealedSearch {
 public:
  /// Round r draws from the streams (seed, first_frame + r, i, kSearch).
  /// Preconditions: rounds ≥ 1, 0 < ess_fraction ≤ 1 (std::invalid_argument).
  AnnealedSearch(const GlobalSearchParams& params, std::uint64_t seed, std::uint64_t first_frame);

  /// Goes on with the search of `cloud` (the same cloud every call, non-empty), weighing at
  /// most `max_weighings` particles (at least 1 is weighed). Returns true once done: the
  /// cloud's weights then carry the frame once (see global_search()).
  bool advance(ParticleCloud& cloud, const WeighRange& weigh, std::size_t max_weighings);

  bool done() const { return done_; }
  /// Rounds begun so far (≥ 1 once advance() has run).
  int rounds() const { return round_ + (weighed_ > 0 || done_ ? 1 : 0); }
  /// Particles weighed so far, over all rounds.
  std::size_t weighings() const { return weighings_; }

 private:
  /// The round's weighing is complete: pick its power, then finish or resample and jitter.
  void end_round(ParticleCloud& cloud);

  GlobalSearchParams params_;
  std::uint64_t seed_, first_frame_;
  int round_ = 0;            ///< The current round.
  std::size_t weighed_ = 0;  ///< Particles of the current round weighed so far.
  std::size_t weighings_ = 0;
  double power_ = 0.0;   ///< Sum of the powers of the rounds done.
  double jitter_ = 1.0;  ///< The current round's jitter scale.
  bool done_ = false;
  std::vector<double> weights_;
};

/// Runs the search on one frame. `weigh(cloud)` must fill cloud.log_likelihood for the frame.
/// On return the cloud's weights carry the frame's likelihood once (the last round's remaining
/// power, without a resampling after it; when the rounds run out first, that round's adaptive
/// power: the frame counts tempered, never more than once) and cloud.log_likelihood holds its
/// last weighing: the caller must not weigh the frame again. Round r draws from the streams
/// (seed, first_frame + r, i, kSearch); returns the number of rounds run (≥ 1).
/// Preconditions: a non-empty cloud, rounds ≥ 1, 0 < ess_fraction ≤ 1 (std::invalid_argument).
int global_search(ParticleCloud& cloud, const std::function<void(ParticleCloud&)>& weigh,
                  const GlobalSearchParams& params, std::uint64_t seed, std::uint64_t first_frame);

}  // namespace raymcl
