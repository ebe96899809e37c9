#pragma once
/// \file particle_filter.hpp
/// Monte Carlo localization of an RGB-D camera in a mesh (SPEC §3): VO prediction, ray-cast
/// inverse-depth update, ESS-triggered low-variance resampling with a KLD-adaptive count,
/// augmented-MCL recovery, heaviest-cluster estimate.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/estimate.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/kld.hpp"
#include "raymcl/likelihood.hpp"
#include "raymcl/map.hpp"
#include "raymcl/motion_model.hpp"
#include "raymcl/ray_caster.hpp"

namespace raymcl {

struct Particle {
  Pose3d T_map_cam = Pose3d::Identity();  ///< Camera optical frame in the map.
  Vector6d velocity =
      Vector6d::Zero();  ///< Camera-frame twist per second (vx vy vz wx wy wz),
                         ///< from the last VO step, for constant-velocity prediction.
};

enum class FilterStatus : int {
  kInitializing = 0,  ///< No measurement processed since (re)initialisation.
  kTracking = 1,      ///< One dominant, compact cluster.
  kUncertain = 2,     ///< Spread or multi-modal, but the data still fits.
  kLost = 3,          ///< The data fits no particle well, or the cloud covers the map.
};

const char* to_string(FilterStatus status);

/// The search a global initialisation runs on its first frame: annealed importance sampling
/// (Neal 2001; as a search, Deutscher et al. 2000 "annealed particle filtering") with adaptive
/// temperatures (Jasra et al. 2011). Why: uniform particles almost never land within the
/// likelihood's narrow peak (~0.1 m, a few degrees), so a plain first update collapses the cloud
/// onto whichever look-alike place happened to be sampled best. Each round weighs the cloud by the
/// next power of the likelihood — the largest step keeping ESS at ess_fraction × N — resamples
/// and jitters it, the jitter shrinking round by round, until the frame has counted once.
/// Costs up to `rounds` extra weighings of the global cloud, once.
struct GlobalSearchParams {
  int rounds = 6;             ///< Annealing rounds on the first frame after init_global (0: off).
  double ess_fraction = 0.1;  ///< ESS share each round's weights keep (sets the power step).
  double sigma_xy = 0.3;      ///< First-round jitter σ in map x and y (m).
  double sigma_z = 0.05;      ///< First-round jitter σ in z (m).
  double sigma_yaw = 0.15;    ///< First-round jitter σ in yaw about map Z (rad).
  double sigma_tilt = 0.02;   ///< First-round jitter σ in roll and pitch (rad).
  double shrink = 0.6;        ///< Each round's jitter σ is this times the last round's.
};

struct FilterConfig {
  int initial_particles = 1000;              ///< Particles after a Gaussian (re)initialisation.
  int global_particles = 20000;              ///< Particles after a global initialisation.
  std::uint64_t seed = 1;                    ///< Fixes every random draw together with the inputs.
  LikelihoodParams likelihood;               ///< Measurement model (SPEC §2).
  MotionNoiseParams motion;                  ///< Prediction noise (SPEC §3).
  KldParams kld;                             ///< Adaptive sample size.
  ClusterParams cluster;                     ///< Clustering for the heaviest-cluster estimate.
  bool adaptive = true;                      ///< KLD-adaptive count; false keeps the count fixed.
  double resample_ess_ratio = 0.5;           ///< Resample when ESS < ratio × N.
  bool recovery = true;                      ///< Augmented MCL injection of global particles.
  double alpha_slow = 0.001;                 ///< Long-term average rate of the mean likelihood.
  double alpha_fast = 0.1;                   ///< Short-term average rate of the mean likelihood.
  double max_injection_fraction = 0.25;      ///< Cap on the share of particles injected per step.
  double uncertain_likelihood_ratio = 0.95;  ///< w_fast/w_slow below this starts a recovery:
                                             ///< UNCERTAIN (at best) until it is over.
  double recovered_likelihood_ratio = 0.98;  ///< w_fast/w_slow back above this ends it...
  int recovered_updates = 10;          ///< ... after this many updates in a row (a look-alike place
                                       ///< can fit almost as well for a moment: keep searching).
  double lost_likelihood_ratio = 0.6;  ///< w_fast/w_slow below this: LOST.
  double recovery_min_injection = 0.1;  ///< Share of particles injected per step at least
                                        ///< while a recovery is on (capped by the maximum).
  double global_height_min = 1.0;  ///< Camera height range above the floor for global samples (m).
  double global_height_max = 1.8;  ///< Upper end of that range (m).
  double tracking_sigma_xy = 0.5;  ///< Position σ (m) below which a single cluster is TRACKING.
  double tracking_cluster_mass = 0.8;       ///< Heaviest-cluster weight share needed for TRACKING.
  double lost_pixel_log_likelihood = -1e9;  ///< Per-pixel mean log-likelihood below which the
                                            ///< filter reports LOST (tuned per sensor model).
  double lost_sigma_xy = 3.0;        ///< Position σ (m) above which the filter reports LOST.
  GlobalSearchParams global_search;  ///< First-frame search after a global initialisation.
};

/// Milliseconds per stage of the last step (SPEC §5 bench stages).
struct StepTimings {
  double predict_ms = 0.0;
  double raycast_ms = 0.0;  ///< Ray casting with scoring fused in.
  double score_ms = 0.0;    ///< Normalisation of the weights (scoring itself is fused).
  double resample_ms = 0.0;
  double estimate_ms = 0.0;
  double total_ms() const { return predict_ms + raycast_ms + score_ms + resample_ms + estimate_ms; }
};

struct FilterEstimate {
  PoseEstimate pose;  ///< Heaviest-cluster mean T_map_cam and covariance.
  FilterStatus status = FilterStatus::kInitializing;
  int particle_count = 0;  ///< Particles at the time of the estimate.
  double effective_sample_size = 0.0;
  double cluster_mass = 0.0;  ///< Weight share of the heaviest cluster.
  int cluster_count = 0;
  double mean_pixel_log_likelihood = 0.0;  ///< (log mean likelihood) / valid pixels.
  int valid_pixels = 0;                    ///< Measured pixels that were scored.
  int injected = 0;                        ///< Particles injected by recovery this step.
  bool resampled = false;
  bool odometry_used = false;      ///< The last prediction used a VO delta.
  bool odometry_rejected = false;  ///< The last VO delta was implausible and ignored.
};

class ParticleFilter {
 public:
  /// `free_space` may be null: global initialisation and recovery are then unavailable.
  /// References must outlive the filter.
  ParticleFilter(const Map& map, const FreeSpace* free_space, const DecimatedCamera& camera,
                 const FilterConfig& config);

