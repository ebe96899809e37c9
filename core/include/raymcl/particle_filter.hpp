#pragma once
/// \file particle_filter.hpp
/// Monte Carlo localization of a body carrying depth cameras in a mesh (docs/filter.md): odometry
/// prediction, ray-cast inverse-depth update, KLD-adaptive resampling, a recovery monitor with
/// relocalization by global search, heaviest-cluster estimate. Each stage is its own unit
/// (motion_model, cloud_scorer, kld_resampler, recovery_monitor, relocalizer, global_search,
/// status_classifier); this class holds the state and runs them in order.
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "raymcl/camera_sensor.hpp"
#include "raymcl/cloud_scorer.hpp"
#include "raymcl/estimate.hpp"
#include "raymcl/floor_observation.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/global_prior.hpp"
#include "raymcl/global_search.hpp"
#include "raymcl/kld_resampler.hpp"
#include "raymcl/likelihood.hpp"
#include "raymcl/map.hpp"
#include "raymcl/motion_model.hpp"
#include "raymcl/particle_cloud.hpp"
#include "raymcl/recovery_monitor.hpp"
#include "raymcl/relocalizer.hpp"
#include "raymcl/status_classifier.hpp"

namespace raymcl {

struct FilterConfig {
  int initial_particles = 1000;           ///< Particles after a Gaussian (re)initialisation.
  int global_particles = 20000;           ///< Most particles of a global cloud (initialisation,
                                          ///< relocalization), which is sized by the free area...
  double global_particles_per_m2 = 20.0;  ///< ... this many per m² of free space...
  int global_particles_min = 5000;        ///< ... and at least this many.
  std::uint64_t seed = 1;                 ///< Fixes every random draw together with the inputs.
  LikelihoodParams likelihood;            ///< Measurement model (docs/measurement_model.md).
  CloudScorerParams scoring;              ///< How the cloud is ray-cast (docs/ray_casting.md §3).
  MotionNoiseParams motion;               ///< Prediction noise (docs/filter.md §3).
  ResamplingParams resampling;            ///< ESS trigger and KLD-adaptive count (§5).
  ClusterParams cluster;                  ///< Clustering for the heaviest-cluster estimate.
  GlobalPriorParams global_prior;         ///< Camera height range of global samples (§2).
  FloorObservationParams floor;      ///< Finding the floor in a frame for global samples (§2).
  GlobalSearchParams global_search;  ///< Annealed search of a global cloud's first frame (§6).
  RecoveryMonitorParams monitor;     ///< Kidnap detection (§7).
  RelocalizerParams relocalization;  ///< Search and verified switch after a detection (§7).
  StatusParams status;               ///< TRACKING / UNCERTAIN / LOST rules (§8).
};

/// Milliseconds per stage of the last step.
struct StepTimings {
  double predict_ms = 0.0;
  double raycast_ms = 0.0;     ///< Ray casting with scoring fused in (and a global search).
  double score_ms = 0.0;       ///< Normalisation of the weights and the fit of the best particle.
  double relocalize_ms = 0.0;  ///< The relocalization candidate: search, weighing, decision.
  double resample_ms = 0.0;
  double estimate_ms = 0.0;
  double total_ms() const {
    return predict_ms + raycast_ms + score_ms + relocalize_ms + resample_ms + estimate_ms;
  }
};

struct FilterEstimate {
  PoseEstimate pose;  ///< Heaviest-cluster mean T_map_body and covariance.
  FilterStatus status = FilterStatus::kInitializing;
  int particle_count = 0;     ///< Particles of the cloud weighed for this estimate.
  int particles_weighed = 0;  ///< All the step weighed: the cloud, a relocalization candidate
                              ///< and its search (what the step's time is spent on).
  double effective_sample_size = 0.0;
  double cluster_mass = 0.0;  ///< Weight share of the heaviest cluster.
  int cluster_count = 0;
  double mean_pixel_log_likelihood = 0.0;  ///< log Σ w_i p(z | x_i) / valid pixels (nats).
  int valid_pixels = 0;                    ///< Measured pixels that were scored.
  int camera = 0;                          ///< Index of the camera the frame came from.
  RecoveryState recovery;                  ///< Fit of the best particle and its averages.
  bool relocalizing = false;               ///< A relocalization candidate competes with the cloud.
  bool verifying = false;    ///< A new place (global init, switch) awaits confirmation.
  bool relocalized = false;  ///< This step replaced the cloud by a relocalization.
  int searches = 0;          ///< Relocalization searches since the last initialisation.
  bool resampled = false;
  bool odometry_used = false;      ///< The last prediction used an odometry delta.
  bool odometry_rejected = false;  ///< The last odometry delta was implausible and ignored.
};

class ParticleFilter {
 public:
  /// `free_space` may be null: global initialisation and relocalization are then unavailable.
  /// At least one camera (std::invalid_argument). The map and free space must outlive the filter.
  ParticleFilter(const Map& map, const FreeSpace* free_space,
                 const std::vector<CameraSensorParams>& cameras, const FilterConfig& config);

