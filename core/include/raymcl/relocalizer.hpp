#pragma once
/// \file relocalizer.hpp
/// Relocalization (docs/filter.md §7): when the recovery monitor suspects that the camera is no
/// longer where the filter thinks, a candidate cloud is drawn from the global prior and searched
/// on the current frame (global_search.hpp), then predicted and weighed alongside the filter's
/// own cloud. The two compete in a sequential test of their evidence (the log marginal
/// likelihood of each later frame, log Σ w_i p(z | x_i)): the candidate replaces the cloud only
/// once it has explained the frames after its search better by switch_log_ratio nats. A false
/// alarm therefore costs a search, never the track; and a real kidnapping is answered by a
/// search over the whole map instead of a trickle of uniform particles.
///
/// Under a time budget (the daemon's particle ceiling) a search can be spread over the frames
/// that arrive while it runs: it weighs a share of its cloud per frame, always against the frame
/// it started on, and the motion of the frames in between is applied to the candidate once the
/// search is done (docs/filter.md §7). Without a budget it runs on its frame at once.
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "raymcl/estimate.hpp"
#include "raymcl/global_prior.hpp"
#include "raymcl/global_search.hpp"
#include "raymcl/kld_resampler.hpp"
#include "raymcl/motion_model.hpp"
#include "raymcl/particle_cloud.hpp"

namespace raymcl {

struct RelocalizerParams {
  bool enabled = true;              ///< Search when the monitor suspects a kidnapping.
  double switch_log_ratio = 20.0;   ///< Evidence (nats) the candidate must gain over the cloud,
                                    ///< summed over the frames after its search, to replace it,
                                    ///< in nats of the untempered pixel likelihood: the test
                                    ///< compares the tempered Λ with this × tempering...
  double min_lead_s = 1.0;          ///< ... while leading without a break for this long (s): a
                                    ///< person or a door in front of the camera for a moment can
                                    ///< make a wrong place look better, a real kidnapping lasts.
  double max_search_s = 3.0;        ///< A candidate that has not won by then is dropped (s).
  double cooldown_s = 0.3;          ///< Pause between a dropped candidate and the next search (s).
  double confirm_distance_m = 0.5;  ///< A candidate whose estimate lies within this distance...
  double confirm_heading_deg = 20.0;  ///< ... and heading of the cloud's confirms it: dropped.
  int verify_searches = 2;      ///< After a global initialisation or a switch, up to this many
                                ///< searches check the new place (a confirmation ends them):
                                ///< one frame can fit a look-alike place as well as the true.
  double verify_delay_s = 0.5;  ///< The first of them starts this long after (s).
};

/// What a relocalization step did.
enum class RelocalizationEvent {
  kNone,       ///< Nothing (idle, or still competing).
  kStarted,    ///< A candidate was drawn and searched on this frame.
  kSwitched,   ///< The candidate won: take() it as the filter's cloud.
  kConfirmed,  ///< The candidate found the cloud's own place: dropped, suspicion cleared.
  kAbandoned,  ///< The candidate lost or timed out: dropped.
};

class Relocalizer {
 public:
  using Weigh = std::function<void(ParticleCloud&)>;

  /// `seed` keys the candidate's own random streams (never shared with the filter's cloud).
  /// `tempering` is the likelihood's (LikelihoodParams::tempering): the evidence Λ sums is
  /// tempered, so the switch threshold is switch_log_ratio × tempering, and a calibration that
  /// counts each frame as a tenth of its pixels needs no retuned relocalizer (docs/filter.md §7).
  /// Preconditions (std::invalid_argument): the params' bounds, tempering finite and ≥ 0.
  Relocalizer(const RelocalizerParams& params, std::uint64_t seed, double tempering = 1.0);

  bool active() const { return active_; }
  const ParticleCloud& candidate() const { return candidate_; }
  /// Evidence gained by the candidate so far (tempered nats).
  double log_ratio() const { return log_ratio_; }
  /// The Λ a candidate must reach to switch (and −Λ to lose): switch_log_ratio × tempering.
  double switch_threshold() const { return switch_threshold_; }
  /// Searches started since construction.
  int searches() const { return searches_; }

