#include "raymcl/particle_filter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "raymcl/parallel.hpp"
#include "raymcl/resampling.hpp"

namespace raymcl {
namespace {

using Clock = std::chrono::steady_clock;

/// Adds the milliseconds since it was made (or last lapped) to a timing field.
class Lap {
 public:
  Lap() : start_(Clock::now()) {}
  void into(double& ms) {
    const auto now = Clock::now();
    ms += std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
  }

 private:
  Clock::time_point start_;
};

/// The relocalization candidate's random streams are keyed by a seed of their own.
std::uint64_t candidate_seed(std::uint64_t seed) { return mix64(seed ^ 0x7265636f76657279ULL); }

std::vector<CameraSensor> make_sensors(const Map& map, const std::vector<CameraSensorParams>& cams,
                                       double d_max) {
  if (cams.empty()) throw std::invalid_argument("filter: at least one camera is needed");
  std::vector<CameraSensor> sensors;
  sensors.reserve(cams.size());
  for (const CameraSensorParams& c : cams) sensors.emplace_back(map, c, static_cast<float>(d_max));
  return sensors;
}

/// The measurement model at the recovery monitor's own σ² (its fit must not move with the σ² the
/// particles are weighed with).
LikelihoodParams with_fit_sigma2(LikelihoodParams params, double sigma2) {
  params.sigma2 = sigma2;
  return params;
}

}  // namespace

ParticleFilter::ParticleFilter(const Map& map, const FreeSpace* free_space,
                               const std::vector<CameraSensorParams>& cameras,
                               const FilterConfig& config)
    : map_(map),
      free_space_(free_space),
      sensors_(make_sensors(map, cameras, config.likelihood.d_max)),
      config_(config),
      likelihood_(config.likelihood),
      scorer_(likelihood_, config.scoring),
      monitor_(config.monitor),
      fit_likelihood_(with_fit_sigma2(config.likelihood, config.monitor.fit_sigma2)),
      relocalizer_(config.relocalization, candidate_seed(config.seed),
                   config.likelihood.tempering) {
  if (config.initial_particles < 1 || config.global_particles < 1 ||
      config.global_particles_min < 1 || !(config.global_particles_per_m2 >= 0.0))
    throw std::invalid_argument("filter: particle counts must be positive");
  if (!(config.resampling.ess_ratio >= 0.0 && config.resampling.ess_ratio <= 1.0))
    throw std::invalid_argument("filter: resampling.ess_ratio must be in [0, 1]");
  if (free_space_ != nullptr && !free_space_->empty())
    prior_.emplace(*free_space_, config.global_prior, sensors_.front().T_body_cam());
}

int ParticleFilter::particle_ceiling() const {
  const int n_max = config_.resampling.kld.n_max;
  return ceiling_ > 0 ? std::min(n_max, ceiling_) : n_max;
}

int ParticleFilter::global_particle_count() const {
  const double area = free_space_ != nullptr ? free_space_->area() : 0.0;
  const double wanted = std::ceil(config_.global_particles_per_m2 * area);
  return static_cast<int>(std::clamp(wanted, static_cast<double>(config_.global_particles_min),
                                     static_cast<double>(config_.global_particles)));
}

template <class Draw>
void ParticleFilter::restart_cloud(int n, Draw draw) {
  cloud_.particles.assign(static_cast<std::size_t>(n), Particle{});
  ++frame_;
  const std::uint64_t frame = frame_;
  parallel_for(cloud_.size(), 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      RandomStream rng(config_.seed, frame, i, StreamPurpose::kInit);
      cloud_.particles[i] = draw(rng, i);
      cloud_.particles[i].velocity = sample_initial_velocity(config_.motion, rng);
    }
  });
  cloud_.reset_weights();
  monitor_.reset();
  relocalizer_.reset();
  search_pending_ = false;
  verifications_pending_ = 0;
  measured_once_ = false;
  independent_draws_ = false;
  dt_since_update_ = 0.0;
  last_odometry_used_ = last_odometry_rejected_ = false;
  estimate_ = FilterEstimate{};
  estimate_.particle_count = n;
}

void ParticleFilter::init_gaussian(const Pose3d& T_map_body, const Vector6d& sigma, int particles) {
  init_gaussian(std::vector<Pose3d>{T_map_body}, sigma, particles);
}

