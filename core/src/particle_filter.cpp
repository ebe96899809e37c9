#include "raymcl/particle_filter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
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
    case FilterStatus::kInitializing:
      return "INITIALIZING";
    case FilterStatus::kTracking:
      return "TRACKING";
    case FilterStatus::kUncertain:
      return "UNCERTAIN";
    case FilterStatus::kLost:
      return "LOST";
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

template <class Draw>
void ParticleFilter::restart_cloud(int n, Draw draw) {
  particles_.assign(n, Particle{});
  ++frame_;
  const std::uint64_t frame = frame_;
  parallel_for(n, 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      RandomStream rng(config_.seed, frame, i, StreamPurpose::kInit);
      particles_[i] = draw(rng);
    }
  });
  log_weights_.assign(n, 0.0);
  weights_.assign(n, 1.0 / n);
  log_likelihood_.assign(n, 0.0);
  w_slow_ = w_fast_ = 0.0;
  recovering_ = false;
  search_pending_ = false;
  recovered_streak_ = 0;
  estimate_ = FilterEstimate{};
  estimate_.particle_count = n;
}

void ParticleFilter::init_gaussian(const Pose3d& T_map_cam, const Vector6d& sigma, int particles) {
  if (particles < 0) throw std::invalid_argument("filter: negative particle count");
  if (!sigma.allFinite() || (sigma.array() < 0).any())
    throw std::invalid_argument("filter: initial sigma must be finite and non-negative");
  const int n = particles > 0 ? particles : config_.initial_particles;
  restart_cloud(n, [&](RandomStream& rng) {
    Particle p;
    // One draw per statement (C++ leaves the order of constructor arguments unspecified: clang
    // drew x first where g++ drew z first, so one seed gave two clouds); z, y, x is g++'s order.
    const double dz = rng.normal(0, sigma[2]);
    const double dy = rng.normal(0, sigma[1]);
    const double dx = rng.normal(0, sigma[0]);
    const Eigen::Vector3d dp(dx, dy, dz);
    const double droll = rng.normal(0, sigma[3]), dpitch = rng.normal(0, sigma[4]),
                 dyaw = rng.normal(0, sigma[5]);
    // Perturbations in the map frame: yaw about map Z, as the sigmas are documented.
    p.T_map_cam.linear() = rpy_to_rotation(droll, dpitch, dyaw) * T_map_cam.linear();
    p.T_map_cam.translation() = T_map_cam.translation() + dp;
    return p;
  });
  estimate_.pose = weighted_mean({T_map_cam}, {1.0});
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
  restart_cloud(n, [this](RandomStream& rng) { return sample_global(rng); });
  search_pending_ = config_.global_search.rounds > 0;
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

namespace {

/// Per-thread buffer for one particle's simulated depths: no allocation per task or step.
float* simulated_buffer(std::size_t size) {
  thread_local std::vector<float> buffer;
  if (buffer.size() < size) buffer.resize(size);
  return buffer.data();
}

/// Interleaves the low 14 bits of v with zeros (one axis of a 2D Morton code).
std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0x3fff;
  v = (v | (v << 8)) & 0x00ff00ff;
  v = (v | (v << 4)) & 0x0f0f0f0f;
  v = (v | (v << 2)) & 0x33333333;
  v = (v | (v << 1)) & 0x55555555;
  return v;
}

/// Side (m) of the cells particles are grouped by for tracing.
constexpr double kTraceCell = 2.0;
/// A cloud spanning at most this (m) in x and y is traced in index order: its particles look at
/// the same part of the map anyway (a tracking cloud).
constexpr double kCompactCloud = 4.0 * kTraceCell;

/// Particle indices in a spatially coherent trace order (low 32 bits of each entry; the high
/// bits hold the sort key): a Z-order curve over kTraceCell cells, then heading octant.
/// Particles traced one after another then see the same walls, so the BVH nodes and triangles
/// they touch are still in cache (−5 % ray-casting time for a global cloud on Willow Garage).
/// Only the order of the work changes: each particle's weight is its own.
void coherent_particle_order(const std::vector<Particle>& particles,
                             std::vector<std::uint64_t>& order,
                             std::vector<std::uint64_t>& scratch) {
  const std::size_t n = particles.size();
  order.resize(n);
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (const Particle& p : particles) {
    const Eigen::Vector3d t = p.T_map_cam.translation();
    lo_x = std::min(lo_x, t.x()), hi_x = std::max(hi_x, t.x());
    lo_y = std::min(lo_y, t.y()), hi_y = std::max(hi_y, t.y());
  }
  const bool compact =
      !(hi_x - lo_x > kCompactCloud || hi_y - lo_y > kCompactCloud);  // NaN: compact
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t key = 0;
    if (!compact) {
      const Eigen::Vector3d t = particles[i].T_map_cam.translation();
      const Eigen::Vector3d f = particles[i].T_map_cam.linear().col(2);  // optical axis
      const auto cell = [](double v, double lo) {
        return static_cast<std::uint32_t>(std::clamp((v - lo) / kTraceCell, 0.0, 16383.0));
      };
      const std::uint32_t octant =
          (f.x() < 0.0) << 2 | (f.y() < 0.0) << 1 | (std::abs(f.x()) < std::abs(f.y()));
      key = (spread_bits(cell(t.x(), lo_x)) | spread_bits(cell(t.y(), lo_y)) << 1) << 3 | octant;
    }
    order[i] = key << 32 | i;
  }
  if (compact) return;
  // Stable LSD radix sort on the 31 key bits, 8 at a time: O(n), ties stay in index order.
  scratch.resize(n);
  for (int shift = 32; shift < 64; shift += 8) {
    std::size_t start[257] = {};
    for (const std::uint64_t e : order) ++start[((e >> shift) & 0xff) + 1];
    for (int b = 0; b < 256; ++b) start[b + 1] += start[b];
    for (const std::uint64_t e : order) scratch[start[(e >> shift) & 0xff]++] = e;
    order.swap(scratch);
  }
}

