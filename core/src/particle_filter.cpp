#include "raymcl/particle_filter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "raymcl/parallel.hpp"
#include "raymcl/resampling.hpp"

namespace raymcl {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// Particles per parallel task: large enough to amortise scheduling, small enough to balance.
constexpr std::size_t kParticleGrain = 32;

}  // namespace

const char* to_string(FilterStatus status) {
  switch (status) {
    case FilterStatus::kInitializing: return "INITIALIZING";
    case FilterStatus::kTracking: return "TRACKING";
    case FilterStatus::kUncertain: return "UNCERTAIN";
    case FilterStatus::kLost: return "LOST";
  }
  return "UNKNOWN";
}

ParticleFilter::ParticleFilter(const Map& map, const FreeSpace* free_space,
                               const DecimatedCamera& camera, const FilterConfig& config)
    : map_(map),
      free_space_(free_space),
      camera_(camera),
      config_(config),
      ray_caster_(map, camera.rays(),
                  RayCasterOptions{static_cast<float>(config.likelihood.d_max), 0.0f, 0}),
      likelihood_(config.likelihood),
      global_height_min_(config.global_height_min),
      global_height_max_(config.global_height_max) {
  if (config.initial_particles < 1 || config.global_particles < 1)
    throw std::invalid_argument("filter: particle counts must be positive");
  if (!(config.resample_ess_ratio >= 0.0 && config.resample_ess_ratio <= 1.0))
    throw std::invalid_argument("filter: resample_ess_ratio must be in [0, 1]");
}

void ParticleFilter::init_gaussian(const Pose3d& T_map_cam, const Vector6d& sigma, int particles) {
  if (particles < 0) throw std::invalid_argument("filter: negative particle count");
  if (!sigma.allFinite() || (sigma.array() < 0).any())
    throw std::invalid_argument("filter: initial sigma must be finite and non-negative");
  const int n = particles > 0 ? particles : config_.initial_particles;
  particles_.assign(n, Particle{});
  ++frame_;
  const std::uint64_t frame = frame_;
  parallel_for(n, 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      RandomStream rng(config_.seed, frame, i, StreamPurpose::kInit);
      Particle& p = particles_[i];
      const Eigen::Vector3d dp(rng.normal(0, sigma[0]), rng.normal(0, sigma[1]),
                               rng.normal(0, sigma[2]));
      const double droll = rng.normal(0, sigma[3]), dpitch = rng.normal(0, sigma[4]),
                   dyaw = rng.normal(0, sigma[5]);
      p.T_map_cam = Pose3d::Identity();
      // Perturbations in the map frame: yaw about map Z, as the sigmas are documented.
      p.T_map_cam.linear() = rpy_to_rotation(droll, dpitch, dyaw) * T_map_cam.linear();
      p.T_map_cam.translation() = T_map_cam.translation() + dp;
    }
  });
  log_weights_.assign(n, 0.0);
  weights_.assign(n, 1.0 / n);
  log_likelihood_.assign(n, 0.0);
  w_slow_ = w_fast_ = 0.0;
  estimate_ = FilterEstimate{};
  estimate_.pose = weighted_mean({T_map_cam}, {1.0});
  estimate_.particle_count = n;
}

Particle ParticleFilter::sample_global(RandomStream& rng) const {
  const FreeCell cell = free_space_->sample(rng);
  const double height = rng.uniform(global_height_min_, global_height_max_);
  const double yaw = rng.uniform(-M_PI, M_PI);
  Particle p;
  p.T_map_cam.linear() = rpy_to_rotation(0.0, 0.0, yaw) * R_body_optical();
  p.T_map_cam.translation() = Eigen::Vector3d(cell.x, cell.y, cell.floor_z + height);
  return p;
}