void ParticleFilter::init_gaussian(const std::vector<Pose3d>& centres, const Vector6d& sigma,
                                   int particles) {
  if (particles < 0) throw std::invalid_argument("filter: negative particle count");
  if (!sigma.allFinite() || (sigma.array() < 0).any())
    throw std::invalid_argument("filter: initial sigma must be finite and non-negative");
  if (centres.empty()) throw std::invalid_argument("filter: no pose to initialise around");
  const int n = particles > 0 ? particles : config_.initial_particles;
  restart_cloud(n, [&](RandomStream& rng, std::size_t i) {
    const Pose3d& T_map_body = centres[i % centres.size()];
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
    p.T_map_body.linear() = rpy_to_rotation(droll, dpitch, dyaw) * T_map_body.linear();
    p.T_map_body.translation() = T_map_body.translation() + dp;
    return p;
  });
  estimate_.pose =
      weighted_mean(centres, std::vector<double>(centres.size(), 1.0 / centres.size()));
  independent_draws_ = true;
}

void ParticleFilter::init_global(int particles) {
  init_global(config_.global_prior.camera_height_min, config_.global_prior.camera_height_max,
              particles);
}

void ParticleFilter::init_global(double camera_height_min, double camera_height_max,
                                 int particles) {
  if (particles < 0) throw std::invalid_argument("filter: negative particle count");
  if (!prior_) throw std::logic_error("filter: global initialisation needs the map's free space");
  GlobalPriorParams prior = config_.global_prior;
  prior.camera_height_min = camera_height_min;
  prior.camera_height_max = camera_height_max;
  prior_.emplace(*free_space_, prior, sensors_.front().T_body_cam());
  const int n = particles > 0 ? particles : global_particle_count();
  restart_cloud(n, [this](RandomStream& rng, std::size_t) { return prior_->sample(rng); });
  search_pending_ = config_.global_search.rounds > 0;
}

void ParticleFilter::predict(const std::optional<Odometry>& odometry, double dt) {
  if (!initialized()) throw std::logic_error("filter: predict before initialisation");
  Lap lap;
  timings_ = StepTimings{};
  ++frame_;
  // An odometry jump beyond a plausible speed is rejected; the particles then move as without.
  last_odometry_rejected_ = odometry && !plausible_delta(odometry->T_prev_curr, dt, config_.motion);
  last_odometry_used_ = odometry && !last_odometry_rejected_;
  const std::optional<Odometry> used = last_odometry_used_ ? odometry : std::nullopt;
  // Time since the last odometry at the end of this step (+∞ until the first): how far the
  // particles' velocities are still the VO's (eq. 3.4).
  if (last_odometry_used_)
    seconds_without_odometry_ = 0.0;
  else if (std::isfinite(dt) && dt > 0.0)
    seconds_without_odometry_ += dt;
  predict_particles(cloud_, used, dt, seconds_without_odometry_, config_.motion, config_.seed,
                    frame_);
  relocalizer_.predict(used, dt, seconds_without_odometry_, config_.motion, frame_);
  if (std::isfinite(dt) && dt > 0.0) dt_since_update_ += dt;
  lap.into(timings_.predict_ms);
}

const CameraSensor& ParticleFilter::checked_sensor(int camera,
                                                   const std::vector<float>& measured) const {
  if (!initialized()) throw std::logic_error("filter: update before initialisation");
  if (camera < 0 || camera >= camera_count())
    throw std::invalid_argument("filter: no camera " + std::to_string(camera));
  const CameraSensor& sensor = sensors_[static_cast<std::size_t>(camera)];
  if (static_cast<int>(measured.size()) != sensor.pixel_count())
    throw std::invalid_argument("filter: measured image has the wrong number of pixels");
  return sensor;
}

double ParticleFilter::probe_weighing_ms(int particles) {
  if (particles < 1 || !independent_draws_) return 0.0;
  // What the first weighing will weigh, seen from the pose the cloud was drawn around.
  const std::vector<Particle> probe(
      cloud_.particles.begin(),
      cloud_.particles.begin() +
          static_cast<std::ptrdiff_t>(std::min<std::size_t>(particles, cloud_.size())));
  const CameraSensor& sensor = sensors_.front();
  std::vector<float> view(static_cast<std::size_t>(sensor.pixel_count()));
  sensor.render(estimate_.pose.T_map_body, view.data());
  InverseDepthLikelihood::Prepared measured;
  likelihood_.prepare(view.data(), sensor.pixel_count(), measured);
  std::vector<double> log_likelihood;
  // One weighing, caches cold: if anything it overestimates, and the first step is then smaller.
  Lap lap;
  double ms = 0.0;
  scorer_.score(probe, sensor, measured, log_likelihood);
  lap.into(ms);
  return ms / static_cast<double>(probe.size());
}