/// The largest power tau in (0, 1] at which weights ∝ exp(tau · log_likelihood) keep an effective
/// sample size of at least target_ess (adaptive tempering, Jasra et al. 2011); ESS falls as tau
/// grows, so bisection finds it. `weights` receives those weights, normalised.
double adaptive_temperature(const std::vector<double>& log_likelihood, double target_ess,
                            std::vector<double>& weights) {
  const std::size_t n = log_likelihood.size();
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

}  // namespace

void ParticleFilter::score_poses(const std::vector<Pose3d>& poses,
                                 const std::vector<float>& measured_depth_m,
                                 std::vector<double>& log_likelihood) const {
  const int pixels = camera_.pixel_count();
  if (static_cast<int>(measured_depth_m.size()) != pixels)
    throw std::invalid_argument("filter: measured image has the wrong number of pixels");
  InverseDepthLikelihood::Prepared measured;
  likelihood_.prepare(measured_depth_m.data(), pixels, measured);
  log_likelihood.resize(poses.size());
  parallel_for(poses.size(), kParticleGrain, [&](std::size_t begin, std::size_t end) {
    float* simulated = simulated_buffer(static_cast<std::size_t>(pixels));
    for (std::size_t i = begin; i < end; ++i) {
      ray_caster_.render(poses[i], simulated);
      log_likelihood[i] = likelihood_.log_likelihood(measured, simulated);
    }
  });
}