  /// Draws `particles` bodies from `prior` (with the frame's floor, when it shows one), with
  /// initial velocities from `motion` (streams (seed, frame, i, kRecovery)), and begins the
  /// global search on the current frame (`weigh` weighs against it, now and in later
  /// continue_search() calls); frames first_frame, first_frame + 1, ... key its rounds. At most
  /// `max_weighings` particles are weighed now; a search that does not finish goes on in
  /// continue_search(). A finished search's candidate is resampled to at most `ceiling`
  /// particles when larger (KLD, from the search's weights). Returns the frame keys it takes: the
  /// rounds run when it finished, else search.rounds (all it may need). Ignored (returns 0) while
  /// in cooldown or active.
  int start(int particles, const GlobalPrior& prior, const std::optional<FloorObservation>& floor,
            const MotionNoiseParams& motion, const WeighRange& weigh,
            const GlobalSearchParams& search, std::uint64_t first_frame,
            std::size_t max_weighings = std::numeric_limits<std::size_t>::max(),
            int ceiling = std::numeric_limits<int>::max(), const ResamplingParams& resampling = {});

  /// A search begun by start() is still running (active() is then true too).
  bool searching() const { return search_.has_value(); }
  /// Goes on with the running search, weighing at most `max_weighings` particles against its
  /// frame. When it finishes, the candidate takes the motion recorded by predict() since then
  /// (`motion`: the noise it was recorded with), and is resampled to at most `ceiling`
  /// particles when larger (KLD, `resampling`).
  void continue_search(const WeighRange& weigh, std::size_t max_weighings,
                       const MotionNoiseParams& motion, const ResamplingParams& resampling,
                       int ceiling);

  /// Moves the candidate like the filter's cloud (its own streams; predict_particles); while a
  /// search runs, records the motion for when it is done.
  void predict(const std::optional<Odometry>& odometry, double dt, double seconds_without_odometry,
               const MotionNoiseParams& motion, std::uint64_t frame);

  /// One frame after the search: weighs the candidate, adds log E_candidate − log E_cloud to the
  /// evidence, and decides (switch, confirm, abandon or go on). `cloud_log_evidence` is the
  /// filter cloud's log Σ w_i p(z | x_i) for the same frame and `cloud_estimate` its estimate.
  /// Resamples the candidate (KLD, at most `ceiling` particles) when it goes on. dt: seconds
  /// since the last frame. Precondition: not searching().
  RelocalizationEvent step(const Weigh& weigh, double cloud_log_evidence,
                           const PoseEstimate& cloud_estimate, const ClusterParams& cluster,
                           const ResamplingParams& resampling, double dt, std::uint64_t frame,
                           int ceiling);

  /// Advances the cooldown clock while idle (dt seconds).
  void tick(double dt);
  /// No search starts for the next `seconds` (at least the current cooldown).
  void defer(double seconds) { cooldown_left_s_ = std::max(cooldown_left_s_, seconds); }

  /// The winning candidate (after kSwitched), leaving the relocalizer idle.
  ParticleCloud take();
  /// Drops any candidate and the cooldown (a (re)initialisation).
  void reset();

 private:
  void drop(bool cooldown);
  /// The search is done: apply the recorded motion, shrink to `ceiling`, begin the competition.
  void finish_search(const MotionNoiseParams& motion, const ResamplingParams& resampling,
                     int ceiling);

  /// One predict() while the search ran, applied to the candidate once it is done.
  struct RecordedMotion {
    std::optional<Odometry> odometry;
    double dt = 0.0, seconds_without_odometry = 0.0;
    std::uint64_t frame = 0;
  };

  RelocalizerParams params_;
  std::uint64_t seed_;
  double switch_threshold_;  ///< switch_log_ratio × the likelihood's tempering.
  ParticleCloud candidate_;
  bool active_ = false;
  std::optional<AnnealedSearch> search_;  ///< The running search, if any.
  std::vector<RecordedMotion> recorded_;  ///< Motion since the search's frame.
  std::uint64_t search_frame_ = 0;        ///< Its first frame key (for the final resampling).
  double log_ratio_ = 0.0;
  double age_s_ = 0.0;
  double lead_s_ = 0.0;  ///< How long the candidate has led without a break.
  double cooldown_left_s_ = 0.0;
  int searches_ = 0;
};

}  // namespace raymcl