void ParticleFilter::score_poses(const std::vector<Pose3d>& poses,
                                 const std::vector<float>& measured_depth_m,
                                 std::vector<double>& log_likelihood, int camera) const {
  if (camera < 0 || camera >= camera_count())
    throw std::invalid_argument("filter: no camera " + std::to_string(camera));
  const CameraSensor& sensor = sensors_[static_cast<std::size_t>(camera)];
  if (static_cast<int>(measured_depth_m.size()) != sensor.pixel_count())
    throw std::invalid_argument("filter: measured image has the wrong number of pixels");
  InverseDepthLikelihood::Prepared measured;
  likelihood_.prepare(measured_depth_m.data(), sensor.pixel_count(), measured);
  scorer_.score_poses(poses, sensor, measured, log_likelihood);
}

const FilterEstimate& ParticleFilter::update(const std::vector<float>& measured_depth_m,
                                             int camera) {
  const CameraSensor& sensor = checked_sensor(camera, measured_depth_m);
  likelihood_.prepare(measured_depth_m.data(), sensor.pixel_count(), measured_);
  const double dt = std::exchange(dt_since_update_, 0.0);
  Lap lap;
  if (measured_.size() == 0) {
    // Not one scored pixel: no information; the cloud and its weights stay as predicted.
    estimate_.valid_pixels = 0;
    estimate_.particles_weighed = 0;
    estimate_.camera = camera;
    estimate_.resampled = estimate_.relocalized = false;
    return estimate_;
  }
  weighed_ = 0;
  const Relocalizer::Weigh weigh = [&](ParticleCloud& cloud) {
    scorer_.score(cloud.particles, sensor, measured_, cloud.log_likelihood);
    weighed_ += cloud.size();
  };
  // The floor of this frame, found once: for a global cloud drawn on it, and for the monitor.
  std::optional<std::optional<FloorObservation>> floor;
  const auto frame_floor = [&]() -> const std::optional<FloorObservation>& {
    if (!floor)
      floor = observe_floor(measured_depth_m, sensor.camera(), sensor.T_body_cam(), config_.floor);
    return *floor;
  };
  double log_evidence = std::numeric_limits<double>::quiet_NaN();
  if (std::exchange(search_pending_, false)) {
    if (config_.global_prior.floor_share > 0.0 && frame_floor()) {
      // The frame shows the floor: the global cloud takes the camera's height and tilt from it
      // (docs/filter.md §2).
      const std::size_t n = cloud_.size();
      const std::uint64_t frame = ++frame_;
      const std::optional<FloorObservation>& observed = frame_floor();
      parallel_for(n, 256, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          RandomStream rng(config_.seed, frame, i, StreamPurpose::kInit);
          cloud_.particles[i] = prior_->sample(rng, i, n, observed);
          cloud_.particles[i].velocity = sample_initial_velocity(config_.motion, rng);
        }
      });
    }
    // The search's weights carry the frame once: it is not weighed again (docs/filter.md §6).
    frame_ += global_search(cloud_, weigh, config_.global_search, config_.seed, frame_ + 1);
    begin_verification();
  } else {
    // A limited first weighing of a Gaussian cloud keeps its first particles: they are
    // independent draws (particle i around centre i mod k keeps every centre), so a smaller draw
    // from the same prior (docs/filter.md §5).
    const int limit = std::exchange(first_weighing_limit_, 0);
    if (std::exchange(independent_draws_, false) && limit > 0 &&
        cloud_.size() > static_cast<std::size_t>(limit)) {
      cloud_.particles.resize(static_cast<std::size_t>(limit));
      cloud_.reset_weights();
    }
    weigh(cloud_);
    lap.into(timings_.raycast_ms);
    log_evidence = accumulate_weights();
  }
  lap.into(timings_.raycast_ms);
  // The monitor judges the fit off the floor (RecoveryMonitorParams::off_floor): floor pixels
  // fit anywhere, and a frame that sees little else is not judged (min_valid_pixels).
  const int valid_pixels = static_cast<int>(measured_.size());
  const std::uint8_t* floor_pixels =
      config_.monitor.off_floor && frame_floor() ? frame_floor()->on_floor.data() : nullptr;
  const auto observe_fit = [&](double seconds) {
    int judged = 0;
    const double fit = best_particle_fit(sensor, floor_pixels, judged);
    monitor_.observe(fit, judged, seconds, seconds_without_odometry_);
  };
  observe_fit(dt);
  lap.into(timings_.score_ms);
  estimate_cloud();
  lap.into(timings_.estimate_ms);
  if (relocalize(weigh, frame_floor, log_evidence, dt, camera)) observe_fit(0.0);
  lap.into(timings_.relocalize_ms);
  measured_once_ = true;
  const double sigma_xy =
      std::sqrt(std::max(estimate_.pose.covariance(0, 0), estimate_.pose.covariance(1, 1)));
  // After a search the frame's evidence is not defined; the mean of the likelihoods stands in.
  if (!std::isfinite(log_evidence)) {
    std::vector<double> scratch;
    log_evidence = normalize_log_weights(cloud_.log_likelihood, scratch) -
                   std::log(static_cast<double>(cloud_.size()));
  }
  estimate_.mean_pixel_log_likelihood = log_evidence / valid_pixels;
  estimate_.camera = camera;
  estimate_.recovery = monitor_.state();
  estimate_.verifying = verifications_pending_ > 0;
  // A fit not yet measured since the monitor's reset is unknown, not zero: a relocalization
  // that lands on the true place while the camera sees only floor is not LOST.
  const double fit_fast =
      monitor_.judged() ? monitor_.state().fit_fast : std::numeric_limits<double>::quiet_NaN();
  estimate_.status =
      classify_status({sigma_xy, estimate_.cluster_mass, fit_fast,
                       monitor_.state().suspect || estimate_.verifying, measured_once_},
                      config_.status);
  RandomStream rng(config_.seed, frame_, 0, StreamPurpose::kResample);
  const int ceiling = relocalizer_.active() ? std::min(particle_ceiling(), relocalization_share())
                                            : particle_ceiling();
  estimate_.resampled = kld_resample(cloud_, config_.resampling, ceiling, rng).resampled;
  estimate_.particles_weighed = static_cast<int>(weighed_);
  lap.into(timings_.resample_ms);
  return estimate_;
}