  /// Gaussian cloud around T_map_body; sigma = (x, y, z [m], roll, pitch, yaw [rad]) applied in
  /// the map frame (yaw about map Z). particles = 0: initial_particles.
  void init_gaussian(const Pose3d& T_map_body, const Vector6d& sigma, int particles = 0);
  /// Gaussian clouds around several body poses: particle i around T_map_body[i mod size()], with
  /// the same sigma (tools: a cloud over the poses of a trajectory). Preconditions as above and a
  /// non-empty list (std::invalid_argument).
  void init_gaussian(const std::vector<Pose3d>& T_map_body, const Vector6d& sigma,
                     int particles = 0);
  /// Uniform over free space (GlobalPrior) with the camera height range given, or the config's;
  /// the first frame then runs the global search. particles = 0: global_particle_count().
  /// Throws std::logic_error without free space.
  void init_global(int particles = 0);
  void init_global(double camera_height_min, double camera_height_max, int particles = 0);
  bool initialized() const { return !cloud_.empty(); }

  /// Moves every particle (and a relocalization candidate) by the body odometry delta, or, when
  /// there is none or it is implausible, by its own velocity. dt: seconds since the last frame.
  void predict(const std::optional<Odometry>& odometry, double dt);
  /// Weighs the cloud against the decimated image of camera `camera` (its pixel_count() optical
  /// depths in metres, NaN = no return), then watches the fit, relocalizes if needed,
  /// estimates and resamples.
  const FilterEstimate& update(const std::vector<float>& measured_depth_m, int camera = 0);

  /// Caps the KLD count below kld.n_max (a time budget; ≤ 0: no cap beyond n_max). Under it, a
  /// relocalization shares the ceiling with the cloud: while one runs, the cloud and the
  /// candidate are each resampled to at most half of it, and a search weighs per step what the
  /// cloud left of it (at least a quarter), spread over as many frames as it needs
  /// (docs/filter.md §7).
  void set_particle_ceiling(int particles) { ceiling_ = particles; }
  /// The count KLD may reach now: min(kld.n_max, ceiling).
  int particle_ceiling() const;
  /// Particles of a global cloud on this map: per_m2 × free area, in [min, global_particles].
  int global_particle_count() const;

  const FilterEstimate& estimate() const { return estimate_; }
  const ParticleCloud& cloud() const { return cloud_; }
  const std::vector<Particle>& particles() const { return cloud_.particles; }
  const std::vector<double>& weights() const { return cloud_.weights; }
  const StepTimings& timings() const { return timings_; }
  /// The cloud's scorer (how the last weighing ray-cast it).
  const CloudScorer& scorer() const { return scorer_; }
  const FilterConfig& config() const { return config_; }
  int camera_count() const { return static_cast<int>(sensors_.size()); }
  const CameraSensor& sensor(int camera) const { return sensors_.at(camera); }
  const Relocalizer& relocalizer() const { return relocalizer_; }
  std::uint64_t frame() const { return frame_; }

  /// The cost of weighing one particle of a Gaussian cloud waiting for its first weighing
  /// (awaiting_first_weighing), on this map and CPU, before a frame has measured it (the
  /// daemon's probe): its first `particles`, weighed once on camera 0 against the view from the
  /// pose it was drawn around. Milliseconds per particle; 0 for particles < 1 or when no such
  /// cloud waits. The filter's state is unchanged.
  double probe_weighing_ms(int particles);
  /// A Gaussian cloud (init_gaussian) waits for its first weighing.
  bool awaiting_first_weighing() const { return independent_draws_; }
  /// That first weighing takes at most `particles` of the cloud (≤ 0: all), its first ones: they
  /// are independent draws, so a smaller draw from the same prior (the daemon's probe,
  /// docs/filter.md §5). Applies to the next first weighing only.
  void limit_first_weighing(int particles) { first_weighing_limit_ = particles; }