void ParticleFilter::init_global(double height_min, double height_max, int particles) {
  if (particles < 0) throw std::invalid_argument("filter: negative particle count");
  if (free_space_ == nullptr || free_space_->empty())
    throw std::logic_error("filter: global initialisation needs the map's free space");
  if (!(height_min <= height_max))
    throw std::invalid_argument("filter: global height range is empty");
  global_height_min_ = height_min;
  global_height_max_ = height_max;
  const int n = particles > 0 ? particles : config_.global_particles;
  particles_.assign(n, Particle{});
  ++frame_;
  const std::uint64_t frame = frame_;
  parallel_for(n, 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      RandomStream rng(config_.seed, frame, i, StreamPurpose::kInit);
      particles_[i] = sample_global(rng);
    }
  });
  log_weights_.assign(n, 0.0);
  weights_.assign(n, 1.0 / n);
  log_likelihood_.assign(n, 0.0);
  w_slow_ = w_fast_ = 0.0;
  estimate_ = FilterEstimate{};
  estimate_.particle_count = n;
}

void ParticleFilter::predict(const std::optional<Odometry>& odometry, double dt) {
  if (!initialized()) throw std::logic_error("filter: predict before initialisation");
  const auto start = Clock::now();
  ++frame_;
  const std::uint64_t frame = frame_;
  const MotionNoiseParams& motion = config_.motion;

  // SPEC §3: a VO jump beyond a plausible speed is rejected; then predict as without VO.
  last_odometry_rejected_ = odometry && !plausible_delta(odometry->T_prev_curr, dt, motion);
  last_odometry_used_ = odometry && !last_odometry_rejected_;
  const bool use_vo = last_odometry_used_;
  const double velocity_scale = dt > 0.0 ? 1.0 / dt : 0.0;
  // Factor the message covariance once per frame, not once per particle.
  std::optional<Matrix6d> factor;
  if (use_vo && odometry->covariance && valid_motion_covariance(*odometry->covariance))
    factor = covariance_factor(*odometry->covariance);

  parallel_for(particles_.size(), 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      RandomStream rng(config_.seed, frame, i, StreamPurpose::kMotion);
      Particle& p = particles_[i];
      if (use_vo) {
        const Pose3d delta = sample_noisy_delta_factored(
            odometry->T_prev_curr, factor ? &*factor : nullptr, 1.0, motion, rng);
        p.T_map_cam = p.T_map_cam * delta;
        p.velocity = log_twist(delta) * velocity_scale;
      } else {
        // Constant velocity: the particle's own last motion, decayed, with inflated noise.
        const Pose3d delta = exp_twist(p.velocity * std::max(dt, 0.0));
        const Pose3d noisy = sample_noisy_delta_factored(
            delta, nullptr, motion.constant_velocity_inflation, motion, rng);
        p.T_map_cam = p.T_map_cam * noisy;
        p.velocity *= motion.velocity_decay;
      }
      // Keep the rotation orthonormal over long runs.
      const Eigen::Quaterniond q(p.T_map_cam.linear());
      p.T_map_cam.linear() = q.normalized().toRotationMatrix();
    }
  });
  timings_ = StepTimings{};
  timings_.predict_ms = ms_since(start);
}

void ParticleFilter::score_poses(const std::vector<Pose3d>& poses,
                                 const std::vector<float>& measured_depth_m,
                                 std::vector<double>& log_likelihood) const {
  const int pixels = camera_.pixel_count();
  if (static_cast<int>(measured_depth_m.size()) != pixels)
    throw std::invalid_argument("filter: measured image has the wrong number of pixels");
  log_likelihood.resize(poses.size());
  parallel_for(poses.size(), kParticleGrain, [&](std::size_t begin, std::size_t end) {
    std::vector<float> simulated_depth_m(pixels);  // One buffer per task: scoring is fused.
    for (std::size_t i = begin; i < end; ++i) {
      ray_caster_.render(poses[i], simulated_depth_m.data());
      log_likelihood[i] =
          likelihood_.log_likelihood(measured_depth_m.data(), simulated_depth_m.data(), pixels);
    }
  });
}