double ParticleFilter::accumulate_weights() {
  // w_i ∝ w_i,prev · p(z | x_i) (docs/filter.md eq. 4.1); the sum Σ w_i,prev p(z | x_i) is the
  // frame's evidence under the predicted cloud, which relocalization compares.
  const std::size_t n = cloud_.size();
  std::vector<double> log_prior_weighted(n), scratch;
  for (std::size_t i = 0; i < n; ++i)
    log_prior_weighted[i] =
        std::log(std::max(cloud_.weights[i], 1e-300)) + cloud_.log_likelihood[i];
  const double log_evidence = normalize_log_weights(log_prior_weighted, scratch);
  for (std::size_t i = 0; i < n; ++i) cloud_.log_weights[i] += cloud_.log_likelihood[i];
  normalize_log_weights(cloud_.log_weights, cloud_.weights);
  return log_evidence;
}

double ParticleFilter::best_particle_fit(const CameraSensor& sensor, const std::uint8_t* excluded,
                                         int& judged) const {
  const auto best = std::max_element(cloud_.weights.begin(), cloud_.weights.end());
  const std::size_t i = static_cast<std::size_t>(best - cloud_.weights.begin());
  return scorer_.explained_fraction(fit_likelihood_, cloud_.particles[i].T_map_body, sensor,
                                    measured_, excluded, judged);
}

void ParticleFilter::estimate_cloud() {
  const int searches = estimate_.searches;
  FilterEstimate est;
  est.pose = heaviest_cluster_estimate(cloud_.poses(), cloud_.weights, config_.cluster,
                                       &est.cluster_mass, &est.cluster_count);
  est.particle_count = static_cast<int>(cloud_.size());
  est.effective_sample_size = effective_sample_size(cloud_.weights);
  est.valid_pixels = static_cast<int>(measured_.size());
  est.odometry_used = last_odometry_used_;
  est.odometry_rejected = last_odometry_rejected_;
  est.searches = searches;
  estimate_ = est;
}

void ParticleFilter::begin_verification() {
  verifications_pending_ = config_.relocalization.verify_searches;
  relocalizer_.defer(config_.relocalization.verify_delay_s);
}