  /// Log-likelihood of each given body pose against a decimated image of a camera (tools, tests).
  void score_poses(const std::vector<Pose3d>& poses, const std::vector<float>& measured_depth_m,
                   std::vector<double>& log_likelihood, int camera = 0) const;

 private:
  template <class Draw>
  void restart_cloud(int n, Draw draw);
  const CameraSensor& checked_sensor(int camera, const std::vector<float>& measured_depth_m) const;
  /// w_i ∝ w_i,prev · p(z | x_i); returns log Σ w_i,prev p(z | x_i).
  double accumulate_weights();
  /// The heaviest particle's explained fraction, without the pixels `excluded` (per pixel, or
  /// null); `judged` receives how many pixels it is over.
  double best_particle_fit(const CameraSensor& sensor, const std::uint8_t* excluded,
                           int& judged) const;
  void estimate_cloud();
  using FrameFloor = std::function<const std::optional<FloorObservation>&()>;
  /// Runs the relocalizer on this frame; true when it replaced the cloud.
  bool relocalize(const Relocalizer::Weigh& weigh, const FrameFloor& frame_floor,
                  double log_evidence, double dt, int camera);
  /// The most particles a relocalization candidate keeps: half the time budget's ceiling, or,
  /// without a budget, no limit.
  int relocalization_share() const;
  /// Particles of a relocalization search: global_particle_count(), or under a budget at most
  /// what `weighings_per_step` a step can weigh in all the search's rounds within
  /// relocalization.max_search_s at frames dt apart (at least kld.n_min).
  int search_particle_count(std::size_t weighings_per_step, double dt) const;
  /// Weighs particles [begin, end) of a relocalization candidate against its search's frame.
  void weigh_search_range(ParticleCloud& cloud, std::size_t begin, std::size_t end);
  /// A new place (global initialisation, switch): up to verify_searches searches check it.
  void begin_verification();

  const Map& map_;
  const FreeSpace* free_space_;
  std::vector<CameraSensor> sensors_;
  FilterConfig config_;
  InverseDepthLikelihood likelihood_;
  CloudScorer scorer_;
  InverseDepthLikelihood::Prepared measured_;         ///< The frame being weighed (reused storage).
  InverseDepthLikelihood::Prepared search_measured_;  ///< The frame a relocalization searches.
  int search_camera_ = 0;                             ///< ... and its camera.
  std::vector<Particle> search_particles_;            ///< Scratch: a range of the candidate...
  std::vector<double> search_log_likelihood_;         ///< ... and its weighing.
  std::size_t weighed_ = 0;                           ///< Particles weighed in this step.
  std::optional<GlobalPrior> prior_;
  RecoveryMonitor monitor_;
  /// likelihood_ at the monitor's fit_sigma2; after monitor_, which checks that σ² first.
  InverseDepthLikelihood fit_likelihood_;
  Relocalizer relocalizer_;

  ParticleCloud cloud_;
  std::uint64_t frame_ = 0;
  int ceiling_ = 0;
  bool search_pending_ = false;     ///< init_global ran and no frame has been weighed since.
  int verifications_pending_ = 0;   ///< Searches still to check a new place (verify_searches).
  bool measured_once_ = false;      ///< A frame has been weighed since the last initialisation.
  bool independent_draws_ = false;  ///< The cloud is init_gaussian's draws, not yet weighed.
  int first_weighing_limit_ = 0;    ///< limit_first_weighing (≤ 0: none).
  double dt_since_update_ = 0.0;    ///< Seconds predicted since the last update.
  double seconds_without_odometry_ =
      std::numeric_limits<double>::infinity();  ///< Since the last odometry used (+∞: none yet).
  bool last_odometry_used_ = false, last_odometry_rejected_ = false;
  FilterEstimate estimate_;
  StepTimings timings_;
};

}  // namespace raymcl