void ParticleFilter::weigh(const std::vector<float>& measured_depth_m) {
  const int pixels = camera_.pixel_count();
  const std::size_t n = particles_.size();
  log_likelihood_.resize(n);
  parallel_for(n, kParticleGrain, [&](std::size_t begin, std::size_t end) {
    std::vector<float> simulated_depth_m(pixels);
    for (std::size_t i = begin; i < end; ++i) {
      ray_caster_.render(particles_[i].T_map_cam, simulated_depth_m.data());
      log_likelihood_[i] =
          likelihood_.log_likelihood(measured_depth_m.data(), simulated_depth_m.data(), pixels);
    }
  });
}

const FilterEstimate& ParticleFilter::update(const std::vector<float>& measured_depth_m) {
  if (!initialized()) throw std::logic_error("filter: update before initialisation");
  if (static_cast<int>(measured_depth_m.size()) != camera_.pixel_count())
    throw std::invalid_argument("filter: measured image has the wrong number of pixels");
  const std::size_t n = particles_.size();

  int valid_pixels = 0;
  const LikelihoodParams& lp = config_.likelihood;
  for (float d : measured_depth_m)
    if (std::isfinite(d) && d >= lp.d_min && d <= lp.d_max) ++valid_pixels;

  auto start = Clock::now();
  if (valid_pixels > 0) {
    weigh(measured_depth_m);
  } else {
    std::fill(log_likelihood_.begin(), log_likelihood_.end(), 0.0);  // No information.
  }
  timings_.raycast_ms = ms_since(start);

  // Weights: w_i ∝ w_i,prev · p(z | x_i). The marginal likelihood Σ w_prev p is what
  // augmented MCL averages (Probabilistic Robotics Table 8.3), here per valid pixel so that
  // the averages stay in floating-point range (a geometric mean over pixels).
  start = Clock::now();
  std::vector<double> log_prior_weighted(n);
  for (std::size_t i = 0; i < n; ++i)
    log_prior_weighted[i] = std::log(std::max(weights_[i], 1e-300)) + log_likelihood_[i];
  std::vector<double> scratch;
  const double log_marginal = normalize_log_weights(log_prior_weighted, scratch);
  for (std::size_t i = 0; i < n; ++i) log_weights_[i] += log_likelihood_[i];
  normalize_log_weights(log_weights_, weights_);
  const double mean_pixel_ll = valid_pixels > 0 ? log_marginal / valid_pixels : 0.0;
  if (valid_pixels > 0) {
    const double w_avg = std::exp(mean_pixel_ll);
    if (w_slow_ <= 0.0) {
      w_slow_ = w_fast_ = w_avg;
    } else {
      w_slow_ += config_.alpha_slow * (w_avg - w_slow_);
      w_fast_ += config_.alpha_fast * (w_avg - w_fast_);
    }
  }
  timings_.score_ms = ms_since(start);

  start = Clock::now();
  std::vector<Pose3d> poses(n);
  for (std::size_t i = 0; i < n; ++i) poses[i] = particles_[i].T_map_cam;
  FilterEstimate est;
  est.pose = heaviest_cluster_estimate(poses, weights_, config_.cluster, &est.cluster_mass,
                                       &est.cluster_count);
  est.particle_count = static_cast<int>(n);
  est.effective_sample_size = effective_sample_size(weights_);
  est.mean_pixel_log_likelihood = mean_pixel_ll;
  est.valid_pixels = valid_pixels;
  est.odometry_used = last_odometry_used_;
  est.odometry_rejected = last_odometry_rejected_;
  const double sigma_xy = std::sqrt(std::max(est.pose.covariance(0, 0), est.pose.covariance(1, 1)));
  if (valid_pixels > 0 && mean_pixel_ll < config_.lost_pixel_log_likelihood) {
    est.status = FilterStatus::kLost;
  } else if (sigma_xy > config_.lost_sigma_xy) {
    est.status = FilterStatus::kLost;
  } else if (est.cluster_mass >= config_.tracking_cluster_mass &&
             sigma_xy <= config_.tracking_sigma_xy) {
    est.status = FilterStatus::kTracking;
  } else {
    est.status = FilterStatus::kUncertain;
  }
  estimate_ = est;
  timings_.estimate_ms = ms_since(start);

  start = Clock::now();
  if (valid_pixels > 0) resample_and_recover();
  timings_.resample_ms = ms_since(start);
  return estimate_;
}