  /// Gaussian cloud of initial_particles around T_map_cam; sigma = (x, y, z [m], roll, pitch,
  /// yaw [rad]) applied in the map frame (yaw about map Z). particles = 0: initial_particles.
  void init_gaussian(const Pose3d& T_map_cam, const Vector6d& sigma, int particles = 0);
  /// Uniform over free space at a camera height in [height_min, height_max] above the floor,
  /// yaw uniform, level camera. Throws std::logic_error without free space.
  /// particles = 0: global_particles.
  void init_global(double height_min, double height_max, int particles = 0);
  bool initialized() const { return !particles_.empty(); }

  /// Moves every particle by the VO delta (odometry present) or by its own velocity
  /// (constant-velocity fallback with inflated noise). dt: seconds since the last frame.
  void predict(const std::optional<Odometry>& odometry, double dt);
  /// Weighs all particles against a decimated measured image (camera().pixel_count() optical
  /// depths in metres, NaN = no return), then estimates, resamples if needed and recovers.
  const FilterEstimate& update(const std::vector<float>& measured_depth_m);

  const FilterEstimate& estimate() const { return estimate_; }
  const std::vector<Particle>& particles() const { return particles_; }
  const std::vector<double>& weights() const { return weights_; }
  const StepTimings& timings() const { return timings_; }
  const FilterConfig& config() const { return config_; }
  const DecimatedCamera& camera() const { return camera_; }
  std::uint64_t frame() const { return frame_; }

  /// Log-likelihood of each given pose against a measured image (used by tools and tests).
  void score_poses(const std::vector<Pose3d>& poses, const std::vector<float>& measured_depth_m,
                   std::vector<double>& log_likelihood) const;

 private:
  void weigh(const std::vector<float>& measured_depth_m);
  void resample_and_recover();
  /// GlobalSearchParams: the annealed search on the first frame after init_global.
  void search_global(const std::vector<float>& measured_depth_m);
  Particle sample_global(RandomStream& rng) const;
  /// Replaces the cloud by n particles, particle i = draw(rng) on its own kInit stream of a new
  /// frame, at equal weights, and forgets the weights, recovery and estimate of the old cloud.
  template <class Draw>
  void restart_cloud(int n, Draw draw);

  const Map& map_;
  const FreeSpace* free_space_;
  const DecimatedCamera& camera_;
  FilterConfig config_;
  RayCaster ray_caster_;
  InverseDepthLikelihood likelihood_;
  InverseDepthLikelihood::Prepared prepared_;  ///< The frame being weighed (reused storage).
  std::vector<std::uint64_t> trace_order_;     ///< (coherence key << 32 | particle) per trace slot.
  std::vector<std::uint64_t> trace_scratch_;   ///< Radix-sort buffer for trace_order_.

  std::vector<Particle> particles_;
  std::vector<double> log_likelihood_;  ///< Of the last update, per particle.
  std::vector<double> log_weights_;     ///< Unnormalised, accumulated since the last resampling.
  std::vector<double> weights_;         ///< Normalised.
  bool last_odometry_used_ = false, last_odometry_rejected_ = false;
  std::uint64_t frame_ = 0;
  double w_slow_ = 0.0, w_fast_ = 0.0;
  bool search_pending_ = false;  ///< init_global ran and no frame has been weighed since.
  bool recovering_ = false;      ///< Between a drop below uncertain_likelihood_ratio and recovery.
  int recovered_streak_ = 0;     ///< Updates in a row with w_fast/w_slow above the recovered ratio.
  double global_height_min_ = 1.0, global_height_max_ = 1.8;
  FilterEstimate estimate_;
  StepTimings timings_;
};

}  // namespace raymcl