void ParticleFilter::weigh(const std::vector<float>& measured_depth_m) {
  // Once per frame: the scored pixels (SPEC §2 skips those without a return), so particles
  // repeat neither the validity tests nor the divisions of the measured side. The rays of
  // unscored pixels are still cast: Embree's packet tracer can return a slightly different depth
  // for a ray (~1e-5 m, rarely) when the other lanes of its packet change, so dropping them from
  // the packets would change results.
  const int pixels = camera_.pixel_count();
  likelihood_.prepare(measured_depth_m.data(), pixels, prepared_);
  const std::size_t n = particles_.size();
  log_likelihood_.resize(n);
  coherent_particle_order(particles_, trace_order_, trace_scratch_);
  parallel_for(n, kParticleGrain, [&](std::size_t begin, std::size_t end) {
    float* simulated = simulated_buffer(static_cast<std::size_t>(pixels));
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t i = trace_order_[k] & 0xffffffffu;
      ray_caster_.render(particles_[i].T_map_cam, simulated);
      log_likelihood_[i] = likelihood_.log_likelihood(prepared_, simulated);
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
  if (valid_pixels > 0 && search_pending_) {
    search_global(measured_depth_m);
    search_pending_ = false;
  }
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
  // The recovery's own evidence: the short-term likelihood average fell below the long-term
  // one (a kidnapping, or a map that no longer fits), however compact the cloud is. A
  // recovery, once started, goes on until the fit is back where it was (hysteresis): a camera
  // that was carried away must not settle on the first place that fits almost as well.
  const double likelihood_ratio = w_slow_ > 0.0 ? w_fast_ / w_slow_ : 1.0;
  if (valid_pixels > 0) {
    // A sudden drop of this frame's fit alone (w_avg/w_slow, e.g. the frame right after a
    // kidnapping) starts it too, before w_fast has had time to follow.
    const double frame_ratio = w_slow_ > 0.0 ? std::exp(mean_pixel_ll) / w_slow_ : 1.0;
    if (likelihood_ratio < config_.uncertain_likelihood_ratio ||
        frame_ratio < config_.uncertain_likelihood_ratio) {
      recovering_ = true;
      recovered_streak_ = 0;
    } else if (recovering_) {
      recovered_streak_ =
          likelihood_ratio >= config_.recovered_likelihood_ratio ? recovered_streak_ + 1 : 0;
      if (recovered_streak_ >= config_.recovered_updates) recovering_ = false;
    }
  }
  if (valid_pixels > 0 && mean_pixel_ll < config_.lost_pixel_log_likelihood) {
    est.status = FilterStatus::kLost;
  } else if (sigma_xy > config_.lost_sigma_xy || likelihood_ratio < config_.lost_likelihood_ratio) {
    est.status = FilterStatus::kLost;
  } else if (est.cluster_mass >= config_.tracking_cluster_mass &&
             sigma_xy <= config_.tracking_sigma_xy && !recovering_) {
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

void ParticleFilter::search_global(const std::vector<float>& measured_depth_m) {
  // Annealed importance sampling on one frame (GlobalSearchParams): round r weighs the cloud by
  // exp((tau_r − tau_{r−1}) · log_likelihood), tau_r chosen adaptively, resamples and jitters, so
  // that the frame has counted once (tau = 1) when the rounds end; the cloud then meets the
  // frame again in the update proper, which estimates from it as from any other.
  const GlobalSearchParams& gs = config_.global_search;
  const std::size_t n = particles_.size();
  const double target_ess = gs.ess_fraction * static_cast<double>(n);
  std::vector<double> weights(n), scaled(n);
  double power = 0.0, jitter = 1.0;
  for (int round = 0; round < gs.rounds && power < 1.0; ++round, jitter *= gs.shrink) {
    weigh(measured_depth_m);
    double step = adaptive_temperature(log_likelihood_, target_ess, weights);
    if (power + step > 1.0) {
      step = 1.0 - power;
      for (std::size_t i = 0; i < n; ++i) scaled[i] = step * log_likelihood_[i];
      normalize_log_weights(scaled, weights);
    }
    power += step;
    ++frame_;  // Fresh random streams for each round.
    const std::uint64_t frame = frame_;
    RandomStream comb_rng(config_.seed, frame, 0, StreamPurpose::kResample);
    const auto picked = low_variance_resample(weights, n, comb_rng.uniform());
    std::vector<Particle> next(n);
    parallel_for(n, 256, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        RandomStream rng(config_.seed, frame, i, StreamPurpose::kSearch);
        Particle p = particles_[picked[i]];
        // Map-frame jitter (yaw about map Z), as init_gaussian applies its sigmas.
        const double droll = rng.normal(0, jitter * gs.sigma_tilt);
        const double dpitch = rng.normal(0, jitter * gs.sigma_tilt);
        const double dyaw = rng.normal(0, jitter * gs.sigma_yaw);
        p.T_map_cam.linear() = rpy_to_rotation(droll, dpitch, dyaw) * p.T_map_cam.linear();
        // One draw per statement, z first, as init_gaussian (and for the same reason).
        const double dz = rng.normal(0, jitter * gs.sigma_z);
        const double dy = rng.normal(0, jitter * gs.sigma_xy);
        const double dx = rng.normal(0, jitter * gs.sigma_xy);
        p.T_map_cam.translation() += Eigen::Vector3d(dx, dy, dz);
        next[i] = p;
      }
    });
    particles_ = std::move(next);
  }
}

void ParticleFilter::resample_and_recover() {
  const std::size_t n = particles_.size();
  const double ess = estimate_.effective_sample_size;
  RandomStream rng(config_.seed, frame_, 0, StreamPurpose::kResample);

  // KLD (Fox 2003): the number of bins a resampled cloud occupies sets the next count. The bins
  // are those of the particles a systematic comb of n_max teeth would pick.
  std::size_t n_next = n;
  KldHistogram histogram(config_.kld);
  if (config_.adaptive) {
    const std::size_t teeth = static_cast<std::size_t>(std::max(config_.kld.n_max, 1));
    const auto picked = low_variance_resample(weights_, teeth, rng.uniform());
    std::size_t last = static_cast<std::size_t>(-1);
    for (std::size_t idx : picked) {
      if (idx == last) continue;  // The comb is sorted: each distinct particle once.
      last = idx;
      histogram.add(particles_[idx].T_map_cam);
    }
    n_next = static_cast<std::size_t>(kld_sample_size(histogram.occupied(), config_.kld));
  }

  // Augmented MCL (Probabilistic Robotics Table 8.3): a share max(0, 1 − w_fast/w_slow) of the
  // new set comes from the global prior. As in KLD-sampling proper, those draws occupy bins
  // too, so a filter that is losing its fit grows towards n_max instead of searching the map
  // with its tracking-size cloud (SPEC §3: few particles when confident, many when lost).
  double inject_probability = 0.0;
  // Not while dead-reckoning without VO: a cloud drifting under the constant-velocity model
  // fits worse without having been carried away, and a look-alike place elsewhere would win.
  if (config_.recovery && free_space_ != nullptr && !free_space_->empty() && w_slow_ > 0.0 &&
      estimate_.odometry_used) {
    const double floor = recovering_ ? config_.recovery_min_injection : 0.0;
    inject_probability =
        std::min(std::max(1.0 - w_fast_ / w_slow_, floor), config_.max_injection_fraction);
  }
  const double inject_offset = rng.uniform();
  const auto injected_count = [&](std::size_t size) {
    return std::min(size, static_cast<std::size_t>(std::floor(
                              inject_probability * static_cast<double>(size) + inject_offset)));
  };
  std::vector<Particle> pool;  // Global draws, keyed by their index: deterministic.
  const auto draw_pool = [&](std::size_t count, bool into_histogram) {
    while (pool.size() < count) {
      RandomStream inject_rng(config_.seed, frame_, pool.size(), StreamPurpose::kRecovery);
      pool.push_back(sample_global(inject_rng));
      if (into_histogram) histogram.add(pool.back().T_map_cam);
    }
  };
  if (inject_probability > 0.0) {
    // Fixed point of n = KLD(bins of the resampled set + bins of p·n global draws); n only
    // grows and is capped by n_max, so a few rounds settle it.
    for (int round = 0; round < 16; ++round) {
      draw_pool(injected_count(n_next), config_.adaptive);
      if (!config_.adaptive) break;
      const auto grown =
          static_cast<std::size_t>(kld_sample_size(histogram.occupied(), config_.kld));
      if (grown <= n_next) break;
      n_next = grown;
    }
    draw_pool(injected_count(n_next), false);
  }
  const std::size_t count = inject_probability > 0.0 ? injected_count(n_next) : 0;

  const bool ess_low = ess < config_.resample_ess_ratio * static_cast<double>(n);
  // Adapting the count needs a resampling; do it when the target differs by more than 2×.
  const bool count_off = config_.adaptive && (n_next * 2 < n || n_next > 2 * n);
  if (!ess_low && !count_off && count == 0) return;

  const auto indices = low_variance_resample(weights_, n_next, rng.uniform());
  std::vector<Particle> next(n_next);
  for (std::size_t i = 0; i < n_next; ++i) next[i] = particles_[indices[i]];

  // The global draws replace particles spread evenly over the (index-sorted) resampled set.
  // The likelihood averages are not restarted (unlike ROS AMCL): injection goes on, and the
  // status stays UNCERTAIN/LOST, until the short-term fit is back to the long-term one.
  if (count > 0) {
    const double stride = static_cast<double>(n_next) / static_cast<double>(count);
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t slot = std::min(n_next - 1, static_cast<std::size_t>(j * stride));
      next[slot] = pool[j];
    }
  }
  particles_ = std::move(next);
  log_weights_.assign(n_next, 0.0);
  weights_.assign(n_next, 1.0 / static_cast<double>(n_next));
  log_likelihood_.assign(n_next, 0.0);
  estimate_.resampled = true;
  estimate_.injected = static_cast<int>(count);
}

}  // namespace raymcl