void ParticleFilter::resample_and_recover() {
  const std::size_t n = particles_.size();
  const double ess = estimate_.effective_sample_size;
  RandomStream rng(config_.seed, frame_, 0, StreamPurpose::kResample);

  // KLD (Fox 2003): the number of bins a resampled cloud occupies sets the next count. The bins
  // are those of the particles a systematic comb of n_max teeth would pick.
  std::size_t n_next = n;
  if (config_.adaptive) {
    const std::size_t teeth = static_cast<std::size_t>(std::max(config_.kld.n_max, 1));
    const auto picked = low_variance_resample(weights_, teeth, rng.uniform());
    KldHistogram histogram(config_.kld);
    std::size_t last = static_cast<std::size_t>(-1);
    for (std::size_t idx : picked) {
      if (idx == last) continue;  // The comb is sorted: each distinct particle once.
      last = idx;
      histogram.add(particles_[idx].T_map_cam);
    }
    n_next = static_cast<std::size_t>(kld_sample_size(histogram.occupied(), config_.kld));
  }

  const bool ess_low = ess < config_.resample_ess_ratio * static_cast<double>(n);
  // Adapting the count needs a resampling; do it when the target differs by more than 2×.
  const bool count_off = config_.adaptive && (n_next * 2 < n || n_next > 2 * n);
  double inject_probability = 0.0;
  if (config_.recovery && free_space_ != nullptr && !free_space_->empty() && w_slow_ > 0.0)
    inject_probability =
        std::clamp(1.0 - w_fast_ / w_slow_, 0.0, config_.max_injection_fraction);
  if (!ess_low && !count_off && inject_probability <= 0.0) return;

  const auto indices = low_variance_resample(weights_, n_next, rng.uniform());
  std::vector<Particle> next(n_next);
  for (std::size_t i = 0; i < n_next; ++i) next[i] = particles_[indices[i]];

  // Augmented MCL (Probabilistic Robotics Table 8.3): replace a share of the particles,
  // spread evenly over the (index-sorted) resampled set, with draws from the global prior.
  int injected = 0;
  if (inject_probability > 0.0) {
    const double expected = inject_probability * static_cast<double>(n_next);
    const std::size_t count = static_cast<std::size_t>(std::floor(expected + rng.uniform()));
    if (count > 0) {
      const double stride = static_cast<double>(n_next) / static_cast<double>(count);
      for (std::size_t j = 0; j < count; ++j) {
        const std::size_t slot = std::min(n_next - 1, static_cast<std::size_t>(j * stride));
        RandomStream inject_rng(config_.seed, frame_, slot, StreamPurpose::kRecovery);
        next[slot] = sample_global(inject_rng);
      }
      injected = static_cast<int>(count);
      // As ROS AMCL: restart the averages after an injection, so that one bad spell does not
      // keep injecting for ~1/alpha_slow frames.
      w_slow_ = w_fast_ = 0.0;
    }
  }
  particles_ = std::move(next);
  log_weights_.assign(n_next, 0.0);
  weights_.assign(n_next, 1.0 / static_cast<double>(n_next));
  log_likelihood_.assign(n_next, 0.0);
  estimate_.resampled = true;
  estimate_.injected = injected;
}

}  // namespace raymcl