int ParticleFilter::search_particle_count(std::size_t weighings_per_step, double dt) const {
  const int wanted = global_particle_count();
  if (ceiling_ <= 0 || config_.global_search.rounds <= 0) return wanted;
  // Under a budget, as many as the search can weigh in all its rounds within max_search_s at
  // this step's share: a search that outlasts the frames it was started for finds a camera that
  // has moved on (its motion is replayed, but its frame grows stale) and holds a growing record.
  const double frame_s = std::clamp(std::isfinite(dt) ? dt : 0.0, 1.0 / 120.0, 1.0);
  const double steps = std::max(1.0, config_.relocalization.max_search_s / frame_s);
  const double affordable = static_cast<double>(weighings_per_step) * steps /
                            static_cast<double>(config_.global_search.rounds);
  const int floor_count = std::min(wanted, config_.resampling.kld.n_min);
  return static_cast<int>(std::clamp(std::floor(affordable), static_cast<double>(floor_count),
                                     static_cast<double>(wanted)));
}

int ParticleFilter::relocalization_share() const {
  return ceiling_ > 0 ? std::max(1, ceiling_ / 2) : std::numeric_limits<int>::max();
}

void ParticleFilter::weigh_search_range(ParticleCloud& cloud, std::size_t begin, std::size_t end) {
  const CameraSensor& sensor = sensors_[static_cast<std::size_t>(search_camera_)];
  if (begin == 0 && end == cloud.size()) {
    scorer_.score(cloud.particles, sensor, search_measured_, cloud.log_likelihood);
  } else {
    search_particles_.assign(cloud.particles.begin() + static_cast<std::ptrdiff_t>(begin),
                             cloud.particles.begin() + static_cast<std::ptrdiff_t>(end));
    scorer_.score(search_particles_, sensor, search_measured_, search_log_likelihood_);
    std::copy(search_log_likelihood_.begin(), search_log_likelihood_.end(),
              cloud.log_likelihood.begin() + static_cast<std::ptrdiff_t>(begin));
  }
  weighed_ += end - begin;
}

bool ParticleFilter::relocalize(const Relocalizer::Weigh& weigh, const FrameFloor& frame_floor,
                                double log_evidence, double dt, int camera) {
  bool switched = false;
  if (!config_.relocalization.enabled || !prior_) return switched;
  const int share = relocalization_share();
  // Under a budget the search takes what the cloud left of the ceiling this step, and at least
  // a quarter of it, so that it always progresses.
  const std::size_t search_weighings =
      ceiling_ > 0 ? static_cast<std::size_t>(std::max<long long>(
                         {static_cast<long long>(ceiling_) - static_cast<long long>(weighed_),
                          ceiling_ / 4, 1}))
                   : std::numeric_limits<std::size_t>::max();
  const WeighRange weigh_search = [&](ParticleCloud& cloud, std::size_t begin, std::size_t end) {
    weigh_search_range(cloud, begin, end);
  };
  if (!relocalizer_.active()) {
    relocalizer_.tick(dt);
    if (!monitor_.state().suspect && verifications_pending_ == 0) return switched;
    // The search weighs against this frame for as many steps as it takes (under a budget).
    search_measured_ = measured_;
    search_camera_ = camera;
    const int rounds =
        relocalizer_.start(search_particle_count(search_weighings, dt), *prior_, frame_floor(),
                           config_.motion, weigh_search, config_.global_search, frame_ + 1,
                           search_weighings, share, config_.resampling);
    frame_ += static_cast<std::uint64_t>(rounds);
    if (rounds > 0) ++estimate_.searches;
  } else if (relocalizer_.searching()) {
    relocalizer_.continue_search(weigh_search, search_weighings, config_.motion, config_.resampling,
                                 share);
  } else if (std::isfinite(log_evidence)) {
    switch (relocalizer_.step(weigh, log_evidence, estimate_.pose, config_.cluster,
                              config_.resampling, dt, frame_,
                              std::min(config_.resampling.kld.n_max, share))) {
      case RelocalizationEvent::kSwitched:
        cloud_ = relocalizer_.take();
        monitor_.reset();
        estimate_cloud();
        estimate_.relocalized = switched = true;
        begin_verification();
        break;
      case RelocalizationEvent::kConfirmed:
        monitor_.clear_suspicion();
        verifications_pending_ = 0;
        break;
      case RelocalizationEvent::kAbandoned:
        verifications_pending_ = std::max(0, verifications_pending_ - 1);
        break;
      default:
        break;
    }
  }
  estimate_.relocalizing = relocalizer_.active();
  return switched;
}

}  // namespace raymcl
